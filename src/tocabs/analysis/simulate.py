"""Dynamic simulation: :func:`simulate` and the run loop it drives, in pieces (:class:`Run`).

A run advances the compiled stepper (tocabs.core.stepper.advance) chunk by chunk of output times,
returning to Python between chunks to store the samples, remesh the tree (feed-mode pay-out), call
the controllers, append to the results file and report progress. The chunks are sized by wall time,
but their ends end no step: the stepper keeps its step size and last step (tocabs.core.stepper.Memory)
from chunk to chunk, and only events end steps (breakpoints, control times, remeshing, the run's
end), so a run's steps and outputs are the same however it is chunked.
"""

from __future__ import annotations

import logging
import math
import threading
import time as wallclock
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field, fields, is_dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from tocabs.analysis import slack
from tocabs.analysis.actuators import Actuators
from tocabs.analysis.arguments import check_simulate
from tocabs.analysis.checks import warn_above_surface
from tocabs.analysis.feed import Slots, remesh
from tocabs.analysis.initial import InitialState
from tocabs.analysis.interrupt import Interrupts
from tocabs.analysis.resources import check_model_memory, check_run_memory
from tocabs.analysis.status import Failure, Outcome, Status
from tocabs.analysis.steady import steady_state
from tocabs.control.base import Controller, ControllerError
from tocabs.control.runtime import ControlRuntime
from tocabs.core.implicit import select_stepper
from tocabs.core.impulse import apply_jumps, jumps_at
from tocabs.core.layout import (
    RB_OUT_EULER,
    RB_OUT_OMEGA,
    RB_OUT_POS,
    RB_OUT_VEL,
    STAT_DRIFT,
    STAT_REJECTED,
    STAT_RHS,
    STAT_SIZE,
    STAT_STEPS,
    TP_PSI,
    TP_PSIDOT,
    TP_SIZE,
)
from tocabs.core.motion import frame_motion
from tocabs.core.prepared import Prepared, prepare
from tocabs.core.rhs import Outputs, make_outputs
from tocabs.core.stepper import INTERRUPTED, MEM_ROWS, MEM_T, OK, REMESH, make_memory
from tocabs.core.topology import Topology
from tocabs.model import RigidBody, System
from tocabs.results.dataset import Layout, make_dataset
from tocabs.results.ncfile import ResultFileError, check_output_path
from tocabs.results.samples import Samples
from tocabs.results.writer import IncrementalWriter, write_netcdf

log = logging.getLogger("tocabs")

CHUNK_WALL_TARGET = 0.25  # s of wall time between returns to Python (progress, interrupts)
CHUNK_WALL_TARGET_WRITING = 1.0  # the same when each chunk is also appended to the results file
MAX_CHUNK = 1000  # output times per chunk at most
ARRAYS_KEPT = 2  # models whose kernel arrays runs reuse (:func:`prepare_run`)
ARRAYS_KEPT_BYTES = 1 << 24  # a model whose arrays are larger is not kept
NO_OUTPUT_YET = "incomplete: the run stopped without finishing (killed or crashed) before its first output"


@dataclass
class Result:
    """Outcome of a run: the dataset (the output variables listed in the README), status (str(status) is
    the dataset's ``status`` attribute), solver statistics, final state."""

    dataset: xr.Dataset
    status: Status
    stats: dict[str, float]
    final_state: InitialState
    topology: Topology = field(repr=False)
    final_system: System | None = field(default=None, repr=False)  # the tree at the end (feed mode changes it)
    saved_until: float | None = None  # time of the last output in the results file written during the run

    @property
    def ok(self) -> bool:
        return self.status.ok

    def to_netcdf(self, path: str | Path, *, overwrite: bool = False) -> Path:
        """Write the dataset to a netCDF file (classic 64-bit offset format, created atomically); returns
        the path. An existing file is refused unless ``overwrite``; the folder must exist."""
        return write_netcdf(self.dataset, path, overwrite=overwrite)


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
    overwrite: bool = False,
) -> Result:
    """Simulate ``system`` from t = 0 and return the sampled :class:`Result`.

    Keyword arguments override the case's ``[simulation]`` settings. ``initial`` gives link
    directions and rates (else ``simulation.start``: the steady state, tocabs.steady_state, raising
    tocabs.SteadyStateError where there is none, or "straight"). ``progress(t, duration)`` is called after each
    chunk of output steps. A failure (non-finite state, constraint blow-up, step collapse) or Ctrl-C
    stops the run and keeps every output computed so far; ``result.status`` says why. With ``output``
    (a netCDF path, whose folder must exist; an existing file is refused unless ``overwrite``, and
    then removed before any work) the results are appended and committed to that file about once a
    second of computing, so a killed run still leaves every output step up to the last commit (its
    status then reads "incomplete ..."); a write that fails (disk full) ends the run as failed.
    Ctrl-C or SIGTERM during the time loop stops it within one integration step (result status
    "interrupted", with at least the first output, the state at t = 0); before the loop (steady start,
    compilation) it raises KeyboardInterrupt, leaving no file; after the last output (the final write)
    it changes nothing: the run and its file are complete, status "completed" (``tocabs run`` then exits
    1 saying so). From the call on, signals only set a flag (tocabs.analysis.interrupt), so none is lost.
    ``controllers`` (tocabs.control) are called at their periods and move the controlled surfaces; an
    exception in one stops the run with its name, the time and the message.
    """
    with Interrupts() as stop:  # first: a signal before it would be a KeyboardInterrupt that a finaliser can drop
        settings = dict(duration=duration, output_interval=output_interval, method=method, rtol=rtol, atol=atol,
                        step=step, max_step=max_step, start=start)  # fmt: skip
        check_simulate(system, settings, initial, progress, case_text, output, controllers)
        if output is not None:
            check_output_path(Path(output), overwrite)
            Path(output).unlink(missing_ok=True)  # never leave another run's results at this run's path
        changes = {k: v for k, v in settings.items() if v is not None}
        if changes:
            system = system.with_settings(**changes)
        overridden = changes.keys() & {"duration", "output_interval"}
        run = Run(system, initial=initial, controllers=controllers, case_text=case_text, warn=bool(overridden))
        stop.raise_if_stopped()
        return run.execute(output=output, progress=progress)


_ARRAYS: dict[System, list] = {}  # system -> [that system, its arrays], oldest first
_ARRAYS_LOCK = threading.Lock()  # runs in threads


def prepare_run(system: System) -> Prepared:
    """tocabs.core.prepared.prepare(system) for a run, reusing the kernel arrays of one of the last ARRAYS_KEPT
    runs whose System was equal to ``system`` (its fields ==) and :func:`_alike` (which tells 0.0 from -0.0, equal
    to ==): the same arrays, built from the same numbers. The arrays are
    read-only (tocabs.core.arrays), and reusing them reuses their compiled twin (tocabs.core.compiling.compiled):
    preparing the 20-link tow of benchmarks/bench_duel.py, twins included, 1.14 -> 0.37 ms. The topology (whose
    arrays a Result hands out), drive and work are new. A System that cannot be hashed, and arrays over
    ARRAYS_KEPT_BYTES, are not kept."""
    kept = None
    try:
        hash(system)
    except TypeError:  # a field that cannot be hashed
        keep = False
    else:
        keep = True
        with _ARRAYS_LOCK:
            entry = _ARRAYS.get(system)
        if entry is not None and _alike(entry[0], system):
            kept = entry[1]
    pr = prepare(system, arrays=kept)
    if kept is None and keep and sum(a.nbytes for a in pr.arrays if isinstance(a, np.ndarray)) <= ARRAYS_KEPT_BYTES:
        with _ARRAYS_LOCK:
            _ARRAYS.pop(system, None)  # (an equal System of other numbers: replaced, and last in the order)
            _ARRAYS[system] = [system, pr.arrays]
            while len(_ARRAYS) > ARRAYS_KEPT:
                del _ARRAYS[next(iter(_ARRAYS))]
    return pr


def _alike(a: object, b: object) -> bool:
    """Whether a and b, equal (==), hold the same numbers: their reprs would be equal (the same types, and no
    0.0 where the other has -0.0), found without writing them out: a repr of a 300 x 300 bathymetry table
    takes some 150 ms, seven times building the arrays; shared parts (``with_settings``) are not walked."""
    if a is b:
        return True
    if type(a) is not type(b):
        return False
    if isinstance(a, float):
        return a != 0.0 or math.copysign(1.0, a) == math.copysign(1.0, b)
    if isinstance(a, tuple):
        return all(map(_alike, a, b))
    if is_dataclass(a):
        return all(_alike(getattr(a, f.name), getattr(b, f.name)) for f in fields(a))
    return repr(a) == repr(b)


STOP_MERGE = 1e-9  # s per s of time: a kink this close to an output time, or to the kink before it, is taken there


def step_stops(kinks: Iterable[float], times: np.ndarray) -> np.ndarray:
    """The times (S,), s, increasing, that steps end at besides the output times ``times`` (T,): the kinks of
    the prescribed motion (tocabs.model.Ship.breakpoints, pay-out schedule times) inside the run, less each
    within STOP_MERGE * max(1, t) of an output time or of the kink kept before it. A blend window's end
    computed as 0.49999999999999994 beside the output at 0.5 would otherwise leave a step of 1e-16 s between
    them, below the steppers' smallest step, and the run would fail there."""
    kept: list[float] = []
    for k in sorted(k for k in kinks if times[0] < k < times[-1]):
        tol = STOP_MERGE * max(1.0, abs(k))
        i = int(np.searchsorted(times, k))  # times[i - 1] < k <= times[i]
        if min(k - times[i - 1], times[i] - k) <= tol or (kept and k - kept[-1] <= tol):
            continue
        kept.append(k)
    return np.asarray(kept, dtype=np.float64)


class Run:
    """One dynamic run of ``system``: the prepared problem, the state, the samples and the pieces of
    the loop (:meth:`advance_chunk`, :meth:`remesh`, :meth:`control`, :meth:`write`), which
    :meth:`execute` strings together."""

    def __init__(
        self,
        system: System,
        *,
        initial: InitialState | None = None,
        controllers: Sequence[Controller] = (),
        case_text: str = "",
        warn: bool = True,
    ) -> None:
        """``warn``: warn of a large output (settings not checked when a case file was loaded)."""
        cfg = system.simulation
        self.system = system
        self.case_text = case_text
        check_model_memory(system)
        self.pr = prepare_run(system)
        lay = self.pr.layout
        n_out = round(cfg.duration / cfg.output_interval)
        self.slots = Slots.for_run(system, self.pr.topology)
        check_run_memory(n_out + 1, self.slots.n_links, lay.n_rigid, self.pr.n_surfaces, cfg.output_interval, warn=warn)
        self.y = self._initial_state(initial)
        slack.start(self.pr, self.y, 0.0)
        slack.check_resolution(self.pr, self.y)
        self.times = np.arange(n_out + 1) * cfg.output_interval
        kinks = set(system.ship.breakpoints()) | (set(system.payout.rate.times) if system.payout else set())
        self.stops = step_stops(kinks, self.times)
        self.stepper, self.method = select_stepper(cfg.method, cfg.rtol, cfg.atol, cfg.max_step, cfg.output_interval)
        self.samples = Samples.empty(self.times, self.slots.n_links, lay.n_rigid, self.pr.n_surfaces)
        self.stats = np.zeros(STAT_SIZE)
        self.t, self.h = 0.0, cfg.step
        self.memory = make_memory(lay.size, lay.n_links)
        self.remeshes = 0
        self.controls = (
            ControlRuntime(system, list(controllers), _surface_names(system)) if controllers else None
        )
        self.actuators = Actuators(system)
        self._slots: tuple[Topology, np.ndarray, bool] | None = None
        self._layout: tuple[Topology, Layout] | None = None

    def link_slots(self) -> np.ndarray:
        """(N,) the result's slot of each link of the current topology (feed.Slots.link_slots), made once per
        topology."""
        topo = self.pr.topology
        if self._slots is None or self._slots[0] is not topo:
            slots = self.slots.link_slots(topo)
            self._slots = topo, slots, self.samples.in_order(slots)
        return self._slots[1]

    def in_place(self, t_list: np.ndarray, rows: int) -> bool:
        """Whether the chunk of output times t_list (``rows`` of them outputs) is sampled into the samples in
        place (tocabs.results.samples.Samples.room): where each time is an output (no control time), the links
        are numbered as the result's (every slot, in order) and no controller sees the rows (its sensor record
        holds views of them). A chunk sampled into new arrays and copied cost some 0.25 ms per run of the 20-link
        tow of benchmarks/bench_duel.py."""
        self.link_slots()
        return self._slots[2] and rows == len(t_list) and self.controls is None

    def layout(self) -> Layout:
        """The result's numbering for the current topology (feed.Slots.layout), made once per topology."""
        if self._layout is None or self._layout[0] is not self.pr.topology:
            self._layout = self.pr.topology, self.slots.layout(self.pr.topology)
        return self._layout[1]

    def _initial_state(self, initial: InitialState | None) -> np.ndarray:
        pr, cfg = self.pr, self.system.simulation
        if initial is None:
            n, nr = pr.layout.n_links, pr.layout.n_rigid
            initial = steady_state(self.system).initial_state if cfg.start == "steady" else InitialState.straight(n, nr)
        tp = self.frame(0.0)
        y = initial.state_vector(pr.layout, tp[TP_PSI], tp[TP_PSIDOT], pr.topology.length[pr.arrays.pay_idx])
        if initial.slack is not None:
            slack.check_initial(pr, y)
        slack.configure(pr, y)  # before the first evaluation: a locked link needs its time constant
        if jumps_at(pr.arrays.harm, 0.0):  # ramp-0 harmonics at t = 0: y is the state just before
            apply_jumps(0.0, y, pr.arrays, pr.drive, pr.work)
        return y

    def frame(self, t: float) -> np.ndarray:
        """The tow-point record (layout TP_*) at t."""
        tp = np.zeros(TP_SIZE)
        frame_motion(t, self.pr.arrays, self.pr.drive, tp)
        return tp

    def advance_chunk(
        self,
        t_list: np.ndarray,
        stop: np.ndarray | None = None,
        t_event: float | None = None,
        out: Outputs | None = None,
    ) -> tuple[int, int, Outputs]:
        """Integrate through the times t_list, sampling there (into ``out``, rows as t_list, set to 0; default:
        new arrays), until the flag stop (1,) int64 is set
        (tocabs.analysis.interrupt): (stepper status, outputs written, outputs). A step ends at t_event
        (default: the last of t_list); the last step may end past the last of t_list otherwise
        (ros34pw2), and the next call goes on from there. A division by zero in the kernels raises
        :class:`KernelError` with the outputs written before it."""
        pr = self.pr
        lay = pr.layout
        out = make_outputs(len(t_list), lay.n_links, lay.n_rigid, pr.n_surfaces) if out is None else out
        stop = np.zeros(1, np.int64) if stop is None else stop
        t_event = float(t_list[-1]) if t_event is None and len(t_list) else t_event
        try:
            code, self.t, self.h, k = self.stepper(self.t, self.y, self.h, t_list, self.stops, self.method, pr.arrays,
                                                   pr.drive, pr.work, out, self.stats, stop,
                                                   np.inf if t_event is None else t_event, self.memory)  # fmt: skip
        except ArithmeticError as error:
            raise KernelError(float(self.memory.sc[MEM_T]), int(self.memory.sc[MEM_ROWS]), out) from error
        return code, k, out

    def event_time(self, t_ctrl: float) -> float:
        """The next time a step must end at: the control time t_ctrl (the output time within 1e-9 of it,
        where there is one, as :meth:`next_times` cuts there) or the run's end."""
        i = int(np.searchsorted(self.times, t_ctrl - 1e-9))
        if i < len(self.times) and abs(self.times[i] - t_ctrl) <= 1e-9:
            return float(self.times[i])
        return min(t_ctrl, float(self.times[-1]))

    def remesh(self) -> None:
        """Split or merge the tow-point link (feed-mode pay-out); actuator commands carry over."""
        commands = self.pr.drive.srf_cmd.copy()
        old, y = self.pr, self.y
        stretch, rate = slack.stretches(old, y)  # tension-only links (docs/slack.md): their chords and records
        system, y_new = remesh(old.system, old.topology, old.layout, y, self.t, stretch=stretch, stretch_rate=rate)
        self.pr = prepare(system)
        self.memory = make_memory(self.pr.layout.size, self.pr.layout.n_links)
        self.y = slack.carry(old, y, self.pr, y_new, self.slots.link_slots(old.topology),
                             self.slots.link_slots(self.pr.topology))  # fmt: skip
        self.pr.drive.srf_cmd[:] = commands
        self.remeshes += 1

    def control(self, t: float, row: Outputs) -> None:
        """Call the controllers due at t with the sampled row (one-row Outputs) and start their actuators."""
        assert self.controls is not None
        for c in self.controls.update(t, _control_record(self.pr.topology, row)):
            self.actuators.apply(self.pr.drive.srf_cmd, c.surface, c.value, t, c.period)

    def dataset(self, i0: int, i1: int, status: str, stats: dict) -> xr.Dataset:
        """The dataset of sample rows i0:i1."""
        layout = self.layout()
        self.samples.slack = slack.link_record(self.pr, self.link_slots(), layout.n_links)
        return make_dataset(self.pr.system, layout, self.samples.rows(i0, i1), status, stats, self.case_text)

    def statistics(self, wall: float) -> dict[str, float]:
        st = self.stats
        return {
            "n_steps": int(st[STAT_STEPS]),
            "n_rejected": int(st[STAT_REJECTED]),
            "n_rhs": int(st[STAT_RHS]),
            "n_remesh": self.remeshes,
            "max_constraint_drift": float(st[STAT_DRIFT]),
            "wall_time": wall,
        }

    def final_state(self) -> InitialState:
        tp = self.frame(self.t)
        return InitialState.from_state_vector(self.y, self.pr.layout, tp[TP_PSI], tp[TP_PSIDOT])

    def next_times(self, chunk: int) -> tuple[np.ndarray, int, float]:
        """The output times of the next chunk (at most ``chunk``), ended early at the next control time,
        which is appended when it is not an output time: (times, output rows among them, control time)."""
        done = self.samples.done
        hi = min(len(self.times), done + chunk)
        t_ctrl = self.controls.next_time() if self.controls is not None else np.inf
        cut = t_ctrl <= self.times[hi - 1] + 1e-9  # a control time within the chunk ends it there
        if cut:
            hi = done + int(np.searchsorted(self.times[done:hi], t_ctrl + 1e-9))
        extra = cut and not (hi > done and abs(self.times[hi - 1] - t_ctrl) <= 1e-9)
        t_list = np.append(self.times[done:hi], t_ctrl) if extra else self.times[done:hi]
        return t_list, hi - done, t_ctrl

    def execute(
        self, *, output: str | Path | None = None, progress: Callable[[float, float], None] | None = None
    ) -> Result:
        """Run to the end (or to a failure, Ctrl-C or SIGTERM), committing to ``output`` as it goes."""
        with Interrupts() as stop:
            self.advance_chunk(self.times[:0], stop.flag)  # compile before the clock starts
            stop.raise_if_stopped()
            writer = None
            if output is not None:
                writer = IncrementalWriter(output, self.dataset(0, 0, "", {}), NO_OUTPUT_YET)
            try:
                status, saved = self._loop(writer, stop, progress)
                return self._result(status, saved, writer)
            finally:
                if writer is not None:
                    writer.file.close()

    def _loop(
        self, writer: IncrementalWriter | None, stop: Interrupts, progress: Callable[[float, float], None] | None
    ) -> tuple[Status, float | None]:
        """The time loop: (how it ended, time of the last output committed to the file)."""
        cfg = self.system.simulation
        target = CHUNK_WALL_TARGET if writer is None else CHUNK_WALL_TARGET_WRITING
        samples = self.samples
        self.wall0 = wallclock.perf_counter()
        self.written, last_write, saved = 0, -np.inf, None  # rows in the output file; the first chunk goes at once
        chunk = 1
        while samples.done < len(self.times) and not (samples.done and stop.stopped):  # the first output (the
            # state the loop starts from, no step taken) even after a signal: an interrupted run keeps at least it
            t_list, rows, t_ctrl = self.next_times(chunk)
            c0 = wallclock.perf_counter()
            failed = None
            in_place = self.in_place(t_list, rows)
            try:
                room = samples.room(rows) if in_place else None
                code, k, out = self.advance_chunk(t_list, stop.flag, self.event_time(t_ctrl), room)
            except KernelError as error:  # a division by zero in the kernels: keep the outputs before it
                failed, k, out = error.time, error.rows, error.out
            commands = self.controls.command if self.controls is not None else None
            samples.store(out, min(k, rows), self.link_slots(), commands, in_place)
            bad = _first_nonfinite(out, min(k, rows))
            if bad is not None:
                samples.done -= min(k, rows) - bad
                return self._nonfinite(float(t_list[bad])), saved
            if failed is not None:
                return self._nonfinite(failed), saved
            if writer is not None and wallclock.perf_counter() - last_write >= CHUNK_WALL_TARGET_WRITING:
                try:
                    saved = _later(self._commit(writer), saved)
                except ResultFileError as error:
                    return _logged(Status.failed(self.t, Failure.OUTPUT, str(error))), saved
                last_write = wallclock.perf_counter()
            if code == INTERRUPTED:
                if stop.stopped:
                    break
                continue  # (another signal, which stop passed on to its handler)
            if code == REMESH:
                self.remesh()
                continue
            if code != OK:
                return _logged(Status.from_code(code, self.t)), saved
            at_control = k == len(t_list) and abs(t_list[-1] - t_ctrl) <= 1e-9 and abs(self.t - t_ctrl) <= 1e-9
            if self.controls is not None and at_control:  # (a step may end at t_ctrl in an earlier chunk)
                try:
                    self.control(t_ctrl, Outputs(*(a[k - 1 : k] for a in out)))
                except ControllerError as error:
                    return _logged(Status.failed(self.t, Failure.CONTROLLER, str(error))), saved
            elapsed = wallclock.perf_counter() - c0
            chunk = max(1, min(MAX_CHUNK, int(chunk * min(64.0, target / max(elapsed, 1e-6)))))
            if progress is not None:
                progress(self.t, cfg.duration)
        if samples.done < len(self.times):  # a signal ended the loop (one after the last output leaves it complete)
            return Status.interrupted(self.t), saved
        return Status.completed(), saved

    def _nonfinite(self, t: float) -> Status:
        return _logged(Status.failed(t, Failure.NONFINITE))

    def _commit(self, writer: IncrementalWriter) -> float | None:
        """Append the rows not yet in the file and commit them: the time of the last one (None: none)."""
        done = self.samples.done
        if done == self.written:
            return None
        stats = self.statistics(wallclock.perf_counter() - self.wall0)
        writer.append(self.dataset(self.written, done, "", {}), str(Status.incomplete(self.times[done - 1])), stats)
        self.written = done
        return float(self.times[done - 1])

    def _result(self, status: Status, saved: float | None, writer: IncrementalWriter | None) -> Result:
        """The result of a run that ended with ``status``; the file's last commit (final status)."""
        wall0 = getattr(self, "wall0", wallclock.perf_counter())
        stats = self.statistics(wallclock.perf_counter() - wall0)
        done = self.samples.done
        _report_slack(self.times[:done], self.samples.out.ten[:done], self.layout())
        ds = self.dataset(0, done, str(status), stats)
        if writer is not None:
            try:
                if status.failure is Failure.OUTPUT:
                    writer.file.pending = 0  # the refused append is not committed; the status is (in place)
                else:
                    saved = _later(self._commit(writer), saved)
                writer.finish(ds, str(status), stats)  # per-link summaries over the whole run
            except ResultFileError as error:
                if status.ok or status.outcome is Outcome.INTERRUPTED:  # the status says it: marked as such
                    status = _logged(Status.failed(self.t, Failure.OUTPUT, str(error)))
                    ds.attrs["status"] = str(status)
                else:  # a run failed before: its status does not say it, nor does the command
                    log.error("%s", error)
                try:
                    writer.abandon(str(status), stats)  # the file says it failed, with its last commit's rows
                except ResultFileError as again:
                    log.error("%s (the file keeps the status of its last commit)", again)
        warn_above_surface(self.system, ds)
        return Result(ds, status, stats, self.final_state(), self.pr.topology, self.pr.system, saved)


RUN_STATUS = "run_status"  # set on the log record of a run's failure: a caller that reports the status itself
# (tocabs run) leaves the record out (tocabs.cli.messages.status_shown_by_the_command)


def _logged(status: Status) -> Status:
    """``status``, a run's failure, logged as an error (for callers of simulate that do not read it)."""
    log.error("simulation %s", status, extra={RUN_STATUS: True})
    return status


class KernelError(ArithmeticError):
    """A division by zero inside the compiled kernels at ``time`` (s; the step or sample under way), after
    ``rows`` of the chunk's outputs ``out`` were written."""

    def __init__(self, time: float, rows: int, out: Outputs) -> None:
        super().__init__(f"division by zero in the kernels at t={time:g} s")
        self.time, self.rows, self.out = time, rows, out


def _first_nonfinite(out: Outputs, rows: int) -> int | None:
    """The first of ``rows`` sampled rows with a non-finite position, tension or tow force (magnitude
    included: a tow force of 1e300 N has no finite tension), else None."""
    tow = out.tow[:rows]
    with np.errstate(over="ignore", invalid="ignore"):
        if np.isfinite(out.pos[:rows].sum() + out.ten[:rows].sum() + np.einsum("ij,ij->", tow, tow)):
            return None  # a sum with a non-finite term is not finite, so all are (finite terms that overflow: below)
        ok = np.isfinite(np.einsum("ij,ij->i", tow, tow))
        ok &= np.isfinite(out.pos[:rows]).all(axis=(1, 2)) & np.isfinite(out.ten[:rows]).all(axis=1)
    bad = np.flatnonzero(~ok)
    return int(bad[0]) if bad.size else None


def _later(new: float | None, old: float | None) -> float | None:
    return old if new is None else new


def _drive(arrays) -> tuple:
    """The tow_point kernel's schedule and harmonic arrays."""
    a = arrays
    return a.speed_t, a.speed_v, a.speed_h, a.head_t, a.head_v, a.head_h, a.tp0, a.harm


def _surface_names(system: System) -> list[str]:
    return [f"{b.name}.{sf.name}" for b in system.bodies if isinstance(b, RigidBody) for sf in b.surfaces]


def _control_record(topo: Topology, row: Outputs) -> dict[str, np.ndarray]:
    """One sampled row (the run's numbering) as sensor quantities per body (SI, rad), for the controllers."""
    nb = len(topo.body_names)
    rigid = topo.body_rigid >= 0
    body = row.body[0]
    position = row.pos[0, topo.body_node].copy()
    euler = np.full((nb, 3), np.nan)
    vel = np.full((nb, 3), np.nan)
    omega = np.full((nb, 3), np.nan)
    rows = topo.body_rigid[rigid]
    position[rigid] = body[rows, RB_OUT_POS : RB_OUT_POS + 3]
    euler[rigid] = body[rows, RB_OUT_EULER : RB_OUT_EULER + 3]
    vel[rigid] = body[rows, RB_OUT_VEL : RB_OUT_VEL + 3]
    omega[rigid] = body[rows, RB_OUT_OMEGA : RB_OUT_OMEGA + 3]
    return {
        "body_position": position, "body_euler": euler, "body_velocity": vel, "body_angular_velocity": omega,
        "body_tension": row.ten[0, topo.body_node - 1], "tow_force": row.tow[0], "deflection": row.defl[0],
    }  # fmt: skip


def _report_slack(times: np.ndarray, ten: np.ndarray, topo: Layout) -> None:
    """Log one warning per slack episode (a time span during which some link has negative tension)."""
    slack = ten < 0.0
    if not slack.any():
        return
    any_slack = slack.any(axis=1).astype(np.int8)
    edges = np.diff(np.concatenate([[0], any_slack, [0]]))
    for i0, i1 in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True):
        links = np.flatnonzero(slack[i0:i1].any(axis=0))
        span = np.where(np.isnan(ten[i0:i1]), np.inf, ten[i0:i1])  # NaN: unused feed-mode slots
        k = np.unravel_index(np.argmin(span), span.shape)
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
