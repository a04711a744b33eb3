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

Measured 2026-12-17 on the shared 2-core machine (load 3-4, other duels running beside), main cdf23a6 beside
the explicit stepper's PI step-size control (tocabs.core.stepper.pi_factor), each twice, alternately; the
cheapest passing tocabs setting (error, CPU, ratio run 1 / run 2; right-hand sides, which do not vary):
- 500 m / 40: main bs32 1e-4 0.24 %, 172 / 108 ms, 50.6x / 73.9x (5434 rhs; 365 of 1411 steps rejected);
  PI bs32 1e-3 0.82 %, 134 / 93 ms, 61.2x / 69.8x (4822 rhs), bs32 1e-4 0.16 %, 59.4x / 68.2x (4981 rhs).
- 500 m / 20: ros34pw2 1e-3 0.92 % (unchanged), 37.9x / 45.2x beside main, 28.0x / 38.4x beside the PI
  branch: the same code, so this is the spread between runs.
- 100 m / 40: main bs32 1e-3 0.36 %, 118.9x / 82.7x (5167 rhs); PI bs32 1e-4 0.04 %, 127.4x / 99.6x (4993 rhs).
- 100 m / 20: main bs32 1e-3 0.45 %, 39.6x / 47.5x (4300 rhs); PI bs32 1e-3 0.39 %, 55.2x / 50.3x (3691 rhs).
ros34pw2 1e-3 fails at 40 links (1.46 %, 2.62 % at 100 m) however tight its tolerance: its steps stay at the
output-interval cap (0.1 s) with rtol 1e-3 to 3e-4, and at that step its error is the method's, not the
interpolant's (steps ending at the outputs: 1.55 %), falling as h^2 (tow tension 100, 31, 7 N and node
positions 434, 113, 25 mm at steps 0.1, 0.05, 0.025 s; bs32 1e-4: 16 N, 0.65 mm), below the method's order 3.

Why (benchmarks/bench_w_jacobian.py: 500 m / 40 links, 10 s at fixed steps 0.1, 0.05, 0.025 s, ROS34PW2 in numpy
with dense finite-difference Jacobians; node-position error at 10 s against dopri5 1e-11): the method's coefficients
are order 3 for any W (checked on a small ODE with the exact, a zero and a random W: orders 3.0), and on the tow
tocabs' W (each link's rate damped by its own exact 3x3 block) gives 68, 12.9, 2.2 mm (orders 2.4, 2.6); each link's
stiffness projected normal to the link: the same to 3 digits; the exact Jacobian: 16, 1.6, 0.14 mm (3.3, 3.6); the
exact d(rates')/d(rates) with tocabs' stiffness: the same as the exact Jacobian; the exact d(rates')/d(directions)
with tocabs' damping: the same as tocabs'. So the order is lost in W's drag terms: tocabs damps each link's rate by
itself, while each node's velocity sums the rates of the links above it, so that every link's acceleration depends
on the rates above it (the last link's on the first link's, 22 1/s across the flow, beside its own 16 1/s); the
exact columns of the top two links alone restore order 3.6 (28, 2.35, 0.157 mm). Not the fix: W in node velocities
with isotropic node drag rates (O(N) on the node tree): 19, 4.6, 1.2 mm (order 2) and a worse duel (2.40 % at 500 m
/ 40): in the flow's plane that coupling is carried by the tensions (exact entries near 0 there), which isotropic
node damping misses; an O(N) W with 3x3 node damping and the tensions' response is what remains to build.

Measured 2026-12-17 (same machine, load 4-5; tocabs.simulate CPU best of 20, main 7e55fe4 and this branch,
alternately, twice each): 500 m / 20, ros34pw2 1e-3: main 42.4 / 43.0 ms, here 37.0 / 38.7 ms (3010 -> 2410 rhs:
steps at the cap end at outputs, each output recorded from the evaluation that starts the next step; error 0.92
-> 0.97 %; the result dataset built directly, 7.3 -> 4.9 ms of it); bench_duel itself, the same code twice:
43.7x / 40.2x (main), 27.9x / 50.5x (here): the spread between runs under this load. The explicit steppers
reuse each output sample's evaluation as the next step's first stage (results bit-identical): 500 m / 40 bs32
1e-3 4822 -> 4222 rhs, simulate best of 20 main 99.4 / 76.6 ms, here 74.1 / 71.5 ms; bench_duel once each (load
5.7-5.9): 500 m / 40 bs32 1e-3 main 93.2x, here 68.1x (noise); 100 m / 20 bs32 1e-3 0.39 %, 3691 -> 3091 rhs,
48.7x -> 59.7x; 100 m / 40 bs32 1e-4 0.04 %, 4993 -> 4393 rhs, 86.0x -> 108.3x. ros34pw2 1e-3 at 100 m / 20: 1.99 %
(fails; 1e-4 1.04 %). 500 m / 80, measured once (MoorDyn's cheapest passing setting, searched here: Euler, EA 1e8 N,
dtM 0.5 ms, coupling 5 ms, 0.66 %, 27-29 s CPU): this branch bs32 1e-4 0.14 %, 166 ms, 166.4x (4636 rhs), bs32 1e-3
0.37 %, 136.2x (4327 rhs), ros34pw2 1e-3 1.87 % (fails); beside main, once each (load 2-3): bs32 1e-4 main 234.5 ms,
114.7x (5236 rhs), here 213.9 ms, 135.9x.

Measured 2026-12-17 10:21-10:25 UTC (same machine, load 3-3.5), main 5fed4c3 and the branch that cut the cost
outside the right-hand side, alternately, twice each: ``bench_duel.py 500 20 ros34pw2:1e-3 bs32:1e-3`` and
``500 40 bs32:1e-3 bs32:1e-4`` (errors and steps unchanged: results bit-identical). 500 m / 20 (MoorDyn 1.01-1.10 s):
ros34pw2 1e-3 (0.97 %) main 18.5 / 20.1 ms, 59.3x / 53.4x, branch 16.6 / 16.4 ms, 60.8x / 64.3x; bs32 1e-3 (1.82 %,
fails) main 21.4 / 19.6 ms, branch 18.4 / 19.0 ms. 500 m / 40 (MoorDyn 3.68-3.84 s): bs32 1e-3 (0.82 %) main 34.3 /
44.2 ms, 107.9x / 86.9x, branch 30.7 / 33.0 ms, 120.5x / 111.4x; bs32 1e-4 (0.16 %) main 36.3 / 36.7 ms, 102.0x /
104.7x, branch 32.3 / 38.1 ms, 114.4x / 96.5x. Best of 3 scatters by some 5 ms at this load; run_tocabs best of 25
(main / branch, twice): 20 ros34pw2 16.1, 15.8 / 16.4, 16.1 ms; 20 bs32 20.6, 19.0 / 16.2, 15.1 ms; 40 bs32 32.9,
32.3 / 28.9, 26.9 ms. The explicit stepper's kernel alone (the whole run in one chunk, best of 12): 40 bs32 23.1 ->
20.7 ms (40 dopri5 1e-4 41.6 -> 37.4 ms), ros34pw2 (another stepper) 10.0-10.7 ms on both. Where a warm 20-link
ros34pw2 run's 15.4 ms of CPU go now: the time loop 11.1 ms (its kernel 10.6 ms, 2410 right-hand sides of 2.8 us
= 6.8 ms of it), the result 2.1 ms (dataset 1.65 ms), the run's setup 1.3 ms (the model's arrays reused from the
run before), the interrupt watcher thread 0.5 ms, the rest 0.4 ms. The branch's last commit beside main, once each
at 10:49 UTC (load 2-3): 500 m / 20 ros34pw2 1e-3 main 18.0 ms, 59.1x, branch 15.1 ms, 64.5x; 500 m / 40 bs32 1e-3
32.1 ms, 112.6x / 29.0 ms, 125.0x, bs32 1e-4 34.3 ms, 105.3x / 32.1 ms, 113.0x.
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
