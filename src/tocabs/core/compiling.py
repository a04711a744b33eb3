"""One line on the ``tocabs`` logger when numba compiles tocabs' kernels for longer than a second.

The first run after an install (or after the core's sources changed) compiles the kernels, a few
minutes with nothing else to show (a fresh ``tocabs demo``: 310 s of CPU, 301 s of it compiling, on a
loaded 2-core machine; benchmarks/bench_compile.py); later runs load them from the on-disk cache.
numba announces each compilation that the cache could not serve as a ``numba:compile`` event (a cache
hit sends none), so a listener starts a one-second timer at the first such event of a tocabs kernel
and, if compiling still goes on when it fires, logs "compiling kernels, once ..." at WARNING (the CLI prints it; ``-q``
hides it). The line is logged at most once per process.

:func:`inner` compiles a kernel that only other kernels call. numba gives every kernel a Python entry
that unboxes its arguments, and for the Arrays and Work records (some 110 arrays) that entry is most of
a small kernel's compile time (about 5 s of 6 s for a ten-line loop over the anchors); an inner kernel
has none, and calling it from Python raises TypeError instead of crashing. :func:`inlined` is an inner
kernel whose body numba inlines into each caller: a kernel that calls the right-hand side
(tocabs.core.rhs.evaluate) links evaluate's code into its own and optimises and emits it again (10-20 s),
so the helpers between evaluate and the steppers are inlined rather than kernels of their own.
"""

from __future__ import annotations

import logging
import threading

from numba.core import event
from numba.core.registry import CPUDispatcher

log = logging.getLogger("tocabs")
DELAY = 1.0  # s of compiling before the line is logged
MESSAGE = "compiling kernels, once (a few minutes on a fresh install; later runs load them from the cache)"


class _Notice(event.Listener):
    """Counts nested compilations of tocabs kernels; logs MESSAGE once if one lasts DELAY."""

    def __init__(self) -> None:
        self.depth = 0
        self.timer: threading.Timer | None = None
        self.done = False

    def _fire(self) -> None:
        if self.depth > 0 and not self.done:
            self.done = True
            log.warning(MESSAGE)

    def on_start(self, ev: event.Event) -> None:
        if self.done or not _ours(ev):
            return
        self.depth += 1
        if self.depth == 1:
            self.timer = threading.Timer(DELAY, self._fire)
            self.timer.daemon = True
            self.timer.start()

    def on_end(self, ev: event.Event) -> None:
        if self.done or not _ours(ev) or self.depth == 0:
            return
        self.depth -= 1
        if self.depth == 0 and self.timer is not None:
            self.timer.cancel()


def _ours(ev: event.Event) -> bool:
    dispatcher = (ev.data or {}).get("dispatcher")
    module = getattr(getattr(dispatcher, "py_func", None), "__module__", "") or ""
    return module.startswith("tocabs.")


NOTICE = _Notice()
event.register("numba:compile", NOTICE)


class _InnerDispatcher(CPUDispatcher):
    """A kernel compiled without a Python entry: only compiled kernels call it."""

    def __call__(self, *args, **kwargs):
        raise TypeError(f"{self.py_func.__qualname__} is called only from compiled kernels (it has no Python entry)")


def inner(func, inline: str = "never"):
    """``func`` as an inner kernel: like ``njit(cache=True)``, without a Python entry (module docstring)."""
    # _nrt set: an inner kernel keeps its reference counts when a kernel compiled without them
    # (tocabs.core.rhs.evaluate) calls it, as numba would otherwise compile it like its caller
    options = {"nopython": True, "no_cpython_wrapper": True, "no_cfunc_wrapper": True, "inline": inline, "_nrt": True}
    dispatcher = _InnerDispatcher(func, targetoptions=options)
    dispatcher.enable_caching()
    return dispatcher


def inlined(func):
    """``func`` as an inner kernel that numba inlines into each kernel calling it (module docstring)."""
    return inner(func, inline="always")
