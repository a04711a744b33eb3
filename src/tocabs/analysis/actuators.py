"""Actuators of the lifting surfaces: controller commands become ramps in the drive record, within
each surface's saturation and rate limit (tocabs.model.LiftingSurface max_deflection, max_rate)."""

from __future__ import annotations

import numpy as np

from tocabs.core.bodies import commanded_deflection
from tocabs.core.layout import CMD_FROM, CMD_T_FROM, CMD_T_TO, CMD_TO
from tocabs.model import RigidBody, System


class Actuators:
    """Saturation, rate limits and trim schedules of the surfaces of ``system`` (in tree order)."""

    def __init__(self, system: System) -> None:
        surfaces = [sf for b in system.bodies if isinstance(b, RigidBody) for sf in b.surfaces]
        self.max_deflection = np.array([sf.max_deflection for sf in surfaces])
        self.max_rate = np.array([sf.max_rate for sf in surfaces])
        self.trim = [sf.deflection for sf in surfaces]

    def apply(self, srf_cmd: np.ndarray, k: int, value: float, t: float, period: float) -> None:
        """Start the ramp of surface k at t towards ``value`` (rad), reached after ``period`` s or
        sooner by its rate limit, with trim plus command kept within the saturation."""
        now = commanded_deflection(srf_cmd, k, t)
        trim = float(self.trim[k](t))
        target = min(max(value, -self.max_deflection[k] - trim), self.max_deflection[k] - trim)
        step = self.max_rate[k] * period
        row = srf_cmd[k]
        row[CMD_FROM], row[CMD_TO] = now, now + min(max(target - now, -step), step)
        row[CMD_T_FROM], row[CMD_T_TO] = t, t + period
