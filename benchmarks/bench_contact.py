"""Seabed contact cost: one right-hand side of a chain lying wholly on the seabed (every node in
contact, with friction) against the same chain with no seabed, 10 to 1000 links.

Run: python benchmarks/bench_contact.py   (prints a table; nothing here is a unit test)

Issue 15 asks that contact add at most 30 % to the right-hand-side cost where every node touches. CPU time
(process_time), the cases interleaved in each of 7 rounds and the median taken, on a 2-core machine at load
3 (other jobs running): before the contact kernel was one pass (a lumping pass over the links into a scratch
array, then a per-node lookup of the seabed through a shared function), flat +48 %, +52 %, +64 % at 10, 100
and 1000 links, slope +54 %, +32 %, +57 %, grid +55 %, +74 %, +75 %; after (each node's stiffness and
tangent from the link ending there and those leaving it, a flat or plane seabed's normal computed once, the
grid looked up in a pass of its own): flat +37 %, +34 %, +15 %, slope +45 %, +40 %, +17 %, grid +47 %,
+52 %, +42 %; with the kernel then inlined into the right-hand side (no call passing the model's arrays),
another run at load 2.5: flat +33 %, +28 %, +26 %, slope +33 %, +28 %, +20 %, grid +39 %, +39 %, +44 %
(the two runs differ by up to 11 points: that is the noise at this load). The kernel alone (timed in a
compiled loop) went from 54-59 % of a free right-hand side to 21 % at 1000 links. The target holds on a
flat or sloped seabed from 100 links, about (+33 %) at 10, and not on a grid (the bilinear lookup per node,
+40 %). The same chain on a 1 deg slope (lying
along its contour) and on that slope written as a 5 x 5 bathymetry grid (each node's depth and normal
interpolated, a cell found by bisection): the slope and grid columns.

Two columns split the flat seabed's cost: "frictionless" (every node touching, no friction) and "above"
(the seabed 10 m below the chain: no node touches, the kernel only finds each node's penetration); a third,
"again", is the no-seabed chain prepared anew, a control of the measurement (each round now starting one
case later). At load 4.5 to 8 (the grid now looking first in the cell of the node before), at 10, 100 and
1000 links: flat +47 %, +28 %, +24 %, slope +54 %, +32 %, +30 %, grid +58 %, +47 %, +48 %, frictionless
+63 %, +28 %, +16 %, above +49 %, +16 %, +3 %, again +13 %, -2 %, -1 % (the noise: about 13 points at 10
links). At 10 links the chain with no node touching costs as much as contact with friction: the excess
there is a cost per call, not the contact law. The kernel timed alone in a compiled loop (contact_loads,
10 links): about 2 us per call with the seabed off (the zeroing of wk.bed and two tests), 5 us with it on
and no node touching (the kernels' records then passed by value: numba counted references to their ~110
arrays). With the records by reference (tocabs.core.compiling.record; load 2.3-2.6, one run, control -10 %,
+10 %, 0 %): flat +17 %, +22 %, +25 %, slope +18 %, +23 %, +34 %, grid +43 %, +29 %, +65 %, frictionless
+18 %, +10 %, +33 %, above -1 %, +9 %, +6 %.

A second table times the contact kernel alone (contact_loads in a compiled loop after each right-hand side,
at its state): its cost over the no-seabed chain's kernel, in % of the no-seabed right-hand side. It is
steadier than the difference of two right-hand sides (its runs agree within 2 points here, 11 on main,
where those differ by up to 25). With the grid's bilinear patches precomputed per cell
(tocabs.core.contact.grid_cells: z = a + b dx + c dy + d dx dy, no division per node) and its lookup back in
the node loop (no wk.bed_below to store and read back), measured beside main before it (2026-12-17, this
script run on main's sources and on these, alternately, two runs each, load 2.4-3.0), at 10, 100 and 1000
links:
    right-hand side  before  grid +47/+46 %, +72/+48 %, +48/+41 %   flat +22/+19 %, +36/+18 %, +46/+21 %
                             control (again) +11/-3 %, +4/-4 %, -7/+5 %
                     after   grid +24/+26 %, +42/+38 %, +34/+39 %   flat +22/+47 %, +21/+28 %, +21/+21 %
                             control (again) -1/0 %, -1/+9 %, +2/0 %
    kernel alone     before  grid +38/+28 %, +50/+39 %, +50/+42 %   flat +22/+17 %, +20/+19 %, +24/+19 %
                     after   grid +21/+23 %, +28/+28 %, +27/+27 %   flat +16/+19 %, +20/+19 %, +19/+21 %
(a third run of main at load 3.7-4.9: grid +50 %, +49 %, +87 %, kernel alone +39 %, +45 %, +59 %, its control
-2 %, 0 %, +25 %). The grid now costs 15-30 ns per node more than a plane (the normal's square root and
division, the cell test and the clamping to the grid), 4-8 points of the right-hand side. The kernel alone
meets the 30 % on the grid at every size (27-28 % at 100 and 1000 links: within the noise of it, not beyond);
the right-hand side measured whole does not at 100 and 1000 links (+34 to +42 %), about 10 points above the
kernel alone there (the flat seabed's gap is smaller: 0-9 points); flat and slope stay at 16-24 % alone.
Tried and dropped, the kernel alone no faster within the noise (or slower): the lookup in a pass of its own
(into wk.bed's columns), a loop for each shape (grid 102 us against 83 us at 1000 links), the next node's
lookup issued one node ahead, the cell index from a uniform axis's spacing (a multiply and a truncation:
twice as slow as the neighbour's cell tried first), and _seabed compiled apart (@inner) instead of inlined.

Where the time went (2026-12-17; the node loop copied into a standalone compiled loop on the 1000-link chain,
variants timed against it in 15 interleaved rounds, the median of the ratios): friction about 40 % of the grid
kernel and 60 % of the flat one, the grid's lookup about 35 % (the cell test 10-15 %, the normal's square root
and division 5 %, the clamping 4 %). The loop is bound by each node's chain of dependent operations (square
roots, divisions, multiply-add pairs), not by the records (no reference counting inside the loop; each array
is read from the records once, before it). Since: friction takes each part's speed along the unnormalised
axis and lateral (one division per part, no unit vector; the loop 0.86-0.89 of before), the cell test is one
comparison pair where the guess is a cell, wk.bed is written row by row in the node loop (no zeroing pass
with the seabed on), and contact_loads is compiled with fast-math "contract" only (a * b + c fused, one
rounding for two: 0.81-0.82 of the loop without it). dydt and wk.bed of these cases, at rest and with random
link rates, equal main's within 4.8e-15 of their largest value. Tried and dropped: one reciprocal for both
friction parts (slower), the regularised law by selects with no division (no gain), one test for both axes'
cells (as two pairs). The kernel alone, main's and this one in one process on the same records (9
interleaved rounds, load 4.4-5.2): 0.77, 0.72, 0.73 of main's on the grid at 10, 100 and 1000 links, 0.82,
0.70, 0.64 flat; over the no-seabed kernel, in % of the no-seabed right-hand side, grid +17, +20, +22 %
(main +23, +29, +30 %), flat +14, +14, +14 % (main +16, +21, +23 %). This script, on main's sources and on
these alternately, two runs each (load 5.0-5.9), at 10, 100 and 1000 links:
    right-hand side  main  grid +34/+36 %, +41/+8 %, +28/+44 %    flat +33/+33 %, +41/-6 %, +25/+29 %
                           control (again) +12/+3 %, +9/-19 %, -5/-1 %
                     now   grid +26/+32 %, +20/+28 %, +36/+28 %   flat +20/+19 %, +12/+12 %, +11/+18 %
                           control (again) -4/+9 %, -6/-2 %, -6/+1 %
    kernel alone     main  grid +24/+26 %, +30/+26 %, +28/+32 %   flat +22/+21 %, +23/+18 %, +20/+20 %
                     now   grid +20/+21 %, +22/+21 %, +27/+24 %   flat +15/+14 %, +16/+15 %, +19/+18 %
At this load the whole right-hand side's differences swing by up to 20 points (the controls), so they show
the target neither met nor missed; the kernel alone, steadier, now meets it on the grid by 3-10 points and
on a flat seabed by 11-16.
"""

from __future__ import annotations

import math
import os
import time

import numpy as np

from bench_core import _rhs_loop
from tocabs import Cable, CableType, Environment, Seabed, Section, Ship, System
from tocabs.analysis.initial import InitialState
from tocabs.core.compiling import entry
from tocabs.core.contact import contact_loads
from tocabs.core.prepared import prepare

DEPTH = 150.0
SHAPES = ("flat", "slope", "grid")
PARTS = ("frictionless", "above")  # the flat seabed's cost split: contact with no friction, and no node touching
ROUNDS = 45  # paired rounds per chain length
CHUNK = 0.01  # s of CPU time per timed loop
INSTANCES = 3  # chains prepared per case (rhs_ratios)


def grounded_chain(n_links: int, seabed: bool, shape: str = "flat") -> System:
    """5 m links of chain trailing from a tow point on the seabed, dragged at 0.5 m/s; shape "flat",
    "slope" (1 deg, descending towards +y: the chain lies along its contour) or "grid" (that slope as a
    5 x 5 bathymetry table covering the run); "frictionless" (flat, no friction) or "above" (flat, 10 m
    below the chain: no node touches, the cost of looking)."""
    law = dict(friction_axial=0.5, friction_lateral=1.0) if shape != "frictionless" else {}
    slope = math.radians(1.0)
    if shape == "slope":
        law.update(slope=slope, slope_direction=math.pi / 2)
    reach = 5.0 * n_links + 100.0
    if shape == "grid":
        g = np.linspace(-reach, reach, 5)
        law.update(bathymetry=tuple((x, y, DEPTH + math.tan(slope) * y) for x in g for y in g))
    depth = DEPTH + (math.tan(slope) * reach if shape == "grid" else 10.0 if shape == "above" else 0.0)
    env = Environment(water_depth=depth, seabed=Seabed(**law)) if seabed else Environment()
    return System(
        cables=[Cable("line", [Section("chain", 5.0 * n_links, n_links)])],
        cable_types=[CableType("chain", 0.1, 28.43, normal_drag=1.2, tangential_drag=0.01)],
        environment=env,
        ship=Ship(speed=0.5, tow_point=(0.0, 0.0, DEPTH)),
    )


def _prepared(n_links: int, seabed: bool, shape: str = "flat") -> tuple[tuple, int]:
    """The right-hand side's arguments for the chain lying 1 mm into the seabed, and the nodes in contact."""
    d = np.tile([-1.0, 0.0, 0.0], (n_links, 1))
    d[0] = [-np.sqrt(1 - 2e-4**2), 0.0, 2e-4]  # the first 5 m link dips 1 mm: the rest lies below the bed
    pr = prepare(grounded_chain(n_links, seabed, shape))
    y = InitialState(d, np.zeros_like(d)).state_vector(pr.layout, 0.0, 0.0)
    args = (y, np.zeros_like(y), pr.arrays, pr.drive, pr.work)
    _rhs_loop(10, *args)
    return args, int(np.count_nonzero(pr.work.bed[:, 0]))


@entry
def _contact_loop(count, m, wk):
    """contact_loads alone, ``count`` times, at the state the last right-hand side left in wk."""
    for i in range(count):
        contact_loads(0.001 * i, m, wk, wk.un)
    return wk.bed[1, 0]


def _median_spread(values: list[float]) -> tuple[float, float, float]:
    """(median, 25th, 75th percentile) of ``values``."""
    lo, mid, hi = np.percentile(values, [25, 50, 75])
    return float(mid), float(lo), float(hi)


def rhs_ratios(
    n_links: int, shapes: tuple[str, ...] = SHAPES + PARTS, rounds: int = ROUNDS, chunk: float = CHUNK
) -> tuple[dict[str, tuple[float, float, float]], dict[str, tuple[float, float, float]], float, dict[str, int]]:
    """The cost of each seabed case over the chain with no seabed, paired: in each of ``rounds`` rounds each
    case's right-hand side (evaluate in a compiled loop, ``chunk`` s of CPU time) is timed beside the
    no-seabed chain's (the pair's order alternating from round to round, the cases' order rotating), and
    the ratio of the two taken; per case the (median, 25th, 75th percentile) of the ratios less 1, the same
    for the contact kernel alone (contact_loads in a compiled loop at the state its right-hand side left,
    over the no-seabed chain's kernel, in parts of the no-seabed right-hand side), the no-seabed right-hand
    side's median CPU seconds, and the nodes in contact in each shape. Each case is prepared INSTANCES times
    and the rounds cycle through them (a prepared chain's memory placement can shift its cost by a few
    per cent for the whole run: "again", the no-seabed chain itself, shows it)."""
    free = [_prepared(n_links, False)[0] for _ in range(INSTANCES)]
    cases: dict[str, list[tuple]] = {}
    touching = {}
    for shape in shapes:
        cases[shape] = []
        for _ in range(INSTANCES):
            args, touching[shape] = _prepared(n_links, True, shape)
            cases[shape].append(args)
    cases["again"] = [_prepared(n_links, False)[0] for _ in range(INSTANCES)]
    t0 = time.process_time()
    _rhs_loop(1000, *free[0])
    count = max(20, int(chunk * 1000 / (time.process_time() - t0)))
    whole: dict[str, list[float]] = {k: [] for k in cases}
    alone: dict[str, list[float]] = {k: [] for k in cases}
    base: list[float] = []
    names = list(cases)
    for r in range(rounds):
        for k in names[r % len(names) :] + names[: r % len(names)]:
            pair = (free[r % INSTANCES], cases[k][(r // INSTANCES) % INSTANCES])
            rhs, kernel = {}, {}
            for i in (0, 1) if r % 2 == 0 else (1, 0):
                args = pair[i]
                t0 = time.process_time()
                _rhs_loop(count, *args)
                rhs[i] = (time.process_time() - t0) / count
                t0 = time.process_time()
                _contact_loop(count, args[2], args[4])
                kernel[i] = (time.process_time() - t0) / count
            whole[k].append(rhs[1] / rhs[0] - 1.0)
            alone[k].append((kernel[1] - kernel[0]) / rhs[0])
            base.append(rhs[0])
    spread = lambda d: {k: _median_spread(v) for k, v in d.items()}  # noqa: E731
    return spread(whole), spread(alone), float(np.median(base)), touching


def _cell(ratio: tuple[float, float, float]) -> str:
    """'+15 (+13..+17)': a ratio's median and quartiles, in %."""
    mid, lo, hi = (100.0 * v for v in ratio)
    return f"{mid:+4.0f} ({lo:+.0f}..{hi:+.0f})"


def main() -> None:
    print(f"load average {os.getloadavg()[0]:.1f}; {ROUNDS} rounds of paired CPU times (module docstring)")
    shown = (*SHAPES, *PARTS, "again")
    head = f"{'links':>6} {'no seabed':>10} {'in contact':>11} " + " ".join(f"{s:>15}" for s in shown)
    kernel = {}
    print("whole right-hand side (evaluate): added over no seabed, %, median (25th..75th percentile); no seabed, us")
    print(head)
    for n in (10, 100, 1000):
        whole, kernel[n], base, touching = rhs_ratios(n)
        assert all(touching[s] == n for s in SHAPES + PARTS[:1]) and touching["above"] == 0, touching
        print(f"{n:6d} {base * 1e6:10.1f} {n:11d} " + " ".join(f"{_cell(whole[s]):>15}" for s in shown))
    print("the contact kernel alone: added over its cost with no seabed, in % of the no-seabed right-hand side")
    print(head)
    for n, k in kernel.items():
        print(f"{n:6d} {'':>10} {'':>11} " + " ".join(f"{_cell(k[s]):>15}" for s in shown))
    print(f"load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
