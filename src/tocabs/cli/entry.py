"""The console entry point and the command line's handling of Ctrl-C (SIGINT) and SIGTERM.

From the first line of :func:`run` to the process's end, both signals go to :data:`SIGNALS` (and, once
the command has ended, are blocked: :func:`block_at_shutdown`), never to Python's defaults (a
KeyboardInterrupt raised into an import, a finaliser or the interpreter's shutdown prints a traceback or
"Exception ignored" and exits 130 or goes on; SIGTERM's default kills the process without a word).
:data:`SIGNALS` records each signal; while a command runs (tocabs.cli.main.main arms it) it also raises
KeyboardInterrupt, which the commands and main turn into exit 1 with one line. Inside ``tocabs run`` the
run's own handler (tocabs.analysis.interrupt) takes over and only sets a flag. A signal recorded while
tocabs imports its libraries ends the command as soon as it is armed; one recorded after the command had
completed makes the exit 1 with a line saying so (tocabs.cli.main)."""

from __future__ import annotations

import signal
from types import FrameType

SIGNAL_NUMBERS = (signal.SIGINT, signal.SIGTERM)


class CommandSignals:
    """The handler of both signals: ``came`` lists the signals received; while ``armed`` each also
    raises KeyboardInterrupt."""

    def __init__(self) -> None:
        self.came: list[int] = []
        self.armed = False

    def __call__(self, signum: int, frame: FrameType | None) -> None:
        self.came.append(signum)
        if self.armed:
            raise KeyboardInterrupt

    def install(self) -> dict[int, object]:
        """Handle both signals here; the handlers they had."""
        return {s: signal.signal(s, self) for s in SIGNAL_NUMBERS}


SIGNALS = CommandSignals()


def run() -> None:
    SIGNALS.install()
    from tocabs.cli.main import main  # numba, scipy, xarray...: seconds, during which a signal is recorded

    try:
        main()
    finally:
        block_at_shutdown()


def block_at_shutdown() -> None:
    """Block both signals for the rest of the process, once the command has chosen its exit: the
    interpreter's shutdown gives them their default handlers back, so one sent in its last instants
    killed the process without a word (exit -2 or -15; a hostile test sent right after the summary line
    met it once in four runs). Blocked, such a signal is dropped as the process ends."""
    if hasattr(signal, "pthread_sigmask"):
        signal.pthread_sigmask(signal.SIG_BLOCK, SIGNAL_NUMBERS)
