"""Explicit versus linearly implicit stepping on the 200 m towed body in heave, 40 to 640 links; the cost of
one ros34pw2 step by its parts on the 500 m duel (--parts).

Run: python benchmarks/bench_implicit.py [links ...]     (prints a table; nothing here is a unit test)
     python benchmarks/bench_implicit.py --parts [links]  (default 20)

Case (issue 17): 200 m of 17.3 mm, 1 kg/m cable at 3 m/s with a 500 kg point body, the tow point
heaving 1 m at 6 s (ramped in over one period), 30 s from the steady state. For each number of links:
wall time (best of 3, after compilation), steps, right-hand sides, and the peak tow tension's error
against a reference run of the same links (dopri5, rtol = atol = 1e-9), for the default dopri5
(rtol 1e-6) and ros34pw2 (tocabs.core.implicit) at a few tolerances. The fitted exponent p of
wall ~ N^p is printed per setting.

--parts: the 500 m tow of benchmarks/bench_duel.py (ros34pw2 rtol 1e-3, 30 s from its steady state, steps at
the 0.1 s cap) prepared as tocabs.simulate prepares it and run to 3 s; then each kernel of a step, called
reps times in a compiled loop at that state (CPU per call, best of 5), and the time loop of the remaining
27 s per step (Run.advance_chunk, CPU, best of 5 runs). Measured 2026-12-17 (load 1-3), 20 links (ny = 120):
before W was kept (main 49010fc, the time loop once): evaluate 2.89 us, _records 1.37 us (node_drag 1.12 of
it), w_matrix 1.01 us, w_solve 0.61 us, record_inner 0.13 us, accept 0.23 us; a step 19.8 us: 4 evaluations
11.6, 4 stage solves 2.4, W's inputs and factors 2.4, the rest (~3.4 us) mostly the stages' sums and the
error norm, whose loops ran entry by entry with a division by h per entry and stage. With W kept up to 3
steps (tocabs.core.implicit.W_KEEP) and those sums taken one stage at a time: evaluate 2.84, _records 1.00,
w_matrix 0.97, w_solve 0.61 us; a step 15.1 us (best of 5). The whole tocabs.simulate call of the duel
(ros34pw2 rtol 1e-3, CPU best of 20, 13:27 UTC, load 1.9-2.0), main d9707a1 and this branch merged with it,
alternately, twice: 500 m / 20 links 14.2, 14.4 -> 12.8, 12.7 ms; 100 m / 20 14.0, 14.4 -> 12.7, 12.7 ms;
500 m / 40 21.6, 24.1 -> 20.0, 20.3 ms.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_all as ba
import tocabs
from _support import moordyn_cases as mc
from _support.systems import heave_tow as heave_system
from tocabs.analysis.simulate import Run
from tocabs.core.compiling import entry
from tocabs.core.implicit import GAMMA, _records, w_matrix, w_solve
from tocabs.core.rhs import evaluate
from tocabs.core.stepper import DRAG_BLOCK, STAT_STEPS

SETTINGS = (("dopri5", 1e-6), ("ros34pw2", 1e-4), ("ros34pw2", 3e-5), ("ros34pw2", 1e-5))


def run(n_links: int, start: tocabs.InitialState, method: str, tol: float, repeat: int = 3):
    best, res = np.inf, None
    for _ in range(repeat):
        res = tocabs.simulate(heave_system(n_links), initial=start, method=method, rtol=tol, atol=tol)
        best = min(best, res.stats["wall_time"])
    return best, res


@entry
def _evaluations(reps, t, y, f, m, dr, wk):
    for _ in range(reps):
        evaluate(t, y, f, m, dr, wk)


@entry
def _records_loop(reps, m, wk, mem, vf):
    for _ in range(reps):
        _records(m, wk, mem, vf)


@entry
def _w_matrix_loop(reps, m, mem, un, g, free, dten, lk, pmat, pvec, emat, evec, held):
    for _ in range(reps):
        w_matrix(m, mem.mass, mem.length, mem.ten, mem.damp, un, g, free, dten, lk, pmat, pvec, emat, evec, held)


@entry
def _w_solve_loop(reps, m, g, mem, dten, lk, un, pmat, pvec, emat, evec, held, r, x, fnode, xnode, cvec):
    for _ in range(reps):
        w_solve(m, g, mem.mass, mem.length, dten, lk, un, pmat, pvec, emat, evec, held, r, x, fnode, xnode, cvec)


def _per_call(kernel, *args, reps: int = 20000) -> float:
    """CPU per call (us) of kernel(reps, *args), best of 5, after a first call."""
    kernel(1, *args)
    best = np.inf
    for _ in range(5):
        c0 = time.process_time()
        kernel(reps, *args)
        best = min(best, (time.process_time() - c0) / reps)
    return 1e6 * best


def parts(links: int) -> None:
    """Print the cost of a ros34pw2 step's parts on the 500 m duel (module docstring)."""
    case = mc.bench_tow(links)
    system = mc.tocabs_system(case, ba.DURATION, ba.OUTPUT).with_settings(method="ros34pw2", rtol=1e-3, atol=1e-3)
    run = Run(system, initial=ba.start_state(case))
    run.advance_chunk(run.times[:31])
    pr, mem, nl = run.pr, run.memory, run.pr.layout.n_links
    m, dr, wk, y = pr.arrays, pr.drive, pr.work, run.y.copy()
    f, x, vf = np.zeros_like(y), np.zeros_like(y), np.zeros(3)
    free = mem.damp[DRAG_BLOCK * (nl + 1) : DRAG_BLOCK * (nl + 1) + nl]
    un = mem.damp[(DRAG_BLOCK + 1) * nl + DRAG_BLOCK :].reshape(nl, 3)
    factors = (np.empty(nl), np.empty((nl, 2)), np.empty((nl + 1, 3, 3)), np.empty((nl + 1, 3)),
               np.empty((nl + 1, 3, 3)), np.empty((nl + 1, 3)), np.empty(nl + 1))  # fmt: skip
    scratch = (np.empty((nl + 1, 3)), np.empty((nl + 1, 3)), np.empty(nl))
    g = 1.0 / (ba.OUTPUT * GAMMA)
    evaluate(run.t, y, f, m, dr, wk)
    print(f"{links} links, state size {y.size}, at t = {run.t:g} s; CPU per call:")
    print(f"  evaluate  {_per_call(_evaluations, run.t, y, f, m, dr, wk):6.2f} us")
    print(f"  _records  {_per_call(_records_loop, m, wk, mem, vf):6.2f} us")
    print(f"  w_matrix  {_per_call(_w_matrix_loop, m, mem, un, g, free, *factors):6.2f} us")
    dten, lk, pmat, pvec, emat, evec, held = factors
    solve = (m, g, mem, dten, lk, un, pmat, pvec, emat, evec, held, f, x, *scratch)
    print(f"  w_solve   {_per_call(_w_solve_loop, *solve):6.2f} us")
    cpu = np.inf
    for _ in range(5):
        run = Run(system, initial=ba.start_state(case))
        run.advance_chunk(run.times[:31])
        steps0 = run.stats[STAT_STEPS]
        c0 = time.process_time()
        run.advance_chunk(run.times[31:])
        cpu = min(cpu, time.process_time() - c0)
        steps = run.stats[STAT_STEPS] - steps0
    print(f"  time loop {1e6 * cpu / steps:6.2f} us a step ({steps:.0f} steps, {1e3 * cpu:.2f} ms; best of 5)")


def main() -> None:
    if sys.argv[1:2] == ["--parts"]:
        parts(int(sys.argv[2]) if len(sys.argv) > 2 else 20)
        return
    sizes = [int(a) for a in sys.argv[1:]] or [40, 80, 160, 320, 640]
    walls: dict[tuple[str, float], list[float]] = {s: [] for s in SETTINGS}
    print(f"{'links':>5} {'method':>9} {'tol':>7} {'wall s':>8} {'steps':>6} {'rhs':>7} {'peak N':>9} {'peak err':>9}")
    for n in sizes:
        start = tocabs.steady_state(heave_system(n)).initial_state
        _, ref = run(n, start, "dopri5", 1e-9, repeat=1)
        peak_ref = float(ref.dataset.tow_tension.max())
        for method, tol in SETTINGS:
            wall, res = run(n, start, method, tol)
            walls[(method, tol)].append(wall)
            peak = float(res.dataset.tow_tension.max())
            err = (peak - peak_ref) / peak_ref
            st = res.stats
            print(
                f"{n:5d} {method:>9} {tol:7.0e} {wall:8.4f} {st['n_steps']:6d} {st['n_rhs']:7d} {peak:9.1f} "
                f"{100 * err:8.3f}%"
            )
    if len(sizes) > 1:
        for (method, tol), w in walls.items():
            p = np.polyfit(np.log(sizes), np.log(w), 1)[0]
            print(f"{method} tol {tol:g}: wall ~ N^{p:.2f}")


if __name__ == "__main__":
    main()
