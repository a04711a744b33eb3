"""Core-engine benchmarks: right-hand-side cost versus links, and real-time factor of a 50-link tow.

Run: python benchmarks/bench_core.py          (prints a table; nothing here is a unit test)

1. Cost of one right-hand-side evaluation (kinematics, loads, O(N) tension solve, accelerations) for
   a towed cable of 10 to 1000 links, timed inside a compiled loop so Python dispatch is excluded;
   the exponent p of cost ~ N^p is fitted by least squares in log-log.
2. A 50-link, 500 m tow at 3 m/s in waves (1.5 m heave at 8 s) with a point body, 60 s from its
   settled state: wall time and real-time factor with the default adaptive method, at a tolerance
   whose tension time series agrees with a tight reference to within 1% of the mean tension.
"""

from __future__ import annotations

import time

import numpy as np

import tocabs
from tocabs import Cable, CableType, Harmonic, PointBody, Section, Ship, SimulationSettings, System
from tocabs.analysis.initial import InitialState
from tocabs.core.compiling import entry
from tocabs.core.prepared import prepare
from tocabs.core.rhs import evaluate


def towed_system(n_links: int, length: float = 500.0, waves: bool = False, duration: float = 60.0) -> System:
    motion = (Harmonic("z", 1.5, 8.0),) if waves else ()
    return System(
        cables=[Cable("main", [Section("armored", length, n_links)], body="fish")],
        cable_types=[CableType("armored", 0.0173, 1.0, normal_drag=1.5, tangential_drag=0.01)],
        bodies=[PointBody("fish", 500.0, volume=0.1, drag_area=0.5)],
        ship=Ship(speed=3.0, tow_point_motion=motion),
        simulation=SimulationSettings(duration=duration, output_interval=0.5),
    )


@entry
def _rhs_loop(count, y, dydt, m, dr, wk):
    acc = 0.0
    for i in range(count):
        evaluate(0.001 * i, y, dydt, m, dr, wk)
        acc += dydt[0]
    return acc


def rhs_seconds(system: System, directions: np.ndarray) -> tuple[float, object]:
    """(seconds per right-hand-side evaluation, the Prepared problem) at rest with link directions (N, 3)."""
    pr = prepare(system)
    m, dr, wk = pr.arrays, pr.drive, pr.work
    y = InitialState(directions, np.zeros_like(directions)).state_vector(pr.layout, 0.0, 0.0)
    dydt = np.zeros_like(y)
    _rhs_loop(10, y, dydt, m, dr, wk)
    count = max(200, int(2e6 / len(directions)))
    best = np.inf
    for _ in range(5):
        t0 = time.perf_counter()
        _rhs_loop(count, y, dydt, m, dr, wk)
        best = min(best, (time.perf_counter() - t0) / count)
    return best, pr


def rhs_cost(n_links: int) -> float:
    """Seconds per right-hand-side evaluation for a towed cable of ``n_links`` links."""
    d = np.tile([-np.cos(0.5), 0.0, np.sin(0.5)], (n_links, 1))
    return rhs_seconds(towed_system(n_links), d)[0]


def realtime_factor() -> list[tuple[str, float, float, float, int]]:
    """(method, rtol, wall s, real-time factor, rhs evaluations) per setting, with the 1% check."""
    settle = tocabs.simulate(towed_system(50, duration=600.0), output_interval=10.0)
    rows = []
    ref = tocabs.simulate(towed_system(50, waves=True), initial=settle.final_state, rtol=1e-9, atol=1e-9)
    ref_t = ref.dataset.tow_tension.values
    for method, tol in (("dopri5", 1e-6), ("dopri5", 1e-4), ("bs32", 1e-3)):
        run = None
        wall = np.inf
        for _ in range(3):
            run = tocabs.simulate(
                towed_system(50, waves=True), initial=settle.final_state, method=method, rtol=tol, atol=tol
            )
            wall = min(wall, run.stats["wall_time"])
        err = np.max(np.abs(run.dataset.tow_tension.values - ref_t)) / ref_t.mean()
        rows.append((f"{method} rtol={tol:g}", err, wall, 60.0 / wall, run.stats["n_rhs"]))
    return rows


def main() -> None:
    sizes = [10, 20, 50, 100, 200, 500, 1000]
    costs = [rhs_cost(n) for n in sizes]
    p = np.polyfit(np.log(sizes), np.log(costs), 1)[0]
    print("right-hand side cost versus links (towed cable, compiled loop)")
    print(f"{'links':>6} {'us/rhs':>9} {'us/link':>8}")
    for n, c in zip(sizes, costs, strict=True):
        print(f"{n:6d} {c * 1e6:9.2f} {c * 1e6 / n:8.3f}")
    print(f"fitted exponent: {p:.3f}  (target <= 1.1)")
    print()
    print("50-link tow in waves (1.5 m heave, 8 s), 60 s simulated, after compilation")
    print(f"{'method':>20} {'max tension err':>16} {'wall s':>8} {'x real time':>12} {'rhs':>8}")
    for name, err, wall, rtf, nrhs in realtime_factor():
        print(f"{name:>20} {err * 100:15.3f}% {wall:8.4f} {rtf:12.0f} {nrhs:8d}")


if __name__ == "__main__":
    main()
