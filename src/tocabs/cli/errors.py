"""Exit codes and the one-paragraph error of every command: ``error: ...`` on stderr, then exit 1
(the run or the machine failed) or 2 (bad input)."""

from __future__ import annotations

import os
import re
from collections.abc import Iterable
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


FORCE_HELP = "replace the output if it exists (a file, or the files this command writes into a folder)"
Force = Annotated[bool, typer.Option("--force", "-f", help=FORCE_HELP)]


def typed_seconds(text: str) -> float:
    """A time typed on the command line, in s: a number and a unit ("30 s", "2 min") or a bare number, read in
    s. A shell passes 30 and "30" alike, so the case file's rule that a quoted number needs its unit cannot
    apply here. Raises ValueError saying why, as tocabs.case.to_si does."""
    from tocabs.case import to_si

    try:
        number = float(text)
    except ValueError:
        return to_si(text, "s")
    return to_si(number, "s")


def check_output(output: Path, force: bool) -> None:
    """Exit 2 when ``output`` exists (without ``force``), is a folder, or its folder is missing or
    cannot be written: checked before any work (the overwrite policy of every command)."""
    from tocabs.results.ncfile import check_output_path

    try:
        check_output_path(output, force)
    except OSError as e:
        raise bad_input(str(e)) from None


def check_folder(folder: Path, force: bool, names: Iterable[str] = ()) -> None:
    """Exit 2 when an output folder's own folder is missing, the folder is a file or cannot be written,
    or it holds one of the files ``names`` the command writes (without ``force``): the overwrite policy
    of folder outputs, checked before any work. :func:`make_folder` then creates the folder alone."""
    if not folder.parent.is_dir():
        raise bad_input(f"the folder {folder.parent} of the output {folder} does not exist (create it first)")
    if folder.exists() and not folder.is_dir():
        raise bad_input(f"the output {folder} is a file, expected a folder")
    where = folder if folder.is_dir() else folder.parent
    if not os.access(where, os.W_OK | os.X_OK):
        raise bad_input(f"the folder {where} of the output {folder} cannot be written (permission denied)")
    held = sorted(n for n in set(names) if (folder / n).exists())
    if held and not force:
        shown = ", ".join(held[:3]) + (f" and {len(held) - 3} more" if len(held) > 3 else "")
        raise bad_input(f"the output folder {folder} holds {shown}; give --force to replace them")


def file_name(text: str) -> str:
    """``text`` as the name of a file in an output folder (no folders, no odd characters)."""
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text)


def make_folder(folder: Path) -> None:
    """Create the output folder checked by :func:`check_folder` (never its parents)."""
    try:
        folder.mkdir(exist_ok=True)
    except OSError as e:
        raise failed(f"cannot create the folder {folder}: {e.strerror or e}") from None
