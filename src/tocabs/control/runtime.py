"""Drives controllers during a run: sensor snapshots from the sampled outputs in, commands out."""

from __future__ import annotations

import copy
import math
from typing import NamedTuple

import numpy as np

from tocabs.control.base import BodySensors, Controller, ControllerError, Sensors
from tocabs.model import RigidBody, System

EPS = 1e-9


class Command(NamedTuple):
    """A controller's command for one surface: surface index, deflection (rad), hold period (s)."""

    surface: int
    value: float
    period: float


class ControlRuntime:
    """Holds the controllers of a run, calls those that are due and returns their commands.

    The run loop applies the commands to the actuators (tocabs.analysis.actuators).
    """

    def __init__(self, system: System, controllers: list[Controller], surface_names: list[str]) -> None:
        self.controllers = [_own_copy(c) for c in controllers]  # runs in two threads never share state
        self.names = surface_names
        surfaces = [sf for b in system.bodies if isinstance(b, RigidBody) for sf in b.surfaces]
        self.controlled = np.array([sf.controlled for sf in surfaces], dtype=bool)
        self.bodies = [b.name for b in system.bodies]
        self.command = np.full(len(surfaces), np.nan)  # latest raw command per surface
        for c in self.controllers:  # (names used once each: checked with simulate's arguments)
            c.reset()
        self.next = np.zeros(len(self.controllers))

    def next_time(self) -> float:
        return float(self.next.min()) if len(self.next) else np.inf

    def update(self, t: float, record: dict[str, np.ndarray]) -> list[Command]:
        """Call the controllers due at t with the snapshot ``record`` (one sampled output row); their
        commands in the order given."""
        sensors = self._sensors(t, record)
        out: list[Command] = []
        for i, c in enumerate(self.controllers):
            if self.next[i] > t + EPS:
                continue
            try:
                returned = c(sensors)
            except Exception as error:  # the user's code: report it with the controller and time
                raise ControllerError(c.name, t, error) from error
            try:
                if isinstance(returned, (str, bytes)):  # (dict("") is {}: no commands, without a word)
                    raise TypeError
                commands = dict(returned)
            except (TypeError, ValueError):  # (was: "'NoneType' object is not iterable")
                expected = "expected a dict of surface name -> deflection (rad)"
                raise ControllerError(c.name, t, TypeError(f"returned {returned!r}, {expected}")) from None
            for name, value in commands.items():
                out.append(Command(self._surface(c, name, t), _deflection(c, name, value, t), c.period))
                self.command[out[-1].surface] = out[-1].value
            self.next[i] = t + c.period
        return out

    def _surface(self, c: Controller, name: str, t: float) -> int:
        if c.surfaces and name not in c.surfaces:
            declared = ", ".join(c.surfaces)
            raise ControllerError(c.name, t, KeyError(f"surface {name!r} is not among its surfaces ({declared})"))
        if name not in self.names:
            controlled = ", ".join(n for n, on in zip(self.names, self.controlled, strict=True) if on)
            error = KeyError(f"unknown surface {name!r}; the controlled surfaces: {controlled}")
            raise ControllerError(c.name, t, error)
        k = self.names.index(name)
        if not self.controlled[k]:
            raise ControllerError(c.name, t, ValueError(f"surface {name!r} is not declared controlled"))
        return k

    def _sensors(self, t: float, rec: dict[str, np.ndarray]) -> Sensors:
        bodies = {}
        for b, name in enumerate(self.bodies):
            bodies[name] = BodySensors(
                depth=float(rec["body_position"][b, 2]), position=rec["body_position"][b].copy(),
                euler=rec["body_euler"][b].copy(), velocity=rec["body_velocity"][b].copy(),
                angular_velocity=rec["body_angular_velocity"][b].copy(), tension=float(rec["body_tension"][b]),
            )  # fmt: skip
        deflections = dict(zip(self.names, map(float, rec["deflection"]), strict=True))
        return Sensors(t, float(np.linalg.norm(rec["tow_force"])), bodies, deflections)


def _own_copy(controller: Controller) -> Controller:
    """A deep copy of ``controller`` for one run (a controller's state belongs to the run using it)."""
    try:
        return copy.deepcopy(controller)
    except Exception as error:  # a user's controller holding something that cannot be copied (a lock, a file)
        raise TypeError(
            f"controller {controller.name!r}: cannot be copied for this run ({type(error).__name__}: {error}); "
            "each run works on its own copy of its controllers, so that runs side by side never share state"
        ) from None


def _deflection(c: Controller, name: str, value: object, t: float) -> float:
    """The command ``value`` of controller c for surface ``name`` at t as a finite deflection (rad); anything
    else stops the run naming the controller, the surface and the value (a NaN reached the dynamics and
    failed the run as a non-finite state, whose advice, a smaller step, hid the cause; an infinity was
    clamped to the saturation; a text raised from float() as an internal error, or was read as a number)."""
    try:  # a text or a truth value is no deflection, though float() reads "0.1" and True (1 rad)
        number = math.nan if isinstance(value, (str, bytes, bool, np.bool_)) else float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        number = math.nan
    if not math.isfinite(number):
        expected = "expected a finite deflection in rad"
        raise ControllerError(c.name, t, ValueError(f"surface {name!r}: got {value!r}, {expected}"))
    return number
