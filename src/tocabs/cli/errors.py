"""Exit codes and the one-paragraph error of every command: ``error: ...`` on stderr, then exit 1
(the run or the machine failed) or 2 (bad input)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

EXIT_FAILED, EXIT_BAD_INPUT = 1, 2


def bad_input(message: str) -> typer.Exit:
    """Print ``message`` as an error; the exit (code 2) to raise."""
    typer.echo(f"error: {message}", err=True)
    return typer.Exit(EXIT_BAD_INPUT)


def failed(message: str) -> typer.Exit:
    """Print ``message`` as an error; the exit (code 1) to raise."""
    typer.echo(f"error: {message}", err=True)
    return typer.Exit(EXIT_FAILED)


Force = Annotated[bool, typer.Option("--force", "-f", help="replace the output file if it exists")]


def check_output(output: Path, force: bool) -> None:
    """Exit 2 when ``output`` exists (without ``force``), is a folder, or its folder is missing or
    cannot be written: checked before any work (the overwrite policy of every command)."""
    from tocabs.results.ncfile import check_output_path

    try:
        check_output_path(output, force)
    except OSError as e:
        raise bad_input(str(e)) from None
