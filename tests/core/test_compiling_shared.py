"""Shared kernels (tocabs.core.compiling: ``inner(shared=True)``, ``entry(shared=True)``): a kernel calling
one calls its symbol instead of linking its code, in the process that compiles them and in a later one
that loads both from the on-disk cache (where the shared kernel must be loaded before its caller), and
a cached caller of a shared kernel that changed since stops with a clear error."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

KERNELS = """
import numba
import numpy as np

from tocabs.core.compiling import entry, inner


@inner(shared=True)
def ratio(x, y):
    return x / y  # y == 0: ZeroDivisionError, raised through the caller


@entry(shared=True)
def fill(out, v):
    for i in range(out.shape[0]):
        out[i] = ratio(v, float(i + 1))


@numba.njit(cache=True)
def total(x, y):
    return ratio(x, y) + ratio(2.0 * x, y)


@numba.njit(cache=True)
def filled(n, v):
    out = np.zeros(n)
    fill(out, v)
    return out.sum()
"""

RUN = """
import json
import sys

sys.path.insert(0, sys.argv[1])
import probe_kernels as k

report = {"total": k.total(3.0, 2.0), "total_int": k.total(3, 2), "filled": k.filled(4, 12.0)}
try:
    k.total(1.0, 0.0)
except ZeroDivisionError as e:
    report["error"] = str(e)
names = ("ratio", "fill", "total", "filled")
report["hits"] = {name: sum(getattr(k, name).stats.cache_hits.values()) for name in names}
if len(sys.argv) > 2:  # the fresh process: the callers' LLVM IR
    ir = [k.total.inspect_llvm(sig).splitlines() for sig in k.total.signatures]
    ir.append(k.filled.inspect_llvm(k.filled.signatures[0]).splitlines())
    report["declared"] = [[s for s in lines if s.startswith("declare") and "tocabs.shared." in s] for lines in ir]
    report["defines_ratio"] = [any(s.startswith("define") and "5ratio" in s for s in lines) for lines in ir]
print(json.dumps(report))
"""


def _process(code: str, folder: Path, cache: Path, *extra: str) -> subprocess.CompletedProcess:
    """Python running ``code`` with the arguments folder, *extra and numba's cache in ``cache``."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}
    return subprocess.run([sys.executable, "-c", code, str(folder), *extra], env=env, capture_output=True, text=True)


def _run(folder: Path, cache: Path, *extra: str) -> dict:
    done = _process(RUN, folder, cache, *extra)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_shared_kernel_called_by_symbol_compiled_and_from_the_cache(tmp_path: Path) -> None:
    (tmp_path / "probe_kernels.py").write_text(textwrap.dedent(KERNELS))
    cache = tmp_path / "cache"
    fresh = _run(tmp_path, cache, "ir")
    again = _run(tmp_path, cache)
    for report in (fresh, again):
        assert report["total"] == 3.0 / 2.0 + 6.0 / 2.0
        assert report["total_int"] == 3 / 2 + 6 / 2
        assert report["filled"] == sum(12.0 / (i + 1) for i in range(4))
        assert report["error"] == "division by zero"
    # the callers declare the shared kernel's symbol, one per signature, and hold none of its code
    # (total on ints calls ratio on (int, int) and (float, int); filled calls fill only: ratio is in fill)
    assert [len(d) for d in fresh["declared"]] == [1, 2, 1]
    assert len({line for d in fresh["declared"][:2] for line in d}) == 3  # a symbol per signature
    assert fresh["defines_ratio"] == [False, False, False]
    assert fresh["hits"] == {"ratio": 0, "fill": 0, "total": 0, "filled": 0}
    # the later process loads all from the cache: the callers' loads load ratio and fill first
    assert again["hits"] == {"ratio": 3, "fill": 1, "total": 2, "filled": 1}


STALE_OLD = """
from tocabs.core.compiling import inner


@inner(shared=True)
def fill(out, v):
    out[0] = v
"""

STALE_NEW = """
import numpy as np

from tocabs.core.compiling import inner


@inner(shared=True)
def fill(out, v):
    out[0] = v
    out[1] = 1.0
    return np.ones(3)  # a result its callers ignore: they need no change
"""

STALE_CALLER = """
import numba
import numpy as np

from stale_kernel import fill


@numba.njit(cache=True)
def total(x):
    out = np.zeros(2)
    fill(out, x)
    return out[0] + out[1]
"""

RUN_STALE = "import sys; sys.path.insert(0, sys.argv[1]); import stale_caller; print(stale_caller.total(3.0))"


def test_a_shared_kernel_whose_return_type_changed_does_not_crash_its_cached_caller(tmp_path: Path) -> None:
    """A shared kernel whose return type changes while its callers' sources do not (hostile test).

    numba keys a kernel's cache on its own source file only, so a caller in another file is loaded from the cache
    after the shared kernel it calls changed. With linking (plain ``njit``) the caller kept the old callee's code:
    stale but safe. With ``shared=True`` the cached caller calls the new kernel's symbol; when its return type
    changed (a kernel whose callers ignore its result may start to return one with no change to them), the caller
    called it with the old return type's convention and the process died (SIGSEGV, exit -11, when the symbol was
    keyed by the argument types only). Now the symbol names the return type too, and the shared kernel is checked
    against the one the caller was compiled with before the caller loads: a clear error that says what to do.
    """
    (tmp_path / "stale_kernel.py").write_text(textwrap.dedent(STALE_OLD))
    (tmp_path / "stale_caller.py").write_text(textwrap.dedent(STALE_CALLER))
    cache = tmp_path / "cache"
    first = _process(RUN_STALE, tmp_path, cache)
    assert first.returncode == 0, first.stderr
    assert float(first.stdout.split()[-1]) == 3.0
    time.sleep(1.1)  # a later modification time: numba's index of stale_kernel is stale, stale_caller's is not
    (tmp_path / "stale_kernel.py").write_text(textwrap.dedent(STALE_NEW))
    again = _process(RUN_STALE, tmp_path, cache)
    assert again.returncode == 1, f"exit {again.returncode} (a negative code: killed by a signal)\n{again.stderr}"
    assert "StaleKernelCache" in again.stderr and "stale_kernel.fill" in again.stderr
    assert "returning none; it now returns array(float64, 1d, C)): delete the cache and run again" in again.stderr
    assert str(cache) in again.stderr
