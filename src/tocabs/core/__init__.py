"""Compiled numerical core: plain arrays in, plain arrays out; no units, no I/O, no plotting.

numba's on-disk cache is checked against each kernel's own source file only, so a kernel whose
callee changed in another module would load stale machine code. The cache therefore lives in a
directory named after a hash of all the core's sources (unless NUMBA_CACHE_DIR is set); caches of
other source versions are removed when a new one is made.
"""

import hashlib
import os
import shutil
from pathlib import Path

import numba


def _cache_dir() -> str:
    digest = hashlib.sha1()
    for source in sorted(Path(__file__).parent.glob("*.py")):
        digest.update(source.read_bytes())
    base = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "tocabs"
    here = base / f"numba-{digest.hexdigest()[:16]}"
    if not here.exists():  # sources changed: caches of other versions are stale
        for old in base.glob("numba-*"):
            shutil.rmtree(old, ignore_errors=True)
    return str(here)


if not os.environ.get("NUMBA_CACHE_DIR"):
    numba.config.CACHE_DIR = _cache_dir()

from tocabs.core import compiling  # noqa: E402, F401  (the "compiling kernels, once" notice)
