"""The towing vessel: mean ship frame M (speed and heading schedules) and the tow point in M."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from tocabs.model.errors import Location, ModelError, check_finite, check_location, check_nonnegative, check_positive
from tocabs.model.motion import ShipMotion
from tocabs.model.schedule import Schedule

AXES = ("x", "y", "z")


@dataclass(frozen=True)
class Harmonic:
    """One harmonic of tow-point displacement along an axis of M (wave-induced ship motion).

    displacement = r((t - start) / ramp) * amplitude * sin(2 pi (t - start) / period + phase) for t >= start, 0
    before, with the ramp r(s) = 10 s^3 - 15 s^4 + 6 s^5 for s < 1, 1 after (zero slope and curvature at both
    ends, so the motion is C2 in time). amplitude m, period s, phase rad, start s, ramp s (default one period).
    ramp = 0 starts at full amplitude: the tow point's velocity jumps by amplitude * 2 pi / period * cos(phase),
    which the cable takes by impulse-momentum; its displacement may not jump, so a start after t = 0 then needs a
    phase of 0 or 180 deg.
    """

    axis: str
    amplitude: float
    period: float
    phase: float = 0.0
    start: float = 0.0
    ramp: float | None = None
    location: Location = ("ship", "tow_point_motion", 0)  # where the harmonic is, for messages

    def __post_init__(self) -> None:
        check_location(self.location)
        if self.axis not in AXES:
            raise ModelError((*self.location, "axis"), self.axis, 'one of "x", "y", "z"')
        object.__setattr__(
            self, "amplitude", check_finite((*self.location, "amplitude"), self.amplitude, "a length in m")
        )
        object.__setattr__(self, "period", check_positive((*self.location, "period"), self.period, "s"))
        object.__setattr__(self, "phase", check_finite((*self.location, "phase"), self.phase, "an angle in rad"))
        object.__setattr__(self, "start", check_nonnegative((*self.location, "start"), self.start, "s"))
        ramp = self.period if self.ramp is None else check_nonnegative((*self.location, "ramp"), self.ramp, "s")
        object.__setattr__(self, "ramp", ramp)
        if ramp == 0.0 and self.start > 0.0 and abs(math.sin(self.phase)) > 1e-9:
            raise ModelError(
                (*self.location, "phase"),
                self.phase,
                "0 or 180 deg with ramp = 0 and a start after t = 0 (the displacement would jump by "
                f"{self.amplitude * math.sin(self.phase):.4g} m at the start), or a ramp > 0",
            )


@dataclass(frozen=True)
class Ship:
    """Motion of the mean ship frame M and of the tow point relative to M.

    speed: schedule of U_M in m/s; heading: schedule of psi_M in rad (0 = along X_R, positive turning
    from X_R towards Y_R, i.e. clockwise seen from above since Z is down). tow_point: position in M, m.
    A speed of zero with a fixed tow point is a tether anchored at that point. blend: s, the width of the window
    centred on each breakpoint of the speed and heading schedules over which the slope turns from one segment's to
    the next's (a parabola; see :meth:`Schedule.blend_half_widths`), so that U' and psi' are continuous.
    """

    speed: Schedule = field(default_factory=lambda: Schedule.constant(0.0, ("ship", "speed")))
    heading: Schedule = field(default_factory=lambda: Schedule.constant(0.0, ("ship", "heading")))
    tow_point: tuple[float, float, float] = (0.0, 0.0, 0.0)
    tow_point_motion: tuple[Harmonic, ...] = ()
    blend: float = 2.0
    motion: ShipMotion | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.speed, Schedule):
            object.__setattr__(
                self,
                "speed",
                Schedule.constant(check_finite(("ship", "speed"), self.speed, "a speed in m/s"), ("ship", "speed")),
            )
        if not isinstance(self.heading, Schedule):
            object.__setattr__(
                self,
                "heading",
                Schedule.constant(
                    check_finite(("ship", "heading"), self.heading, "an angle in rad"), ("ship", "heading")
                ),
            )
        if len(self.tow_point) != 3:
            raise ModelError(("ship", "tow_point"), self.tow_point, "three coordinates [x, y, z] in m")
        object.__setattr__(
            self,
            "tow_point",
            tuple(check_finite(("ship", "tow_point", i), v, "a length in m") for i, v in enumerate(self.tow_point)),
        )
        for h in self.tow_point_motion:
            if not isinstance(h, Harmonic):
                raise ModelError(("ship", "tow_point_motion"), h, "a list of Harmonic")
        object.__setattr__(self, "blend", check_positive(("ship", "blend"), self.blend, "s"))

    def breakpoints(self) -> tuple[float, ...]:
        """Times where the prescribed motion changes form: ends of the schedules' blend windows (unblended
        breakpoints themselves), harmonic starts and ramp ends."""
        ts = {h.start for h in self.tow_point_motion} | {h.start + h.ramp for h in self.tow_point_motion}
        for schedule in (self.speed, self.heading):
            for t, hw in zip(schedule.times, schedule.blend_half_widths(self.blend), strict=True):
                ts |= {t - hw, t + hw}
        return tuple(sorted(ts))
