"""Sea-state benchmarks: the cost of wave kinematics and of the vessel's RAO motion on a 50-link tow in a
200-component sea.

Run: python benchmarks/bench_sea.py          (prints tables; nothing here is a unit test)

1. Right-hand-side cost of a 50-link, 500 m tow with a point body in still water, in a JONSWAP sea
   (Hs 2.5 m, Tp 9 s, 200 components) with the kinematics evaluated exactly at every right-hand side
   (kinematics_interval = 0) and with the default time grid, and with the vessel moving in that sea from the
   example RAO table (examples/survey_vessel_rao.csv, tow point 28 m aft) with its motion evaluated exactly
   and from its tabulated grid; timed (CPU time) inside a compiled loop whose time advances 1 ms per
   evaluation, as an explicit run's stages do.
2. 120 s of the tow from its steady state (3 m/s, tow point 5 m deep): wall time and real-time factor
   in still water and in the sea (default grids, and exact), and the tow tension's difference between
   the grids and the exact evaluation (std of the difference over the std of the tension).
3. The same 120 s in the sea (default grid) by integrator and tolerance, with the tow tension's error
   against dopri5 at rtol 1e-9: the real-time factor at 1 % accuracy (issue 16's target, >= 300x), from the
   run's wall time and from the process's CPU time around it less that of a one-output run (set-up and
   results; the machine may be shared: compare the ratio to dopri5 rtol 1e-6 of the same run).
4. Screening sea states with the linear analysis: tocabs.spectral_response of the example survey tow
   (examples/survey_tow_sea_state.toml, 50 links) in 100 JONSWAP sea states (Hs, Tp, direction) with the
   linear model given: CPU ms per sea state with the model's modal decomposition (made once, its cost shown
   apart) and with the direct Schur solve at every frequency (the decomposition refused).

Run one part: python benchmarks/bench_sea.py [rhs|runs|integrators|spectral]
"""

from __future__ import annotations

import dataclasses
import math
import sys
import time
from pathlib import Path

import numpy as np

import tocabs
import tocabs.analysis.modal
import tocabs.analysis.simulate
from tocabs import Cable, CableType, PointBody, Section, Ship, SimulationSettings, System, Waves
from tocabs.analysis.initial import InitialState
from tocabs.core.compiling import entry
from tocabs.core.layout import SEA_RAO_DT, ST_EVALS
from tocabs.core.prepared import prepare
from tocabs.core.rhs import evaluate

MOTION = tocabs.load_case(Path(__file__).parents[1] / "examples" / "survey_tow_sea_state.toml").ship.motion


def tow(waves: Waves | None, duration: float = 120.0, *, rao: bool = False) -> System:
    return System(
        cables=[Cable("main", [Section("armored", 500.0, 50)], body="fish")],
        cable_types=[CableType("armored", 0.0173, 1.0, normal_drag=1.5, tangential_drag=0.01)],
        bodies=[PointBody("fish", 500.0, volume=0.1, drag_area=0.5)],
        ship=Ship(speed=3.0, tow_point=(-28.0 if rao else 0.0, 0.0, 5.0), motion=MOTION if rao else None),
        simulation=SimulationSettings(duration=duration, output_interval=0.5),
        waves=waves,
    )


def sea(interval: float | None = None) -> Waves:
    return Waves(significant_height=2.5, peak_period=9.0, components=200, seed=1, kinematics_interval=interval)


@entry
def _rhs_loop(count, y, dydt, m, dr, wk):
    acc = 0.0
    for i in range(count):
        evaluate(20.0 + 0.001 * i, y, dydt, m, dr, wk)
        acc += dydt[0]
    return acc


def rhs_cost(system: System, *, exact_vessel: bool = False) -> tuple[float, float]:
    """CPU seconds per right-hand side (the cheapest of five loops), and wave-field evaluations per right-hand side
    (exact_vessel: the RAO motion evaluated at every right-hand side instead of from its grid)."""
    pr = prepare(system)
    m, dr, wk = pr.arrays, pr.drive, pr.work
    if exact_vessel:
        record = m.sea.copy()
        record[SEA_RAO_DT] = 0.0
        record.flags.writeable = False  # as the prepared arrays: the same compiled types
        m = m._replace(sea=record)
    n = pr.layout.n_links
    d = np.tile([-np.cos(0.5), 0.0, np.sin(0.5)], (n, 1))
    y = InitialState(d, np.zeros((n, 3))).state_vector(pr.layout, 0.0, 0.0)
    dydt = np.zeros_like(y)
    _rhs_loop(10, y, dydt, m, dr, wk)
    count = 20000
    best = np.inf
    evals = 0.0
    for _ in range(5):
        e0 = wk.sea_t[ST_EVALS] if wk.sea_t.size else 0.0
        t0 = time.process_time()
        _rhs_loop(count, y, dydt, m, dr, wk)
        best = min(best, (time.process_time() - t0) / count)
        evals = ((wk.sea_t[ST_EVALS] if wk.sea_t.size else 0.0) - e0) / count
    return best, evals


def runs() -> list[tuple[str, float, float, int, float]]:
    """(setting, wall s, x real time, rhs, tension difference to its exact setting / tension std) per setting."""
    settle = tocabs.simulate(tow(None, 600.0), output_interval=10.0).final_state
    rows = []
    exact = {}
    settings = (
        ("sea, exact kinematics (interval 0)", sea(0.0), False),
        ("sea, default grid", sea(), False),
        ("sea + RAO vessel motion, exact (interval 0)", sea(0.0), True),
        ("sea + RAO vessel motion, default grids", sea(), True),
        ("still water", None, False),
    )
    for name, waves, rao in settings:
        wall = np.inf
        run = None
        for _ in range(2):
            run = tocabs.simulate(tow(waves, rao=rao), initial=settle)
            wall = min(wall, run.stats["wall_time"])
        ten = run.dataset.tow_tension.values
        ref = exact.setdefault(rao, ten)
        err = np.std(ten - ref) / np.std(ref)
        rows.append((name, wall, 120.0 / wall, run.stats["n_rhs"], err))
    return rows


def counting_fields(run):
    """``run()`` and the wave-field evaluations (grid times of the kinematics) its prepared problems made."""
    prepared = []
    original = tocabs.analysis.simulate.prepare

    def keep(*args, **kwargs):
        prepared.append(original(*args, **kwargs))
        return prepared[-1]

    tocabs.analysis.simulate.prepare = keep
    try:
        result = run()
    finally:
        tocabs.analysis.simulate.prepare = original
    return result, sum(float(p.work.sea_t[ST_EVALS]) for p in prepared if p.work.sea_t.size)


def cheapest_at_one_percent() -> list[tuple[str, float, float, float, float, int, float, bool]]:
    """(setting, tension error, wall s, x real time, CPU x real time, rhs, field evaluations, repeatable) of the
    sea with the default
    grid over integrators and tolerances (CPU: the process's CPU time of the cheapest of three runs less the
    cheapest of three runs of one output interval, its set-up and results, after a first run of one output
    interval has loaded the method's kernels); the error is max |T - T_ref| / mean T_ref of the tow tension against
    dopri5 at rtol 1e-9 (the 1 % accuracy of bench_core's tow in waves); field evaluations: of a fourth run
    (tocabs.core.waves: the kinematics' grid times evaluated); repeatable: the four runs' tensions are
    bit-identical."""
    settle = tocabs.simulate(tow(None, 600.0), output_interval=10.0).final_state
    ref = tocabs.simulate(tow(sea()), initial=settle, rtol=1e-9, atol=1e-9).dataset.tow_tension.values
    rows = []
    for method, tol in (("dopri5", 1e-6), ("dopri5", 1e-4), ("bs32", 1e-3), ("ros34pw2", 1e-4), ("ros34pw2", 1e-3)):
        wall, cpu, setup, tensions, run = np.inf, np.inf, np.inf, [], None
        tocabs.simulate(tow(sea(), 0.5), initial=settle, method=method, rtol=tol, atol=tol)  # its kernels loaded
        for _ in range(3):
            c0 = time.process_time()
            tocabs.simulate(tow(sea(), 0.5), initial=settle, method=method, rtol=tol, atol=tol)  # one output
            setup = min(setup, time.process_time() - c0)
            c0 = time.process_time()
            run = tocabs.simulate(tow(sea()), initial=settle, method=method, rtol=tol, atol=tol)
            cpu = min(cpu, time.process_time() - c0)
            wall = min(wall, run.stats["wall_time"])
            tensions.append(run.dataset.tow_tension.values)
        run, fields = counting_fields(
            lambda: tocabs.simulate(tow(sea()), initial=settle, method=method, rtol=tol, atol=tol)  # noqa: B023
        )
        tensions.append(run.dataset.tow_tension.values)
        cpu -= setup  # the cheapest run less the cheapest set-up, both after the kernels were loaded
        err = float(np.max(np.abs(run.dataset.tow_tension.values - ref)) / ref.mean())
        same = all(np.array_equal(t, tensions[0]) for t in tensions)
        rows.append((f"{method} rtol={tol:g}", err, wall, 120.0 / wall, 120.0 / cpu, run.stats["n_rhs"], fields, same))
    return rows


def screening(count: int = 100) -> tuple[float, float, float, float]:
    """(decomposition CPU ms, CPU ms per sea state with it, CPU ms per sea state by the direct solve, largest
    relative difference of the stds) for ``count`` sea states of the example survey tow, the linear model given."""
    system = tocabs.load_case(Path(__file__).parents[1] / "examples" / "survey_tow_sea_state.toml")
    heights, periods = (1.0, 2.5, 4.0, 5.5), (6.0, 8.0, 10.0, 12.0, 14.0)
    grid = [(hs, tp, d) for hs in heights for tp in periods for d in range(0, 360, 72)]
    seas = [dataclasses.replace(system, waves=dataclasses.replace(system.waves, significant_height=hs, peak_period=tp,
                                direction=math.radians(d))) for hs, tp, d in grid[:count]]  # fmt: skip
    lin = tocabs.linearize(system)
    c0 = time.process_time()
    _ = lin.tow_response
    decompose = time.process_time() - c0
    c0 = time.process_time()
    fast = [tocabs.spectral_response(s, linear=lin)["std"].values for s in seas]
    modal = (time.process_time() - c0) / len(seas)
    limit = tocabs.analysis.modal.MAX_CONDITION
    tocabs.analysis.modal.MAX_CONDITION = 0.0  # refuse the decomposition: the direct solve for every sea state
    try:
        direct_lin = tocabs.linearize(system)
        few = seas[:: max(1, len(seas) // 10)]
        c0 = time.process_time()
        slow = [tocabs.spectral_response(s, linear=direct_lin)["std"].values for s in few]
        direct = (time.process_time() - c0) / len(few)
    finally:
        tocabs.analysis.modal.MAX_CONDITION = limit
    diff = max(float(np.max(np.abs(b / a - 1))) for a, b in zip(fast[:: max(1, len(seas) // 10)], slow, strict=True))
    return decompose * 1e3, modal * 1e3, direct * 1e3, diff


def main(parts: list[str]) -> None:
    parts = parts or ["rhs", "runs", "integrators", "spectral"]
    if "rhs" in parts:
        rhs_table()
    if "runs" in parts:
        runs_table()
    if "integrators" in parts:
        integrators_table()
    if "spectral" in parts:
        spectral_table()


def rhs_table() -> None:
    print("right-hand side of a 50-link tow, 200 components")
    print("| sea | CPU us per rhs | field evaluations per rhs |")
    print("| --- | ---: | ---: |")
    cases = (
        ("still water", tow(None), False),
        ("sea, exact kinematics", tow(sea(0.0)), False),
        ("sea, default grid", tow(sea()), False),
        ("sea + RAO vessel motion, exact vessel motion, default kinematics grid", tow(sea(), rao=True), True),
        ("sea + RAO vessel motion, default grids", tow(sea(), rao=True), False),
    )
    for name, system, exact_vessel in cases:
        cost, evals = rhs_cost(system, exact_vessel=exact_vessel)
        print(f"| {name} | {cost * 1e6:.2f} | {evals:.4f} |")
    print()


def runs_table() -> None:
    print("120 s from the steady tow (dopri5, rtol 1e-6)")
    print("| sea | wall s | x real time | rhs | tension difference / tension std |")
    print("| --- | ---: | ---: | ---: | ---: |")
    for name, wall, factor, nrhs, err in runs():
        print(f"| {name} | {wall:.3f} | {factor:.0f} | {nrhs} | {err:.2e} |")
    print()


def integrators_table() -> None:
    print("120 s in the sea (default grid) by integrator, tension error against dopri5 rtol 1e-9 (>= 300x at 1%?)")
    print("| setting | tension error | wall s | x real time | x real time (CPU) | CPU ratio to dopri5 1e-6 | rhs "
          "| field evaluations | per rhs | 4 runs identical |")  # fmt: skip
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |")
    rows = cheapest_at_one_percent()
    base = rows[0][4]
    for name, err, wall, factor, cpu_factor, nrhs, fields, same in rows:
        print(f"| {name} | {err * 100:.3f}% | {wall:.3f} | {factor:.0f} | {cpu_factor:.0f} | {cpu_factor / base:.2f} "
              f"| {nrhs} | {fields:.0f} | {fields / nrhs:.3f} | {same} |")  # fmt: skip
    print()


def spectral_table() -> None:
    decompose, modal, direct, diff = screening()
    print("spectral_response of the 50-link example survey tow, 100 sea states, linear model given (CPU time)")
    print("| method | ms per sea state |")
    print("| --- | ---: |")
    print(f"| modal decomposition (made once: {decompose:.0f} ms) | {modal:.1f} |")
    print(f"| direct Schur solve at every frequency | {direct:.1f} |")
    print(f"largest relative difference of the stds: {diff:.1e}")


if __name__ == "__main__":
    main(sys.argv[1:])
