"""First-run cost of ``tocabs demo``: CPU time of a fresh run, and the compile time of each kernel.

Run: python benchmarks/bench_compile.py [--keep DIR]      (nothing here is a unit test)

Runs ``tocabs demo`` in this process with an empty numba cache (a temporary NUMBA_CACHE_DIR, or DIR
with --keep), so every kernel it needs compiles, and prints the process's CPU time (time.process_time:
on a loaded machine CPU time, not wall time, is the figure to compare), the part spent compiling,
and each kernel's compile time from numba's ``numba:compile`` events: exclusive (less the kernels it
compiled on the way) and inclusive, and the folder of the demo's files (to compare two versions'
results). A kernel another one inlines (tocabs.core.compiling.inlined) compiles inside its caller and
has no row.
"""

from __future__ import annotations

import collections
import os
import sys
import tempfile
import time

KEEP = sys.argv[sys.argv.index("--keep") + 1] if "--keep" in sys.argv else None
os.environ["NUMBA_CACHE_DIR"] = KEEP or tempfile.mkdtemp(prefix="tocabs-numba-")

from numba.core import event  # noqa: E402  (after NUMBA_CACHE_DIR is set)


class _Recorder(event.Listener):
    """Exclusive and inclusive CPU seconds of each compiled dispatcher, by qualified name."""

    def __init__(self) -> None:
        self.stack: list[list] = []
        self.exclusive: dict[str, float] = collections.defaultdict(float)
        self.inclusive: dict[str, float] = collections.defaultdict(float)

    def on_start(self, ev: event.Event) -> None:
        func = getattr((ev.data or {}).get("dispatcher"), "py_func", None)
        name = f"{getattr(func, '__module__', '?')}.{getattr(func, '__qualname__', '?')}"
        self.stack.append([name, time.process_time(), 0.0])

    def on_end(self, ev: event.Event) -> None:
        name, start, nested = self.stack.pop()
        spent = time.process_time() - start
        self.inclusive[name] += spent
        self.exclusive[name] += spent - nested
        if self.stack:
            self.stack[-1][2] += spent


def main() -> None:
    recorder = _Recorder()
    event.register("numba:compile", recorder)
    cpu0, wall0 = time.process_time(), time.perf_counter()
    from tocabs.cli.main import app

    out = tempfile.mkdtemp(prefix="tocabs-demo-")
    app(["demo", "-q", "-o", out], standalone_mode=False)
    cpu, wall = time.process_time() - cpu0, time.perf_counter() - wall0
    compiling = sum(recorder.exclusive.values())
    cache = "the cache in " + KEEP if KEEP else "an empty cache"
    print(f"tocabs demo with {cache}: {cpu:.1f} s CPU ({wall:.1f} s wall), {compiling:.1f} s CPU of it compiling")
    print(f"its files: {out}")
    print(f"{'exclusive s':>12} {'inclusive s':>12}  kernel")
    for name in sorted(recorder.exclusive, key=recorder.exclusive.get, reverse=True):
        if recorder.exclusive[name] >= 0.5:
            print(f"{recorder.exclusive[name]:12.1f} {recorder.inclusive[name]:12.1f}  {name}")


if __name__ == "__main__":
    main()
