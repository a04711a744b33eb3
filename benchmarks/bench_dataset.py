"""What building a run's result dataset costs beside the whole ``tocabs.simulate`` call, in CPU time.

Run: python benchmarks/bench_dataset.py 20 200    (links of the 500 m bench tow of bench_duel.py)

The case is bench_duel's 500 m tow (tests/_support/moordyn_cases.py ``bench_tow``: 60 s, outputs every
0.1 s, 601 rows) run with ros34pw2 at rtol 1e-3 from its steady state. For each number of links it
prints the best of ``--repeat`` whole calls of ``tocabs.simulate`` (``time.process_time``) and the best of
as many builds of that run's dataset (tocabs.results.dataset.make_dataset, timed on the inputs the run
gave it), with the dataset's share of the whole call. On a shared machine a process's own CPU time is
what compares; the two figures come from one process.
"""

from __future__ import annotations

import argparse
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
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    inputs: list[tuple] = []

    def recording(*a, **k):  # the run's own call, its inputs kept to time the build again
        inputs.append((a, k))
        return make_dataset(*a, **k)

    simulate_module.make_dataset = recording
    for links in args.links:
        case = mc.bench_tow(links)
        state = ba.start_state(case)
        system = mc.tocabs_system(case, ba.DURATION, ba.OUTPUT)
        whole, build = [], []
        for _ in range(args.repeat + 1):  # the first call compiles or loads the kernels
            c0 = time.process_time()
            tocabs.simulate(system, initial=state, method="ros34pw2", rtol=1e-3)
            whole.append(time.process_time() - c0)
            a, k = inputs[-1]
            c0 = time.process_time()
            make_dataset(*a, **k)
            build.append(time.process_time() - c0)
        w, b = min(whole[1:]), min(build[1:])
        print(f"{links:5d} links: simulate {w * 1e3:8.1f} ms CPU, its dataset {b * 1e3:7.2f} ms ({b / w:.0%})")


if __name__ == "__main__":
    main()
