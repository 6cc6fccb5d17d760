"""Shared fixtures of the Python tests: the repository, the command line, its scenarios.

CTest runs these against the module in the build tree (PYTHONPATH) and tells where the
`airsusp` executable of the same build is (AIRSUSP_CLI), so that every comparison with the
command line is with the same engine.
"""

from __future__ import annotations

import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(
    os.environ.get("AIRSUSP_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2])
)
SCENARIOS = SOURCE_DIR / "scenarios"
TEST2 = SCENARIOS / "test2_bump_5cm.yaml"
CLI_PREFIX = "airsusp: error: "


def cli_path() -> pathlib.Path:
    path = os.environ.get("AIRSUSP_CLI")
    if path:
        return pathlib.Path(path)
    for preset in ("py", "ci", "release", "dev"):
        candidate = SOURCE_DIR / "build" / preset / "apps" / "airsusp"
        if candidate.exists():
            return candidate
    pytest.fail("no airsusp executable: set AIRSUSP_CLI (CTest does)")


def run_cli(*args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
    """Runs the command line of the same build; its output as text."""
    done = subprocess.run(
        [str(cli_path()), *args], capture_output=True, text=True, timeout=600
    )
    if check and done.returncode != 0:
        raise AssertionError(f"airsusp {' '.join(args)} exited {done.returncode}: {done.stderr}")
    return done


def cli_error(*args: str) -> str:
    """The one-line message `airsusp` prints for bad input, without its prefix."""
    done = run_cli(*args, check=False)
    assert done.returncode == 2, done
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(CLI_PREFIX), done.stderr
    return lines[0][len(CLI_PREFIX) :]


def load_summary(folder: pathlib.Path) -> dict:
    """The runs of a folder's summary.json by key, without its "provenance" (which says
    what command wrote the file)."""
    with open(folder / "summary.json", encoding="utf-8") as f:
        summary = json.load(f)
    summary.pop("provenance")
    return summary


def without_provenance(text: str) -> str:
    """A summary.md or run CSV without what says which command wrote it: summary.md's
    "Written by airsusp ..." paragraph, a CSV's "# command: ..." line."""
    lines = text.splitlines(keepends=True)
    kept = []
    for i, line in enumerate(lines):
        if line.startswith("# command: ") or line.startswith("Written by airsusp "):
            continue
        if i > 0 and lines[i - 1].startswith("Written by airsusp ") and line == "\n":
            continue
        kept.append(line)
    return "".join(kept)


def python_env() -> dict[str, str]:
    """The environment of a child interpreter that imports the same module."""
    import airsusp

    env = dict(os.environ)
    package_parent = str(pathlib.Path(airsusp.__file__).resolve().parents[1])
    env["PYTHONPATH"] = os.pathsep.join(
        p for p in (package_parent, env.get("PYTHONPATH", "")) if p
    )
    env.setdefault("MPLBACKEND", "Agg")
    return env


@pytest.fixture(scope="session")
def test2_path() -> pathlib.Path:
    return TEST2
