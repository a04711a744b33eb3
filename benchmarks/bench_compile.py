"""First-run cost of ``tocabs demo``: CPU time of a fresh run, and the compile time of each kernel.

Run: python benchmarks/bench_compile.py [--keep DIR]      (nothing here is a unit test)

Runs ``tocabs demo`` in this process with an empty numba cache (a temporary NUMBA_CACHE_DIR, or DIR
with --keep), so every kernel it needs compiles, and prints the process's CPU time (time.process_time:
on a loaded machine CPU time, not wall time, is the figure to compare), the part spent compiling,
and each kernel's compile time from numba's ``numba:compile`` events: exclusive (less the kernels it
compiled on the way) and inclusive, with the number of signatures it compiled, and the folder of the
demo's files (to compare two versions' results). A kernel another one inlines
(tocabs.core.compiling.inlined) compiles inside its caller and has no row. Then where the compiling
went, by phase (exclusive CPU s): numba's front end by compiler pass (type inference, inlining, IR
rewrites, lowering to LLVM IR), LLVM's IR parsing, function and module optimisation and code
generation, and the cache's reads and writes.
"""

from __future__ import annotations

import collections
import functools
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
        self.count: dict[str, int] = collections.defaultdict(int)

    def on_start(self, ev: event.Event) -> None:
        func = getattr((ev.data or {}).get("dispatcher"), "py_func", None)
        name = f"{getattr(func, '__module__', '?')}.{getattr(func, '__qualname__', '?')}"
        self.stack.append([name, time.process_time(), 0.0])
        self.count[name] += 1

    def on_end(self, ev: event.Event) -> None:
        name, start, nested = self.stack.pop()
        spent = time.process_time() - start
        self.inclusive[name] += spent
        self.exclusive[name] += spent - nested
        if self.stack:
            self.stack[-1][2] += spent


class _Phases:
    """Exclusive CPU seconds of the compiler's phases: wrapped numba and llvmlite functions, nested
    ones subtracted from the one that called them."""

    def __init__(self) -> None:
        self.stack: list[list] = []
        self.exclusive: dict[str, float] = collections.defaultdict(float)

    def wrap(self, owner, attr: str, phase) -> None:
        old = getattr(owner, attr)

        @functools.wraps(old)
        def timed(*args, **kwargs):
            name = phase(*args) if callable(phase) else phase
            self.stack.append([time.process_time(), 0.0])
            try:
                return old(*args, **kwargs)
            finally:
                start, nested = self.stack.pop()
                spent = time.process_time() - start
                self.exclusive[name] += spent - nested
                if self.stack:
                    self.stack[-1][1] += spent

        setattr(owner, attr, timed)

    def install(self) -> None:
        import llvmlite.binding as ll
        from numba.core import caching, codegen, compiler_machinery

        self.wrap(compiler_machinery.PassManager, "_runPass", lambda pm, i, pss, st: f"numba pass {pss.name()}")
        self.wrap(ll, "parse_assembly", "LLVM IR parse")
        self.wrap(codegen.CPUCodeLibrary, "_optimize_functions", "LLVM function passes")
        self.wrap(codegen.CPUCodeLibrary, "_optimize_final_module", "LLVM module passes")
        self.wrap(codegen.CPUCodeLibrary, "finalize", "LLVM linking and the rest of finalize")
        self.wrap(codegen.JITCodeLibrary, "_finalize_specific", "LLVM code generation")
        self.wrap(caching.Cache, "save_overload", "cache write")
        self.wrap(caching.Cache, "load_overload", "cache read")


def main() -> None:
    recorder = _Recorder()
    event.register("numba:compile", recorder)
    phases = _Phases()
    phases.install()
    cpu0, wall0 = time.process_time(), time.perf_counter()
    from tocabs.cli.main import app

    out = tempfile.mkdtemp(prefix="tocabs-demo-")
    app(["demo", "-q", "-o", out], standalone_mode=False)
    cpu, wall = time.process_time() - cpu0, time.perf_counter() - wall0
    compiling = sum(recorder.exclusive.values())
    cache = "the cache in " + KEEP if KEEP else "an empty cache"
    print(f"tocabs demo with {cache}: {cpu:.1f} s CPU ({wall:.1f} s wall), {compiling:.1f} s CPU of it compiling")
    print(f"its files: {out}")
    print(f"{'exclusive s':>12} {'inclusive s':>12} {'signatures':>10}  kernel")
    for name in sorted(recorder.exclusive, key=recorder.exclusive.get, reverse=True):
        if recorder.exclusive[name] >= 0.5:
            row = f"{recorder.exclusive[name]:12.1f} {recorder.inclusive[name]:12.1f} {recorder.count[name]:10d}"
            print(f"{row}  {name}")
    print(f"{'exclusive s':>12}  phase")
    for name in sorted(phases.exclusive, key=phases.exclusive.get, reverse=True):
        if phases.exclusive[name] >= 0.5:
            print(f"{phases.exclusive[name]:12.1f}  {name}")


if __name__ == "__main__":
    main()
