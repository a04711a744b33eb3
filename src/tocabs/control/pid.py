"""PID autopilots for towed-body control surfaces (depth, pitch, depth with an inner pitch loop)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from numbers import Real

from tocabs.control.base import Controller, Sensors
from tocabs.model.schedule import Schedule


@dataclass
class PID:
    """u = kp e + ki int(e) + kd de/dt, clamped to [lo, hi], with anti-windup by conditional
    integration (the integral stops growing while the output is saturated in the error's direction).
    The derivative acts on the measurement (no kick on setpoint steps)."""

    kp: float
    ki: float = 0.0
    kd: float = 0.0
    lo: float = -math.inf
    hi: float = math.inf
    integral: float = field(default=0.0, init=False)
    previous: float | None = field(default=None, init=False)

    def reset(self) -> None:
        self.integral, self.previous = 0.0, None

    def update(self, setpoint: float, measured: float, dt: float, rate: float | None = None) -> float:
        """One step; ``rate`` (d measured/dt) replaces the finite difference when given."""
        error = setpoint - measured
        if rate is None:
            rate = 0.0 if self.previous is None else (measured - self.previous) / dt
        self.previous = measured
        raw = self.kp * error + self.ki * (self.integral + error * dt) - self.kd * rate
        u = min(max(raw, self.lo), self.hi)
        if u == raw or (u >= self.hi and error < 0) or (u <= self.lo and error > 0):
            self.integral += error * dt
        return u


def _check(factory: str, name: str, setpoint: object, **numbers: object) -> None:
    """TypeError or ValueError naming the argument of an autopilot ``factory`` that is not what it must be:
    ``setpoint`` a number or a Schedule; each of ``numbers`` a number, or a (kp, ki, kd) triple of them
    for the arguments named ``*_gains``; ``limit`` and ``max_pitch`` positive."""

    def refuse(error: type[Exception], key: str, value: object, expected: str) -> Exception:
        return error(f"{factory} {name!r}: {key}: got {value!r}, expected {expected}")

    def real(value: object) -> bool:
        return isinstance(value, Real) and not isinstance(value, bool)

    if not (isinstance(setpoint, Schedule) or real(setpoint)):
        raise refuse(TypeError, "setpoint", setpoint, "a number (m or rad) or a tocabs.Schedule of them")
    for key, value in numbers.items():
        if key.endswith("_gains"):
            if not (isinstance(value, (tuple, list)) and len(value) == 3 and all(map(real, value))):
                raise refuse(TypeError, key, value, "three numbers (kp, ki, kd)")
        elif not real(value):
            raise refuse(TypeError, key, value, "a number")
        elif key in ("limit", "max_pitch") and not value > 0:
            raise refuse(ValueError, key, value, "a positive angle in rad")


def _setpoint(value: float | Schedule, t: float) -> float:
    return float(value(t)) if isinstance(value, Schedule) else float(value)


@dataclass
class _Law:
    body: str
    surface: str

    def reset(self) -> None:
        for part in vars(self).values():
            if isinstance(part, PID):
                part.reset()


def targets(controller: Controller) -> tuple[str, str] | None:
    """(body, surface) that an autopilot of this module senses and commands; None for another law."""
    law = controller.law
    return (law.body, law.surface) if isinstance(law, _Law) else None


@dataclass
class _DepthLaw(_Law):
    setpoint: float | Schedule
    pid: PID
    period: float

    def __call__(self, s: Sensors) -> dict[str, float]:
        depth = s.bodies[self.body].depth
        return {self.surface: self.pid.update(_setpoint(self.setpoint, s.time), depth, self.period)}


@dataclass
class _PitchLaw(_Law):
    setpoint: float | Schedule
    pid: PID
    period: float

    def __call__(self, s: Sensors) -> dict[str, float]:
        b = s.bodies[self.body]
        q = float(b.angular_velocity[1])
        rate = q if math.isfinite(q) else None
        return {self.surface: self.pid.update(_setpoint(self.setpoint, s.time), b.pitch, self.period, rate)}


@dataclass
class _DepthPitchLaw(_Law):
    setpoint: float | Schedule
    outer: PID
    inner: PID
    period: float

    def __call__(self, s: Sensors) -> dict[str, float]:
        b = s.bodies[self.body]
        pitch_cmd = self.outer.update(_setpoint(self.setpoint, s.time), b.depth, self.period)
        q = float(b.angular_velocity[1])
        return {self.surface: self.inner.update(pitch_cmd, b.pitch, self.period, q if math.isfinite(q) else None)}


def DepthAutopilot(
    name: str, body: str, surface: str, setpoint: float | Schedule, kp: float, ki: float = 0.0, kd: float = 0.0,
    period: float = 0.1, limit: float = math.inf, **options,
) -> Controller:  # fmt: skip
    """Deflection of ``surface`` (rad) from the depth error of ``body`` (m). Gains in rad/m, rad/(m s),
    rad s/m; the sign of kp decides which way the surface acts (positive for a depressor whose positive
    deflection pushes the body down). ``limit`` clamps the command (anti-windup)."""
    _check("DepthAutopilot", name, setpoint, kp=kp, ki=ki, kd=kd, limit=limit)
    law = _DepthLaw(body, surface, setpoint, PID(kp, ki, kd, -limit, limit), period)
    return Controller(name, period, law, **options)


def PitchAutopilot(
    name: str, body: str, surface: str, setpoint: float | Schedule, kp: float, ki: float = 0.0, kd: float = 0.0,
    period: float = 0.1, limit: float = math.inf, **options,
) -> Controller:  # fmt: skip
    """Deflection of ``surface`` from the pitch error of ``body`` (rad); the derivative uses the pitch rate q."""
    _check("PitchAutopilot", name, setpoint, kp=kp, ki=ki, kd=kd, limit=limit)
    law = _PitchLaw(body, surface, setpoint, PID(kp, ki, kd, -limit, limit), period)
    return Controller(name, period, law, **options)


def DepthPitchAutopilot(
    name: str, body: str, surface: str, setpoint: float | Schedule, depth_gains: tuple[float, float, float],
    pitch_gains: tuple[float, float, float], max_pitch: float = math.radians(15.0), period: float = 0.1,
    limit: float = math.inf, **options,
) -> Controller:  # fmt: skip
    """Outer depth loop commanding pitch (clamped to +-max_pitch) and inner pitch loop commanding the surface."""
    _check(
        "DepthPitchAutopilot", name, setpoint, depth_gains=depth_gains, pitch_gains=pitch_gains, max_pitch=max_pitch,
        limit=limit,
    )  # fmt: skip
    outer = PID(*depth_gains, -max_pitch, max_pitch)
    inner = PID(*pitch_gains, -limit, limit)
    return Controller(name, period, _DepthPitchLaw(body, surface, setpoint, outer, inner, period), **options)
