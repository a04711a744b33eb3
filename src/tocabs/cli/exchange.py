"""Commands that look at results and exchange them with other tools: ``view``, ``export``, ``import-moordyn``.

Each reads its input, writes its output and exits 0; bad input (an unreadable or wrong file, a bad
option) is one ``error:`` line and exit code 2, never a traceback.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Annotated

import typer

from tocabs.case import CaseError, load_case_text
from tocabs.case.errors import show
from tocabs.cli.errors import Force, bad_input, check_folder, check_output, typed_seconds
from tocabs.cli.main import _open_results, _read_text
from tocabs.cli.messages import Quiet, Verbose, setup_logging

log = logging.getLogger("tocabs.cli")


def view(
    result: Annotated[
        Path, typer.Argument(help="result file (netCDF)", exists=True, dir_okay=False, metavar="RESULT.nc")
    ],
    output: Annotated[Path, typer.Option("--output", "-o", help="HTML file to write", metavar="FILE.html")],
    frames: Annotated[int, typer.Option(min=2, help="at most this many frames (evenly spaced)", metavar="N")] = 1000,
    at: Annotated[str | None, typer.Option(help='time shown when the page opens, e.g. "30 s"', metavar="TIME")] = None,
    force: Force = False,
    quiet: Quiet = False,
    verbose: Verbose = False,
) -> None:
    """Write an interactive 3D replay of a result: one self-contained HTML file (works offline).

    The cable tree coloured by link tension, the bodies with their attitude, the tow point and ship
    heading, the free surface (with the waves of a sea state) and seabed when the case has them; play,
    pause and scrub; drag to orbit; a time-series panel (tow tension, body depth) with a cursor at the
    frame shown. Frames are every k-th output sample so that at most --frames remain; the time series
    keep every sample.

    Examples:

      tocabs view towed.nc -o towed.html

      tocabs view payout_2ftps.nc -o replay.html --at "30 s" --frames 600
    """
    from tocabs.plot.view import frame_indices, write_view

    setup_logging(quiet, verbose)
    check_output(output, force)
    start = None
    if at is not None:
        try:
            start = typed_seconds(at)
        except ValueError as e:
            raise bad_input(f'--at: got {show(at)}, expected a time such as "30 s": {e}') from None
    ds = _open_results([result])[0][0]
    t0, t1 = float(ds.time.values[0]), float(ds.time.values[-1])
    if start is not None and not t0 <= start <= t1:
        raise bad_input(f"--at: got {show(at)}, expected a time of the result, {t0:g} s to {t1:g} s")
    try:
        path = write_view(ds, output, max_frames=frames, start_time=start)
        shown = len(frame_indices(ds.sizes["time"], frames))
        log.info(f"{shown} frames of {ds.sizes['time']} output samples, {ds.sizes['link']} links")
    except ValueError as e:
        raise bad_input(f"{result}: {e}") from None
    except OSError as e:
        raise bad_input(f"cannot write {output}: {e}") from None
    if not quiet:
        typer.echo(f"wrote {path} ({path.stat().st_size / 1e6:.2g} MB)")


def export(
    result: Annotated[
        Path, typer.Argument(help="result file (netCDF)", exists=True, dir_okay=False, metavar="RESULT.nc")
    ],
    vtk: Annotated[
        Path | None, typer.Option("--vtk", help="folder for cable.pvd, bodies.pvd and their .vtp files", metavar="DIR")
    ] = None,
    csv: Annotated[Path | None, typer.Option("--csv", help="CSV file of the time series", metavar="FILE.csv")] = None,
    force: Force = False,
    quiet: Quiet = False,
    verbose: Verbose = False,
) -> None:
    """Export a result for other tools: a VTK time series for ParaView, a CSV table of time series.

    --vtk DIR writes cable.pvd (links as lines with tension and slack, node velocities) and bodies.pvd
    (one point per body with its axis, length and diameter, for glyphs). --csv FILE writes every
    variable with one value per sample (tow tension, body depth and attitude, cable lengths, ...).

    Examples:

      tocabs export towed.nc --vtk towed-vtk

      tocabs export towed.nc --csv towed.csv
    """
    from tocabs.results.export import write_csv, write_vtk

    setup_logging(quiet, verbose)
    if vtk is None and csv is None:
        raise bad_input("export: give --vtk DIR, --csv FILE or both")
    if csv is not None:
        check_output(csv, force)
    if vtk is not None:
        check_folder(vtk, force, ("cable.pvd", "bodies.pvd"))
    ds = _open_results([result])[0][0]
    written = []
    try:
        if vtk is not None:
            written += write_vtk(ds, vtk)
        if csv is not None:
            written.append(write_csv(ds, csv))
    except OSError as e:
        raise bad_input(f"cannot write the export: {e}") from None
    log.info(f"{ds.sizes['time']} samples exported")
    if not quiet:
        for path in written:
            typer.echo(f"wrote {path}")


def import_moordyn(
    lines: Annotated[
        Path, typer.Argument(help="MoorDyn v2 input file", exists=True, dir_okay=False, metavar="LINES.txt")
    ],
    output: Annotated[Path, typer.Option("--output", "-o", help="case file to write", metavar="CASE.toml")],
    force: Force = False,
    quiet: Quiet = False,
    verbose: Verbose = False,
) -> None:
    """Translate a MoorDyn v2 input file into a tocabs case file.

    Line types, points (the fixed or coupled point holding the tree becomes the tow point, free points
    with mass or volume become point bodies), lines with their segment counts, the options g and rho
    and the current profile of Currents = 1. What has no tocabs counterpart is listed in one note
    (and in the case file's header); what would change the physics is refused.

    Examples:

      tocabs import-moordyn lines.txt -o mooring.toml
    """
    from tocabs.case.moordyn import MoorDynError, convert

    setup_logging(quiet, verbose)
    check_output(output, force)
    text = _read_text(lines)
    try:
        case, notes = convert(text, source=str(lines), folder=lines.parent)
        load_case_text(case, source=str(output))
    except (MoorDynError, CaseError) as e:
        raise bad_input(str(e)) from None
    try:
        output.write_text(case, encoding="utf-8")
    except OSError as e:
        raise bad_input(f"cannot write {output}: {e}") from None
    bodies = case.count('kind = "point"')
    log.info(f"{case.count('[[cables]]')} cables and {bodies} point bodies")
    if notes and not quiet:
        typer.echo("note: not carried over from " + str(lines) + ": " + "; ".join(notes), err=True)
    if not quiet:
        typer.echo(f"wrote {output}")


def register(app: typer.Typer) -> None:
    """Add the commands to the ``tocabs`` application."""
    app.command("view")(view)
    app.command("export")(export)
    app.command("import-moordyn")(import_moordyn)
