"""Interrupts that always stop a run: while :class:`Interrupts` is active, Ctrl-C (SIGINT) and SIGTERM
raise nothing; they set a flag that the compiled stepper reads at every step
(tocabs.core.stepper.advance, its ``stop`` argument) and that the run loop reads between chunks.

The stepper runs without the interpreter lock, and Python runs its signal handlers only between
bytecodes of the main thread, so the signal's wake-up byte (signal.set_wakeup_fd) is read by a small
watcher thread, which sets the flag at once. Outside the main thread nothing is installed (the flag
then stays 0).
"""

from __future__ import annotations

import signal
import socket
import threading

import numpy as np

SIGNALS = (signal.SIGINT, signal.SIGTERM)


class Interrupts:
    """A context manager; ``flag`` (1,) int64 is nonzero once a signal came, ``signum`` says which."""

    def __init__(self) -> None:
        self.flag = np.zeros(1, np.int64)
        self.signum: int | None = None
        self._old: dict[int, object] = {}
        self._thread: threading.Thread | None = None

    @property
    def stopped(self) -> bool:
        return self.signum is not None or bool(self.flag[0])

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
        self._r, self._w = socket.socketpair()
        self._w.setblocking(False)
        self._old = {s: signal.signal(s, self._handler) for s in SIGNALS}
        self._old_fd = signal.set_wakeup_fd(self._w.fileno(), warn_on_full_buffer=False)
        self._thread = threading.Thread(target=self._watch, args=(self._r,), daemon=True, name="tocabs-interrupts")
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        if self._thread is None:
            return
        signal.set_wakeup_fd(self._old_fd)
        for s, old in self._old.items():
            signal.signal(s, old)
        self._w.close()
        self._thread.join()
        self._r.close()
        self._thread = None
        if self.signum is None and self.flag[0]:
            self.signum = int(self.flag[0])
