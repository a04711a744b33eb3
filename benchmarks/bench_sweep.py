"""Sweep benchmarks (DESIGN §6: 1000 steady states of a sweep in < 10 s on 2 cores; dynamic sweeps scale
with workers, issue 18: a speed-up >= 1.6 on 2 workers against 1).

Run: python benchmarks/bench_sweep.py [--points 1000] [--dynamic 8]   (prints figures; not a unit test)

Steady: examples/tow_chart.toml (a 500 m, 50-link tow, 400 kg point body), 40 speeds (1-8 kn) x 25
body masses (200-680 kg), through tocabs.sweep exactly as `tocabs sweep` runs it (every point
validated and converted from the case tables, solved, summarised; the pool's start and the dataset
included), on 2 local workers, after the kernels are in numba's cache. Dynamic: 60 s runs of the same tow
heaved 1 m at 8 s at the tow point, 1 worker (in this process) against 2 worker processes, the same points.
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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=1000, help="steady points (40 speeds x points/40 masses)")
    parser.add_argument("--dynamic", type=int, default=8, help="dynamic points")
    args = parser.parse_args()
    masses = max(1, args.points // 40)
    values = {"ship.speed": "1:8:40 kn", "bodies.fish.mass": f"200:680:{masses} kg"}
    timed(case=CASE, values={"ship.speed": "3,5 kn"}, jobs=1)  # kernels into this process (cache or compile)
    print(f"load average at the start: {', '.join(f'{x:.2f}' for x in os.getloadavg())} ({os.cpu_count()} cores)")
    for jobs in (2, 1):
        wall, used, ds = timed(case=CASE, values=values, jobs=jobs)
        n = ds.attrs["points"]
        each, cpu_each = 1e3 * wall / n, 1e3 * used / n
        print(f"steady: {n} points of a 50-link tow, {jobs} worker(s): {wall:.2f} s wall ({each:.2f} ms a point), "
              f"{used:.2f} s CPU ({cpu_each:.2f} ms a point), {ds.attrs['completed']} completed")  # fmt: skip
    dyn = {"bodies.fish.mass": f"300:500:{args.dynamic} kg"}
    one, cpu_one, a = timed(case=HEAVED, values=dyn, compute="run", duration=60.0, jobs=1)
    two, cpu_two, b = timed(case=HEAVED, values=dyn, compute="run", duration=60.0, jobs=2)
    same = all((a[v].values == b[v].values).all() for v in a.data_vars if v != "status")
    print(f"dynamic: {args.dynamic} runs of 60 s: 1 worker {one:.2f} s wall ({cpu_one:.2f} s CPU), 2 workers "
          f"{two:.2f} s wall ({cpu_two:.2f} s CPU), speed-up {one / two:.2f} (results identical: {same})")  # fmt: skip
    print(f"load average at the end: {', '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
