"""Pay-out and reel-in of a cable at the tow point (paper, "Numerical Solution Procedure")."""

from __future__ import annotations

from dataclasses import dataclass

from tocabs.model.errors import ModelError, check_positive
from tocabs.model.schedule import Schedule

MODES = ("paper", "feed")


@dataclass(frozen=True)
class Payout:
    """Variable cable length at the tow point.

    cable: the cable paid out (it must start at the tow point). rate: pay-out speed schedule, m/s
    (negative = reel-in). mode "paper": the number of links is fixed; the first ``variable_links``
    links of the cable (from the tow point) change length between ``min_length`` and ``max_length``
    (m). Pay-out lengthens the variable link farthest from the tow point first, then the next
    closer; reel-in shortens the tow-point link first, then the next. The hand-over from one link to
    the next is smoothed over ``smoothing`` times (max_length - min_length) of length, so node
    positions, velocities and accelerations stay continuous. Lumped masses follow the link lengths
    (paper Eqs. 11-12); the thrust of the changing mass is neglected, as in the paper.

    mode "feed": only the tow-point link changes length. When it grows past ``max_length`` a link of
    ``max_length - min_length`` is split off below it (the new node on the straight link, with the
    velocity of that point of the link: positions and momentum are unchanged); when it shrinks below
    ``min_length`` it is merged with the link below. Any length can be deployed or recovered. The
    paid cable must carry no branches.
    """

    cable: str
    rate: Schedule
    min_length: float
    max_length: float
    variable_links: int = 1
    mode: str = "paper"
    smoothing: float = 0.2

    def __post_init__(self) -> None:
        p = ("payout",)
        if self.mode not in MODES:
            raise ModelError((*p, "mode"), self.mode, 'one of "paper", "feed"')
        if not isinstance(self.rate, Schedule):
            raise ModelError((*p, "rate"), self.rate, "a schedule of pay-out speed in m/s")
        if isinstance(self.variable_links, bool) or not isinstance(self.variable_links, int) or self.variable_links < 1:
            raise ModelError((*p, "variable_links"), self.variable_links, "an integer >= 1")
        if self.mode == "feed" and self.variable_links != 1:
            raise ModelError((*p, "variable_links"), self.variable_links, '1 in "feed" mode (the tow-point link)')
        lo = check_positive((*p, "min_length"), self.min_length, "m")
        hi = check_positive((*p, "max_length"), self.max_length, "m")
        if hi <= lo:
            raise ModelError((*p, "max_length"), self.max_length, f"a length greater than min_length ({lo:g} m)")
        object.__setattr__(self, "min_length", lo)
        object.__setattr__(self, "max_length", hi)
        s = check_positive((*p, "smoothing"), self.smoothing, "(fraction of max_length - min_length)")
        if s > 0.5:
            raise ModelError((*p, "smoothing"), self.smoothing, "a fraction in (0, 0.5]")
        object.__setattr__(self, "smoothing", s)

    def extremes(self, duration: float) -> tuple[float, float]:
        """Least and greatest cumulative pay-out (m) over [0, duration] (at breakpoints or zero crossings)."""
        times = sorted({0.0, duration, *(t for t in self.rate.times if 0.0 < t < duration)})
        values = [float(self.rate(t)) for t in times]
        cands = list(times)
        for t0, v0, t1, v1 in zip(times, values, times[1:], values[1:], strict=False):
            if v0 * v1 < 0:  # the rate changes sign inside the segment: a turning point of the total
                cands.append(t0 + (t1 - t0) * v0 / (v0 - v1))
        totals = [self.rate.integral(0.0, t) for t in cands]
        return min(totals), max(totals)
