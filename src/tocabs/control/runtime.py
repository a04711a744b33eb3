"""Drives controllers during a run: sensor snapshots from the sampled outputs, actuator limits."""

from __future__ import annotations

import numpy as np

from tocabs.control.base import BodySensors, Controller, ControllerError, Sensors
from tocabs.core.rhs import Arrays
from tocabs.model import RigidBody, System

EPS = 1e-9


class ControlRuntime:
    """Holds the controllers of a run and applies their commands to ``arrays.srf_cmd``."""

    def __init__(self, system: System, controllers: list[Controller], surface_names: list[str]) -> None:
        self.controllers = list(controllers)
        self.names = surface_names
        surfaces = [sf for b in system.bodies if isinstance(b, RigidBody) for sf in b.surfaces]
        self.controlled = np.array([sf.controlled for sf in surfaces], dtype=bool)
        self.max_deflection = np.array([sf.max_deflection for sf in surfaces])
        self.max_rate = np.array([sf.max_rate for sf in surfaces])
        self.trim = [sf.deflection for sf in surfaces]
        self.bodies = [b.name for b in system.bodies]
        self.command = np.full(len(surfaces), np.nan)  # latest raw command per surface
        for c in self.controllers:  # (names used once each: checked with simulate's arguments)
            c.reset()
        self.next = np.zeros(len(self.controllers))

    def next_time(self) -> float:
        return float(self.next.min()) if len(self.next) else np.inf

    def update(self, t: float, arrays: Arrays, record: dict[str, np.ndarray]) -> None:
        """Call the controllers due at t with the snapshot ``record`` (one sampled output row)."""
        sensors = self._sensors(t, record)
        for i, c in enumerate(self.controllers):
            if self.next[i] > t + EPS:
                continue
            try:
                commands = dict(c(sensors))
            except Exception as error:  # the user's code: report it with the controller and time
                raise ControllerError(c.name, t, error) from error
            for name, value in commands.items():
                self._actuate(c, name, float(value), t, arrays)
            self.next[i] = t + c.period

    def _actuate(self, c: Controller, name: str, value: float, t: float, arrays: Arrays) -> None:
        if name not in self.names:
            raise ControllerError(c.name, t, KeyError(f"unknown surface {name!r}; surfaces: {', '.join(self.names)}"))
        k = self.names.index(name)
        if not self.controlled[k]:
            raise ControllerError(c.name, t, ValueError(f"surface {name!r} is not declared controlled"))
        self.command[k] = value
        cmd = arrays.srf_cmd[k]
        span = cmd[3] - cmd[2]
        now = cmd[1] if span <= 0 else cmd[0] + min(1.0, max(0.0, (t - cmd[2]) / span)) * (cmd[1] - cmd[0])
        trim = float(self.trim[k](t))
        target = min(max(value, -self.max_deflection[k] - trim), self.max_deflection[k] - trim)
        step = self.max_rate[k] * c.period
        target = now + min(max(target - now, -step), step)
        arrays.srf_cmd[k] = (now, target, t, t + c.period)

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
