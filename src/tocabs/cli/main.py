"""The ``tocabs`` command line: run a case, find its steady state or its modes, plot and animate results,
print the case-file schema, run the demo.

Exit codes: 0 success, 1 simulation failure (partial results are still written), 2 bad input (a
one-paragraph message naming the key, no traceback).
"""

from __future__ import annotations

import json
import math
import re
import signal
import sys
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Annotated

import numpy as np
import typer
import typer.core
import xarray as xr
from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

from tocabs._version import __version__
from tocabs.analysis.interrupt import Interrupts
from tocabs.analysis.simulate import Result, simulate
from tocabs.analysis.status import Outcome, SimulationError
from tocabs.analysis.steady import SteadyStateError, steady_state
from tocabs.case import CaseError, case_schema, load_case_data, load_case_text, load_controllers, read_tables
from tocabs.case.errors import show
from tocabs.case.load import with_simulation
from tocabs.case.units import describe
from tocabs.cli import stats as stats_command
from tocabs.cli import sweep as sweep_command
from tocabs.cli.entry import SIGNALS
from tocabs.cli.errors import (
    EXIT_BAD_INPUT,
    EXIT_FAILED,
    Force,
    bad_input,
    check_folder,
    check_output,
    failed,
    file_name,
    make_folder,
    typed_seconds,
)
from tocabs.cli.messages import Quiet, Verbose, setup_logging, status_shown_by_the_command
from tocabs.control import Controller
from tocabs.core.compiling import JitDisabled, StaleKernelCache
from tocabs.model import ModelError, System
from tocabs.results.ncfile import ResultReadError, open_result
from tocabs.sweeps.summary import describe_last

PROGRESS_AFTER = 3.0  # s of wall time before a progress bar appears
TYPER_INTERRUPTED = 130  # the exit code typer gives a command that raised KeyboardInterrupt
INTERRUPTED = "interrupted while no time loop was running; nothing more was written"
INTERRUPTED_AFTER = "interrupted as the command finished: it had completed, and its outputs are complete"

app = typer.Typer(
    name="tocabs",
    help="Towed and tethered cable systems (finite-segment method of Kamman & Huston).\n\n"
    "Examples:\n\n"
    "  tocabs demo -o demo\n\n"
    "  tocabs run examples/towed_body.toml -o towed.nc\n\n"
    "  tocabs plot towed.nc -o figures\n\n"
    "Any command takes --debug: a failure's traceback as well as its message.",
    no_args_is_help=True,
    add_completion=True,
    rich_markup_mode=None,
    pretty_exceptions_enable=False,
)
# help lists an argument by its metavar (RESULT.nc), as it does options, not by its Python type
typer.core.TyperArgument.display_type_rich = lambda self, ctx: None  # type: ignore[method-assign]



def main() -> None:
    """The console entry point: every failure ends as one paragraph on stderr and exit 1 (the run or
    the machine failed) or 2 (bad input), never a traceback (``--debug``: the traceback as well).

    SIGINT and SIGTERM raise KeyboardInterrupt while the command runs (tocabs.cli.entry): exit 1 with
    one line; one that comes after the command had completed (or was swallowed on the way) still
    makes the exit 1, with a line saying the outputs are complete."""
    debug = "--debug" in sys.argv[1:]
    if debug:
        sys.argv.remove("--debug")
    old = SIGNALS.install()
    in_process = any(h is not SIGNALS for h in old.values())  # called in a process that did not start with run()
    if in_process:
        SIGNALS.came.clear()
    try:
        code = _command(debug)
    finally:
        if in_process:
            for s, handler in old.items():
                signal.signal(s, handler)
    sys.exit(code)


def _command(debug: bool) -> int:
    """Run the command with the signals armed; its exit code."""
    try:
        try:
            SIGNALS.armed = True
            if SIGNALS.came:  # while tocabs was starting
                raise KeyboardInterrupt
            app()
            code = 0
        finally:
            SIGNALS.armed = False
    except KeyboardInterrupt:
        return _fail(EXIT_FAILED, INTERRUPTED, debug)
    except SystemExit as e:
        if e.code == TYPER_INTERRUPTED:  # typer turns a KeyboardInterrupt inside a command into this, silently
            return _fail(EXIT_FAILED, INTERRUPTED, debug)
        code = e.code if isinstance(e.code, int) else 0 if e.code is None else 1
    except MemoryError:
        return _fail(EXIT_FAILED, "out of memory: the problem is too large for this machine", debug)
    except RecursionError:
        return _fail(EXIT_BAD_INPUT, "the input is nested too deeply to read", debug)
    except (JitDisabled, StaleKernelCache) as e:  # the kernels cannot run here: the message says why
        return _fail(EXIT_FAILED, f"{e}", debug)
    except OSError as e:
        return _fail(EXIT_FAILED, f"{e}", debug)
    except Exception as e:  # a defect of tocabs: say so in one paragraph
        advice = "" if debug else "; run again with --debug for the traceback"
        return _fail(EXIT_FAILED, f"internal error ({type(e).__name__}: {e}){advice}", debug)
    if code == 0 and SIGNALS.came:
        return _fail(EXIT_FAILED, INTERRUPTED_AFTER, False)
    return code


def _fail(code: int, message: str, debug: bool) -> int:
    """Print ``message`` as the error (and the traceback with ``debug``); returns ``code``."""
    if debug:
        import traceback

        traceback.print_exc()
    typer.echo(f"error: {message}", err=True)
    return code


def _print_version(value: bool) -> None:
    if value:
        typer.echo(f"tocabs {__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    version: Annotated[
        bool, typer.Option("--version", callback=_print_version, is_eager=True, help="print the version and exit")
    ] = False,
) -> None:
    """Towed and tethered cable systems (finite-segment method of Kamman & Huston)."""


def _stderr_console() -> Console:
    return Console(stderr=True)


class _ProgressBar:
    """A progress bar of simulated time and speed on a terminal, shown once a run has lasted PROGRESS_AFTER s."""

    def __init__(self, enabled: bool) -> None:
        self.console = _stderr_console()
        self.enabled = enabled and self.console.is_terminal
        self.start = time.perf_counter()
        self.bar: Progress | None = None

    def __call__(self, t: float, duration: float) -> None:
        elapsed = time.perf_counter() - self.start
        if not self.enabled or (self.bar is None and elapsed < PROGRESS_AFTER):
            return
        if self.bar is None:
            self.bar = Progress(
                TextColumn("simulating"),
                BarColumn(),
                TextColumn("t = {task.completed:.1f} / {task.total:g} s"),
                TextColumn("{task.fields[speed]}"),
                TimeRemainingColumn(),
                console=self.console,
                transient=True,
            )
            self.bar.start()
            self.task = self.bar.add_task("run", total=duration, speed="")
        self.bar.update(self.task, completed=t, speed=f"{t / elapsed:.3g}x real time")

    def __enter__(self) -> _ProgressBar:
        return self

    def __exit__(self, *exc: object) -> None:
        if self.bar is not None:
            self.bar.stop()


def _load(text: str, source: str) -> System:
    try:
        return load_case_text(text, source=source)
    except CaseError as e:
        raise bad_input(str(e)) from None


OPTIONS = {"duration": "--duration", "output_interval": "--output-interval"}  # settings the run command overrides


def _override(value: str | None, flag: str) -> float | None:
    if value is None:
        return None
    try:
        return typed_seconds(value)
    except ValueError as e:
        raise bad_input(f"{flag}: got {show(value)}, expected {describe('s', gt=0)}: {e}.") from None


def _load_with_options(text: str, source: str, given: dict[str, str | None]) -> tuple[System, list[Controller]]:
    """The case of file ``text`` and its controllers, with the settings given on the command line
    (``given``: setting name -> the text typed) in place of the file's, so that every check of the case sees
    the run's values (a pay-out's reeling over the duration was refused for the file's duration). A value
    that is not a positive time, or that the case's other settings refuse, is bad input naming the option
    (:func:`_with_overrides`)."""
    values = {k: _override(v, OPTIONS[k]) for k, v in given.items() if v is not None}
    try:
        data = read_tables(text, source)
        return load_case_data(data, source, values), load_controllers(with_simulation(data, values), source)
    except CaseError as e:
        if e.path.removeprefix("simulation.") in values:  # refused with the file's other settings: say so
            _with_overrides(_load(text, source), given)  # of the option typed, not the case key it replaces
        raise bad_input(str(e)) from None


def _with_overrides(system: System, given: dict[str, str | None]) -> System:
    """``system`` with the settings given on the command line (``given``: setting name -> the text typed);
    a refused value is bad input naming the option, not the case key it replaces."""
    values = {k: _override(v, OPTIONS[k]) for k, v in given.items() if v is not None}
    try:
        return system.with_settings(**values) if values else system
    except ModelError as e:
        name = e.location[-1] if e.location[:1] == ("simulation",) else None
        if name in values:
            raise bad_input(f"{OPTIONS[name]}: got {show(given[name])}, expected {e.expected}") from None
        raise bad_input(str(e)) from None


def _write_or_exit(write: Callable[[], Path], output: Path) -> Path:
    """``write()``; a refused write (permissions, disk full) exits 1 with the reason."""
    try:
        return write()
    except OSError as e:
        raise failed(f"cannot write {output}: {e.strerror or e}") from None


def _simulate_and_save(
    system: System,
    text: str,
    output: Path,
    quiet: bool,
    controllers: list[Controller],
    force: bool = False,
) -> Result:
    """Run with ``controllers``, writing the netCDF file as the run goes (a killed run leaves every output
    so far), and report; exits 1 on failure, 2 on bad settings or an output that exists (without
    ``force``), is a folder, or whose folder is missing or not writable."""
    check_output(output, force)
    try:
        with _ProgressBar(enabled=not quiet) as progress, status_shown_by_the_command():
            result = simulate(
                system, progress=progress, case_text=text, output=output, controllers=controllers, overwrite=force
            )
    except ModelError as e:
        raise bad_input(str(e)) from None
    except (FileExistsError, FileNotFoundError, IsADirectoryError, PermissionError) as e:
        raise bad_input(str(e)) from None
    except OSError as e:
        raise failed(f"cannot write {output}: {e}") from None
    except SimulationError as e:  # no steady state to start from, or a failure with no results to keep
        raise failed(str(e)) from None
    if not result.ok:
        saved = result.saved_until
        where = f"results up to t={saved:g} s saved in {output}" if saved is not None else f"no results in {output}"
        verb = "was " if result.status.outcome is Outcome.INTERRUPTED else ""  # "the run was interrupted at t=..."
        raise failed(f"the run {verb}{result.status}; {where}")
    if not quiet:
        typer.echo(_summary(result, output))
    return result


def _summary(result: Result, output: Path) -> str:
    ds = result.dataset
    t = float(ds["time"][-1])
    wall = result.stats["wall_time"]
    parts = [f"{result.status}: {t:g} s simulated in {wall:.3g} s ({t / max(wall, 1e-9):.3g}x real time)"]
    parts.append(f"final tow tension {float(ds['tow_tension'][-1]):.4g} N")
    parts += [describe_last(ds)] if ds.sizes["body"] else []
    parts += _slack_summary(ds)
    return "; ".join(parts) + f"; results in {output}"


def _slack_summary(ds: xr.Dataset) -> list[str]:
    """The summary's slack part: how many links went slack and the largest snap load."""
    n = int(ds.attrs.get("slack_links", 0))
    if n == 0:
        return []
    text = f"{n} link(s) went slack"
    if "snap_tension" in ds and np.isfinite(ds["snap_tension"].values).any():
        j = int(np.nanargmax(ds["snap_tension"].values))
        peak, when = float(ds["snap_tension"][j]), float(ds["snap_time"][j])
        text += f", peak snap tension {peak:.4g} N in link {j} at t={when:.4g} s"
    return [text]


def _parse_var(spec: str) -> tuple[str, dict[str, int | str]]:
    """Split a --var spec: node_position:node=-1,axis=z -> ("node_position", {"node": -1, "axis": "z"})."""
    name, _, rest = spec.partition(":")
    select: dict[str, int | str] = {}
    for item in filter(None, rest.split(",")):
        dim, eq, value = (s.strip() for s in item.partition("="))
        if not eq or not dim or not value:
            raise bad_input(f'--var: got {show(spec)}, expected NAME or NAME:DIM=VALUE,... e.g. "link_tension:link=0"')
        select[dim] = int(value) if re.fullmatch(r"[+-]?\d+", value) else value
    return name.strip(), select


def _timed(sources: list[xr.Dataset]) -> bool:
    """Whether some result has time series (a steady state, one instant, is drawn as its shape only)."""
    return any(ds.sizes["time"] > 1 for ds in sources)


def _figure_files(sources: list[xr.Dataset], labels: list[str], specs: list[str]) -> list[str]:
    """The files of :func:`_save_figures`: a time series per spec (when :func:`_timed`), side and top
    shape views per result."""
    series = [file_name(spec) + ".png" for spec in specs] if _timed(sources) else []
    return series + [file_name(f"{label}_shape_{view}") + ".png" for label in labels for view in ("side", "top")]


def _save_figures(sources: list[xr.Dataset], labels: list[str], specs: list[str], out_dir: Path) -> list[Path]:
    """Time series of each variable spec (results overlaid) and side and top shape views of each result
    (only the shapes when every result is a single instant, such as a steady state), into the files
    :func:`_figure_files` names."""
    from tocabs.plot import plot_shapes, plot_timeseries  # matplotlib only when drawing

    timed = _timed(sources)
    names = iter(_figure_files(sources, labels, specs))
    written = []
    make_folder(out_dir)
    try:
        for spec in specs if timed else []:
            var, select = _parse_var(spec)
            fig = plot_timeseries(sources, var, select=select, labels=labels)
            written.append(out_dir / next(names))
            fig.savefig(written[-1], dpi=120)
        for ds in sources:
            for view in ("side", "top"):
                written.append(out_dir / next(names))
                plot_shapes(ds, view=view).savefig(written[-1], dpi=120)
    except ValueError as e:
        raise bad_input(str(e)) from None
    return written


@app.command()
def run(
    case: Annotated[Path, typer.Argument(help="case file (TOML)", exists=True, dir_okay=False, metavar="CASE.toml")],
    output: Annotated[Path, typer.Option("--output", "-o", help="netCDF file to write", metavar="RESULT.nc")],
    duration: Annotated[
        str | None, typer.Option(help='override simulation.duration, e.g. "30 s"', metavar="TIME")
    ] = None,
    output_interval: Annotated[
        str | None, typer.Option(help='override simulation.output_interval, e.g. "0.1 s"', metavar="TIME")
    ] = None,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="no progress bar or summary; errors only")] = False,
    verbose: Verbose = False,
    force: Force = False,
) -> None:
    """Simulate a case (with the autopilots of its [[controllers]]) and write the results to a netCDF file.

    Prints one summary line: status, final tow tension, body depths and where the results are.
    Exit code 0 on success, 1 if the simulation failed (partial results are written), 2 on bad input.

    Examples:

      tocabs run examples/towed_body.toml -o towed.nc

      tocabs run examples/ship_turn.toml -o turn.nc --duration "60 s" --output-interval "0.5 s"
    """
    setup_logging(quiet, verbose)
    check_output(output, force)
    with Interrupts() as stop:  # from here on a signal is a flag that simulate reads: never lost
        text = _read_text(case)
        given = {"duration": duration, "output_interval": output_interval}
        system, controllers = _load_with_options(text, str(case), given)
        try:
            stop.raise_if_stopped()
            _simulate_and_save(system, text, output, quiet, controllers, force)
        except KeyboardInterrupt:  # simulate raises it only before the time loop, before the file exists
            raise failed(
                "interrupted before the time loop (while loading, compiling or finding the steady start); no results "
                f"were written to {output}"
            ) from None
        SIGNALS.armed = False  # the work is done: a signal from here on is one after it (main says so)
    if stop.stopped:  # after the time loop had ended: the run and its file are complete
        raise failed(
            f'interrupted after the run had completed; its results in {output} are complete (status "completed")'
        )


def _read_text(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8-sig")  # a byte-order mark is not part of the TOML
    except (OSError, UnicodeDecodeError) as e:
        raise bad_input(f"cannot read {path}: {e}") from None


def _open_results(paths: list[Path]) -> list[tuple[xr.Dataset, str]]:
    """Result datasets and labels of ``paths``; a file that is not a readable result is bad input (exit 2)."""
    opened = []
    for path in paths:
        try:
            opened.append((open_result(path), path.stem))
        except ResultReadError as e:
            raise bad_input(str(e)) from None
    for (ds, _), path in zip(opened, paths, strict=True):
        if "node_position" not in ds or "time" not in ds.dims:
            raise bad_input(f"{path} is not a tocabs result file (it has no node_position over time)")
    return opened


@app.command()
def plot(
    results: Annotated[
        list[Path],
        typer.Argument(help="result files (netCDF) to overlay", exists=True, dir_okay=False, metavar="RESULT.nc..."),
    ],
    output_dir: Annotated[Path, typer.Option("--output-dir", "-o", help="folder for the PNG figures", metavar="DIR")],
    var: Annotated[
        list[str] | None,
        typer.Option(
            help="variable to plot against time, repeatable; select entries as NAME:DIM=VALUE,... "
            "(default: tow_tension and body_depth)",
            metavar="SPEC",
        ),
    ] = None,
    quiet: Quiet = False,
    verbose: Verbose = False,
    force: Force = False,
) -> None:
    """Plot time series of result variables (files overlaid) and side and top views of the cable shape.

    The folder is created (its parent must exist); figures it holds already are replaced only with --force.

    Examples:

      tocabs plot towed.nc -o figures

      tocabs plot dopri5.nc rk4.nc -o compare --var tow_tension --var "link_tension:link=-1"

      tocabs plot towed.nc -o figures --var "node_position:node=-1,axis=z"
    """
    setup_logging(quiet, verbose)
    check_folder(output_dir, force)
    opened = _open_results(results)
    datasets = [ds for ds, _ in opened]
    labels = [name for _, name in opened]
    if len(set(labels)) < len(labels):
        labels = [str(p.with_suffix("")) for p in results]
    specs = var or ["tow_tension", *(["body_depth"] if datasets[0].sizes.get("body", 0) else [])]
    for spec in specs:
        _parse_var(spec)  # a bad spec is refused before any figure is drawn
    check_folder(output_dir, force, _figure_files(datasets, labels, specs))
    for path in _save_figures(datasets, labels, specs, output_dir):
        if not quiet:
            typer.echo(f"wrote {path}")


@app.command()
def schema(quiet: Quiet = False, verbose: Verbose = False) -> None:
    """Print the JSON schema of the case file.

    Examples:

      tocabs schema > tocabs-case.schema.json
    """
    setup_logging(quiet, verbose)
    typer.echo(json.dumps(case_schema(), indent=2))


@app.command()
def demo(
    output_dir: Annotated[
        Path, typer.Option("--output-dir", "-o", help="folder for results and figures", metavar="DIR")
    ] = Path("tocabs-demo"),
    quiet: Quiet = False,
    verbose: Verbose = False,
    force: Force = False,
) -> None:
    """Run the paper's example (Kamman & Huston, Figs. 6-9) and write its results and figures.

    Two branches and two towed bodies at 12 kn; 50, 100 and 150 ft of cable paid out at 2, 4 and
    6 ft/s from the steady tow. Writes payout_2ftps.nc, payout_4ftps.nc, payout_6ftps.nc, the
    analogues of the paper's Fig. 7 (tension at the ship), Fig. 8 (pitch of body 1) and Fig. 9
    (depth of body 1), and a side view of the system before and after the pay-out.

    Examples:

      tocabs demo

      tocabs demo -o /tmp/demo
    """
    from tocabs.cli.demo import figures, output_files, paper_case, run_file, run_rates

    setup_logging(quiet, verbose)
    check_folder(output_dir, force, output_files())
    system, text = paper_case()
    started = time.perf_counter()
    try:
        runs = run_rates(system, text)
    except SteadyStateError as e:
        raise failed(f"no steady state to start from: {e}") from None
    make_folder(output_dir)
    for rate, result in runs.items():
        path = output_dir / run_file(rate)
        output = _write_or_exit(partial(result.to_netcdf, path, overwrite=force), path)
        if not result.ok:
            raise failed(f"the {rate:g} ft/s run {result.status}; its results are in {output}")
        if not quiet:
            typer.echo(_summary(result, output))
    stop = max(system.payout.rate.times)
    for name, fig in figures(runs, stop).items():
        fig.savefig(output_dir / f"{name}.png", dpi=150)
        if not quiet:
            typer.echo(f"wrote {output_dir / f'{name}.png'}")
    if not quiet:
        typer.echo(f"the paper's example in {time.perf_counter() - started:.3g} s: results and figures in {output_dir}")


@app.command()
def steady(
    case: Annotated[Path, typer.Argument(help="case file (TOML)", exists=True, dir_okay=False, metavar="CASE.toml")],
    output: Annotated[
        Path, typer.Option("--output", "-o", help="netCDF file for the steady state", metavar="RESULT.nc")
    ],
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="no summary line")] = False,
    verbose: Verbose = False,
    force: Force = False,
) -> None:
    """Solve the steady tow (equilibrium in the mean ship frame at the t = 0 speed and heading).

    Writes a one-instant result (same variables as `tocabs run`). Exit 1 when no equilibrium exists.

    Examples:

      tocabs steady examples/towed_body.toml -o steady.nc
    """
    setup_logging(quiet, verbose)
    check_output(output, force)
    system = _load(_read_text(case), str(case))
    try:
        state = steady_state(system)
    except SimulationError as e:  # no equilibrium, or one too large to solve
        raise failed(str(e)) from None
    _write_or_exit(lambda: state.to_netcdf(output, overwrite=force), output)
    if not quiet:
        ds = state.dataset
        parts = [f"steady state: tow tension {float(ds['tow_tension'][0]):.4g} N"]
        parts += [describe_last(ds)] if ds.sizes["body"] else []
        typer.echo("; ".join(parts) + f"; written to {output}")


@app.command()
def modes(
    case: Annotated[Path, typer.Argument(help="case file (TOML)", exists=True, dir_okay=False, metavar="CASE.toml")],
    count: Annotated[int, typer.Option("--count", "-n", min=1, help="how many of the lowest modes", metavar="N")] = 10,
    plot: Annotated[Path | None, typer.Option("--plot", help="folder for mode-shape figures", metavar="DIR")] = None,
    quiet: Quiet = False,
    verbose: Verbose = False,
    force: Annotated[
        bool, typer.Option("--force", "-f", help="replace mode-shape figures in the --plot folder")
    ] = False,
) -> None:
    """Natural frequencies, damping ratios and shapes of the linearised system about its steady tow.

    Examples:

      tocabs modes examples/towed_body.toml

      tocabs modes examples/towed_body.toml -n 4 --plot modes
    """
    from tocabs.analysis.linearize import linearize
    from tocabs.plot import plot_mode_shape

    setup_logging(True, verbose)
    if plot is not None:
        check_folder(plot, force, [_mode_file(k) for k in range(count)])
    system = _load(_read_text(case), str(case))
    try:
        lin = linearize(system)
    except SimulationError as e:
        raise failed(str(e)) from None
    m = lin.modes(count=count)
    console = Console()
    console.print(f"{'mode':>4} {'omega (rad/s)':>14} {'f (Hz)':>10} {'period (s)':>11} {'damping':>9}")
    for k in range(m.sizes["mode"]):
        omega = float(m["natural_frequency"][k])
        lam = complex(m["eigenvalue"][k].item())
        period = f"{2 * math.pi / abs(lam.imag):11.4g}" if lam.imag != 0 else f"{'-':>11}"
        zeta = float(m["damping_ratio"][k])
        console.print(f"{k:4d} {omega:14.5g} {omega / (2 * math.pi):10.4g} {period} {zeta:9.4f}")
    if plot is not None:
        make_folder(plot)
        steady_ds = lin.steady.dataset
        scale = 0.1 * float(abs(steady_ds["node_position"].values).max() or 1.0)
        for k in range(m.sizes["mode"]):
            shape = m["node_shape"].isel(mode=k).real.values
            fig = plot_mode_shape(steady_ds, shape, scale, f"mode {k}: {float(m['natural_frequency'][k]):.4g} rad/s")
            fig.savefig(plot / _mode_file(k), dpi=120)
        if not quiet:
            typer.echo(f"mode shapes written to {plot}")


def _mode_file(k: int) -> str:
    return f"mode_{k}.png"


@app.command()
def animate(
    result_file: Annotated[
        Path, typer.Argument(help="result file (netCDF)", exists=True, dir_okay=False, metavar="RESULT.nc")
    ],
    output: Annotated[Path, typer.Option("--output", "-o", help="GIF file to write", metavar="FILE.gif")],
    view: Annotated[str, typer.Option("--view", help='"side" (x-z of M) or "top" (x-y)', metavar="VIEW")] = "side",
    fps: Annotated[int, typer.Option("--fps", min=1, help="frames per second", metavar="N")] = 10,
    frames: Annotated[int, typer.Option("--frames", min=2, help="at most this many frames", metavar="N")] = 200,
    quiet: Quiet = False,
    verbose: Verbose = False,
    force: Force = False,
) -> None:
    """Animate the cable shape over time as a GIF.

    Examples:

      tocabs animate towed.nc -o towed.gif

      tocabs animate turn.nc -o turn.gif --view top --frames 100
    """
    from tocabs.plot import animate_shapes

    if view not in ("side", "top"):
        raise bad_input(f'--view: got {show(view)}, expected "side" or "top"')
    if output.suffix.lower() != ".gif":
        raise bad_input(f"--output: got {show(output.name)}, expected a .gif file (the animation is a GIF)")
    setup_logging(quiet, verbose)
    check_output(output, force)
    ds = _open_results([result_file])[0][0]
    path = _write_or_exit(lambda: animate_shapes(ds, output, view=view, fps=fps, max_frames=frames), output)
    if not quiet:
        typer.echo(f"wrote {path}")


from tocabs.cli import exchange  # noqa: E402  (its commands use the helpers above)

exchange.register(app)
# statistics of result time series (tocabs.cli.stats)
app.command()(stats_command.stats)
# sweeps and their charts (tocabs.cli.sweep)
app.command()(sweep_command.sweep)
app.command()(sweep_command.chart)
