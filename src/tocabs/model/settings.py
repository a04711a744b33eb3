"""How a dynamic run is integrated and sampled."""

from __future__ import annotations

import math
from dataclasses import dataclass

from tocabs.model.errors import ModelError, check_positive

METHODS = ("dopri5", "bs32", "rk4", "ros34pw2")
STARTS = ("steady", "straight")


@dataclass(frozen=True)
class SimulationSettings:
    """Integration settings.

    duration, output_interval: s. start: initial condition: "steady" (default: the equilibrium in M at
    the t = 0 speed and heading, tocabs.steady_state) or "straight" (every link along -x of M, bodies
    aligned with M, at rest relative to M). method: "dopri5" (adaptive Dormand-Prince 5(4), default), "bs32" (adaptive
    Bogacki-Shampine 3(2)), "rk4" (classical, fixed step) or "ros34pw2" (linearly implicit Rosenbrock-W
    3(2), tocabs.core.implicit: steps not held by the fastest link modes). rtol, atol: error tolerances of the
    adaptive methods on link directions (1) and their rates (1/s). step: the fixed step of "rk4", s
    (also the first trial step of the adaptive methods). max_step: upper bound on adaptive steps, s.
    """

    duration: float = 60.0
    output_interval: float = 0.1
    start: str = "steady"
    method: str = "dopri5"
    rtol: float = 1e-6
    atol: float = 1e-6
    step: float = 0.01
    max_step: float = math.inf

    def __post_init__(self) -> None:
        p = ("simulation",)
        object.__setattr__(self, "duration", check_positive((*p, "duration"), self.duration, "s"))
        object.__setattr__(self, "output_interval", check_positive((*p, "output_interval"), self.output_interval, "s"))
        if self.start not in STARTS:
            raise ModelError((*p, "start"), self.start, " or ".join(f'"{s}"' for s in STARTS))
        if self.method not in METHODS:
            raise ModelError((*p, "method"), self.method, "one of " + ", ".join(f'"{m}"' for m in METHODS))
        object.__setattr__(self, "rtol", check_positive((*p, "rtol"), self.rtol, "(relative)"))
        object.__setattr__(self, "atol", check_positive((*p, "atol"), self.atol, "(absolute)"))
        object.__setattr__(self, "step", check_positive((*p, "step"), self.step, "s"))
        if self.max_step != math.inf:
            object.__setattr__(self, "max_step", check_positive((*p, "max_step"), self.max_step, "s"))
        if self.output_interval > self.duration:
            raise ModelError((*p, "output_interval"), self.output_interval, f"at most the duration ({self.duration} s)")
        ratio = self.duration / self.output_interval
        if not ratio <= 1e9:
            expected = f"at most 1e9 outputs in {self.duration:g} s"
            raise ModelError((*p, "output_interval"), self.output_interval, expected)
        steps = round(ratio)
        if abs(steps * self.output_interval - self.duration) > 1e-9 * self.duration:
            raise ModelError(
                (*p, "output_interval"), self.output_interval, f"a divisor of the duration ({self.duration} s)"
            )
