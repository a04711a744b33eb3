"""Exit codes and the one-paragraph error of every command: ``error: ...`` on stderr, then exit 1
(the run or the machine failed) or 2 (bad input)."""

from __future__ import annotations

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
