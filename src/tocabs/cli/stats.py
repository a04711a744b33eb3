"""`tocabs stats RESULT.nc`: mean, std, extremes, significant amplitude and MPM of result time series;
`tocabs stats CASE.toml --linear`: the same statistics from the linear spectral analysis of the case's sea state
(tocabs.spectral_response), without a time-domain run.

Registered on the main app by tocabs.cli.main. Exit codes: 0, 1 for a failed analysis (no steady state), or 2
for bad input (an unreadable file, an unknown variable, a single-instant result, a case without a sea or RAOs)
with one message.
"""

from __future__ import annotations

import json
import logging
import math
from pathlib import Path
from typing import Annotated

import typer
import xarray as xr

from tocabs.case.errors import show
from tocabs.cli.errors import bad_input, failed, typed_seconds
from tocabs.cli.messages import Verbose, setup_logging
from tocabs.results.ncfile import ResultReadError, open_result
from tocabs.results.statistics import DEFAULT_VARIABLES, STATISTICS, statistics

log = logging.getLogger("tocabs.cli")
LINEAR_STATISTICS = ("mean", "std", "significant_amplitude", "mpm")  # a linear analysis has no record: no min, max


def stats(
    result: Annotated[
        Path, typer.Argument(help="result file written by tocabs run (with --linear: a case file)", metavar="RESULT.nc")
    ],
    var: Annotated[
        list[str] | None,
        typer.Option("--var", help="variable to summarise (repeatable); default: tow_tension, body_depth, link_tension",
                     metavar="NAME"),
    ] = None,
    duration: Annotated[
        str | None, typer.Option(help='duration of the most probable maximum, e.g. "3 h" (default: the record; '
                                 "with --linear: the case's duration)", metavar="TIME"),
    ] = None,
    skip: Annotated[
        str | None, typer.Option(help='leave out the start of the record, e.g. "60 s" (transients)', metavar="TIME"),
    ] = None,
    linear: Annotated[
        bool, typer.Option("--linear", help="read a case file and give the linear spectral statistics of its sea "
                           "state, driven by the vessel's RAO motion (no time-domain run)"),
    ] = False,
    as_json: Annotated[bool, typer.Option("--json", help="print JSON instead of a table")] = False,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="the table only (no footnote, no warnings)")] = False,
    verbose: Verbose = False,
) -> None:
    """Statistics of a run's time series: mean, std, min, max, significant amplitude (2 std) and the most
    probable maximum (mean + std sqrt(2 ln(D / Tz)), Rayleigh peaks) over a stated duration; with --linear, the
    same from the linear model of a case in its sea state, in milliseconds.

    Examples:

      tocabs stats towed.nc

      tocabs stats towed.nc --var tow_tension --skip "60 s" --duration "3 h" --json

      tocabs stats examples/survey_tow_sea_state.toml --linear
    """
    setup_logging(quiet, verbose)
    span = _seconds(duration, "--duration")
    if span is not None and not (math.isfinite(span) and span > 0):
        raise bad_input(f"--duration: got {show(duration)}, expected a positive time")
    if linear:
        if skip is not None:
            raise bad_input("--skip: a linear analysis has no record to skip; give it with a result file only")
        _linear(result, tuple(var) if var else DEFAULT_VARIABLES, span, as_json, quiet)
        return
    try:
        ds = open_result(result)
    except ResultReadError as error:
        hint = " (a case file? add --linear for its linear spectral statistics)" if result.suffix == ".toml" else ""
        raise bad_input(f"{result}: cannot be read as a tocabs result file ({error}){hint}") from None
    start = _seconds(skip, "--skip") or 0.0
    names = tuple(var) if var else tuple(v for v in DEFAULT_VARIABLES if v in ds)
    if "time" not in ds.dims:
        raise bad_input(f"{result}: holds no time series (no time dimension)")
    record = ds.sel(time=slice(start, None))
    if record.sizes["time"]:
        t = record["time"].values
        log.info(f"{record.sizes['time']} samples from t = {t[0]:g} s to {t[-1]:g} s of {result}")
    try:
        table = statistics(record, names, span)
    except ValueError as error:
        raise bad_input(f"{result}: {error}") from None
    rows = _rows(table, names)
    if as_json:
        typer.echo(json.dumps({"duration": table.attrs["duration"], "statistics": rows}, indent=2))
        return
    _print_table(rows, STATISTICS)
    if not quiet:
        typer.echo(f"MPM over {table.attrs['duration']:g} s; Tz: mean zero-upcrossing period, s")


def _linear(path: Path, names: tuple[str, ...], span: float | None, as_json: bool, quiet: bool) -> None:
    """The --linear table: tocabs.spectral_response of the case at ``path`` for the variables ``names``."""
    from tocabs.analysis.linearize import linearize
    from tocabs.analysis.status import SimulationError
    from tocabs.case import CaseError, load_case
    from tocabs.sea.spectral import spectral_response

    try:
        system = load_case(path)
    except CaseError as error:
        raise bad_input(str(error)) from None
    except OSError as error:
        raise bad_input(f"{path}: cannot be read as a case file ({error})") from None
    if system.waves is None:
        raise bad_input(f"{path}: waves: the case has none, expected a [waves] table (the sea state to analyse)")
    if system.ship.motion is None:
        raise bad_input(f"{path}: ship.motion: the case has none, expected a [ship.motion] RAO table (the linear "
                        "analysis is driven by the vessel's motion in the sea)")  # fmt: skip
    try:
        lin = linearize(system)
    except SimulationError as error:
        raise failed(str(error)) from None
    outputs, labels = _linear_outputs(names, system, lin.output_names)
    ds = spectral_response(system, outputs=outputs, linear=lin, duration=span)
    log.info(f"linear model of {lin.A.shape[0]} states; {ds.sizes['frequency']} frequencies x "
             f"{ds.attrs['directions']} directions in {1e3 * ds.attrs['wall_time']:.0f} ms")  # fmt: skip
    rows = []
    for j, label in enumerate(labels):
        row = {"variable": label, "units": str(ds["output_units"].values[j])}
        row.update({s: float(ds[s].values[j]) for s in LINEAR_STATISTICS}, Tz=float(ds["zero_upcrossing_period"][j]))
        rows.append(row)
    if as_json:
        typer.echo(json.dumps({"analysis": "linear", "duration": ds.attrs["duration"], "statistics": rows}, indent=2))
        return
    _print_table(rows, LINEAR_STATISTICS)
    if not quiet:
        typer.echo(f"linear spectral analysis, driven by the vessel's RAO motion without wave kinematics on the "
                   f"cable (docs/sea.md); MPM over {ds.attrs['duration']:g} s; Tz: mean zero-upcrossing period, s")


def _linear_outputs(names: tuple[str, ...], system, available: tuple[str, ...]) -> tuple[list[str], list[str]]:
    """The linear model's outputs for result variable names (tow_tension, body_depth, link_tension) or its own
    output names, and their row labels (as tocabs stats labels a result's rows)."""
    outputs, labels = [], []
    for name in names:
        if name == "body_depth":
            pairs = [(f"{b.name}.depth", f"body_depth[{b.name}]") for b in system.bodies]
        elif name == "link_tension":
            links = [o for o in available if o.startswith("link_tension.")]
            pairs = [(o, f"link_tension[{o.split('.')[1]}]") for o in links]
        elif name in available:
            pairs = [(name, name)]
        else:
            shown = ", ".join(available[:8]) + (", ..." if len(available) > 8 else "")
            raise bad_input(f"--var: got {show(name)}, expected tow_tension, body_depth, link_tension or an output of "
                            f"the linear model ({shown})")  # fmt: skip
        outputs += [p[0] for p in pairs]
        labels += [p[1] for p in pairs]
    return outputs, labels


def _print_table(rows: list[dict], columns: tuple[str, ...]) -> None:
    header = ["variable", "units", *columns, "Tz"]
    lines = [header] + [[r["variable"], r["units"], *(_fmt(r[s]) for s in columns), _fmt(r["Tz"])] for r in rows]
    widths = [max(len(line[i]) for line in lines) for i in range(len(header))]
    for line in lines:
        typer.echo("  ".join(cell.rjust(w) if i > 1 else cell.ljust(w) for i, (cell, w) in enumerate(zip(line, widths,
                                                                                                    strict=True))))


def _seconds(value: str | None, option: str) -> float | None:
    if value is None:
        return None
    try:
        return typed_seconds(value)
    except ValueError as error:
        raise bad_input(f'{option}: got {show(value)}, expected a time such as "3 h": {error}') from None


def _rows(table: xr.Dataset, names: tuple[str, ...]) -> list[dict]:
    rows = []
    for name in names:
        da = table[name]
        tz = table[f"{name}_tz"]
        others = [d for d in da.dims if d != "statistic"]
        stacked = da.stack(entry=others) if others else da.expand_dims(entry=[0])
        tz_flat = (tz.stack(entry=others) if others else tz.expand_dims(entry=[0])).values
        for j in range(stacked.sizes["entry"]):
            label = name
            if others:
                index = stacked["entry"].values[j]
                index = index if isinstance(index, tuple) else (index,)
                label += "[" + ", ".join(str(i) for i in index) + "]"
            values = stacked.isel(entry=j).values
            row = {"variable": label, "units": da.attrs.get("units", "")}
            row.update({s: float(values[k]) for k, s in enumerate(STATISTICS)}, Tz=float(tz_flat[j]))
            rows.append(row)
    return rows


def _fmt(x: float) -> str:
    return "nan" if not math.isfinite(x) else f"{x:.5g}"
