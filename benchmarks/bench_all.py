"""Every performance target of tocabs measured in one run, with MoorDyn side by side.

Run: python benchmarks/bench_all.py            (prints the tables; nothing here is a unit test)
     python benchmarks/bench_all.py --readme   (also writes them into README.md, "## Performance")

1. Right-hand-side cost versus links, and the 50-link tow in waves (benchmarks/bench_core.py).
2. tocabs against MoorDyn v2 on the same towed cables (tests/_support/moordyn_cases.py
   ``bench_tow``: 500 m at 3 m/s, 500 kg body, tow point 20 m deep heaving 1.5 m at 8 s, with 20, 40
   and 80 links; and ``TOWED_HEAVE``, the 100 m tow of the agreement tests, with 20 and 40 links:
   shorter segments, so shorter MoorDyn steps), 60 s from the steady tow. Matched accuracy: each
   code's tow-point tension time series (every 0.1 s) within 1% of the mean tension of that code's
   own converged answer at the same links (tocabs: dopri5 at rtol 1e-10; MoorDyn: EA = 1e8 N, the
   inextensible stand-in of REFERENCES V7, RK2 at a time step of 0.2 of a segment's axial crossing
   time, coupled at every step).
   Each code runs at the cheapest of its settings that meets this: tocabs over integrators and
   tolerances; MoorDyn over EA (1e8 N and the softer 1e7 N), time scheme (LEuler, Euler, RK2, RK4;
   Heun and AB2-AB4 diverged at once from a loaded state), time step (1.2 to 0.4 of the crossing
   time) and coupling interval (5 ms, 1 ms). The gap between the two converged answers
   (the lumping difference of tests/crosscheck, ~1/N^2) is reported beside them. Times are CPU time
   (``time.process_time``) of each code's whole call after compilation, side by side in one process
   (:class:`Duel`): tocabs' System, ``simulate`` and its result's series, best of 3; MoorDyn's
   ``moordyn.Step`` loop from Python, once, right after tocabs' (the Python cost per call is measured
   and reported). MoorDyn's converged answer and cheapest setting are kept in DUEL_CACHE under the
   moordyn version, case and search grid (``--duel-cache``); ``benchmarks/bench_duel.py`` runs one duel.
2b. A slack case (tests/crosscheck/moordyn_cases.py ``slack_heave``: a 500 kg body below a tow point
   heaving at ~2 g, the cable slack and snapping every cycle), 25 s with 10 and 20 links: each code at
   the cheapest setting whose peak tensions (top and body link) are within 1% and slack fractions
   within 0.01 of its own converged answer (tocabs: dopri5 rtol 1e-9; MoorDyn: RK2 at 0.1 of the
   axial crossing time, coupled every step); real-time factor and MoorDyn ratio.
3. The paper's example (examples/kamman_huston_fig6.toml), after compilation.
4. Steady state and linearisation with eigen-analysis of a 100-link tow (if tocabs has them).
5. Sweeps (benchmarks/bench_sweep.py): 1000 steady points on 2 workers; 8 dynamic points, 2 workers against 1.
6. The second start of ``tocabs run examples/towed_body.toml`` (a subprocess, after a first run).
7. Whole-run cost versus links (issue 17): the 200 m towed body in heave (tests/_support/systems.py
   ``heave_tow``), 20 to 640 links, 30 s from the steady state: the cheapest of SCALING_SETTINGS whose
   tow tension series is within 1% (as in 2.) of dopri5 at rtol 1e-9 with the same links, CPU time of
   the whole run per simulated second (best of 3) and the fitted exponent of CPU time ~ N^p.
8. The 6000 m deep tow (:func:`deep_tow`, 600 links of 10 m) in heave, 60 s from the steady state:
   real-time factor (simulated time over CPU time) of the cheapest of SCALING_SETTINGS within 1% of
   dopri5 at rtol 1e-8.
9. The first ``tocabs demo`` on a fresh install (:func:`first_demo`: empty numba, matplotlib and pint caches),
   wall and CPU time, and its second run.

``--only core,duel,...`` runs only the named sections (SECTIONS), e.g. the cheap ones on a loaded machine.

BLAS runs on one thread (unless OPENBLAS_NUM_THREADS etc. are set): on a shared machine threaded
eigen-solvers time erratically.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import platform
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # one core for everything (set before numpy loads BLAS)

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT / "tests"))

import bench_core  # noqa: E402
import bench_sweep  # noqa: E402
import tocabs  # noqa: E402
from _support import moordyn_cases as mc  # noqa: E402

DURATION = 60.0
OUTPUT = 0.1
ACCURACY = 0.01  # matched accuracy: max |T - T_ref| / mean(T_ref) of the tow-point tension
# (cable, case at N links, numbers of links): the benchmark tow of bench_core (long segments: MoorDyn's
# steps of ms) and the 100 m heaving tow of tests/crosscheck (short segments: steps of 0.1-0.3 ms)
DUELS = (
    ("500 m", mc.bench_tow, (20, 40, 80)),
    ("100 m", mc.TOWED_HEAVE.with_links, (20, 40)),
)
# (method, rtol = atol) for the adaptive methods, (method, step in s) for rk4
TOCABS_SETTINGS = (
    ("rk4", 0.1),
    ("rk4", 0.05),
    ("bs32", 1e-3),
    ("bs32", 1e-4),
    ("dopri5", 1e-4),
    ("dopri5", 1e-5),
    ("dopri5", 1e-6),
    ("ros34pw2", 1e-3),
    ("ros34pw2", 1e-4),
)
MOORDYN_RHS_PER_STEP = {"LEuler": 1, "Euler": 1, "RK2": 2, "RK4": 4}
TOCABS_RHS_PER_STEP = {"rk4": 4, "bs32": 3, "dopri5": 6, "ros34pw2": 4}  # first-same-as-last: one stage reused
MOORDYN_EA = (1e8, 1e7)
MOORDYN_SCHEMES = ("LEuler", "Euler", "RK2", "RK4")  # Heun and AB2-AB4 diverged at once from a loaded state
MOORDYN_FACTORS = (1.2, 1.0, 0.8, 0.6, 0.4)  # time step / axial crossing time of a segment
MOORDYN_COUPLING = (5e-3, 1e-3)
SCALING_LINKS = (20, 40, 80, 160, 320, 640)
SCALING_SETTINGS = (("ros34pw2", 1e-3), ("ros34pw2", 1e-4), ("ros34pw2", 1e-5), ("dopri5", 1e-6))
SECTIONS = ("slack", "core", "duel", "paper", "analyses", "sweeps", "start", "scaling", "deep", "first")
DUEL_TARGET = {20: 50.0}  # issue 17: >= 50x MoorDyn at 20 links, >= 100x at 40 and 80
DUEL_TARGET_DEFAULT = 100.0
DUEL_CACHE = Path(tempfile.gettempdir()) / "tocabs_duel"  # MoorDyn's searches (Duel.moordyn_reference)


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}, numba, moordyn {moordyn_version()}"


def moordyn_version() -> str:
    try:
        from importlib.metadata import version

        return version("moordyn")
    except Exception:
        return "not installed"


def start_state(case: mc.CrossCase) -> tocabs.InitialState:
    """The steady tow of ``case`` (tocabs.steady_state when it exists, else a long settle)."""
    if hasattr(tocabs, "steady_state"):
        return tocabs.steady_state(mc.tocabs_system(case, motion=False)).initial_state
    return mc.settled_state(case, settle=1500.0)


def moordyn_call_overhead(case: mc.CrossCase, calls: int = 20000) -> float:
    """Seconds per ``moordyn.Step`` call spent outside MoorDyn's integration (a zero-length step)."""
    import moordyn

    with tempfile.TemporaryDirectory() as tmp:
        path = mc.moordyn_input(case, Path(tmp))
        cwd = os.getcwd()
        os.chdir(tmp)
        try:
            with mc._quiet():
                system = moordyn.Create(str(path))
                moordyn.Init_NoIC(system, [0.0, 0.0, -case.tow_depth], [0.0, 0.0, 0.0])
            x, v = [0.0, 0.0, -case.tow_depth], [0.0, 0.0, 0.0]
            t0 = time.perf_counter()
            for _ in range(calls):
                moordyn.Step(system, x, v, 0.0, 0.0)
            per = (time.perf_counter() - t0) / calls
            with mc._quiet():
                moordyn.Close(system)
        finally:
            os.chdir(cwd)
    return per


def cheapest_moordyn(trial, cost: str) -> dict | None:
    """MoorDyn's cheapest setting within ACCURACY: for each EA and scheme the largest step and then the
    longest coupling interval that passes, the cheapest of those by ``cost``. ``trial(ea, factor, coupling,
    scheme)`` runs one setting and returns its row: "err" (of the tension), ``cost`` and "failed" (diverged)."""
    best = None
    for ea in MOORDYN_EA:
        for scheme in MOORDYN_SCHEMES:
            found = False
            for factor in MOORDYN_FACTORS:  # largest step first: the first one within ACCURACY is the cheapest
                for coupling in MOORDYN_COUPLING:  # longest coupling interval first, likewise
                    row = trial(ea, factor, coupling, scheme)
                    if row["err"] <= ACCURACY:
                        found = True
                        if best is None or row[cost] < best[cost]:
                            best = row
                        break
                    if row["failed"]:
                        break  # diverged: a shorter coupling interval will not save this step
                if found:
                    break
                if ea != mc.EA_DEFAULT and row["err"] < 10 * ACCURACY:
                    break  # a stable step: the softer line's error is its elasticity, shorter steps keep it
    return best


def tension_gap(tow: np.ndarray, ref: np.ndarray) -> float:
    """max |T - T_ref| / mean(T_ref) of two tow-point tension series (K,) N after t = 0 (inf if not finite)."""
    err = np.abs(tow[1:] - ref[1:])
    return float(np.max(err) / np.mean(ref[1:])) if np.all(np.isfinite(err)) else np.inf


def tow_error(series: mc.Series, ref: np.ndarray) -> float:
    """:func:`tension_gap` of a run's tow tension against ``ref`` (K,) N; inf if the run failed."""
    return tension_gap(series.tow_tension, ref) if series.status == "completed" else np.inf


class Duel:
    """One duel's case and its two codes, each run timed in ``time.process_time`` of its whole call: tocabs'
    ``tests/_support/moordyn_cases.py run_tocabs`` (System, simulate, the result's series), MoorDyn's
    ``moordyn.Step`` loop from Python. On a shared machine a process's own CPU time is what compares, and
    only ratios measured in one process are reported."""

    def __init__(self, cable: str, make, links: int) -> None:
        self.cable, self.links = cable, links
        self.case = make(links)
        self.state = start_state(self.case)
        self.nodes = mc.state_nodes(self.case, self.state)
        self.tensions = mc.state_tensions(self.case, self.state, current=False)

    def tocabs(self, method: str, value: float, repeat: int = 3) -> dict:
        """tocabs at one setting (rk4: its step in s; else rtol = atol): the run of the best CPU time of ``repeat``,
        with its time loop's wall time ("loop")."""
        opts = dict(step=value) if method == "rk4" else dict(rtol=value, atol=value)
        cpu, run = np.inf, None
        for _ in range(repeat):
            c0 = time.process_time()
            this = mc.run_tocabs(self.case, self.state, DURATION, OUTPUT, method=method, **opts)
            if time.process_time() - c0 < cpu:
                cpu, run = time.process_time() - c0, this
        stats = run.extra["result"].stats
        name = f"rk4 step {value:g} s" if method == "rk4" else f"{method} rtol {value:g}"
        return dict(setting=name, run=run, cpu=cpu, loop=run.wall, rhs=stats["n_rhs"], steps=stats["n_steps"],
                    rejected=stats["n_rejected"])  # fmt: skip

    def moordyn(self, ea: float, factor: float, coupling: float, scheme: str) -> dict:
        """MoorDyn at one setting (dtM = ``factor`` of a segment's axial crossing time, coupling 0: every step)."""
        dtm, dtc = mc.moordyn_steps(self.case, ea=ea, factor=factor, coupling=coupling)
        c0 = time.process_time()
        run = mc.run_moordyn(self.case, self.nodes, self.tensions, DURATION, OUTPUT, ea=ea, dtm=dtm, coupling=dtc,
                             scheme=scheme)  # fmt: skip
        cpu = time.process_time() - c0
        return dict(ea=ea, factor=factor, coupling=coupling, scheme=scheme, run=run, cpu=cpu, dtm=dtm,
                    setting=f"{scheme}, EA {ea:.0e} N, dtM {dtm * 1e3:.3g} ms, coupling {dtc * 1e3:.3g} ms",
                    rhs_rate=MOORDYN_RHS_PER_STEP[scheme] / dtm)  # fmt: skip

    def search_key(self) -> str:
        """What MoorDyn's search depends on: its version, the case, the search grid and the run."""
        return repr((moordyn_version(), self.case, MOORDYN_EA, MOORDYN_SCHEMES, MOORDYN_FACTORS, MOORDYN_COUPLING,
                     ACCURACY, DURATION, OUTPUT))  # fmt: skip

    def moordyn_reference(self, cache: Path | None, log) -> tuple[np.ndarray, dict | None]:
        """MoorDyn's converged tow tension (K,) N (EA 1e8 N, RK2 at 0.2 of the crossing time, coupled every
        step) and its cheapest setting within ACCURACY of it (:func:`cheapest_moordyn` by CPU time: ea, factor,
        coupling, scheme), kept in ``cache`` under this moordyn version, case and search grid: the search runs
        MoorDyn at some 10-20 settings (minutes at 80 links), and its answer depends on nothing of tocabs'."""
        key = self.search_key()
        path = cache / f"{self.cable.split()[0]}_{self.links}_moordyn_search.json" if cache else None
        if path is not None and path.exists():
            kept = json.loads(path.read_text())
            if kept["key"] == key:
                log(f"  MoorDyn {self.links:3d} links: converged answer and cheapest setting from {path}")
                return np.array(kept["converged"]), kept["best"]
        conv = self.moordyn(mc.EA_DEFAULT, 0.2, 0.0, "RK2")["run"].tow_tension

        def trial(ea: float, factor: float, coupling: float, scheme: str) -> dict:
            row = self.moordyn(ea, factor, coupling, scheme)
            row["err"], row["failed"] = tow_error(row["run"], conv), row["run"].status != "completed"
            log(f"  MoorDyn {self.links:3d} links {row['setting']}: error {row['err']:.2e}, {row['cpu']:.3f} s CPU")
            return row

        found = cheapest_moordyn(trial, "cpu")
        best = None if found is None else {k: found[k] for k in ("ea", "factor", "coupling", "scheme")}
        if path is not None:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(json.dumps(dict(key=key, converged=conv.tolist(), best=best)))
        return conv, best


def versus_moordyn(cable: str, make, links: int, log, cache: Path | None = DUEL_CACHE) -> dict:
    """Cheapest tocabs and MoorDyn settings within ACCURACY of their own converged answers on one duel, timed
    side by side (MoorDyn's cheapest setting runs again right after tocabs' settings), and the gap between the
    two converged answers."""
    duel = Duel(cable, make, links)
    ref = mc.run_tocabs(duel.case, duel.state, DURATION, OUTPUT, rtol=1e-10, atol=1e-10).tow_tension
    conv, best = duel.moordyn_reference(cache, log)
    quiet = logging.getLogger("tocabs")
    level = quiet.level
    quiet.setLevel(logging.CRITICAL)  # an rk4 step past its stability limit fails loudly: expected here
    tried: dict[str, dict] = {}
    try:
        for method, value in TOCABS_SETTINGS:
            row = duel.tocabs(method, value)
            row["err"] = tow_error(row.pop("run"), ref)
            row["rhs_rate"] = row["rhs"] / DURATION
            tried[row["setting"]] = row
            log(f"  tocabs {links:3d} links {row['setting']}: error {row['err']:.2e}, {row['cpu'] * 1e3:.1f} ms CPU "
                f"(time loop {row['loop'] * 1e3:.1f} ms wall), {row['rhs']} rhs")  # fmt: skip
    finally:
        quiet.setLevel(level)
    passing = [r for r in tried.values() if r["err"] <= ACCURACY]
    best_t = min(passing, key=lambda r: r["cpu"], default=None)
    best_m = None
    if best is not None:
        best_m = duel.moordyn(best["ea"], best["factor"], best["coupling"], best["scheme"])
        best_m["err"] = tow_error(best_m.pop("run"), conv)
        log(f"  MoorDyn {links:3d} links {best_m['setting']}: error {best_m['err']:.2e}, {best_m['cpu']:.3f} s CPU")
    default = duel.moordyn(mc.EA_DEFAULT, 0.6, 5e-4, "RK2")  # the settings of the agreement tests
    default["err"] = tow_error(default.pop("run"), conv)
    return dict(cable=cable, links=links, segment=duel.case.link_length, tocabs=best_t, tocabs_tried=tried,
                moordyn=best_m, moordyn_default=default, overhead=moordyn_call_overhead(duel.case),
                gap=tension_gap(conv, ref))  # fmt: skip


SLACK_DURATION = 25.0
SLACK_OUTPUT = 0.01
SLACK_LINKS = (10, 20)
SLACK_TOCABS = (("dopri5", 1e-4), ("dopri5", 1e-5), ("dopri5", 1e-6), ("bs32", 1e-4), ("bs32", 1e-5))
SLACK_MOORDYN = ((0.6, 1e-3), (0.4, 1e-3), (0.3, 1e-3), (0.3, 5e-4), (0.2, 5e-4))  # (dtM / crossing, coupling)


def slack_figures(s: mc.Series, static: float) -> np.ndarray:
    """Peak tensions of the top and body link (N) and their slack fractions (tension <= 2% of the static
    top tension) after the first 5 s."""
    sel = s.time >= 5.0
    top, body = s.top_tension[sel], s.body_tension[sel]
    return np.array([top.max(), body.max(), np.mean(top <= 0.02 * static), np.mean(body <= 0.02 * static)])


def slack_error(f: np.ndarray, ref: np.ndarray) -> float:
    """Matched accuracy of the slack case: max of the peaks' relative errors / 1% and the slack
    fractions' absolute errors / 0.01 (<= 1: within)."""
    return float(max(np.max(np.abs(f[:2] / ref[:2] - 1)) / 0.01, np.max(np.abs(f[2:] - ref[2:])) / 0.01))


def slack_duel(links: int, log) -> dict:
    """Cheapest tocabs and MoorDyn settings on slack_heave(links) within the matched accuracy."""
    case = mc.slack_heave(links)
    state = mc.vertical_state(case)
    ten = mc.state_tensions(case, state, current=False)
    static = float(ten[0])
    ref = slack_figures(mc.run_tocabs(case, state, SLACK_DURATION, SLACK_OUTPUT, rtol=1e-9, atol=1e-9), static)
    best_t = None
    for method, tol in SLACK_TOCABS:
        runs = [mc.run_tocabs(case, state, SLACK_DURATION, SLACK_OUTPUT, method=method, rtol=tol, atol=tol)
                for _ in range(3)]  # fmt: skip
        wall = min(r.wall for r in runs)
        err = slack_error(slack_figures(runs[0], static), ref)
        log(f"  slack tocabs {links} links {method} rtol {tol:g}: error {err:.2f}, {wall:.3f} s")
        if err <= 1.0 and (best_t is None or wall < best_t["wall"]):
            best_t = dict(setting=f"{method} rtol {tol:g}", wall=wall)
    nodes = mc.state_nodes(case, state)

    def moordyn(factor: float, coupling: float) -> tuple[mc.Series, float]:
        dtm, dtc = mc.moordyn_steps(case, ea=case.axial_stiffness, factor=factor, coupling=coupling)
        run = mc.run_moordyn(case, nodes, ten, SLACK_DURATION, SLACK_OUTPUT, ea=case.axial_stiffness, dtm=dtm,
                             coupling=dtc)  # fmt: skip
        return run, dtm

    conv_run, _ = moordyn(0.1, 0.0)
    conv = slack_figures(conv_run, static)
    best_m = None
    for factor, coupling in SLACK_MOORDYN:
        run, dtm = moordyn(factor, coupling)
        err = slack_error(slack_figures(run, static), conv) if run.status == "completed" else np.inf
        log(f"  slack MoorDyn {links} links dtM {dtm * 1e3:.3g} ms coupling {coupling * 1e3:g} ms: error {err:.2f}, "
            f"{run.wall:.3f} s")  # fmt: skip
        if err <= 1.0 and (best_m is None or run.wall < best_m["wall"]):
            best_m = dict(setting=f"RK2, dtM {dtm * 1e3:.3g} ms, coupling {coupling * 1e3:g} ms", wall=run.wall)
    gap = float(np.max(np.abs(ref[:2] / conv[:2] - 1)))
    return dict(links=links, tocabs=best_t, moordyn=best_m, gap=gap, ref=ref, conv=conv)


def slack_report(rows: list[dict]) -> list[str]:
    lines = [
        "",
        f"Slack case, {SLACK_DURATION:g} s (`slack_heave`: 500 kg body on 40 m of cable, EA 2 MN, BA 200 N s, tow "
        "point heaving 1.2 m at 2.5 s, peak acceleration ~2 g; the cable goes slack and snaps every cycle). "
        "Each code at its cheapest setting whose peak tensions are within 1% and slack fractions within 0.01 "
        "of its own converged answer (tocabs dopri5 rtol 1e-9; MoorDyn RK2 at 0.1 of the axial crossing "
        "time, coupled every step). 'gap': the converged peaks' largest difference between the codes.",
        "",
        "| links | tocabs setting | wall s | x real time | MoorDyn setting | wall s | ratio | gap |",
        "| ---: | --- | ---: | ---: | --- | ---: | ---: | ---: |",
    ]
    for d in rows:
        t, m = d["tocabs"], d["moordyn"]
        ts = f"{t['setting']} | {t['wall']:.3f} | {SLACK_DURATION / t['wall']:.0f}" if t else "none | - | -"
        ms = f"{m['setting']} | {m['wall']:.3f}" if m else "none | -"
        ratio = fmt_ratio(m["wall"] / t["wall"]) if t and m else "-"
        lines.append(f"| {d['links']} | {ts} | {ms} | {ratio} | {d['gap'] * 100:.1f}% |")
    return lines


def paper_example(log) -> tuple[float, float] | None:
    """(wall of the whole simulate call, of its time loop) for the paper's example, s, best of 5."""
    path = ROOT / "examples" / "kamman_huston_fig6.toml"
    if not path.exists():
        log("  examples/kamman_huston_fig6.toml is missing: paper example skipped")
        return None
    system = tocabs.load_case(path)
    tocabs.simulate(system)  # compile
    best = (np.inf, np.inf)
    for _ in range(5):
        t0 = time.perf_counter()
        result = tocabs.simulate(system)
        best = min(best, (time.perf_counter() - t0, result.stats["wall_time"]))
    log(f"  paper example: {best[0]:.4f} s per simulate call, {best[1]:.4f} s in its time loop")
    return best


def analyses(log) -> dict[str, float]:
    """Seconds for the steady state, the linearisation and the eigen-analysis of a 100-link tow."""
    out: dict[str, float] = {}
    if not hasattr(tocabs, "steady_state"):
        log("  tocabs.steady_state is missing: steady state skipped")
        return out
    system = bench_core.towed_system(100)
    st = tocabs.steady_state(system)  # compile
    out["steady"] = min(_timed(lambda: tocabs.steady_state(system)) for _ in range(10))
    if not hasattr(tocabs, "linearize"):
        log("  tocabs.linearize is missing: linearisation skipped")
        return out
    lin = tocabs.linearize(system, steady=st)  # compile
    lin.modes()
    out["linearize"] = min(_timed(lambda: tocabs.linearize(system, steady=st)) for _ in range(5))
    out["modes"] = min(_timed(lin.modes) for _ in range(5))
    log(f"  steady {out['steady'] * 1e3:.1f} ms, linearize {out['linearize']:.3f} s, modes {out['modes']:.3f} s")
    return out


def _timed(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


BREAKDOWN = """
import json, sys, tempfile, time
t0 = time.perf_counter()
import tocabs
t1 = time.perf_counter()
system = tocabs.load_case(sys.argv[1])
t2 = time.perf_counter()
result = tocabs.simulate(system)
t3 = time.perf_counter()
with tempfile.TemporaryDirectory() as tmp:
    result.to_netcdf(tmp + "/out.nc")
t4 = time.perf_counter()
print(json.dumps(dict(imports=t1 - t0, load_case=t2 - t1, simulate=t3 - t2, loop=result.stats["wall_time"],
                      write=t4 - t3)))
"""


def second_start(log) -> dict[str, float]:
    """Wall of a later ``tocabs run`` (best of 3 after the first; and its time loop), and where a fresh
    process spends it."""
    import json

    import xarray as xr

    case = ROOT / "examples" / "towed_body.toml"
    exe = Path(sys.executable).with_name("tocabs")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "tocabs"]
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "towed.nc"
        run = [*cmd, "run", str(case), "-o", str(out), "--force"]  # the same output each time
        subprocess.run(run, check=True, capture_output=True)  # the first run compiles and caches
        total = np.inf
        for _ in range(3):  # best of three later starts
            t0 = time.perf_counter()
            subprocess.run(run, check=True, capture_output=True)
            total = min(total, time.perf_counter() - t0)
        with xr.open_dataset(out) as ds:
            loop = float(ds.attrs.get("wall_time", np.nan))
    proc = subprocess.run([sys.executable, "-c", BREAKDOWN, str(case)], check=True, capture_output=True, text=True)
    parts = json.loads(proc.stdout.strip().splitlines()[-1])
    log(f"  second tocabs run: {total:.2f} s in all, {loop:.2f} s time loop; in a fresh process: {parts}")
    return dict(total=total, loop=loop, **{f"part_{k}": v for k, v in parts.items()})


def first_demo(log) -> dict[str, float]:
    """Section 9: the first ``tocabs demo`` on a fresh install (issue 17: under 30 s in all): a subprocess with
    empty numba, matplotlib and pint caches (NUMBA_CACHE_DIR, MPLCONFIGDIR and XDG_CACHE_HOME in a temporary
    folder), its wall time and its CPU time (user + system, from the children's resource usage), and the same
    command's second run from the caches it left."""
    import resource

    exe = Path(sys.executable).with_name("tocabs")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "tocabs"]
    times = {}
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, NUMBA_CACHE_DIR=f"{tmp}/numba", MPLCONFIGDIR=f"{tmp}/mpl", XDG_CACHE_HOME=f"{tmp}/xdg")
        for run in ("first", "second"):
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            subprocess.run([*cmd, "demo", "-o", f"{tmp}/demo", "--force"], check=True, capture_output=True, env=env)
            wall = time.perf_counter() - t0
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime
            times[f"{run}_wall"], times[f"{run}_cpu"] = wall, cpu
            log(f"  {run} tocabs demo: {wall:.1f} s wall, {cpu:.1f} s CPU")
    return times


def fmt_ratio(x: float) -> str:
    return f"{x:.0f}x" if x >= 10 else f"{x:.1f}x"


def _yes(ok: bool) -> str:
    return "yes" if ok else "**no**"


def sweep_figures(log) -> dict:
    """benchmarks/bench_sweep.py: 1000 steady points on 2 workers, 8 dynamic points on 2 workers against 1."""
    bench_sweep.warm()
    steady = bench_sweep.steady_sweep(1000, 2)
    log(f"  1000 steady points, 2 workers: {steady['wall']:.2f} s")
    dynamic = bench_sweep.dynamic_speedup(8, 600.0)
    log(f"  8 dynamic points: speed-up {dynamic['speedup']:.2f} on 2 workers")
    return {"steady": steady, "dynamic": dynamic}


def sweep_rows(sweeps: dict) -> list[str]:
    s, d = sweeps["steady"], sweeps["dynamic"]
    return [
        f"| {s['points']} steady states of a 50-link tow (`benchmarks/bench_sweep.py`, 2 local workers) | "
        f"{s['wall']:.1f} s wall, {s['completed']} completed ({1e3 * s['cpu'] / s['points']:.1f} ms of CPU a point) "
        f"| < 10 s | {_yes(s['wall'] < 10)} |",
        f"| dynamic sweep points, 2 workers against 1 ({d['points']} runs of {d['duration']:g} s, same bench) | "
        f"{d['speedup']:.2f} ({d['one']:.1f} s and {d['two']:.1f} s wall; results identical: "
        f"{'yes' if d['identical'] else 'NO'}) | >= 1.6 | {_yes(d['speedup'] >= 1.6 and d['identical'])} |",
    ]


def deep_tow(n_links: int = 600) -> tocabs.System:
    """A 6000 m deep tow: the heave tow's cable (tests/_support/systems.py ``heave_tow``) in ``n_links`` links
    at 1 m/s with a 2000 kg body (0.5 m^3, CdA 1 m^2), the tow point heaving 1 m at 8 s (ramped in over one
    period), 60 s sampled every 0.1 s."""
    from _support.systems import heave_tow

    return heave_tow(n_links, length=6000.0, speed=1.0, body=(2000.0, 0.5, 1.0), period=8.0, duration=60.0)


def cheapest_within(system: tocabs.System, ref_rtol: float, log, repeat: int = 3) -> dict:
    """The cheapest of SCALING_SETTINGS whose tow tension (every output) is within ACCURACY of the mean
    tension of dopri5 at ``ref_rtol`` from the same steady start: setting, error, peak-tension error, CPU
    time of the whole run (``time.process_time`` around ``tocabs.simulate``: on a shared machine the
    process's own time, not the wall clock) best of ``repeat``, the time loop's wall time, steps, rejected
    steps and right-hand sides; with every setting tried."""
    start = tocabs.steady_state(system).initial_state
    ref = tocabs.simulate(system, initial=start, method="dopri5", rtol=ref_rtol, atol=ref_rtol)
    t_ref = ref.dataset.tow_tension.values
    peak_ref = float(np.max(t_ref))
    tried, best = {}, None
    for method, tol in SCALING_SETTINGS:
        cpu, wall, res = np.inf, np.inf, None
        for _ in range(repeat):
            c0 = time.process_time()
            res = tocabs.simulate(system, initial=start, method=method, rtol=tol, atol=tol)
            cpu = min(cpu, time.process_time() - c0)
            wall = min(wall, res.stats["wall_time"])
        t = res.dataset.tow_tension.values
        err = float(np.max(np.abs(t[1:] - t_ref[1:])) / np.mean(t_ref[1:])) if res.ok else np.inf
        st = res.stats
        row = dict(setting=f"{method} rtol {tol:g}", err=err, peak_err=float(np.max(t)) / peak_ref - 1.0, cpu=cpu,
                   wall=wall, steps=st["n_steps"], rejected=st["n_rejected"], rhs=st["n_rhs"])  # fmt: skip
        tried[row["setting"]] = row
        if err <= ACCURACY and (best is None or cpu < best["cpu"]):
            best = row
    duration = system.simulation.duration
    log(f"  {system.cables[0].sections[0].links} links (reference peak {peak_ref:.1f} N): " + "; ".join(
        f"{k} {r['err'] * 100:.2f}% (peak {r['peak_err'] * 100:+.3f}%) {r['cpu']:.4f} s CPU, {r['steps']} steps, "
        f"{r['rejected']} rejected, {r['rhs']} rhs" for k, r in tried.items()))  # fmt: skip
    return dict(best=best, tried=tried, duration=duration, links=system.cables[0].sections[0].links)


def scaling(log) -> list[dict]:
    """Section 7: :func:`cheapest_within` of the heave tow at SCALING_LINKS links."""
    from _support.systems import heave_tow

    return [cheapest_within(heave_tow(n), 1e-9, log) for n in SCALING_LINKS]


def deep(log) -> dict:
    """Section 8: :func:`cheapest_within` of the 6000 m deep tow (reference rtol 1e-8), best of 3 like section 7
    (CPU time on a shared machine varies by tens of per cent from run to run)."""
    return cheapest_within(deep_tow(), 1e-8, log)


def scaling_rows(rows: list[dict], deep_row: dict | None) -> tuple[list[str], list[str]]:
    """Table rows (the summary's) and the detailed table of sections 7 and 8."""
    lines, detail = [], []
    good = [r for r in rows if r["best"] is not None]
    if len(good) > 1:
        n = np.array([r["links"] for r in good], dtype=float)
        w = np.array([r["best"]["cpu"] / r["duration"] for r in good])
        p = float(np.polyfit(np.log(n), np.log(w), 1)[0])
        lines.append(
            f"| whole run vs links, 200 m heave tow, {int(n[0])}-{int(n[-1])} links at 1% | exponent {p:.2f} "
            f"({w[0] * 1e3:.1f} to {w[-1] * 1e3:.0f} ms CPU per simulated s) | <= 1.1 | {_yes(p <= 1.1)} |"
        )
    if deep_row is not None:
        b, what = deep_row["best"], f"6000 m deep tow, {deep_row['links']} links, in heave"
        if b is None:
            lines.append(f"| {what} | no setting within 1% | >= 50x | **no** |")
        else:
            factor = deep_row["duration"] / b["cpu"]
            lines.append(
                f"| {what} | {factor:.0f}x real time ({b['setting']}, error "
                f"{b['err'] * 100:.2f}%) | >= 50x | {_yes(factor >= 50)} |"
            )
    if rows:
        detail += [
            "",
            "Whole run versus links: the 200 m towed body in 1 m / 6 s heave, 30 s from the steady state "
            "(tests/_support/systems.py `heave_tow`); each setting's tow tension error against dopri5 at rtol "
            "1e-9, CPU time of the whole run best of 3 (the cheapest within 1% in bold):",
            "",
            "| links | " + " | ".join(f"{m} {t:g}" for m, t in SCALING_SETTINGS) + " |",
            "| ---: |" + " ---: |" * len(SCALING_SETTINGS),
        ]
        for r in rows:
            cells = []
            for m, t in SCALING_SETTINGS:
                x = r["tried"][f"{m} rtol {t:g}"]
                cell = f"{x['cpu'] * 1e3:.1f} ms, {x['err'] * 100:.2f}%"
                cells.append(f"**{cell}**" if r["best"] is x else cell)
            detail.append(f"| {r['links']} | " + " | ".join(cells) + " |")
    return lines, detail


def report(core, rtf, duel, paper, ana, start, host, slack=(), sweeps=None, scale=(), deep_row=None, first=None) -> str:
    sizes, costs, p = core or ([], [], np.nan)
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    lines = [
        f"`python benchmarks/bench_all.py --readme` of {time.strftime('%Y-%m-%d')} on {host}, BLAS on one thread "
        f"(load average {load} at the end; figures vary by about 20% with the load; tocabs' timings are best of "
        "3 to 10, MoorDyn's runs once; CPU time where a row says so, else wall time).",
        "",
        "| target | measured | target | met |",
        "| --- | --- | --- | --- |",
    ]
    notes = []
    if sizes:
        per_link = costs[-1] / sizes[-1] * 1e6
        lines.append(
            f"| right-hand side, {sizes[0]}-{sizes[-1]} links | exponent {p:.2f}, {per_link:.2f} us/link "
            f"at {sizes[-1]} | exponent <= 1.1, ~0.1 us/link | {_yes(p <= 1.1)} |"
        )
    ok = [r for r in rtf if r[1] <= ACCURACY]
    if ok:
        name, err, _wall, factor, _ = max(ok, key=lambda r: r[3])
        lines.append(
            f"| 50-link tow in waves, 60 s | {factor:.0f}x real time ({name}, tension error "
            f"{err * 100:.2g}%) | >= 1000x at 1% | {_yes(factor >= 1000)} |"
        )
    for d in duel:
        t, m = d["tocabs"], d["moordyn"]
        what = f"vs MoorDyn, {d['cable']} tow, {d['links']} links ({d['segment']:.3g} m segments)"
        target = DUEL_TARGET.get(d["links"], DUEL_TARGET_DEFAULT)
        if t is None or m is None:
            lines.append(f"| {what} | no setting within 1% | >= {target:.0f}x | **no** |")
            continue
        ratio = m["cpu"] / t["cpu"]
        lines.append(
            f"| {what}, 60 s at 1%, CPU of each whole call | tocabs {t['cpu'] * 1e3:.1f} ms ({t['setting']}, "
            f"{t['err'] * 100:.2f}%), MoorDyn {m['cpu']:.2f} s ({m['setting']}): {fmt_ratio(ratio)} | "
            f">= {target:.0f}x | {_yes(ratio >= target)} |"
        )
        if ratio < target:
            notes.append(
                f"MoorDyn ratio missed on the {d['cable']} tow at {d['links']} links: {fmt_ratio(ratio)} against "
                f"{target:.0f}x. tocabs' call took {t['cpu'] * 1e3:.1f} ms of CPU, {t['loop'] * 1e3:.1f} ms of it "
                f"(wall) its time loop of {t['steps']} steps and {t['rhs']} right-hand sides; the rest is the "
                "run's setup and its result dataset."
            )
    if paper is not None:
        call, loop = paper
        lines.append(
            f"| paper's example (Fig. 6), 60 s with pay-out | {call:.3f} s per `simulate` call "
            f"({loop:.3f} s time loop) | < 0.5 s | {_yes(call < 0.5)} |"
        )
    if "steady" in ana:
        lines.append(
            f"| steady state, 100 links | {ana['steady'] * 1e3:.1f} ms | < 50 ms | {_yes(ana['steady'] < 0.05)} |"
        )
    if "modes" in ana:
        both = ana["linearize"] + ana["modes"]
        lines.append(
            f"| linearisation + modes, 100 links | {both:.2f} s ({ana['linearize']:.2f} s linearize, "
            f"{ana['modes']:.2f} s modes) | < 2 s | {_yes(both < 2)} |"
        )
    if sweeps:
        lines += sweep_rows(sweeps)
    scale_lines, scale_detail = scaling_rows(list(scale), deep_row)
    lines += scale_lines
    if first:
        lines.append(
            f"| first `tocabs demo` on a fresh install (empty numba, matplotlib and pint caches) | "
            f"{first['first_wall']:.1f} s wall, {first['first_cpu']:.1f} s CPU (the second run: "
            f"{first['second_wall']:.1f} s wall) | < 30 s | {_yes(first['first_wall'] < 30)} |"
        )
    if start:
        total, loop = start["total"], start["loop"]
        lines.append(
            f"| second `tocabs run examples/towed_body.toml` | {total:.2f} s ({loop:.2f} s of it the time loop "
            f"of the 120 s run) | < 3 s | {_yes(total < 3)} |"
        )
        if total >= 3:
            notes.append(
                f"Second start missed by {total - 3:.2f} s ({(total / 3 - 1) * 100:.0f}%). A fresh process spends "
                f"{start['part_imports']:.2f} s importing tocabs (its names load on first use), "
                f"{start['part_load_case']:.2f} s in load_case (importing pydantic, pint and the case modules; pint's "
                f"unit registry from its cache), {start['part_simulate'] - start['part_loop']:.2f} s in simulate "
                "outside its time loop (importing numba, xarray with pandas and the kernels' modules, loading the "
                f"cached kernels, the steady start, building the dataset) and {start['part_write']:.2f} s writing "
                "the netCDF file; the CLI adds typer and rich."
            )
    if sizes:
        lines += [
            "",
            "Right-hand side (towed cable, compiled loop):",
            "",
            "| links | us per right-hand side | us per link |",
            "| ---: | ---: | ---: |",
        ]
        lines += [f"| {n} | {c * 1e6:.3g} | {c * 1e6 / n:.3f} |" for n, c in zip(sizes, costs, strict=True)]
    if rtf:
        lines += [
            "",
            "50-link tow in 1.5 m, 8 s waves, 60 s (benchmarks/bench_core.py; error against rtol 1e-9):",
            "",
            "| setting | tension error | wall s | x real time | rhs |",
            "| --- | ---: | ---: | ---: | ---: |",
        ]
        lines += [f"| {n} | {e * 100:.3f}% | {w:.4f} | {f:.0f} | {k} |" for n, e, w, f, k in rtf]
    if duel:
        lines += [
            "",
            "tocabs and MoorDyn on the same tows, 60 s from the steady tow: the 500 m tow (3 m/s, 500 kg body, "
            "tow point 20 m deep heaving 1.5 m at 8 s; tests/_support/moordyn_cases.py `bench_tow`) and the "
            "100 m tow of the agreement tests (2 m/s, 200 kg body, 1.5 m at 8 s; `TOWED_HEAVE`). Each code at "
            "its cheapest setting whose tow-point tension series (every 0.1 s) stays within 1% of the mean "
            "tension of that code's converged answer at the same links (tocabs: dopri5 rtol 1e-10; MoorDyn: "
            "EA 1e8 N, RK2 at 0.2 of a segment's axial crossing time, coupled every step), searched over "
            "integrators and tolerances (tocabs) and over EA 1e8/1e7 N, schemes LEuler/Euler/RK2/RK4, steps "
            "1.2-0.4 of the crossing time and coupling 5/1 ms (MoorDyn). 'gap': the largest difference "
            "between the two converged answers (the lumping difference of tests/crosscheck, ~1/N^2). "
            "Times: CPU time (`time.process_time`) of each code's whole call, side by side in one process: tocabs' "
            "System, `simulate` and its result's series (best of 3), "
            "MoorDyn's `moordyn.Step` loop from Python (once, right after tocabs' runs), which includes "
            f"{duel[0]['overhead'] * 1e6:.1f} us of Python per call (measured). MoorDyn's converged answer and "
            f"cheapest setting are searched once per moordyn version and kept in {DUEL_CACHE}.",
            "",
            "| cable | links | tocabs setting | error | rhs/s | CPU s | MoorDyn setting | error | rhs/s "
            "| CPU s | ratio | gap | MoorDyn as in the tests |",
            "| --- | ---: | --- | ---: | ---: | ---: | --- | ---: | ---: | ---: | ---: | ---: | --- |",
        ]
        for d in duel:
            t, m, m0 = d["tocabs"], d["moordyn"], d["moordyn_default"]
            ts = (
                f"{t['setting']} | {t['err'] * 100:.2f}% | {t['rhs_rate']:.0f} | {t['cpu']:.4f}"
                if t
                else "none | - | - | -"
            )
            ms = (
                f"{m['setting']} | {m['err'] * 100:.2f}% | {m['rhs_rate']:.0f} | {m['cpu']:.3f}"
                if m
                else "none | - | - | -"
            )
            ratio = fmt_ratio(m["cpu"] / t["cpu"]) if t and m else "-"
            m0s = f"{m0['setting']}: {m0['err'] * 100:.2f}%, {m0['cpu']:.2f} s"
            lines.append(f"| {d['cable']} | {d['links']} | {ts} | {ms} | {ratio} | {d['gap'] * 100:.2f}% | {m0s} |")
    elif moordyn_version() == "not installed":
        lines += ["", "(moordyn is not installed: `pip install moordyn` for the comparison)"]
    lines += scale_detail
    if slack:
        lines += slack_report(list(slack))
    for note in notes:
        lines += ["", note]
    return "\n".join(lines)


def write_readme(table: str) -> None:
    path = ROOT / "README.md"
    text = path.read_text()
    m = re.search(r"^## Performance\n(.*?)(?=^## )", text, flags=re.S | re.M)
    if m is None:
        raise SystemExit("README.md has no '## Performance' section followed by another section")
    path.write_text(text[: m.start(1)] + "\n" + table + "\n\n" + text[m.end(1) :])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--readme", action="store_true", help="write the tables into README.md")
    parser.add_argument("--quiet", action="store_true", help="only the final tables")
    parser.add_argument("--slack-only", action="store_true", help="only the slack case (no README update)")
    parser.add_argument("--duel-cache", type=Path, default=DUEL_CACHE, help="MoorDyn's searches (section 2)")
    parser.add_argument("--only", default=",".join(SECTIONS), help=f"comma-separated sections of {', '.join(SECTIONS)}")
    args = parser.parse_args()
    only = set(args.only.split(","))
    if only - set(SECTIONS):
        parser.error(f"--only: unknown section(s) {', '.join(sorted(only - set(SECTIONS)))}; expected {SECTIONS}")
    if args.readme and only != set(SECTIONS):
        parser.error("--readme writes the whole table: run every section (no --only)")
    moordyn = moordyn_version() != "not installed"

    def log(msg: str) -> None:
        if not args.quiet:
            print(msg, flush=True)

    slack = []
    if moordyn and ("slack" in only or args.slack_only):
        log("slack case: tocabs versus MoorDyn")
        slack = [slack_duel(n, log) for n in SLACK_LINKS]
    if args.slack_only:
        print("\n".join(slack_report(slack)))
        return

    core, rtf = None, []
    if "core" in only:
        log("right-hand side cost (bench_core)")
        sizes = [10, 20, 50, 100, 200, 500, 1000]
        costs = [bench_core.rhs_cost(n) for n in sizes]
        core = (sizes, costs, float(np.polyfit(np.log(sizes), np.log(costs), 1)[0]))
        log("50-link tow in waves (bench_core)")
        rtf = bench_core.realtime_factor()
    duel = []
    if moordyn and "duel" in only:
        log("tocabs versus MoorDyn")
        duel = [versus_moordyn(cable, make, n, log, args.duel_cache) for cable, make, links in DUELS for n in links]

    def section(name: str, title: str, measure, skipped):
        """``measure(log)`` when the section was asked for, else ``skipped`` (what report takes for none)."""
        if name not in only:
            return skipped
        log(title)
        return measure(log)

    paper = section("paper", "paper example", paper_example, None)
    ana = section("analyses", "steady state and linearisation", analyses, {})
    sweeps = section("sweeps", "sweeps (bench_sweep)", sweep_figures, None)
    start = section("start", "second start of tocabs run", second_start, None)
    scale = section("scaling", "whole run versus links (heave tow)", scaling, [])
    deep_row = section("deep", "6000 m deep tow", deep, None)
    first = section("first", "first tocabs demo on a fresh install", first_demo, None)
    table = report(core, rtf, duel, paper, ana, start, machine(), slack, sweeps, scale, deep_row, first)
    print(table)
    if args.readme:
        write_readme(table)
        log("README.md updated")


if __name__ == "__main__":
    main()
