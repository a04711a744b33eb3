"""Seabed contact cost: one right-hand side of a chain lying wholly on the seabed (every node in
contact, with friction) against the same chain with no seabed, 10 to 1000 links.

Run: python benchmarks/bench_contact.py   (prints a table; nothing here is a unit test)

Issue 15 asks that contact add at most 30 % to the right-hand-side cost where every node touches;
measured on a loaded 2-core machine (wall time): +3.0 % (10 links), +3.2 % (100), +9.7 % (1000); a
hostile test on 2026-12-16 timing the same kernels in CPU time (process_time, cases interleaved, median
of 7 rounds, load 3) found +53 % (10), +63 % (100), +76 % (1000) for the flat seabed and +55 %, +79 %,
+115 % for the grid, and this script at load 2.7 gave flat +27 %, +58 %, +124 %: the target is not
shown; an idle machine must decide. The same chain
on a 1 deg slope (lying along its contour) and on that slope written as a 5 x 5 bathymetry grid
(each node's depth and normal interpolated, a cell found by bisection): the last two columns. One run
at load ~6 on 2 cores (the ratios are noisy there: the flat column gave +6.8 %, +38 %, -10 % at 10,
100, 1000 links in it): slope +39 %, +37 %, +52 %, grid +50 %, +95 %, +53 % over no seabed; to be
measured on an idle machine before any claim.
"""

from __future__ import annotations

import math

import numpy as np

from bench_core import rhs_seconds
from tocabs import Cable, CableType, Environment, Seabed, Section, Ship, System

DEPTH = 150.0


def grounded_chain(n_links: int, seabed: bool, shape: str = "flat") -> System:
    """5 m links of chain trailing from a tow point on the seabed, dragged at 0.5 m/s; shape "flat",
    "slope" (1 deg, descending towards +y: the chain lies along its contour) or "grid" (that slope as a
    5 x 5 bathymetry table covering the run)."""
    law = dict(friction_axial=0.5, friction_lateral=1.0)
    slope = math.radians(1.0)
    if shape == "slope":
        law.update(slope=slope, slope_direction=math.pi / 2)
    reach = 5.0 * n_links + 100.0
    if shape == "grid":
        g = np.linspace(-reach, reach, 5)
        law.update(bathymetry=tuple((x, y, DEPTH + math.tan(slope) * y) for x in g for y in g))
    depth = DEPTH + (math.tan(slope) * reach if shape == "grid" else 0.0)
    env = Environment(water_depth=depth, seabed=Seabed(**law)) if seabed else Environment()
    return System(
        cables=[Cable("line", [Section("chain", 5.0 * n_links, n_links)])],
        cable_types=[CableType("chain", 0.1, 28.43, normal_drag=1.2, tangential_drag=0.01)],
        environment=env,
        ship=Ship(speed=0.5, tow_point=(0.0, 0.0, DEPTH)),
    )


def rhs_cost(n_links: int, seabed: bool, shape: str = "flat") -> tuple[float, int]:
    """(seconds per right-hand side, nodes in contact) for the chain lying 1 mm into the seabed."""
    d = np.tile([-1.0, 0.0, 0.0], (n_links, 1))
    d[0] = [-np.sqrt(1 - 2e-4**2), 0.0, 2e-4]  # the first 5 m link dips 1 mm: the rest lies below the bed
    seconds, pr = rhs_seconds(grounded_chain(n_links, seabed, shape), d)
    return seconds, int(np.count_nonzero(pr.work.bed[:, 0]))


def main() -> None:
    head = f"{'links':>6} {'no seabed us':>13} {'contact us':>11} {'in contact':>11} {'added':>7}"
    print(f"{head} {'slope':>7} {'grid':>7}")
    for n in (10, 100, 1000):
        free, _ = rhs_cost(n, False)
        bed, touching = rhs_cost(n, True)
        slope, _ = rhs_cost(n, True, "slope")
        grid, _ = rhs_cost(n, True, "grid")
        print(
            f"{n:6d} {free * 1e6:13.2f} {bed * 1e6:11.2f} {touching:11d} {bed / free - 1:7.1%} "
            f"{slope / free - 1:7.1%} {grid / free - 1:7.1%}"
        )


if __name__ == "__main__":
    main()
