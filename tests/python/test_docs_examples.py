"""Every example of README.md and docs/*.md runs as written.

Each ```sh, ```bash and ```python block of a page is run, in the page's order, in a scratch
folder that looks like a checkout after `make install`: `airsusp` on the PATH (the
executable of this build), `scenarios/` and `examples/` of the source tree,
`build/ci/apps/airsusp` and `build/ci/python` of this build, and `my.yaml` and `car.yaml`
as the README's first example writes them (`airsusp defaults > my.yaml`,
`airsusp defaults --preset realistic > car.yaml`). A ```yaml block right after a line that
ends in "`NAME.yaml`:" is that file, written before the page's later blocks run. Shell
blocks run under `bash -e -o pipefail`; Python blocks run one after another in one
interpreter kept for the whole page, sharing their names as a reader's session would; a
`>>>` block is a session whose expected error lines are checked; a block holding
`if __name__ == "__main__":` is saved and run as its own script (as a Dask or
multiprocessing script must be).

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
FENCE = re.compile(r"^```(sh|bash|python|yaml)\n(.*?)^```", re.M | re.S)
FILE_BEFORE = re.compile(r"`([A-Za-z0-9_.-]+\.yaml)`:\s*$")
NOT_RUN = re.compile(r"<!-- not run: (.+?) -->\s*$")


def blocks_of(page: str) -> list[tuple[int, str, str, str | None]]:
    """(line, language, text, why not run) of every runnable block of a page."""
    text = (SOURCE_DIR / page).read_text(encoding="utf-8")
    out = []
    for m in FENCE.finditer(text):
        line = text.count("\n", 0, m.start()) + 1
        before = text[: m.start()].rstrip("\n").rsplit("\n", 1)[-1]
        if m.group(1) == "yaml":
            # Only a yaml block that names its file is one; the others are fragments.
            named = FILE_BEFORE.search(before)
            if named:
                out.append((line, "file:" + named.group(1), m.group(2), None))
            continue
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
    for name, extra in (("my.yaml", []), ("car.yaml", ["--preset", "realistic"])):
        done = subprocess.run([str(cli), "defaults", *extra], capture_output=True, text=True,
                              check=True)
        (folder / name).write_text(done.stdout, encoding="utf-8")
    env = python_env()
    env["PATH"] = os.pathsep.join([str(folder / "bin"), env.get("PATH", "")])
    env["PYTHONPATH"] = os.pathsep.join([str(module_dir), env.get("PYTHONPATH", "")])
    return env


# Runs the Python blocks of one page in one namespace, one block per line of its standard
# input (JSON: [line, text]), answering each with one line: "ok" or what failed. A `>>>`
# block runs statement by statement, its expected error lines compared with what is raised.
RUNNER = r'''
import json, os, sys, traceback
# The answers go out on a copy of the standard output; what the blocks print (Python's or
# the engine's own) goes to the standard error, a log file.
answers = os.fdopen(os.dup(1), "w")
os.dup2(2, 1)
sys.stdout = sys.stderr
namespace = {"__name__": "docs_example"}

def run(line, text):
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
                    return f"line {line}: {code}: expected {want!r}, raised {raised!r}"
            elif raised:
                return f"line {line}: {code}: raised {raised!r}"
        return "ok"
    try:
        exec(compile(text, f"block at line {line}", "exec"), namespace)
    except Exception:
        return f"the block at line {line} failed: " + traceback.format_exc()
    return "ok"

for request in sys.stdin:
    line, text = json.loads(request)
    print(json.dumps(run(line, text)), file=answers, flush=True)
'''


@pytest.mark.parametrize("page", PAGES)
def test_every_example_of_the_page_runs_as_written(page, tmp_path):
    blocks = blocks_of(page)
    env = scratch_checkout(tmp_path)
    runner = tmp_path / "run_blocks.py"
    runner.write_text(RUNNER, encoding="utf-8")
    log = open(tmp_path / "python.log", "w", encoding="utf-8")
    python = subprocess.Popen([sys.executable, str(runner)], cwd=tmp_path, env=env, text=True,
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=log)
    try:
        for line, language, text, why in blocks:
            if why is not None:
                assert len(why) > 10, f"{page}:{line}: say why the block is not run"
                continue
            if language.startswith("file:"):
                (tmp_path / language[5:]).write_text(text, encoding="utf-8")
                continue
            if language == "python" and 'if __name__ == "__main__":' in text:
                script = tmp_path / f"example_{line}.py"
                script.write_text(text, encoding="utf-8")
                done = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env,
                                      capture_output=True, text=True, timeout=900)
                assert done.returncode == 0, (
                    f"{page}:{line}: {done.stdout}\n{done.stderr[-3000:]}")
                continue
            if language == "python":
                python.stdin.write(json.dumps([line, text]) + "\n")
                python.stdin.flush()
                answer = json.loads(python.stdout.readline() or '"the interpreter ended"')
                assert answer == "ok", f"{page}: {answer}"
                continue
            done = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", text], cwd=tmp_path,
                                  env=env, capture_output=True, text=True, timeout=900)
            assert done.returncode == 0, (
                f"{page}:{line}: exit {done.returncode}\n{text}\n"
                f"{done.stdout[-2000:]}\n{done.stderr[-3000:]}")
    finally:
        python.stdin.close()
        python.wait(timeout=60)
        log.close()


def test_blocks_not_run_are_few_and_say_why():
    skipped = [(page, line, why) for page in PAGES for line, _, _, why in blocks_of(page)
               if why is not None]
    run = [(page, line) for page in PAGES for line, _, _, why in blocks_of(page) if why is None]
    assert len(skipped) <= 12, skipped
    assert len(run) >= 20, run
