"""The console entry point: an interrupt while tocabs starts (importing numba, scipy, xarray) exits 1
with one line instead of a traceback; then tocabs.cli.main.main runs the command.

While the imports run, Ctrl-C and SIGTERM only record that they came: raised as KeyboardInterrupt
they could land in a finaliser or an import hook, where Python prints "Exception ignored" and goes
on as if nothing had happened.
"""

from __future__ import annotations

import signal
import sys

SIGNALS = (signal.SIGINT, signal.SIGTERM)


def run() -> None:
    came: list[int] = []
    old = {s: signal.signal(s, lambda signum, frame: came.append(signum)) for s in SIGNALS}
    try:
        from tocabs.cli.main import main
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)
    if came:
        sys.stderr.write("error: interrupted while tocabs was starting; nothing was written\n")
        sys.exit(1)
    main()
