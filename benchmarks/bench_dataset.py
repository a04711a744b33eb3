"""What a ``tocabs.simulate`` call costs outside its time loop, and its result dataset's part of it, in CPU time.

Run: python benchmarks/bench_dataset.py 20 200    (links of the 500 m bench tow of bench_duel.py)

The case is bench_duel's 500 m tow (tests/_support/moordyn_cases.py ``bench_tow``: 60 s, outputs every
0.1 s, 601 rows) run with ros34pw2 at rtol = atol = 1e-3 (bench_duel.py's ``ros34pw2:1e-3``) from its
steady state. For each number of links it prints the best and the median of ``--repeat`` whole calls of
``tocabs.simulate`` (``time.process_time``), of the stepper calls within them (the compiled time loop, its
dispatch included), of the rest (setup, the Python side of the loop, the result), and of as many builds of
that run's dataset (tocabs.results.dataset.make_dataset, timed on the inputs the run gave it). On a shared
machine a process's own CPU time is what compares; the figures come from one process.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT / "tests"))

import bench_all as ba  # noqa: E402
import tocabs  # noqa: E402
import tocabs.analysis.simulate as simulate_module  # noqa: E402
from _support import moordyn_cases as mc  # noqa: E402
from tocabs.results.dataset import make_dataset  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("links", type=int, nargs="*", default=[20, 200])
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args()
    inputs: list[tuple] = []
    in_stepper = [0.0]

    def recording(*a, **k):  # the run's own call, its inputs kept (the last only) to time the build again
        inputs[:] = [(a, k)]
        return make_dataset(*a, **k)

    def timed_stepper(*a, **k):  # the run's stepper, the CPU time of its calls added up
        stepper, method = select_stepper(*a, **k)

        def call(*x):
            c0 = time.process_time()
            try:
                return stepper(*x)
            finally:
                in_stepper[0] += time.process_time() - c0

        return call, method

    select_stepper = simulate_module.select_stepper
    simulate_module.make_dataset = recording
    simulate_module.select_stepper = timed_stepper
    for links in args.links:
        case = mc.bench_tow(links)
        state = ba.start_state(case)
        system = mc.tocabs_system(case, ba.DURATION, ba.OUTPUT)
        whole, loop, build = [], [], []
        for _ in range(args.repeat + 1):  # the first call compiles or loads the kernels
            in_stepper[0] = 0.0
            c0 = time.process_time()
            tocabs.simulate(system, initial=state, method="ros34pw2", rtol=1e-3, atol=1e-3)
            whole.append(time.process_time() - c0)
            loop.append(in_stepper[0])
            a, k = inputs[-1]
            c0 = time.process_time()
            make_dataset(*a, **k)
            build.append(time.process_time() - c0)
        outside = [w - s for w, s in zip(whole, loop, strict=True)]

        def ms(v: list[float]) -> str:
            return f"{min(v[1:]) * 1e3:6.2f} / {statistics.median(v[1:]) * 1e3:6.2f}"

        print(f"{links:5d} links, ms CPU best / median: simulate {ms(whole)}, stepper calls {ms(loop)}, "
              f"outside them {ms(outside)}, of which the dataset {ms(build)}")  # fmt: skip


if __name__ == "__main__":
    main()
