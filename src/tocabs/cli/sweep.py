"""`tocabs sweep` (a case over a grid of key values, one netCDF file) and `tocabs chart` (its figures).

Registered on the main app by tocabs.cli.main. Exit codes as there: 0 every point completed, 1 some
point failed or the sweep was interrupted (the file holds what finished), 2 bad input (before anything
runs, naming the key path).
"""

from __future__ import annotations

import logging
import re
import time
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

from tocabs.case import CaseError
from tocabs.case.errors import show
from tocabs.cli.errors import (
    EXIT_FAILED,
    Force,
    bad_input,
    check_folder,
    check_output,
    file_name,
    make_folder,
    typed_seconds,
)
from tocabs.cli.messages import Quiet, Verbose, setup_logging
from tocabs.results.ncfile import ResultReadError, open_result
from tocabs.sweeps.evaluate import COMPLETED, COMPUTES
from tocabs.sweeps.execute import SCHEDULER_ENV

log = logging.getLogger("tocabs.cli")

MAX_REASONS = 3  # failed points listed in the summary


def _pairs(items: list[str], option: str, example: str) -> dict[str, str]:
    out: dict[str, str] = {}
    for item in items:
        key, eq, values = (s.strip() for s in item.partition("="))
        if not eq or not key or not values:
            raise bad_input(f"{option}: got {show(item)}, expected KEY=VALUES, e.g. {example}")
        if key in out:
            raise bad_input(f"{option}: {key} given twice")
        out[key] = values
    return out


def _seconds(value: str | None, option: str) -> float | None:
    if value is None:
        return None
    try:
        return typed_seconds(value)
    except ValueError as e:
        raise bad_input(f'{option}: got {show(value)}, expected a time such as "60 s": {e}') from None


class _PointProgress:
    """A progress bar over points on a terminal."""

    def __init__(self, enabled: bool) -> None:
        console = Console(stderr=True)
        columns = (TextColumn("sweep"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn())
        self.bar = Progress(*columns, console=console, transient=True) if enabled and console.is_terminal else None
        self.task = None

    def __call__(self, finished: int, total: int) -> None:
        if self.bar is None:
            return
        if self.task is None:
            self.bar.start()
            self.task = self.bar.add_task("points", total=total)
        self.bar.update(self.task, completed=finished)

    def close(self) -> None:
        if self.bar is not None and self.task is not None:
            self.bar.stop()


def sweep(
    case: Annotated[Path, typer.Argument(help="case file (TOML)", exists=True, dir_okay=False, metavar="CASE.toml")],
    output: Annotated[Path, typer.Option("--output", "-o", help="netCDF file for the sweep", metavar="SWEEP.nc")],
    set_: Annotated[
        list[str] | None,
        typer.Option(
            "--set",
            help='KEY=VALUES, repeatable: a list "2,5,8kn" or a range START:STOP:COUNT[UNIT] "500:2000:4 m"',
            metavar="KEY=VALUES",
        ),
    ] = None,
    zip_: Annotated[
        list[str] | None, typer.Option("--zip", help="KEY,KEY,...: swept keys that share one dimension", metavar="KEYS")
    ] = None,
    draw: Annotated[
        list[str] | None,
        typer.Option(
            help='KEY=DIST, repeatable: "uniform(LOW,HIGH)UNIT", "normal(MEAN,SD)UNIT", "integers(A,B)", "seeds"',
            metavar="KEY=DIST",
        ),
    ] = None,
    draws: Annotated[int | None, typer.Option(min=0, help="number of Monte Carlo draws", metavar="N")] = None,
    seed: Annotated[int | None, typer.Option(min=0, help="seed of the generator of the draws", metavar="SEED")] = None,
    compute: Annotated[
        str, typer.Option(help='"steady", "run" (statistics of a dynamic run) or "modes"', metavar="WHAT")
    ] = "steady",
    quantity: Annotated[
        list[str] | None,
        typer.Option(
            help="run: summary to take statistics of, repeatable (tow_tension, max_tension, body_depth, body_layback)",
            metavar="NAME",
        ),
    ] = None,
    modes: Annotated[int, typer.Option(min=1, help="modes: how many of the lowest", metavar="N")] = 4,
    duration: Annotated[
        str | None, typer.Option(help='run: override simulation.duration, e.g. "300 s"', metavar="TIME")
    ] = None,
    output_interval: Annotated[
        str | None, typer.Option(help="run: override simulation.output_interval", metavar="TIME")
    ] = None,
    transient: Annotated[
        str | None, typer.Option(help='run: time left out of the statistics, e.g. "30 s"', metavar="TIME")
    ] = None,
    jobs: Annotated[
        int | None, typer.Option(min=1, help="local worker processes (default: the usable cores)", metavar="N")
    ] = None,
    scheduler: Annotated[
        str | None,
        typer.Option(
            envvar=SCHEDULER_ENV, help="address of a dask.distributed scheduler to run the points on", metavar="ADDRESS"
        ),
    ] = None,
    resume: Annotated[
        bool, typer.Option(help="keep the points finished by an interrupted sweep, compute the rest")
    ] = False,
    force: Force = False,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="no progress bar or summary; errors only")] = False,
    verbose: Verbose = False,
) -> None:
    """Evaluate a case over a grid of key values (a tow chart, a sensitivity study, Monte Carlo draws).

    Keys are the case's key paths (as error messages spell them): ship.speed,
    cables[0].sections[0].length, bodies.fish.mass; cables.NAME.length sets a cable's length (its
    scope) at a fixed link length. Each point is loaded and checked exactly as a case file; every key
    and value is checked before anything runs. Finished points are recorded beside the output as they
    finish (OUTPUT.points), so an interrupted sweep keeps them and --resume computes the rest.

    Examples:

      tocabs sweep examples/tow_chart.toml --set ship.speed=2:10:9kn --set cables.main.length=250,500m -o c.nc

      tocabs sweep tow.toml --set bodies.fish.mass=200,400kg --compute run --duration "120 s" -o runs.nc

      tocabs sweep tow.toml --draw "bodies.fish.drag_area=normal(0.5,0.05) m^2" --draws 20 -o mc.nc
    """
    from tocabs.sweeps import SweepError, SweepInterrupted, make_plan, make_sweep
    from tocabs.sweeps import execute as run_plan
    from tocabs.sweeps.evaluate import Task
    from tocabs.sweeps.plan import read_case
    from tocabs.sweeps.report import draw_summary
    from tocabs.sweeps.spec import read_table

    setup_logging(quiet, verbose)
    check_output(output, force or resume)  # --resume finishes the sweep of an existing output
    sets: dict[str, object] = dict(_pairs(set_ or [], "--set", '"ship.speed=2,5,8kn"'))
    drawn = _pairs(draw or [], "--draw", '"bodies.fish.mass=normal(400,20) kg"')
    try:
        table = read_table(read_case(case)[0])
    except CaseError as e:
        raise bad_input(str(e)) from None
    sets, drawn = {**table.sets, **sets}, {**table.draws, **drawn}
    if not sets and not drawn:
        raise bad_input(
            'sweep: nothing to sweep: give --set KEY=VALUES (e.g. --set "ship.speed=2,5,8kn"), --draw, or a [sweep] '
            "table in the case"
        )
    if compute not in COMPUTES:
        raise bad_input(f"--compute: got {show(compute)}, expected one of {', '.join(COMPUTES)}")
    zips = table.zips + [[k.strip() for k in group.split(",")] for group in zip_ or []]
    draws = table.count if draws is None else draws
    seed = table.seed if seed is None else seed
    try:
        task = Task(
            compute,
            tuple(quantity) if quantity else Task.outputs,
            modes,
            _seconds(duration, "--duration"),
            _seconds(output_interval, "--output-interval"),
            _seconds(transient, "--transient") or 0.0,
        )
    except ValueError as e:
        raise bad_input(f"--quantity: {e}") from None
    try:
        plan = make_plan(case, make_sweep(sets, zips=zips, draws=drawn, count=draws, seed=seed), task)
    except SweepError as e:
        raise bad_input(f"sweep: {e}") from None
    except CaseError as e:
        raise bad_input(str(e)) from None
    dims = ", ".join(f"{d.name} ({d.size})" for d in plan.sweep.dimensions)
    log.info(f"{plan.sweep.size} points over {dims}; compute = {compute}")
    started = time.perf_counter()
    progress = _PointProgress(enabled=not quiet)
    try:
        ds = run_plan(
            plan, jobs=jobs, scheduler=scheduler, output=output, resume=resume, overwrite=force, progress=progress
        )
    except SweepError as e:
        raise bad_input(f"sweep: {e}") from None
    except SweepInterrupted as e:
        typer.echo(f"error: the sweep stopped: {e}; results so far in {output}", err=True)
        raise typer.Exit(EXIT_FAILED) from None
    except OSError as e:
        raise bad_input(f"cannot write {output}: {e}") from None
    finally:
        progress.close()
    failed = [(i, s) for i, s in enumerate(ds["status"].values.ravel()) if s != COMPLETED]
    if not quiet:
        wall = time.perf_counter() - started
        shape = " x ".join(map(str, plan.sweep.shape))
        typer.echo(
            f"{ds.attrs['points']} points ({shape}): {ds.attrs['completed']} completed, {ds.attrs['failed']} failed, "
            f"in {wall:.3g} s ({ds.attrs['kept']} kept from before); results in {output}"
        )
        for line in draw_summary(ds):
            typer.echo(line)
    if failed:
        for i, status in failed[:MAX_REASONS]:
            typer.echo(f"error: point {_where(plan, i)}: {status}", err=True)
        if len(failed) > MAX_REASONS:
            typer.echo(f"error: and {len(failed) - MAX_REASONS} more failed points (see the status variable)", err=True)
        raise typer.Exit(EXIT_FAILED)


def _where(plan, index: int) -> str:
    return ", ".join(f"{k}={v}" for k, v in plan.sweep.assignment(index))


def chart(
    sweep_file: Annotated[
        Path,
        typer.Argument(help="sweep file (netCDF from tocabs sweep)", exists=True, dir_okay=False, metavar="SWEEP.nc"),
    ],
    output_dir: Annotated[Path, typer.Option("--output-dir", "-o", help="folder for the PNG figures", metavar="DIR")],
    var: Annotated[
        list[str] | None,
        typer.Option(
            help="summary to plot against one sweep dimension (lines) or two (contours), repeatable", metavar="NAME"
        ),
    ] = None,
    x: Annotated[
        str | None, typer.Option(help="horizontal-axis dimension (default ship.speed or the first)", metavar="DIM")
    ] = None,
    lines: Annotated[
        str | None, typer.Option(help="dimension drawn as separate lines (default: the other)", metavar="DIM")
    ] = None,
    select: Annotated[
        list[str] | None,
        typer.Option(help="DIM=VALUE picking one entry of another dimension, e.g. body=fish", metavar="DIM=VALUE"),
    ] = None,
    contour: Annotated[bool, typer.Option(help="draw two-dimensional summaries as contours, not lines")] = False,
    quiet: Quiet = False,
    verbose: Verbose = False,
    force: Force = False,
) -> None:
    """Draw a sweep: the tow chart (depth, tension and layback against ship speed, one line per scope)
    when the sweep has ship.speed, and line or contour plots of each --var.

    Examples:

      tocabs chart chart.nc -o figures

      tocabs chart chart.nc -o figures --var cable_tension --var body_depth --contour
    """
    from tocabs.plot.chart import SPEED, plot_contour, plot_lines, tow_chart

    setup_logging(quiet, verbose)
    check_folder(output_dir, force)
    try:
        ds = open_result(sweep_file)
    except ResultReadError as e:
        raise bad_input(str(e)) from None
    if "status" not in ds:
        raise bad_input(f"{sweep_file} is not a sweep (no status variable): make it with tocabs sweep")
    picks = _pairs(select or [], "--select", "body=fish")
    try:
        ds = ds.sel({d: _label_value(ds, d, v) for d, v in picks.items()})
    except (KeyError, ValueError) as e:
        raise bad_input(f"--select: {e}") from None
    dims = list(ds["status"].dims)
    out = {}
    try:
        if SPEED in dims and len(dims) <= 2 and not var:
            out["tow_chart"] = tow_chart(ds, scope=lines)
        first = x or (SPEED if SPEED in dims else dims[0])
        if first not in dims:
            raise ValueError(f"--x: got {show(first)}, expected one of the sweep's dimensions {', '.join(dims)}")
        other = lines or next((d for d in dims if d != first), None)
        log.info(f"horizontal axis {first}" + (f", {'contours' if contour else 'lines'} over {other}" if other else ""))
        for name in var or ([] if out else [v for v in ds.data_vars if v != "status"]):
            if contour and other is not None:
                out[name] = plot_contour(ds, name, first, other)
            else:
                out[name] = plot_lines(ds, name, first, lines=other)
    except ValueError as e:
        raise bad_input(str(e)) from None
    files = {name: file_name(name) + ".png" for name in out}
    check_folder(output_dir, force, files.values())
    make_folder(output_dir)
    for name, fig in out.items():
        path = output_dir / files[name]
        fig.savefig(path, dpi=120)
        if not quiet:
            typer.echo(f"wrote {path}")


def _label_value(ds, dim: str, value: str) -> object:
    if dim not in ds.dims:
        raise ValueError(f"no dimension {dim!r} (the dimensions are {', '.join(ds.dims)})")
    labels = ds[dim].values
    if labels.dtype.kind in "US":
        return value
    return labels[int(value)] if re.fullmatch(r"[+-]?\d+", value) else float(value)
