"""Steady-state and linear-analysis benchmarks (DESIGN §6: steady state of a 100-link tow < 50 ms;
linearisation and eigen-analysis of 100 links < 2 s).

Run: python benchmarks/bench_analysis.py          (prints a table; nothing here is a unit test)

The towed cable of bench_core (500 m, point body, 3 m/s) with N = 20, 50, 100 links, in uniform
water and in a depth-dependent current (the sweeps then iterate on depth). Times are the best of
five after compilation, on one core: the BLAS is limited to one thread (set before numpy loads), as
multithreaded BLAS on these small dense matrices only adds overhead on a shared machine.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import dataclasses
import time

import numpy as np

import tocabs
from bench_core import towed_system
from tocabs import Environment, System

SHEAR = Environment(current=((0.0, 0.5, 0.2, 0.0), (200.0, 0.0, 0.0, 0.0)))


def best_of(run, repeat: int = 5) -> tuple[float, object]:
    """Least wall time of ``repeat`` calls of run() (s) and the last result."""
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = run()
        best = min(best, time.perf_counter() - t0)
    return best, out


def case(n: int, current: bool) -> System:
    system = towed_system(n)
    return dataclasses.replace(system, environment=SHEAR) if current else system


def main() -> None:
    tocabs.linearize(case(5, True)).modes()  # compile
    print("steady state and linear analysis, towed cable of bench_core, after compilation, one core")
    header = f"{'links':>5} {'current':>8} {'sweeps':>6} {'newton':>6} {'steady ms':>9} {'linearize s':>11}"
    print(header + f" {'modes s':>8} {'100 freq s':>10} {'lowest mode rad/s':>17}")
    for current in (False, True):
        for n in (20, 50, 100):
            system = case(n, current)
            t_steady, steady = best_of(lambda s=system: tocabs.steady_state(s))
            t_lin, lin = best_of(lambda s=system, st=steady: tocabs.linearize(s, steady=st), 3)
            t_modes, modes = best_of(lin.modes, 3)
            t_freq, _ = best_of(
                lambda m=lin: m.frequency_response("tow_z", ["tow_tension", "fish.depth"], np.logspace(-2, 1, 100)),
                1,
            )
            print(
                f"{n:5d} {('sheared' if current else 'none'):>8} {steady.sweeps:6d} {steady.iterations:6d} "
                f"{t_steady * 1e3:9.1f} {t_lin:11.3f} {t_modes:8.3f} {t_freq:10.3f} "
                f"{modes.natural_frequency.values[0]:17.5f}"
            )


if __name__ == "__main__":
    main()
