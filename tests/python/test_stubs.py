"""The type stubs (airsusp/_core.pyi) describe the compiled module as it is: every class,
function, method and property of the stubs exists in the module, and every public name of
the module is in the stubs, so an editor's completion and a type checker see what runs."""

import ast
import inspect
import pathlib

import os

import airsusp._core as core

# The source tree's stubs (the build tree holds a copy made at build time).
STUBS = pathlib.Path(os.environ.get("AIRSUSP_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
STUBS = STUBS / "python" / "airsusp" / "_core.pyi"


def stub_tree():
    return ast.parse(STUBS.read_text(encoding="utf-8"))


def stub_names():
    """{name: set of member names} for classes, {name: None} for functions and values."""
    names = {}
    for node in stub_tree().body:
        if isinstance(node, ast.ClassDef):
            names[node.name] = {
                item.name
                for item in node.body
                if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef))
            } | {
                item.target.id
                for item in node.body
                if isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name)
            }
        elif isinstance(node, ast.FunctionDef):
            names[node.name] = None
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names[node.target.id] = None
    return names


def public(names):
    return {n for n in names if not n.startswith("_")}


def test_every_name_of_the_stubs_is_in_the_module():
    missing = []
    for name, members in stub_names().items():
        if name.startswith("_") and name != "__version__":
            continue
        if not hasattr(core, name):
            missing.append(name)
            continue
        for member in members or ():
            if member.startswith("__") and member != "__init__":
                continue
            if not hasattr(getattr(core, name), member):
                missing.append(f"{name}.{member}")
    assert missing == [], f"in _core.pyi but not in the module: {missing}"


def test_every_public_name_of_the_module_is_in_the_stubs():
    stubs = stub_names()
    missing = []
    for name in public(dir(core)):
        value = getattr(core, name)
        if inspect.ismodule(value):
            continue
        if name not in stubs:
            missing.append(name)
            continue
        if inspect.isclass(value) and stubs[name] is not None:
            for member in public(vars(value)):
                if member not in stubs[name]:
                    missing.append(f"{name}.{member}")
    assert missing == [], f"in the module but not in _core.pyi: {missing}"
