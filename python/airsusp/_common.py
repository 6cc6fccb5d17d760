"""What the modules of the package share: the sources a scenario may be given as, the loader
that accepts each of them, and the docstrings' lists of controllers."""

from __future__ import annotations

import math
import numbers
import operator
import os
from collections.abc import Mapping
from typing import Any, Optional, Sequence, Union

from ._core import Scenario, controller_types

def _lists_controllers(function):
    """Fills the {controllers} and {bounded_controllers} of a docstring from the engine's
    controllers (controller_types()), so that no list of them is written here."""
    if function.__doc__ is None:  # python -OO
        return function
    types = controller_types()
    every = [t["name"] for t in types]
    bounded = [t["name"] for t in types if t["bounded_command"]]
    if len(bounded) > 1:
        bounded = [", ".join(bounded[:-1]) + " and " + bounded[-1]]
    text = function.__doc__.replace("{controllers}", ", ".join(every))
    function.__doc__ = text.replace("{bounded_controllers}", "".join(bounded))
    return function


ScenarioSource = Union[Scenario, Mapping[str, Any], str, "os.PathLike[str]"]
Overrides = Union[Mapping[str, Any], Sequence[str], None]


def load_scenario(
    source: ScenarioSource,
    overrides: Overrides = None,
    *,
    base_dir: Union[str, "os.PathLike[str]", None] = None,
) -> Scenario:
    """Loads and validates a scenario, from whichever source it is given.

    Args:
        source: a path to a scenario file (str or os.PathLike); YAML text (a str with a
            line break; ``Scenario.from_yaml`` for one-line text); a nested dict with the
            keys of a scenario file; or a Scenario (then only the overrides are applied).
        overrides: {"key.path": value} or ["key.path=value", ...], applied in order after
            the source, as the command line's ``--set``.
        base_dir: folder that relative paths in YAML text or a dict start from (a file's
            paths start from its own folder); the working folder by default.

    Returns:
        The validated Scenario.

    Raises:
        ValueError: not a valid scenario, with the message ``airsusp check`` prints
            (``origin:line:column: key.path: what is wrong, the accepted range and unit``).
    """
    if isinstance(source, Scenario):
        return source.with_overrides(overrides) if overrides else source
    if isinstance(source, Mapping):
        return Scenario.from_dict(source, base_dir=_folder(base_dir), overrides=overrides)
    if isinstance(source, str) and ("\n" in source or "\r" in source):
        return Scenario.from_yaml(source, base_dir=_folder(base_dir), overrides=overrides)
    if isinstance(source, (str, os.PathLike)):
        return Scenario.from_file(os.fspath(source), overrides=overrides)
    raise TypeError(
        "load_scenario: expected a path, YAML text, a dict or a Scenario, not "
        f"{type(source).__name__}"
    )


def _folder(base_dir: Union[str, "os.PathLike[str]", None]) -> str:
    return "." if base_dir is None else os.fspath(base_dir)


def _out_folder(out_dir: Union[str, "os.PathLike[str]", None]) -> Optional[str]:
    """An output folder as text, refused as the command line refuses --out (ValueError)
    when it is empty or it or a folder above it is a file; None stays None."""
    if out_dir is None:
        return None
    folder = os.fspath(out_dir)
    if not folder:
        raise ValueError("out_dir: an empty folder name; give the folder to write to")
    path = os.path.abspath(folder)
    missing = None  # the topmost folder that does not exist yet
    while True:
        if os.path.exists(path) and not os.path.isdir(path):
            where = "" if path == os.path.abspath(folder) else f" {path}"
            raise ValueError(f"out_dir {folder}:{where} is a file, not a folder")
        if not os.path.exists(path):
            missing = path
        parent = os.path.dirname(path)
        if parent == path:
            break
        path = parent
    if missing is not None:
        # Made now to know that it can be (a read-only place, /proc), and taken back again.
        try:
            os.makedirs(folder)
        except OSError as error:
            raise ValueError(f"out_dir {folder}: cannot create the folder: {error.strerror}") from None
        path = os.path.abspath(folder)
        while True:
            os.rmdir(path)
            if path == missing:
                break
            path = os.path.dirname(path)
    elif not os.access(folder, os.W_OK | os.X_OK):
        raise ValueError(f"out_dir {folder}: cannot write into the folder")
    return folder


def _whole(option: str, value: Any, accepted: str) -> int:
    """A whole-number option as int, refused as the command line refuses it (2.5 is not 2):
    any integer type (numpy's too) or a real number without a fraction."""
    if not isinstance(value, bool):
        try:
            return operator.index(value)
        except TypeError:
            pass
        if isinstance(value, numbers.Real) and math.isfinite(value) and float(value).is_integer():
            return int(value)
    raise ValueError(f"{option}: value {value!r} is not a whole number in {accepted}")


def _real(option: str, value: Any, unit: str) -> float:
    """A number option as float, or ValueError naming the option (not float()'s message)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{option}: value {value!r} is not a number [{unit}]")
    return float(value)
