"""Cost of one commit of the results file (tocabs.results.ncfile.RecordFile) against the size of the
file: a commit appends one second's worth of outputs of the towed-body example and syncs; its cost
must not grow with the file (runs of 200 000 s exist).

    python benchmarks/bench_writer.py
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

import tocabs
from tocabs.results.writer import STATS, IncrementalWriter

EXAMPLE = Path(__file__).parents[1] / "examples" / "towed_body.toml"


def main(rows_per_commit: int = 200, commits: int = 400) -> None:
    ds = tocabs.simulate(tocabs.load_case(EXAMPLE).with_settings(duration=rows_per_commit * 0.5 - 0.5)).dataset
    stats = dict.fromkeys(STATS, 0.0)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "bench.nc"
        w = IncrementalWriter(path, ds.isel(time=slice(0, 0)), "incomplete")
        costs = []
        for k in range(commits):
            chunk = ds.assign_coords(time=ds.time + k * rows_per_commit * 0.5)
            t0 = time.perf_counter()
            w.append(chunk, f"incomplete after {k}", stats)
            costs.append(time.perf_counter() - t0)
        size = path.stat().st_size
        w.finish(ds.isel(time=slice(0, 0)), "completed", stats)
    costs = np.array(costs) * 1e3
    n = len(costs) // 10
    links = ds.sizes["link"]
    print(f"{rows_per_commit} rows of {links} links per commit, {commits} commits, final file {size / 1e6:.0f} MB")
    first, last = np.median(costs[:n]), np.median(costs[-n:])
    print(f"commit: first tenth median {first:.1f} ms, last tenth median {last:.1f} ms, max {costs.max():.1f} ms")


if __name__ == "__main__":
    main()
