"""Interrupts that always stop a run: while :class:`Interrupts` is active, Ctrl-C (SIGINT) and SIGTERM
raise nothing; they set a flag that the compiled stepper reads at every step
(tocabs.core.stepper.advance, its ``stop`` argument) and that Python code reads at fixed points
(:meth:`Interrupts.raise_if_stopped`, the run loop between chunks).

Why a flag and not KeyboardInterrupt: Python raises KeyboardInterrupt wherever the main thread happens
to be, and when that is a finaliser (``__del__``, a weakref callback, the garbage collector) the
exception is printed as "Exception ignored" and dropped, and the run goes on as if no signal had come.
Inside :func:`tocabs.simulate` a signal is therefore never an exception: it is raised again as
KeyboardInterrupt only at the points that check the flag.

The stepper runs without the interpreter lock, and Python runs its signal handlers only between
bytecodes of the main thread, so the signal's wake-up byte (signal.set_wakeup_fd) is read by a small
watcher thread, which sets the flag at once. Outside the main thread nothing is installed (the flag
then stays 0). Entering while another :class:`Interrupts` is active shares its flag.
"""

from __future__ import annotations

import signal
import socket
import threading

import numpy as np

SIGNALS = (signal.SIGINT, signal.SIGTERM)


class Interrupts:
    """A context manager; ``flag`` (1,) int64 is nonzero once a signal came, ``signum`` says which."""

    _active: Interrupts | None = None  # the outermost one entered in the main thread

    def __init__(self) -> None:
        self.flag = np.zeros(1, np.int64)
        self.signum: int | None = None
        self._old: dict[int, object] = {}
        self._thread: threading.Thread | None = None
        self._outer: Interrupts | None = None

    @property
    def stopped(self) -> bool:
        return self.signum is not None or bool(self.flag[0])

    def raise_if_stopped(self) -> None:
        """Raise KeyboardInterrupt if a signal came (for the points before and after the time loop)."""
        if self.stopped:
            raise KeyboardInterrupt

    def _handler(self, signum: int, frame: object) -> None:
        self.signum = signum
        self.flag[0] = signum

    def _watch(self, sock: socket.socket) -> None:
        while True:
            try:
                data = sock.recv(64)
            except OSError:
                return
            if not data:
                return
            self.flag[0] = data[0] or 1

    def __enter__(self) -> Interrupts:
        if threading.current_thread() is not threading.main_thread():
            return self
        if Interrupts._active is not None:
            self._outer = Interrupts._active
            self.flag = self._outer.flag
            return self
        self._r, self._w = socket.socketpair()
        self._w.setblocking(False)
        self._old = {s: signal.signal(s, self._handler) for s in SIGNALS}
        self._old_fd = signal.set_wakeup_fd(self._w.fileno(), warn_on_full_buffer=False)
        self._thread = threading.Thread(target=self._watch, args=(self._r,), daemon=True, name="tocabs-interrupts")
        self._thread.start()
        Interrupts._active = self
        return self

    def __exit__(self, *exc: object) -> None:
        if self._outer is not None:
            self.signum = self._outer.signum
            return
        if self._thread is None:
            return
        Interrupts._active = None
        signal.set_wakeup_fd(self._old_fd)
        for s, old in self._old.items():
            signal.signal(s, old)
        self._w.close()
        self._thread.join()
        self._r.close()
        self._thread = None
        if self.signum is None and self.flag[0]:
            self.signum = int(self.flag[0])


def raise_if_interrupted() -> None:
    """Raise KeyboardInterrupt if a signal came while an :class:`Interrupts` is active (long Python
    loops outside the time loop, such as the steady state's Newton iterations, call this)."""
    active = Interrupts._active
    if active is not None:
        active.raise_if_stopped()
