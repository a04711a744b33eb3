"""Dynamic simulation: :func:`simulate` runs the compiled stepper chunk by chunk."""

from __future__ import annotations

import logging
import time as wallclock
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

from tocabs.analysis.feed import Slots, remesh
from tocabs.analysis.initial import InitialState
from tocabs.analysis.steady import steady_state
from tocabs.control.base import Controller, ControllerError
from tocabs.control.runtime import ControlRuntime
from tocabs.core.arrays import build_arrays
from tocabs.core.impulse import apply_jumps
from tocabs.core.motion import TP_PSI, TP_PSIDOT, TP_SIZE, tow_point
from tocabs.core.rhs import RB_OUT, make_work
from tocabs.core.stepper import (
    OK,
    REMESH,
    STAT_DRIFT,
    STAT_REJECTED,
    STAT_RHS,
    STAT_SIZE,
    STAT_STEPS,
    STATUS_REASON,
    TABLEAUS,
    advance,
)
from tocabs.core.topology import Topology, build_topology
from tocabs.model import RigidBody, System
from tocabs.results.dataset import Layout, make_dataset
from tocabs.results.writer import IncrementalWriter

log = logging.getLogger("tocabs")

CHUNK_WALL_TARGET = 0.25  # s of wall time between returns to Python (progress, interrupts)
CHUNK_WALL_TARGET_WRITING = 1.0  # the same when each chunk is also appended to the results file


@dataclass
class Result:
    """Outcome of a run: the dataset (DESIGN §3 names), status, solver statistics, final state."""

    dataset: xr.Dataset
    status: str
    stats: dict[str, float]
    final_state: InitialState
    topology: Topology = field(repr=False)
    final_system: System | None = field(default=None, repr=False)  # the tree at the end (feed mode changes it)

    @property
    def ok(self) -> bool:
        return self.status == "completed"

    def to_netcdf(self, path: str | Path) -> Path:
        """Write the dataset to a netCDF4 file (h5netcdf engine); returns the path."""
        path = Path(path)
        self.dataset.to_netcdf(path, engine="h5netcdf")
        return path


def simulate(
    system: System,
    *,
    duration: float | None = None,
    output_interval: float | None = None,
    method: str | None = None,
    rtol: float | None = None,
    atol: float | None = None,
    step: float | None = None,
    max_step: float | None = None,
    start: str | None = None,
    initial: InitialState | None = None,
    progress: Callable[[float, float], None] | None = None,
    case_text: str = "",
    output: str | Path | None = None,
    controllers: Sequence[Controller] = (),
) -> Result:
    """Simulate ``system`` from t = 0 and return the sampled :class:`Result`.

    Keyword arguments override the case's ``[simulation]`` settings. ``initial`` gives link
    directions and rates (else ``simulation.start``: the steady state, tocabs.steady_state, raising
    tocabs.SteadyStateError where there is none, or "straight"). ``progress(t, duration)`` is called after each
    chunk of output steps. A failure (non-finite state, constraint blow-up, step collapse) or Ctrl-C
    stops the run and keeps every output computed so far; ``result.status`` says why. With ``output``
    (a netCDF path) the results are appended to that file about once a second of computing, so a
    killed run still leaves every output step up to the last append (its status then reads
    "incomplete ...").
    ``controllers`` (tocabs.control) are called at their periods and move the controlled surfaces; an
    exception in one stops the run with its name, the time and the message.
    """
    changes = {
        k: v
        for k, v in dict(
            duration=duration,
            output_interval=output_interval,
            method=method,
            rtol=rtol,
            atol=atol,
            step=step,
            max_step=max_step,
            start=start,
        ).items()
        if v is not None
    }
    if changes:
        system = system.with_settings(**changes)
    cfg = system.simulation
    topo = build_topology(system)
    arrays = build_arrays(system, topo)
    n, nr, ns, nv = topo.n_links, topo.n_rigid, len(arrays.srf), len(arrays.pay_idx)
    work = make_work(n, len(topo.row_idx), nr, ns, nv)
    tp = np.zeros(TP_SIZE)
    tow_point(0.0, *_drive(arrays), tp)
    if initial is not None:
        start = initial
    elif cfg.start == "steady":
        start = steady_state(system).initial_state
    else:
        start = InitialState.straight(n, nr)
    y = start.state_vector(n, nr, tp[TP_PSI], tp[TP_PSIDOT], topo.length[arrays.pay_idx])
    apply_jumps(0.0, y, arrays, work)  # ramp-0 harmonics starting at t = 0: the initial state is just before them
    n_out = round(cfg.duration / cfg.output_interval)
    times = np.arange(n_out + 1) * cfg.output_interval
    kinks = set(system.ship.breakpoints()) | (set(system.payout.rate.times) if system.payout else set())
    stops = np.asarray(sorted(s for s in kinks if 0.0 < s < cfg.duration), dtype=np.float64)
    tab = TABLEAUS[cfg.method]
    te = tab.e if tab.e is not None else np.zeros_like(tab.b)
    slots = Slots.for_run(system, topo)
    n_slots = slots.n_links
    pos = np.full((n_out + 1, n_slots + 1, 3), np.nan)
    ten = np.full((n_out + 1, n_slots), np.nan)
    lens = np.full((n_out + 1, n_slots), np.nan)
    tow = np.full((n_out + 1, 3), np.nan)
    body = np.full((n_out + 1, nr, RB_OUT), np.nan)
    defl = np.full((n_out + 1, ns), np.nan)
    stats = np.zeros(STAT_SIZE)
    t, h = 0.0, cfg.step
    done = 0
    remeshes = 0
    status = "completed"
    chunk = 1

    def step(t_out, out_pos, out_ten, out_len, out_tow, out_body, out_defl):
        return advance(
            t, y, h, t_out, stops, tab.a, tab.b, tab.c, te, tab.adaptive, tab.fsal, tab.order, cfg.rtol, cfg.atol,
            cfg.max_step, arrays, work, out_pos, out_ten, out_len, out_tow, out_body, out_defl, stats,
        )  # fmt: skip

    step(times[:0], pos[:0, : n + 1], ten[:0, :n], lens[:0, :n], tow[:0], body[:0], defl[:0])  # compile
    writer = IncrementalWriter(output) if output is not None else None

    def partial(i0: int, i1: int, note: str, stats_d: dict) -> xr.Dataset:
        return make_dataset(
            system, slots.layout(topo), times[i0:i1], pos[i0:i1], ten[i0:i1], tow[i0:i1], body[i0:i1], defl[i0:i1],
            lens[i0:i1], note, stats_d, case_text, commands[i0:i1],
        )  # fmt: skip

    control = ControlRuntime(system, list(controllers), _surface_names(system)) if controllers else None
    commands = np.full((n_out + 1, ns), np.nan)
    wall0 = wallclock.perf_counter()
    written, last_write = 0, -np.inf  # rows already in the output file; the first chunk goes at once
    while done < n_out + 1:
        hi = min(n_out + 1, done + chunk)
        t_ctrl = control.next_time() if control is not None else np.inf
        if t_ctrl <= times[hi - 1] + 1e-9:  # stop at the next control time
            hi = done + int(np.searchsorted(times[done:hi], t_ctrl + 1e-9))
        at_ctrl = np.isfinite(t_ctrl) and not (hi > done and abs(times[hi - 1] - t_ctrl) <= 1e-9)
        t_list = np.append(times[done:hi], t_ctrl) if at_ctrl else times[done:hi]
        m_rows = len(t_list)
        link_slot = slots.link_slots(topo)
        node_slot = np.concatenate([[0], link_slot + 1])
        c_pos, c_ten, c_len = np.empty((m_rows, n + 1, 3)), np.empty((m_rows, n)), np.empty((m_rows, n))
        c_tow, c_body, c_defl = np.empty((m_rows, 3)), np.empty((m_rows, nr, RB_OUT)), np.empty((m_rows, ns))
        c0 = wallclock.perf_counter()
        try:
            code, t, h, k = step(t_list, c_pos, c_ten, c_len, c_tow, c_body, c_defl)
        except KeyboardInterrupt:
            status = f"interrupted at t={t:.6g} s: stopped by the user (Ctrl-C)"
            break
        real = min(k, hi - done)
        pos[done : done + real] = c_pos[:real, :1]  # unused slots sit at the tow point
        pos[done : done + real, node_slot] = c_pos[:real]
        ten[done : done + real, link_slot] = c_ten[:real]
        lens[done : done + real, link_slot] = c_len[:real]
        tow[done : done + real], body[done : done + real], defl[done : done + real] = (
            c_tow[:real],
            c_body[:real],
            c_defl[:real],
        )
        if control is not None:
            commands[done : done + real] = control.command
        done += real
        try:
            if writer is not None and wallclock.perf_counter() - last_write >= CHUNK_WALL_TARGET_WRITING:
                writer.append(partial(written, done, "running", {}))
                written, last_write = done, wallclock.perf_counter()
        except KeyboardInterrupt:  # the file was closed cleanly on the way out of the append
            status = f"interrupted at t={t:.6g} s: stopped by the user (Ctrl-C)"
            break
        if code == REMESH:
            commands_in_force = arrays.srf_cmd.copy()
            system, y = remesh(system, topo, y, t)
            topo = build_topology(system)
            arrays = build_arrays(system, topo)
            arrays.srf_cmd[:] = commands_in_force
            n = topo.n_links
            work = make_work(n, len(topo.row_idx), nr, ns, nv)
            remeshes += 1
            continue
        if code != OK:
            status = f"failed at t={t:.6g} s: {STATUS_REASON[code]}"
            log.error("simulation %s", status)
            break
        if control is not None and k == m_rows and abs(t - t_ctrl) <= 1e-9:
            row = _control_record(topo, c_pos[-1], c_ten[-1], c_tow[-1], c_body[-1], c_defl[-1])
            try:
                control.update(t_ctrl, arrays, row)
            except ControllerError as error:
                status = f"failed at t={t:.6g} s: {error}"
                log.error("simulation %s", status)
                break
        elapsed = wallclock.perf_counter() - c0
        target = CHUNK_WALL_TARGET if writer is None else CHUNK_WALL_TARGET_WRITING
        chunk = max(1, min(1000, int(chunk * min(64.0, target / max(elapsed, 1e-6)))))
        if progress is not None:
            progress(t, cfg.duration)
    wall = wallclock.perf_counter() - wall0
    stats_d = {
        "n_steps": int(stats[STAT_STEPS]),
        "n_rejected": int(stats[STAT_REJECTED]),
        "n_rhs": int(stats[STAT_RHS]),
        "n_remesh": remeshes,
        "max_constraint_drift": float(stats[STAT_DRIFT]),
        "wall_time": wall,
    }
    layout = slots.layout(topo)
    slack = ten[:done] < 0.0
    _report_slack(times[:done], slack, ten[:done], layout)
    ds = partial(0, done, status, stats_d)
    if writer is not None:
        writer.append(partial(written, done, "running", {}))
        writer.finish(ds)
    return Result(ds, status, stats_d, _final_state(y, t, arrays, n, nr, nv), topo, system)


def _drive(arrays) -> tuple:
    """The tow_point kernel's schedule and harmonic arrays."""
    a = arrays
    return a.speed_t, a.speed_v, a.speed_h, a.head_t, a.head_v, a.head_h, a.tp0, a.harm


def _surface_names(system: System) -> list[str]:
    return [f"{b.name}.{sf.name}" for b in system.bodies if isinstance(b, RigidBody) for sf in b.surfaces]


def _control_record(topo: Topology, pos, ten, tow, body, defl) -> dict[str, np.ndarray]:
    """One sampled row as sensor quantities per body (SI, rad), for the controllers."""
    nb = len(topo.body_names)
    rigid = topo.body_rigid >= 0
    position = pos[topo.body_node].copy()
    euler = np.full((nb, 3), np.nan)
    vel = np.full((nb, 3), np.nan)
    omega = np.full((nb, 3), np.nan)
    rows = topo.body_rigid[rigid]
    position[rigid] = body[rows, 0:3]
    euler[rigid], vel[rigid], omega[rigid] = body[rows, 3:6], body[rows, 6:9], body[rows, 9:12]
    return {
        "body_position": position, "body_euler": euler, "body_velocity": vel, "body_angular_velocity": omega,
        "body_tension": ten[topo.body_node - 1], "tow_force": tow, "deflection": defl,
    }  # fmt: skip


def _final_state(y: np.ndarray, t: float, arrays, n: int, nr: int, nv: int) -> InitialState:
    tp = np.zeros(TP_SIZE)
    tow_point(t, *_drive(arrays), tp)
    return InitialState.from_state_vector(y, n, nr, tp[TP_PSI], tp[TP_PSIDOT], nv)


def _report_slack(times: np.ndarray, slack: np.ndarray, ten: np.ndarray, topo: Layout) -> None:
    """Log one warning per slack episode (a time span during which some link has negative tension)."""
    if not slack.any():
        return
    any_slack = slack.any(axis=1).astype(np.int8)
    edges = np.diff(np.concatenate([[0], any_slack, [0]]))
    for i0, i1 in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True):
        links = np.flatnonzero(slack[i0:i1].any(axis=0))
        k = np.unravel_index(np.argmin(ten[i0:i1]), ten[i0:i1].shape)
        worst = int(k[1])
        log.warning(
            "slack cable from t=%.6g s to t=%.6g s in %d link(s) (links %s); most negative tension %.4g N in link %d "
            "(cable %r, %.4g m from its start) at t=%.6g s. A rigid link carries compression a real cable cannot: "
            "results in this span are not physical.",
            times[i0],
            times[i1 - 1],
            len(links),
            _ranges(links),
            ten[i0 + k[0], worst],
            worst,
            topo.cable_names[topo.link_cable[worst]],
            topo.link_arc[worst],
            times[i0 + k[0]],
        )


def _ranges(idx: np.ndarray) -> str:
    parts, start = [], idx[0]
    for a, b in zip(idx, np.append(idx[1:], -2), strict=True):
        if b != a + 1:
            parts.append(f"{start}" if start == a else f"{start}-{a}")
            start = b
    return ", ".join(parts)
