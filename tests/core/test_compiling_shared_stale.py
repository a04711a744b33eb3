"""A shared kernel whose return type changes while its callers' sources do not (hostile test).

numba keys a kernel's cache on its own source file only, so a caller in another file is loaded from the cache
after the shared kernel it calls changed. With linking (plain ``njit``) the caller kept the old callee's code:
stale but safe. With ``shared=True`` the cached caller calls the new kernel's symbol; when its return type
changed (a kernel whose callers ignore its result may start to return one with no change to them), the caller
called it with the old return type's convention and the process died (SIGSEGV, exit -11, when the symbol was
keyed by the argument types only). Now the symbol names the return type too, and the shared kernel is checked
against the one the caller was compiled with before the caller loads: a clear error that says what to do.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

OLD = """
from tocabs.core.compiling import inner


@inner(shared=True)
def fill(out, v):
    out[0] = v
"""

NEW = """
import numpy as np

from tocabs.core.compiling import inner


@inner(shared=True)
def fill(out, v):
    out[0] = v
    out[1] = 1.0
    return np.ones(3)  # a result its callers ignore: they need no change
"""

CALLER = """
import numba
import numpy as np

from stale_kernel import fill


@numba.njit(cache=True)
def total(x):
    out = np.zeros(2)
    fill(out, x)
    return out[0] + out[1]
"""

RUN = "import sys; sys.path.insert(0, sys.argv[1]); import stale_caller; print(stale_caller.total(3.0))"


def _run(folder: Path, cache: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}
    return subprocess.run([sys.executable, "-c", RUN, str(folder)], env=env, capture_output=True, text=True)


def test_a_shared_kernel_whose_return_type_changed_does_not_crash_its_cached_caller(tmp_path: Path) -> None:
    (tmp_path / "stale_kernel.py").write_text(textwrap.dedent(OLD))
    (tmp_path / "stale_caller.py").write_text(textwrap.dedent(CALLER))
    cache = tmp_path / "cache"
    first = _run(tmp_path, cache)
    assert first.returncode == 0, first.stderr
    assert float(first.stdout.split()[-1]) == 3.0
    time.sleep(1.1)  # a later modification time: numba's index of stale_kernel is stale, stale_caller's is not
    (tmp_path / "stale_kernel.py").write_text(textwrap.dedent(NEW))
    again = _run(tmp_path, cache)
    assert again.returncode == 1, f"exit {again.returncode} (a negative code: killed by a signal)\n{again.stderr}"
    assert "StaleKernelCache" in again.stderr and "stale_kernel.fill" in again.stderr
    assert "returning none; it now returns array(float64, 1d, C)): delete the cache and run again" in again.stderr
    assert str(cache) in again.stderr
