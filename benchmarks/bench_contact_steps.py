"""Steps under seabed contact: does the contact law at its defaults hold the time step down?

Run: python benchmarks/bench_contact_steps.py   (prints one table; not a unit test)

Issue 15 asks for no step-size collapse from contact stiffness at the defaults. The two seabed examples,
examples/bottom_sled.toml (20 links of chain dragged along the bed at 0.5 kn, 30 s) and
examples/mooring_catenary.toml (50 links, 376 m of them grounded, 60 s in a current), run with each
method from their steady states, with the contact law at its defaults (MoorDyn's kBot = 3e6 Pa/m and
cBot = 3e5 Pa s/m per unit contact area, times the diameter) and with both 10 times softer and 10 times
stiffer. A step held by the contact scales as the law's stiffness and damping do (as 1/c where the
damping's rate c/m limits an explicit step, as k^-1/2 where its frequency does); a collapse would show as
steps falling towards the smallest step, or rejections piling up. Columns: steps, rejected steps,
right-hand sides, the mean step (duration / steps) and the CPU time of the run after compilation
(time.process_time, the first run of each case and method not timed), with its real-time factor.

Measured 2026-12-17 (main dc95920, load 1.6, other jobs beside; steps and rejections do not vary):
- bottom_sled at the defaults: dopri5 7377 steps (4.1 ms mean, 129x real time), bs32 9692 (3.1 ms, 195x),
  ros34pw2 12373 with 2191 rejected (2.4 ms, 74x); 10x softer 656 / 841 / 1268 steps, 10x stiffer 74536 /
  98034 / 123302. The step scales as 1/c: the contact's damping rate c/m, 3e4 N s/m^2 over 28.4 kg/m, about
  1000 1/s, holds the explicit step (its stiffness's 103 rad/s would allow ~30 ms). No collapse: the
  explicit methods reject 2-3 steps of 7000-98000 and run 129-195x faster than real time at the defaults.
- mooring_catenary at the defaults: 20935 / 27542 / 36373 steps (2.9 / 2.2 / 1.7 ms, 75x / 111x / 36x);
  10x softer 10002 / 13080 / 16395 (the cable's own modes share the limit). 10x stiffer it has no steady
  state: the Newton iteration stops at a residual of 0.0088 1/s^2 after 30 iterations.
- ros34pw2 treats contact explicitly (its W holds no contact terms): 16-22 % of its steps are rejected on
  both cases, and at the defaults it is the slowest of the three here.
"""

from __future__ import annotations

import time
from pathlib import Path

import tocabs
from tocabs.case.load import load_case_text

ROOT = Path(__file__).resolve().parent.parent
CASES = ("bottom_sled", "mooring_catenary")
SCALES = (0.1, 1.0, 10.0)  # the contact law's stiffness and damping over their defaults
METHODS = ("dopri5", "bs32", "ros34pw2")
DIAMETER = 0.1  # m: both examples' chain
K_AREA, C_AREA = 3e6, 3e5  # Pa/m, Pa s/m: the defaults per unit contact area (tocabs.model.seabed)


def case_text(name: str, scale: float) -> str:
    """The example's case text with the seabed law's stiffness and damping per length scaled from their defaults."""
    text = (ROOT / "examples" / f"{name}.toml").read_text()
    if scale == 1.0:
        return text
    law = f'stiffness = "{K_AREA * DIAMETER * scale:g} Pa"\ndamping = "{C_AREA * DIAMETER * scale:g} Pa s"'
    return text.replace("[environment.seabed]", f"[environment.seabed]\n{law}", 1)


def main() -> None:
    print(f"{'case':17s} {'law':>5s} {'method':8s} {'steps':>7s} {'rejected':>8s} {'rhs':>7s} {'mean step':>10s}"
          f" {'CPU':>8s} {'x real time':>11s}  status")  # fmt: skip
    for name in CASES:
        for scale in SCALES:
            try:
                system = load_case_text(case_text(name, scale))
                start = tocabs.steady_state(system).initial_state
            except tocabs.SteadyStateError as err:
                print(f"{name:17s} {scale:5g} no steady state: {str(err)[:90]}")
                continue
            for method in METHODS:
                tocabs.simulate(system, initial=start, method=method)  # compiles; not timed
                c0 = time.process_time()
                r = tocabs.simulate(system, initial=start, method=method)
                cpu = time.process_time() - c0
                st, duration = r.stats, system.simulation.duration
                mean = duration / st["n_steps"] * 1e3
                print(f"{name:17s} {scale:5g} {method:8s} {st['n_steps']:7d} {st['n_rejected']:8d} {st['n_rhs']:7d}"
                      f" {mean:8.2f} ms {cpu:6.2f} s {duration / cpu:11.0f}  {r.status}")  # fmt: skip


if __name__ == "__main__":
    main()
