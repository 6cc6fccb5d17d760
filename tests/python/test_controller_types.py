"""The controllers are listed once, in the engine's registry (controller_types()): the
scenario schema, the command line's lists and defaults, the docstrings of the module and the
package all say what it holds, and the type stubs hold no copy of the list."""

import ast
import inspect

import airsusp
import airsusp._core as core
from conftest import SOURCE_DIR, TEST2, cli_error, run_cli

STUBS = SOURCE_DIR / "python" / "airsusp" / "_core.pyi"


def names():
    return [t["name"] for t in airsusp.controller_types()]


def bounded():
    return [t["name"] for t in airsusp.controller_types() if t["bounded_command"]]


def test_the_registry_lists_the_built_in_controllers_in_order():
    types = airsusp.controller_types()
    assert names()[:4] == ["backstepping", "limited_backstepping", "skyhook", "lqr"]
    assert [t["name"] for t in types if t["continuous_time"]] == ["backstepping"]
    assert all(t["description"] for t in types)
    paths = set(airsusp.key_paths())
    for t in types:
        assert set(t["keys"]) <= paths, t["name"]
    lqr = next(t for t in types if t["name"] == "lqr")
    assert "controller.lqr.max_command_V" in lqr["keys"]


def test_the_schema_lists_every_controller():
    for preset in ("thesis", "realistic"):
        text = airsusp.defaults(preset)
        assert f"; one of {', '.join(names())}\n" in text
        for t in airsusp.controller_types():
            if t["keys"]:
                assert f"\n  {t['name']}:" in text


def test_the_command_line_lists_every_controller():
    every = ", ".join(names())
    assert cli_error("compare", "--controllers", "") == (
        f"--controllers: an empty list; give at least one of {every}"
    )
    assert cli_error("frequency", str(TEST2), "--controllers", "") == (
        f"--controllers: an empty list; give at least one of {every}"
    )
    assert f"accepted passive, {every}" in cli_error("compare", "--controllers", "nope")
    assert f"(default {','.join(bounded())})" in run_cli("robustness", "--help").stdout
    assert ",".join(bounded()) in run_cli("valve-sizing", "--help").stdout


def test_docstrings_name_the_registrys_controllers():
    every = names()
    assert all(n in airsusp.Controller.__doc__ for n in every)
    assert inspect.getdoc(core.Scenario.controller).endswith(
        ", ".join(f"'{n}'" for n in every) + "."
    )
    assert inspect.getdoc(core.Controller.name).endswith(f"or '{every[-1]}'.")
    assert "None: every controller (" + ", ".join(every) + ")" in airsusp.compare.__doc__
    last = bounded()
    assert "None: " + ", ".join(last[:-1]) + " and " + last[-1] + "." in airsusp.robustness.__doc__
    assert "{controllers}" not in airsusp.compare.__doc__
    assert "{bounded_controllers}" not in airsusp.robustness.__doc__


def test_the_stubs_hold_no_list_of_controllers():
    """A list written into the stubs would drift from the registry: they point to
    controller_types() instead."""
    tree = ast.parse(STUBS.read_text(encoding="utf-8"))
    listing = []
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            doc = ast.get_docstring(node) or ""
            if sum(f"'{n}'" in doc for n in names()) > 1:
                listing.append(node.name)
    assert listing == []
