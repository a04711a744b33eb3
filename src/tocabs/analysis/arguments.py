"""Checks of the Python API's arguments, made before any work: a wrong type raises TypeError, a wrong
value ValueError, each message naming the function, the argument, the value received and what is
expected (``simulate(): system: got 'case.toml' (a str), expected a tocabs.System ...``)."""

from __future__ import annotations

import math
import os
from collections.abc import Collection, Mapping, Sequence
from numbers import Integral, Real

from tocabs.analysis.initial import InitialState
from tocabs.control.base import Controller
from tocabs.control.pid import targets
from tocabs.model import RigidBody, System
from tocabs.model.settings import METHODS, STARTS

SETTING_UNITS = {"duration": "s", "output_interval": "s", "step": "s", "max_step": "s", "rtol": "", "atol": ""}
TEXT_WITH_UNIT = 'SI numbers (tocabs.case.to_si("60 s", "s") reads a value with a unit)'


def show(value: object) -> str:
    """A value and its type, shortened: ``'case.toml' (a str)``."""
    text = repr(value)
    return f"{text if len(text) <= 60 else text[:57] + '...'} (a {type(value).__name__})"


def refuse(error: type[Exception], function: str, name: str, value: object, expected: str) -> Exception:
    """The exception ``error`` for argument ``name`` of ``function``, to raise."""
    return error(f"{function}(): {name}: got {show(value)}, expected {expected}")


def check_system(function: str, system: object) -> None:
    """``system`` must be a :class:`tocabs.System`; a path says to read the case file first."""
    if isinstance(system, System):
        return
    if isinstance(system, (str, os.PathLike)):
        raise refuse(
            TypeError, function, "system", system,
            f"a tocabs.System: read the case file first, tocabs.{function}(tocabs.load_case({str(system)!r}))",
        )  # fmt: skip
    raise refuse(TypeError, function, "system", system, "a tocabs.System (from tocabs.load_case, or built directly)")


def check_number(function: str, name: str, value: object, unit: str, *, positive: bool = False) -> None:
    """``value`` must be a real number (not a bool) in ``unit`` ("" if none), finite and > 0 if ``positive``."""
    kind = "a positive number" if positive else "a number"
    expected = f"{kind} in {unit}" if unit else kind
    if isinstance(value, bool) or not isinstance(value, Real):
        hint = f"; the Python API takes {TEXT_WITH_UNIT}" if isinstance(value, str) else ""
        raise refuse(TypeError, function, name, value, expected + hint)
    if positive and not (math.isfinite(value) and value > 0):
        raise refuse(ValueError, function, name, value, expected)


def check_count(function: str, name: str, value: object, least: int) -> None:
    """``value`` must be an integer >= ``least``."""
    if isinstance(value, bool) or not isinstance(value, Integral):
        raise refuse(TypeError, function, name, value, f"an integer >= {least}")
    if value < least:
        raise refuse(ValueError, function, name, value, f"an integer >= {least}")


def check_choice(function: str, name: str, value: object, choices: Collection[str]) -> None:
    """``value`` must be one of the strings ``choices``."""
    expected = "one of " + ", ".join(map(repr, choices))
    if not isinstance(value, str):
        raise refuse(TypeError, function, name, value, expected)
    if value not in choices:
        raise refuse(ValueError, function, name, value, expected)


def check_instance(function: str, name: str, value: object, kind: type, expected: str) -> None:
    """``value`` must be None or an instance of ``kind`` (described by ``expected``)."""
    if value is not None and not isinstance(value, kind):
        raise refuse(TypeError, function, name, value, f"None or {expected}")


def check_controllers(function: str, controllers: object) -> None:
    """A sequence of :class:`tocabs.control.Controller` with names used once each."""
    if isinstance(controllers, Controller):
        raise refuse(TypeError, function, "controllers", controllers, "a list of controllers: controllers=[pilot]")
    if isinstance(controllers, (str, bytes)) or not isinstance(controllers, Sequence):
        raise refuse(TypeError, function, "controllers", controllers, "a list of tocabs.control.Controller")
    seen: dict[str, int] = {}
    for i, c in enumerate(controllers):
        if not isinstance(c, Controller):
            raise refuse(TypeError, function, f"controllers[{i}]", c, "a tocabs.control.Controller")
        if c.name in seen:
            raise refuse(
                ValueError, function, f"controllers[{i}].name", c.name,
                f"a name no other controller has (controllers[{seen[c.name]}] has it)",
            )  # fmt: skip
        seen[c.name] = i


def check_simulate(
    system: object,
    settings: Mapping[str, object],
    initial: object,
    progress: object,
    case_text: object,
    output: object,
    controllers: object,
) -> None:
    """The arguments of :func:`tocabs.simulate` (``settings``: its keyword overrides of ``[simulation]``;
    their values are checked by :class:`tocabs.SimulationSettings`)."""
    f = "simulate"
    check_system(f, system)
    for name, value in settings.items():
        if value is None:
            continue
        if name == "method":
            check_choice(f, name, value, METHODS)
        elif name == "start":
            check_choice(f, name, value, STARTS)
        else:
            check_number(f, name, value, SETTING_UNITS[name])
    check_instance(f, "initial", initial, InitialState, "a tocabs.InitialState (e.g. result.final_state)")
    if progress is not None and not callable(progress):
        raise refuse(TypeError, f, "progress", progress, "None or a callable progress(t, duration)")
    if not isinstance(case_text, str):
        raise refuse(TypeError, f, "case_text", case_text, "the case file's text (a str)")
    if output is not None and not isinstance(output, (str, os.PathLike)):
        raise refuse(TypeError, f, "output", output, "None or the path of a netCDF file to write")
    check_controllers(f, controllers)
    check_targets(f, system, controllers)


def check_targets(function: str, system: System, controllers: Sequence[Controller]) -> None:
    """The body and surface of each autopilot (tocabs.control.pid) exist, the surface controlled, and so
    does each surface another law declares (``Controller.surfaces``; a law that declares none names its
    surfaces only when called: tocabs.control.ControllerError at that time)."""
    rigid = {b.name: b for b in system.bodies if isinstance(b, RigidBody)}
    controlled = [f"{b}.{sf.name}" for b, body in rigid.items() for sf in body.surfaces if sf.controlled]
    for i, c in enumerate(controllers):
        for j, surface in enumerate(c.surfaces):
            if surface not in controlled:
                expected = "one of the controlled surfaces: " + (", ".join(controlled) or "(none: set controlled=True)")
                raise refuse(ValueError, function, f"controllers[{i}] ({c.name!r}) surfaces[{j}]", surface, expected)
        found = targets(c)
        if found is None:
            continue
        body, surface = found
        if body not in rigid:
            expected = "one of the rigid bodies: " + (", ".join(rigid) or "(none)")
            raise refuse(ValueError, function, f"controllers[{i}] ({c.name!r}) body", body, expected)
        if surface not in controlled:
            expected = "one of the controlled surfaces: " + (", ".join(controlled) or "(none: set controlled=True)")
            raise refuse(ValueError, function, f"controllers[{i}] ({c.name!r}) surface", surface, expected)
