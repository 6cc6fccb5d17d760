"""reproduce(): the thesis' tests with the figures of the command line's summary.json."""

from __future__ import annotations

import json
import pathlib
import subprocess
import sys

import pytest

import airsusp
from conftest import load_summary, python_env, run_cli, without_provenance


@pytest.fixture(scope="module")
def cli_results(tmp_path_factory) -> pathlib.Path:
    out = tmp_path_factory.mktemp("cli_reproduce")
    run_cli("reproduce", "--out", str(out), "--no-figures", "--quiet")
    return out


def test_reproduce_is_summary_json(cli_results: pathlib.Path):
    report = airsusp.reproduce()
    summary = load_summary(cli_results)
    assert list(report) == list(summary)
    assert len(report) == 12
    for key in summary:
        assert report[key] == summary[key], key
    assert report.markdown == without_provenance(
        (cli_results / "summary.md").read_text(encoding="utf-8")
    )
    assert report.all_as_expected
    r = report.results["test2_bump_5cm/active"]
    assert r.metrics == summary["test2_bump_5cm/active"]
    assert r["body_accel_m_s2"].shape == (3001,)
    # Table 5.2 as the README gives it.
    peak = "max_abs_body_accel_m_s2"
    assert report["test2_bump_5cm/active"][peak] == pytest.approx(1.3964, abs=5e-5)
    assert report["test2_bump_5cm/passive"][peak] == pytest.approx(4.0747, abs=5e-5)


def test_the_acceptance_one_liner_prints_summary_json_s_figures(cli_results: pathlib.Path):
    code = "import airsusp; print(airsusp.reproduce()['test2_bump_5cm/active'])"
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=python_env(),
        cwd=str(cli_results), timeout=300, check=True,
    )
    assert done.stdout == f"{load_summary(cli_results)['test2_bump_5cm/active']}\n"


def test_reproduce_into_a_folder_writes_the_cli_s_files(cli_results: pathlib.Path, tmp_path):
    report = airsusp.reproduce(tmp_path, figures=False)
    # The same files but for the command line the CLI's name (Python's have none).
    files = ["summary.md", "test2_bump_5cm_active.csv", "test1_roll_passive.csv"]
    for name in files:
        ours = (tmp_path / name).read_text(encoding="utf-8")
        cli = (cli_results / name).read_text(encoding="utf-8")
        assert "# command: " not in ours, name
        assert without_provenance(ours) == without_provenance(cli), name
    md = (tmp_path / "summary.md").read_text(encoding="utf-8")
    assert f"\n\nWritten by airsusp {airsusp.__version__}.\n\n" in md
    assert load_summary(tmp_path) == load_summary(cli_results) == dict(report)
    provenance = json.loads((tmp_path / "summary.json").read_text())["provenance"]
    assert provenance == {"airsusp_version": airsusp.__version__, "command_line": None}


def test_an_out_dir_that_is_a_file_is_refused_as_the_command_line_refuses_it(tmp_path):
    # It used to raise "RuntimeError: filesystem error: cannot create directories".
    (tmp_path / "my.yaml").write_text("name: x\n")
    with pytest.raises(ValueError, match=r"out_dir .*my.yaml: is a file, not a folder"):
        airsusp.reproduce(tmp_path / "my.yaml")
    with pytest.raises(ValueError, match=r"out_dir .*under: .*my.yaml is a file, not a folder"):
        airsusp.reproduce(tmp_path / "my.yaml" / "under")
    with pytest.raises(ValueError, match="out_dir: an empty folder name"):
        airsusp.reproduce("")
    # A folder that cannot be made (it used to be RuntimeError: filesystem error).
    with pytest.raises(ValueError, match=r"out_dir /proc/airsusp-x: cannot create the folder"):
        airsusp.reproduce("/proc/airsusp-x", figures=False)
