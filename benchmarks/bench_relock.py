"""CPU time and heap allocations per call of the re-lock test tocabs.core.relock.quiet, on a line whose
tension-only links are all free and taut (the case where the whole test runs after every accepted step).

Run: NUMBA_NRT_STATS=1 python benchmarks/bench_relock.py [LINKS ...]   (default 10 100 1000 links)
CPU time (time.process_time) of many calls after compilation; allocations from numba's runtime counters,
which count only with NUMBA_NRT_STATS=1 (otherwise reported as unknown).
"""

from __future__ import annotations

import sys
import time

import numpy as np
from numba.core.runtime import rtsys

from tocabs import Cable, CableType, PointBody, Section, System
from tocabs.core.compiling import entry
from tocabs.core.layout import SL_FREE, SL_MODE, SL_SIZE, SL_STRETCH
from tocabs.core.prepared import prepare
from tocabs.core.relock import quiet


def free_line(links: int) -> tuple:
    """(state, arrays, work) of a 100 m line of tension-only links, every one free, taut and at rest."""
    wire = CableType("wire", diameter=0.01, mass_per_length=0.5, axial_stiffness=2e6)
    system = System((Cable("line", (Section("wire", 100.0, links),), body="weight"),), (wire,),
                    (PointBody("weight", mass=500.0),))  # fmt: skip
    p = prepare(system)
    lay, wk = p.arrays.lay, p.work
    y = np.zeros(lay.size)
    for i in range(lay.n_slack):
        k = lay.slack + SL_SIZE * i
        y[k + SL_MODE], y[k + SL_STRETCH] = SL_FREE, 1e-3
    wk.t[:] = 1000.0
    wk.mass[:] = 0.5 * 100.0 / links
    wk.un[:, 2] = 1.0
    wk.known[:links] = 1.0
    return y, p.arrays, wk


@entry
def repeat(y, m, wk, tol, calls):
    """quiet ``calls`` times from compiled code (a call from Python costs more than the test: unboxing its records)."""
    ok = True
    for _ in range(calls):
        ok &= quiet(y, m, wk, tol)
    return ok


def allocations() -> int | None:
    stats = rtsys.get_allocation_stats()
    return stats.alloc if stats.alloc or stats.free else None


def measure(links: int, calls: int) -> tuple[float, float | None]:
    """(us of CPU time per call, heap allocations per call or None) of quiet on ``free_line(links)``."""
    y, m, wk = free_line(links)
    assert repeat(y, m, wk, 1e-3, 1)  # compiles, and the whole test runs to its end
    before = allocations()
    start = time.process_time()
    repeat(y, m, wk, 1e-3, calls)
    cpu = (time.process_time() - start) / calls * 1e6
    after = allocations()
    return cpu, None if before is None or after is None else (after - before) / calls


if __name__ == "__main__":
    for n in [int(a) for a in sys.argv[1:]] or [10, 100, 1000]:
        cpu, alloc = measure(n, max(20_000, 20_000_000 // n))
        shown = "unknown" if alloc is None else f"{alloc:g}"
        print(f"{n:5d} links: {cpu:8.2f} us per call (CPU), allocations per call: {shown}")
