"""Every example of README.md and docs/*.md runs as written.

Each ```sh, ```bash and ```python block of a page is run, in the page's order, in a scratch
folder that looks like a checkout after `make install`: `airsusp` on the PATH (the
executable of this build), `scenarios/` and `examples/` of the source tree,
`build/ci/apps/airsusp` and `build/ci/python` of this build, and `my.yaml` as the README's
first example writes it (`airsusp defaults > my.yaml`). Shell blocks run under
`bash -e -o pipefail`; Python blocks run one after another in one interpreter, sharing
their names as a reader's session would; a `>>>` block is a session whose expected error
lines are checked; a block holding `if __name__ == "__main__":` is saved and run as its own
script (as a Dask or multiprocessing script must be).

A block that cannot run inside the tests (it installs, it calls `make test` itself, it
needs a SLURM cluster) is preceded by a line `<!-- not run: why -->`; the test checks that
every such block says why.
"""

from __future__ import annotations

import json
import os
import pathlib
import re
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR, cli_path, python_env

PAGES = ["README.md"] + sorted(
    str(p.relative_to(SOURCE_DIR)) for p in (SOURCE_DIR / "docs").glob("*.md")
)
FENCE = re.compile(r"^```(sh|bash|python)\n(.*?)^```", re.M | re.S)
NOT_RUN = re.compile(r"<!-- not run: (.+?) -->\s*$")


def blocks_of(page: str) -> list[tuple[int, str, str, str | None]]:
    """(line, language, text, why not run) of every runnable block of a page."""
    text = (SOURCE_DIR / page).read_text(encoding="utf-8")
    out = []
    for m in FENCE.finditer(text):
        line = text.count("\n", 0, m.start()) + 1
        before = text[: m.start()].rstrip("\n").rsplit("\n", 1)[-1]
        why = NOT_RUN.search(before)
        out.append((line, m.group(1), m.group(2), why.group(1) if why else None))
    return out


def scratch_checkout(folder: pathlib.Path) -> dict[str, str]:
    """The folder as the examples expect it, and the environment they run in."""
    cli = cli_path().resolve()
    import airsusp

    module_dir = pathlib.Path(airsusp.__file__).resolve().parents[1]
    for name in ("scenarios", "examples"):
        (folder / name).symlink_to(SOURCE_DIR / name)
    (folder / "build" / "ci" / "apps").mkdir(parents=True)
    (folder / "build" / "ci" / "apps" / "airsusp").symlink_to(cli)
    (folder / "build" / "ci" / "python").symlink_to(module_dir)
    (folder / "bin").mkdir()
    (folder / "bin" / "airsusp").symlink_to(cli)
    done = subprocess.run([str(cli), "defaults"], capture_output=True, text=True, check=True)
    (folder / "my.yaml").write_text(done.stdout, encoding="utf-8")
    env = python_env()
    env["PATH"] = os.pathsep.join([str(folder / "bin"), env.get("PATH", "")])
    env["PYTHONPATH"] = os.pathsep.join([str(module_dir), env.get("PYTHONPATH", "")])
    return env


# Runs the Python blocks of one page in one namespace; a `>>>` block line by line, its
# expected error lines compared with what is raised.
RUNNER = r'''
import json, sys, traceback
blocks = json.load(open(sys.argv[1]))
namespace = {"__name__": "docs_example"}
for line, text in blocks:
    if text.lstrip().startswith(">>>"):
        statements = []
        for raw in text.splitlines():
            if raw.startswith(">>> "):
                statements.append([raw[4:], []])
            elif statements:
                statements[-1][1].append(raw)
        for code, expected in statements:
            try:
                exec(compile(code, f"block at line {line}", "single"), namespace)
                raised = None
            except Exception as e:
                raised = f"{type(e).__name__}: {e}"
            want = "\n".join(expected).strip()
            if want and want.split(":", 1)[0].endswith("Error"):
                if raised != want:
                    print(f"line {line}: {code}\n  expected {want}\n  raised   {raised}")
                    sys.exit(1)
            elif raised:
                print(f"line {line}: {code}\n  raised {raised}")
                sys.exit(1)
        continue
    try:
        exec(compile(text, f"block at line {line}", "exec"), namespace)
    except Exception:
        print(f"the block at line {line} failed:")
        traceback.print_exc(file=sys.stdout)
        sys.exit(1)
'''


@pytest.mark.parametrize("page", PAGES)
def test_every_example_of_the_page_runs_as_written(page, tmp_path):
    blocks = blocks_of(page)
    env = scratch_checkout(tmp_path)
    python_blocks: list[tuple[int, str]] = []

    def flush_python() -> None:
        if not python_blocks:
            return
        listing = tmp_path / "blocks.json"
        listing.write_text(json.dumps(python_blocks), encoding="utf-8")
        runner = tmp_path / "run_blocks.py"
        runner.write_text(RUNNER, encoding="utf-8")
        done = subprocess.run([sys.executable, str(runner), str(listing)], cwd=tmp_path,
                              env=env, capture_output=True, text=True, timeout=900)
        assert done.returncode == 0, f"{page}: {done.stdout}\n{done.stderr[-3000:]}"
        python_blocks.clear()

    for line, language, text, why in blocks:
        if why is not None:
            assert len(why) > 10, f"{page}:{line}: say why the block is not run"
            continue
        if language == "python" and 'if __name__ == "__main__":' in text:
            flush_python()
            script = tmp_path / f"example_{line}.py"
            script.write_text(text, encoding="utf-8")
            done = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env,
                                  capture_output=True, text=True, timeout=900)
            assert done.returncode == 0, f"{page}:{line}: {done.stdout}\n{done.stderr[-3000:]}"
            continue
        if language == "python":
            python_blocks.append((line, text))
            continue
        flush_python()
        done = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", text], cwd=tmp_path,
                              env=env, capture_output=True, text=True, timeout=900)
        assert done.returncode == 0, (
            f"{page}:{line}: exit {done.returncode}\n{text}\n"
            f"{done.stdout[-2000:]}\n{done.stderr[-3000:]}")
    flush_python()


def test_blocks_not_run_are_few_and_say_why():
    skipped = [(page, line, why) for page in PAGES for line, _, _, why in blocks_of(page)
               if why is not None]
    run = [(page, line) for page in PAGES for line, _, _, why in blocks_of(page) if why is None]
    assert len(skipped) <= 12, skipped
    assert len(run) >= 20, run
