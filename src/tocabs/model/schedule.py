"""Piecewise-linear schedules of a scalar in time (ship speed, heading, pay-out rate)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tocabs.model.errors import Location, ModelError, check_finite, check_location


@dataclass(frozen=True)
class Schedule:
    """A scalar that varies piecewise linearly between breakpoints, constant beyond the ends.

    times: breakpoint times in s, strictly increasing; values: the scalar at each breakpoint (SI).
    """

    times: tuple[float, ...]
    values: tuple[float, ...]
    location: Location = ("schedule",)  # where the schedule is, for messages, e.g. ("ship", "speed")

    def __post_init__(self) -> None:
        check_location(self.location)
        if len(self.times) == 0 or len(self.times) != len(self.values):
            raise ModelError(
                self.location,
                {"times": self.times, "values": self.values},
                "at least one [time, value] pair",
            )
        times = tuple(check_finite((*self.location, i, 0), t, "a time in s") for i, t in enumerate(self.times))
        values = tuple(check_finite((*self.location, i, 1), v, "a finite number") for i, v in enumerate(self.values))
        for i in range(1, len(times)):
            if times[i] <= times[i - 1]:
                raise ModelError((*self.location, i, 0), times[i], f"a time later than {times[i - 1]} s")
        object.__setattr__(self, "times", times)
        object.__setattr__(self, "values", values)

    @classmethod
    def constant(cls, value: float, location: Location = ("schedule",)) -> Schedule:
        """A schedule that holds ``value`` for all time."""
        return cls((0.0,), (float(value),), location)

    def __call__(self, t: float | np.ndarray) -> float | np.ndarray:
        """Value at time(s) ``t``."""
        return np.interp(t, self.times, self.values)

    def arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """(times, values) as float64 arrays, shape (k,), for the compiled kernels."""
        return np.asarray(self.times, dtype=np.float64), np.asarray(self.values, dtype=np.float64)

    def blend_half_widths(self, blend: float) -> tuple[float, ...]:
        """Half-widths h_k (s) of the blend windows [t_k - h_k, t_k + h_k] at the breakpoints, for a window ``blend``
        s wide: blend / 2, shortened to half the interval to each neighbouring breakpoint and so as to start no
        earlier than t = 0 (a breakpoint at or before t = 0 stays unblended: the run starts on its later segment).
        """
        ts = self.times
        out = []
        for k, t in enumerate(ts):
            h = min(0.5 * blend, max(t, 0.0))
            if k > 0:
                h = min(h, 0.5 * (t - ts[k - 1]))
            if k < len(ts) - 1:
                h = min(h, 0.5 * (ts[k + 1] - t))
            out.append(h if len(ts) > 1 else 0.0)
        return tuple(out)

    def integral(self, t0: float, t1: float) -> float:
        """Integral of the schedule from ``t0`` to ``t1`` (exact for the piecewise-linear form)."""
        knots = [t for t in self.times if t0 < t < t1]
        ts = np.array([t0, *knots, t1])
        ys = self(ts)
        return float(np.sum(0.5 * (ys[1:] + ys[:-1]) * np.diff(ts)))
