"""Explicit versus linearly implicit stepping on the 200 m towed body in heave, 40 to 640 links.

Run: python benchmarks/bench_implicit.py [links ...]     (prints a table; nothing here is a unit test)

Case (issue 17): 200 m of 17.3 mm, 1 kg/m cable at 3 m/s with a 500 kg point body, the tow point
heaving 1 m at 6 s (ramped in over one period), 30 s from the steady state. For each number of links:
wall time (best of 3, after compilation), steps, right-hand sides, and the peak tow tension's error
against a reference run of the same links (dopri5, rtol = atol = 1e-9), for the default dopri5
(rtol 1e-6) and ros34pw2 (tocabs.core.implicit) at a few tolerances. The fitted exponent p of
wall ~ N^p is printed per setting.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import tocabs
from _support.systems import heave_tow as heave_system

SETTINGS = (("dopri5", 1e-6), ("ros34pw2", 1e-4), ("ros34pw2", 3e-5), ("ros34pw2", 1e-5))


def run(n_links: int, start: tocabs.InitialState, method: str, tol: float, repeat: int = 3):
    best, res = np.inf, None
    for _ in range(repeat):
        res = tocabs.simulate(heave_system(n_links), initial=start, method=method, rtol=tol, atol=tol)
        best = min(best, res.stats["wall_time"])
    return best, res


def main() -> None:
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
