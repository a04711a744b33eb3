"""Shared kernels (tocabs.core.compiling: ``inner(shared=True)``, ``entry(shared=True)``): a kernel calling
one calls its symbol instead of linking its code, in the process that compiles them and in a later one
that loads both from the on-disk cache (where the shared kernel must be loaded before its caller)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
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


def _run(folder: Path, cache: Path, *extra: str) -> dict:
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}
    done = subprocess.run([sys.executable, "-c", RUN, str(folder), *extra], env=env, capture_output=True, text=True)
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
