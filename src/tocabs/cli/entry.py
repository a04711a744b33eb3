"""The console entry point: an interrupt while tocabs starts (importing numba, scipy, xarray) exits 1
with one line instead of a traceback; then tocabs.cli.main.main runs the command."""

from __future__ import annotations

import sys


def run() -> None:
    try:
        from tocabs.cli.main import main
    except KeyboardInterrupt:
        sys.stderr.write("error: interrupted while tocabs was starting; nothing was written\n")
        sys.exit(1)
    main()
