"""What the commands print besides their results: the ``-q``/``-v`` options and the tocabs logger's
records as plain ``warning: ...`` lines on stderr."""

from __future__ import annotations

import logging
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Annotated

import typer

from tocabs.analysis.simulate import RUN_STATUS

Quiet = Annotated[bool, typer.Option("--quiet", "-q", help="print errors only")]
Verbose = Annotated[bool, typer.Option("--verbose", "-v", help="also print informational messages")]


class _EchoHandler(logging.Handler):
    """Writes tocabs log records to stderr as plain lines ("warning: ...")."""

    def emit(self, record: logging.LogRecord) -> None:
        typer.echo(f"{record.levelname.lower()}: {record.getMessage()}", err=True)


_HANDLER = _EchoHandler()


def setup_logging(quiet: bool, verbose: bool = False) -> None:
    """Show the tocabs logger's errors only (quiet), also its informational records (verbose), or its
    warnings and errors (neither)."""
    log = logging.getLogger("tocabs")
    if _HANDLER not in log.handlers:
        log.addHandler(_HANDLER)
    level = logging.ERROR if quiet else logging.INFO if verbose else logging.WARNING
    _HANDLER.setLevel(level)
    log.setLevel(min(level, logging.WARNING))


@contextmanager
def status_shown_by_the_command() -> Iterator[None]:
    """While active, the records of a run's failure (tocabs.analysis.simulate.RUN_STATUS) are left out: the
    command says it in its own error line (a failed ``tocabs run`` printed it twice)."""
    _HANDLER.addFilter(_not_run_status)
    try:
        yield
    finally:
        _HANDLER.removeFilter(_not_run_status)


def _not_run_status(record: logging.LogRecord) -> bool:
    return not getattr(record, RUN_STATUS, False)
