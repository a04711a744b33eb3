"""The controller contract.

A controller is called every ``period`` seconds (from t = 0) with a read-only :class:`Sensors`
snapshot and returns commanded deflections (rad) for named surfaces ("body.surface", surfaces
declared ``controlled``). Between calls the command is held (zero-order hold); the actuator moves the
surface from its present command towards the new one within its rate limit and saturation
(``LiftingSurface.max_rate``, ``max_deflection``), so limits hold at every instant. The command is
added to the surface's scheduled deflection (its trim). Sensor noise (standard deviations per
quantity) and a delay of whole periods are optional. An exception raised by a controller stops the
run; its status names the controller, the time and the original message, and the results are kept.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from numbers import Integral, Real

import numpy as np

NOISY = ("depth", "yaw", "pitch", "roll", "tension", "tow_tension")


@dataclass(frozen=True)
class BodySensors:
    """What a body's sensors read. SI units, angles in rad.

    depth m; position (3,) mass centre in M, m; euler (yaw, pitch, roll) relative to M; velocity (3,)
    relative to the fluid, body axes, m/s (NaN for point bodies); angular_velocity (3,) body axes,
    rad/s (NaN for point bodies); tension: of the link the body hangs from, N.
    """

    depth: float
    position: np.ndarray
    euler: np.ndarray
    velocity: np.ndarray
    angular_velocity: np.ndarray
    tension: float

    @property
    def yaw(self) -> float:
        return float(self.euler[0])

    @property
    def pitch(self) -> float:
        return float(self.euler[1])

    @property
    def roll(self) -> float:
        return float(self.euler[2])


@dataclass(frozen=True)
class Sensors:
    """Snapshot at ``time`` (s): tow-point tension (N), each body's sensors, surface deflections (rad)."""

    time: float
    tow_tension: float
    bodies: Mapping[str, BodySensors]
    deflections: Mapping[str, float]


@dataclass
class Controller:
    """A control law ``law(sensors) -> {surface: deflection}`` called every ``period`` s.

    noise: standard deviation of Gaussian noise added to the sensed quantities named in NOISY
    (m, rad, N); delay: the law sees the snapshot of ``delay`` periods earlier; seed: noise seed.
    surfaces: the surfaces ("body.surface") the law commands, checked against the system before a run
    starts (a command for another one then stops the run); empty: checked only when commanded.
    """

    name: str
    period: float
    law: Callable[[Sensors], Mapping[str, float]]
    noise: Mapping[str, float] = field(default_factory=dict)
    delay: int = 0
    seed: int = 0
    surfaces: Sequence[str] = ()

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise self._refuse(TypeError, "name", self.name, "a non-empty str")
        if isinstance(self.period, bool) or not isinstance(self.period, Real):
            raise self._refuse(TypeError, "period", self.period, "a positive time in s")
        if not (math.isfinite(self.period) and self.period > 0):
            raise self._refuse(ValueError, "period", self.period, "a positive time in s")
        if not callable(self.law):
            raise self._refuse(TypeError, "law", self.law, "a callable law(sensors) -> {surface: deflection in rad}")
        if not isinstance(self.noise, Mapping):
            raise self._refuse(
                TypeError, "noise", self.noise, f"a mapping of standard deviations by {', '.join(NOISY)}"
            )
        unknown = sorted(set(self.noise) - set(NOISY))
        if unknown:
            raise self._refuse(ValueError, "noise", unknown, f"quantities among {', '.join(NOISY)}")
        for key, sd in self.noise.items():
            if isinstance(sd, bool) or not isinstance(sd, Real) or not (math.isfinite(sd) and sd >= 0):
                raise self._refuse(ValueError, f"noise[{key!r}]", sd, "a standard deviation >= 0 (m, rad or N)")
        if isinstance(self.surfaces, str) or not isinstance(self.surfaces, Sequence):
            raise self._refuse(TypeError, "surfaces", self.surfaces, 'a list of surface names ("body.surface")')
        for i, surface in enumerate(self.surfaces):
            if not isinstance(surface, str) or "." not in surface:
                raise self._refuse(TypeError, f"surfaces[{i}]", surface, 'a surface name "body.surface"')
        self.surfaces = tuple(self.surfaces)
        for key in ("delay", "seed"):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, Integral):
                raise self._refuse(TypeError, key, value, "a whole number >= 0")
            if value < 0:
                raise self._refuse(ValueError, key, value, "a whole number >= 0")
        self.reset()

    def _refuse(self, error: type[Exception], key: str, value: object, expected: str) -> Exception:
        return error(f"Controller {self.name!r}: {key}: got {value!r}, expected {expected}")

    def reset(self) -> None:
        """Forget past snapshots (and reset the law if it has state)."""
        self._rng = np.random.default_rng(self.seed)
        self._queue: list[Sensors] = []
        if hasattr(self.law, "reset"):
            self.law.reset()

    def __call__(self, sensors: Sensors) -> Mapping[str, float]:
        self._queue.append(self._noisy(sensors))
        seen = self._queue[0] if len(self._queue) > self.delay else None
        if len(self._queue) > self.delay:
            self._queue.pop(0)
        return {} if seen is None else self.law(seen)

    def _noisy(self, s: Sensors) -> Sensors:
        if not self.noise:
            return s
        rng = self._rng
        sd = self.noise

        def jitter(b: BodySensors) -> BodySensors:
            euler = b.euler + rng.normal(0.0, [sd.get("yaw", 0.0), sd.get("pitch", 0.0), sd.get("roll", 0.0)])
            return BodySensors(
                b.depth + rng.normal(0.0, sd.get("depth", 0.0)), b.position, euler, b.velocity,
                b.angular_velocity, b.tension + rng.normal(0.0, sd.get("tension", 0.0)),
            )  # fmt: skip

        return Sensors(
            s.time, s.tow_tension + rng.normal(0.0, sd.get("tow_tension", 0.0)),
            {k: jitter(b) for k, b in s.bodies.items()}, s.deflections,
        )  # fmt: skip


class ControllerError(RuntimeError):
    """A controller failed during a run (it raised, or commanded an unknown or uncontrolled surface, or a
    value that is not a finite deflection): carries its name, the time and the original exception. The run
    stops with a failed status (tocabs.analysis.status.Failure.CONTROLLER) whose reason is this message; bad
    arguments to :class:`Controller` raise TypeError or ValueError when it is built."""

    def __init__(self, name: str, time: float, error: BaseException) -> None:
        self.name, self.time, self.error = name, time, error
        super().__init__(f"controller {name!r} raised at t={time:g} s: {type(error).__name__}: {error}")
