"""Seabed contact cost: the right-hand side of a chain lying wholly on the seabed (every node in contact, with
friction) against the same chain with no seabed, 10, 100 and 1000 links.

Run: python benchmarks/bench_contact.py   (prints two tables in about a minute, once compiled; not a unit test)

Issue 15 asks that contact add at most 30 % to the right-hand side's cost where every node touches. What is
measured is that: the whole right-hand side, tocabs.core.rhs.evaluate (kinematics, loads, seabed contact,
tension solve, accelerations), called in a compiled loop (bench_core._rhs_loop) for CHUNK s of CPU time
(time.process_time), of the chain on the seabed, over the same loop of the same chain prepared without a
seabed. The two are timed one beside the other in each of ROUNDS rounds (the pair's order alternating, the
cases' order rotating), and each round gives one ratio; the table shows, per case, the median of the
ratios less 1 and, in brackets, their 25th and 75th percentiles (a loaded machine's bursts widen the upper
quartile more than they move the median). Each case is prepared INSTANCES times and the rounds cycle
through the pairs of instances: one prepared chain can run a few per cent slower than another for a whole
process (its arrays' placement in memory), which a single pair would read as a cost of contact.

Columns: flat, slope (1 deg, the chain along its contour) and grid (that slope as a 5 x 5 bathymetry grid:
each node's depth, normal and cell looked up) are the criterion's cases; frictionless (flat, no friction)
and above (the seabed 10 m below the chain: no node touches, the kernel only finds each node's penetration)
split the flat seabed's cost; again (the no-seabed chain prepared anew) is the control, whose reading is
the measurement's own noise. The second table times the contact kernel alone (contact_loads in a compiled
loop, at the state its right-hand side left) beside the no-seabed chain's, in % of the no-seabed right-hand
side: the part of the cost inside the kernel, steadier than the whole.

Measured 2026-12-17, 10:28-10:31 UTC, load 3.0-3.5 on 2 cores (other sessions' jobs running): this script
run on the branch point's sources (main 5fed4c3, "before") and on these ("now") alternately, two runs
each; medians, run 1 / run 2, at 10, 100 and 1000 links:
    whole right-hand side  before  flat +24/+28, +22/+23, +23/+22 %   grid +28/+34, +32/+32, +30/+31 %
                                   above +19/+22, +10/+13, +5/+6 %     again +2/+1, +1/+1, +1/+1 %
                           now     flat +20/+19, +20/+21, +24/+19 %   grid +21/+19, +24/+26, +27/+26 %
                                   above +11/+9, +9/+5, +10/+5 %       again +3/-0, +1/+1, +0/+1 %
    kernel alone           before  flat +18/+18, +19/+18, +19/+19 %   grid +23/+23, +27/+27, +27/+27 %
                           now     flat +9/+9, +16/+16, +18/+18 %     grid +12/+12, +23/+23, +24/+25 %
(slope within 5 points of flat, frictionless within 4; quartiles at 10 links now: flat +14..+34 and
+14..+27, grid +14..+35 and +14..+31 %; before: flat +22..+36, +23..+45, grid +23..+40, +26..+52 %.) An
earlier pair of runs (10:09-10:14, load 5.5-6.0, before the grid's guessed-cell path below): now flat
+16/+16, +21/+20, +21/+29 %, grid +21/+20, +27/+28, +26/+30 %; before flat +25/+27, grid +30/+29, +29/+31,
+30/+32 %. At 10 links the criterion is now met with a margin (medians flat +16 to +20 %, grid +19 to
+21 %; before +24 to +34 %); at 100 and 1000 links the grid went from +29 to +32 % to +24 to +30 % (the
kernel alone 27 -> 23-25 %) and flat stays at +19 to +29 %: within 30 % by every median, by 0 to 6 points
on the grid, the upper quartiles above it. (The earlier figures of +10 to +27 % came from the
medians of 7 unpaired rounds, whose control swung by up to 20 points.)

Where the 10-link cost went. The kernel read some 15 arrays from the records (wk.pos, m.sb_link, ...); each
read counts a reference (an atomic increment, and an atomic decrement where the variable dies), and numba's
reference-count pruning leaves them where a loop or a branch lies between: 24 increment and 28 decrement calls
in contact_loads' compiled code, some 0.2 us per call, as much as the contact law of 10 nodes. The kernel now
reads them as borrowed views (tocabs.core.compiling.borrowed: no reference held), which left 5 and 6 (the
arguments'). Timed with scratch variants of the kernel in the whole right-hand side (fresh numba caches,
paired as here, load 3-4): flat +23 -> +15 %, grid +31 -> +19 %, no node touching +17 -> +8 % at 10 links; the
kernel alone 0.43 -> 0.23 us per call flat, 0.54 -> 0.32 us grid, 0.30 -> 0.10 us with nothing touching. The
same variants located the rest: a kernel doing nothing, or only zeroing wk.bed, costs nothing measurable (-2
to +1 %); before the change, without the node loop +16-18 % (the fixed cost), without the tow point's track
and heading (_origin) no change, without friction 0-5 points. What remains at 10 links: the contact law, some
15 ns per node (flat; the grid's lookup 7-8 ns more: the cell test, the clamping, the normal's square root and
division), 9 % (flat) and 12-13 % (grid) of the right-hand side in the kernel, and 7-11 points outside it, in
the first call of each right-hand side: the kernel called twice per right-hand side (scratch, load 3.1-3.7)
adds only the kernel alone's cost for the second call (flat +18 -> +26 %, grid +20 -> +36 %; the kernel alone
+8 and +13 points a call), so the first call's excess is, most likely, the kernel's code and data going cold
between right-hand sides (instruction fetch, branch history, the contact arrays: the rest of evaluate runs
through more code than the caches hold), not the call, the arithmetic or the writes to wk.q (the kernel
without them reads the same). dydt and wk.bed of the bench chains (10 and 100 links, every shape, at rest and
with random link rates, at t = 0 and 3.7 s) are the old kernel's bit for bit. The grid's lookup then evaluates
the patch straight away where the node lies in the cell of the node before (no clamping, no search; bit for
bit the same): its contact cost at 1000 links 0.93 of before (kernel alone +26/+26 % against +28 %, scratch
variants at load 3.1-3.4). Tried and dropped: one division for both friction parts (10 links +14/+19 % against
+16/+19 % flat/grid, within the noise; 1000 links no gain), the arrays passed to the node loop as arguments
instead of the records (1 point of the kernel alone at 10 links: within the noise).

Before (this file's history in git): the kernel was made one pass over the nodes, the records passed by
reference (tocabs.core.compiling.record), the grid's bilinear patches precomputed per cell, friction given
one division per part, and contact_loads compiled with fast-math "contract"; the right-hand side's cost over
the no-seabed chain went from +48 to +75 % to the "before" figures above.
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
