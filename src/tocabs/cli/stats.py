"""`tocabs stats RESULT.nc`: mean, std, extremes, significant amplitude and MPM of result time series.

Registered on the main app by tocabs.cli.main. Exit codes: 0, or 2 for bad input (an unreadable file,
an unknown variable, a single-instant result) with one message.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated

import typer
import xarray as xr

from tocabs.case import to_si
from tocabs.case.errors import show
from tocabs.cli.errors import bad_input
from tocabs.results.ncfile import ResultReadError, open_result
from tocabs.results.statistics import DEFAULT_VARIABLES, STATISTICS, statistics


def stats(
    result: Annotated[Path, typer.Argument(help="result file written by tocabs run", metavar="RESULT.nc")],
    var: Annotated[
        list[str] | None,
        typer.Option("--var", help="variable to summarise (repeatable); default: tow_tension, body_depth, link_tension",
                     metavar="NAME"),
    ] = None,
    duration: Annotated[
        str | None, typer.Option(help='duration of the most probable maximum, e.g. "3 h" (default: the record)',
                                 metavar="TIME"),
    ] = None,
    skip: Annotated[
        str | None, typer.Option(help='leave out the start of the record, e.g. "60 s" (transients)', metavar="TIME"),
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="print JSON instead of a table")] = False,
) -> None:
    """Statistics of a run's time series: mean, std, min, max, significant amplitude (2 std) and the most
    probable maximum (mean + std sqrt(2 ln(D / Tz)), Rayleigh peaks) over a stated duration."""
    try:
        ds = open_result(result)
    except ResultReadError as error:
        raise bad_input(f"{result}: cannot be read as a tocabs result file ({error})") from None
    span = _seconds(duration, "--duration")
    start = _seconds(skip, "--skip") or 0.0
    if span is not None and not (math.isfinite(span) and span > 0):
        raise bad_input(f"--duration: got {show(duration)}, expected a positive time")
    names = tuple(var) if var else tuple(v for v in DEFAULT_VARIABLES if v in ds)
    if "time" not in ds.dims:
        raise bad_input(f"{result}: holds no time series (no time dimension)")
    try:
        table = statistics(ds.sel(time=slice(start, None)), names, span)
    except ValueError as error:
        raise bad_input(f"{result}: {error}") from None
    rows = _rows(table, names)
    if as_json:
        typer.echo(json.dumps({"duration": table.attrs["duration"], "statistics": rows}, indent=2))
        return
    header = ["variable", "units", *STATISTICS, "Tz"]
    lines = [header] + [[r["variable"], r["units"], *(_fmt(r[s]) for s in STATISTICS), _fmt(r["Tz"])] for r in rows]
    widths = [max(len(line[i]) for line in lines) for i in range(len(header))]
    for line in lines:
        typer.echo("  ".join(cell.rjust(w) if i > 1 else cell.ljust(w) for i, (cell, w) in enumerate(zip(line, widths,
                                                                                                    strict=True))))
    typer.echo(f"MPM over {table.attrs['duration']:g} s; Tz: mean zero-upcrossing period, s")


def _seconds(value: str | None, option: str) -> float | None:
    if value is None:
        return None
    try:
        return to_si(value, "s")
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
