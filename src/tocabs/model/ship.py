"""The towing vessel: mean ship frame M (speed and heading schedules) and the tow point in M."""

from __future__ import annotations

from dataclasses import dataclass, field

from tocabs.model.errors import Location, ModelError, check_finite, check_location, check_nonnegative, check_positive
from tocabs.model.schedule import Schedule

AXES = ("x", "y", "z")


@dataclass(frozen=True)
class Harmonic:
    """One harmonic of tow-point displacement along an axis of M (wave-induced ship motion).

    displacement = amplitude * sin(2 pi (t - start) / period + phase) for t >= start, 0 before.
    amplitude m, period s, phase rad, start s.
    """

    axis: str
    amplitude: float
    period: float
    phase: float = 0.0
    start: float = 0.0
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


@dataclass(frozen=True)
class Ship:
    """Motion of the mean ship frame M and of the tow point relative to M.

    speed: schedule of U_M in m/s; heading: schedule of psi_M in rad (0 = along X_R, positive turning
    from X_R towards Y_R, i.e. clockwise seen from above since Z is down). tow_point: position in M, m.
    A speed of zero with a fixed tow point is a tether anchored at that point.
    """

    speed: Schedule = field(default_factory=lambda: Schedule.constant(0.0, ("ship", "speed")))
    heading: Schedule = field(default_factory=lambda: Schedule.constant(0.0, ("ship", "heading")))
    tow_point: tuple[float, float, float] = (0.0, 0.0, 0.0)
    tow_point_motion: tuple[Harmonic, ...] = ()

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

    def breakpoints(self) -> tuple[float, ...]:
        """Times where the prescribed motion has a kink (schedule breakpoints, harmonic starts)."""
        ts = set(self.speed.times) | set(self.heading.times) | {h.start for h in self.tow_point_motion}
        return tuple(sorted(ts))
