"""One MoorDyn duel of benchmarks/bench_all.py, side by side in one process, in CPU time.

Run: python benchmarks/bench_duel.py 500 20 ros34pw2:1e-3 bs32:1e-3    (cable 500 or 100 m, links, settings)

The case, references, accuracy test and timing are bench_all's (section 2, :class:`bench_all.Duel`): tocabs'
converged answer (dopri5 rtol 1e-10, computed each run) and MoorDyn's (EA 1e8 N, RK2 at 0.2 of the axial
crossing time, coupled every step), the tow-point tension series within ACCURACY of the mean. MoorDyn's
converged answer and cheapest passing setting are searched as bench_all does (EA, scheme, step, coupling) and
kept in ``--cache`` (default bench_all.DUEL_CACHE, shared with bench_all), so that later runs only time
MoorDyn's cheapest setting again beside tocabs' settings. Times are ``time.process_time`` of each code's whole
call (tocabs: its System, ``tocabs.simulate`` and the result's series, best of 3, its time loop's wall time
beside it; MoorDyn: its ``moordyn.Step`` loop from Python, once): on a shared machine a process's own CPU time
is what compares, and only the ratio measured in one process is reported.

The current figures are the README's performance table (bench_all.py section 2, the same duels); what each
change to the integrators did to them is in the commit messages of this file and of tocabs.core.implicit,
and docs/integrators.md.
"""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

import bench_all as ba  # noqa: E402  (puts tests/ on the path)
from _support import moordyn_cases as mc  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cable", choices=("500", "100"))
    parser.add_argument("links", type=int)
    parser.add_argument(
        "settings", nargs="*", default=["ros34pw2:1e-3", "bs32:1e-3", "bs32:1e-4"], help="method:rtol (rk4:step)"
    )
    parser.add_argument("--cache", type=Path, default=ba.DUEL_CACHE)
    args = parser.parse_args()
    cable, make, _ = next(d for d in ba.DUELS if d[0] == f"{args.cable} m")
    duel = ba.Duel(cable, make, args.links)
    ref = mc.run_tocabs(duel.case, duel.state, ba.DURATION, ba.OUTPUT, rtol=1e-10, atol=1e-10).tow_tension
    conv, best = duel.moordyn_reference(args.cache, lambda msg: print(msg, flush=True))
    if best is None:
        raise SystemExit(f"{cable} / {args.links} links: no MoorDyn setting within {ba.ACCURACY:.0%}")
    logging.getLogger("tocabs").setLevel(logging.CRITICAL)  # an rk4 step past its stability limit fails loudly
    rows = []
    for setting in args.settings:
        method, value = setting.split(":")
        row = duel.tocabs(method, float(value))
        row["err"] = ba.tow_error(row.pop("run"), ref)
        rows.append(row)
    m = duel.moordyn(best["ea"], best["factor"], best["coupling"], best["scheme"])
    print(f"{cable}, {args.links} links; MoorDyn {m['setting']}: error {ba.tow_error(m['run'], conv):.2%}, "
          f"CPU {m['cpu']:.3f} s")  # fmt: skip
    for r in rows:
        print(f"  tocabs {r['setting']}: error {r['err']:.2%}, CPU {r['cpu'] * 1e3:.1f} ms (time loop "
              f"{r['loop'] * 1e3:.1f} ms wall), {m['cpu'] / r['cpu']:.1f}x; {r['steps']} steps, {r['rejected']} "
              f"rejected, {r['rhs']} rhs")  # fmt: skip


if __name__ == "__main__":
    main()
