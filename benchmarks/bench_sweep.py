"""Sweep benchmarks (DESIGN §6: 1000 steady states of a sweep in < 10 s on 2 cores; dynamic sweeps scale
with workers, issue 18: a speed-up >= 1.6 on 2 workers against 1).

Run: python benchmarks/bench_sweep.py [--points 1000] [--dynamic 8] [--duration 600]   (prints figures; not a unit test)

Steady: examples/tow_chart.toml (a 500 m, 50-link tow, 400 kg point body), 40 speeds (1-8 kn) x 25 body
masses (200-680 kg), through tocabs.sweep exactly as `tocabs sweep` runs it (every point validated and
converted from the case tables, solved, summarised; the pool's start and the dataset included), on 2
local workers, after the kernels are in numba's cache. Dynamic: 600 s runs (a short sea-state record;
--duration) of the same tow heaved 1 m at 8 s at the tow point, 1 worker (in this process) against 2
worker processes, the same points.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import resource
import time
from pathlib import Path

import tocabs

CASE = (Path(__file__).parents[1] / "examples" / "tow_chart.toml").read_text()  # the documented tow chart base
HEAVED = (
    CASE
    + """
[[ship.tow_point_motion]]
axis = "z"
amplitude = "1 m"
period = "8 s"
"""
)


def cpu() -> float:
    """CPU seconds of this process and of its finished worker processes."""
    own, workers = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + workers.ru_utime + workers.ru_stime


def timed(**kwargs) -> tuple[float, float, object]:
    """(wall s, CPU s, dataset) of one sweep."""
    t0, c0 = time.perf_counter(), cpu()
    ds = tocabs.sweep(**kwargs)
    return time.perf_counter() - t0, cpu() - c0, ds


def warm() -> None:
    """The kernels into this process (from numba's cache, or compiled), for steady and dynamic points."""
    timed(case=CASE, values={"ship.speed": "3,5 kn"}, jobs=1)
    timed(case=HEAVED, values={"ship.speed": "3 kn"}, compute="run", duration=1.0, jobs=1)


def steady_sweep(points: int, jobs: int) -> dict:
    """Steady points (40 speeds x points/40 masses) on ``jobs`` workers: wall s, CPU s, counts."""
    masses = max(2, points // 40)
    values = {"ship.speed": "1:8:40 kn", "bodies.fish.mass": f"200:680:{masses} kg"}
    wall, used, ds = timed(case=CASE, values=values, jobs=jobs)
    return {"jobs": jobs, "points": ds.attrs["points"], "completed": ds.attrs["completed"], "wall": wall, "cpu": used}


def dynamic_speedup(points: int, duration: float) -> dict:
    """The same dynamic points on 1 worker (this process) and on 2 worker processes."""
    dyn = {"bodies.fish.mass": f"300:500:{points} kg"}
    one, cpu_one, a = timed(case=HEAVED, values=dyn, compute="run", duration=duration, jobs=1)
    two, cpu_two, b = timed(case=HEAVED, values=dyn, compute="run", duration=duration, jobs=2)
    same = all((a[v].values == b[v].values).all() for v in a.data_vars if v != "status")
    return {"points": points, "duration": duration, "one": one, "cpu_one": cpu_one, "two": two,
            "cpu_two": cpu_two, "speedup": one / two, "identical": same}  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=1000, help="steady points (40 speeds x points/40 masses)")
    parser.add_argument("--dynamic", type=int, default=8, help="dynamic points")
    parser.add_argument("--duration", type=float, default=600.0, help="simulated seconds of each dynamic point")
    args = parser.parse_args()
    warm()
    print(f"load average at the start: {', '.join(f'{x:.2f}' for x in os.getloadavg())} ({os.cpu_count()} cores)")
    for jobs in (2, 1):
        s = steady_sweep(args.points, jobs)
        n = s["points"]
        print(f"steady: {n} points of a 50-link tow, {jobs} worker(s): {s['wall']:.2f} s wall "
              f"({1e3 * s['wall'] / n:.2f} ms a point), {s['cpu']:.2f} s CPU ({1e3 * s['cpu'] / n:.2f} ms a point), "
              f"{s['completed']} completed")  # fmt: skip
    d = dynamic_speedup(args.dynamic, args.duration)
    print(f"dynamic: {d['points']} runs of {d['duration']:g} s: 1 worker {d['one']:.2f} s wall ({d['cpu_one']:.2f} s "
          f"CPU), 2 workers {d['two']:.2f} s wall ({d['cpu_two']:.2f} s CPU), speed-up {d['speedup']:.2f} "
          f"(results identical: {d['identical']})")  # fmt: skip
    print(f"load average at the end: {', '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
