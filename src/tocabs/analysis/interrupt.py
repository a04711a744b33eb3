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
bytecodes of the main thread, so the flag is set at once by the signal's wake-up byte, which
Python's C-level handler writes to the file given to signal.set_wakeup_fd: where the platform has
memory files (os.memfd_create, Linux), that file is one page mapped into memory, and the flag lives
at its start (offset 0, where the first byte goes), so the byte is the flag, set inside the signal
handler itself; elsewhere a small watcher thread per run reads the byte from a socket and sets the
flag. The page is made once per process (again in a forked child, whose inherited one is its
parent's): a thread started and joined per run cost some 0.1-0.35 ms of CPU time, the page 0.01 ms.
Outside the main thread nothing is installed (the flag then stays 0). Entering while another
:class:`Interrupts` is active shares its flag; on leaving, the outermost keeps a copy of its flag
(the page is the next run's).

Python writes the wake-up byte of every signal that has a Python handler (SIGALRM, SIGCHLD, SIGUSR1, those of
asyncio's loop.add_signal_handler), so the stepper also returns at one of those; only SIGINT and SIGTERM stop
the run: :attr:`Interrupts.stopped` clears the flag of the others and passes their bytes on to the wake-up file
that was set before (asyncio's reads them there to call its handlers), and the run goes on.
"""

from __future__ import annotations

import mmap
import os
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
        self._installed = False
        self._outer: Interrupts | None = None

    @property
    def stopped(self) -> bool:
        """Whether SIGINT or SIGTERM came (the flag of other signals is cleared here: :meth:`_pass_on`; asked
        from another thread, as raise_if_interrupted may be, only Python's handler answers, which runs in the
        main thread)."""
        if self._outer is not None:
            return self._outer.stopped
        if self.signum is not None:
            return True
        if not self._installed or self._thread is not None:  # (the flag is set by SIGNALS alone)
            return bool(self.flag[0])
        # the page: what its bytes held decides, the flag read once; a byte that lands after this read or after
        # the pass-on (signals unblocked again) sets the flag anew and is sorted at the next ask (a SIGUSR1 storm,
        # every 200 us, was read as a stop)
        if not self.flag[0] or threading.current_thread() is not threading.main_thread():
            return False
        return self._pass_on() is not None or self.signum is not None

    def raise_if_stopped(self) -> None:
        """Raise KeyboardInterrupt if a signal came (for the points before and after the time loop)."""
        if self.stopped:
            raise KeyboardInterrupt

    def _handler(self, signum: int, frame: object) -> None:
        self.signum = signum
        self.flag[0] = signum

    def _pass_on(self) -> int | None:
        """Sort the wake-up bytes on the page (signals blocked meanwhile, so that none comes between reading and
        clearing): the first of SIGNALS among them (the flag left set), else None, their bytes written to the
        wake-up file before ours and the flag cleared."""
        fd = self._fd
        mask = signal.pthread_sigmask(signal.SIG_BLOCK, signal.valid_signals())
        try:
            came = os.pread(fd, os.lseek(fd, 0, os.SEEK_CUR), 0)
            ours = next((b for b in came if b in SIGNALS), None)
            if ours is None:
                os.lseek(fd, 0, os.SEEK_SET)
                self.flag[0] = 0
                self._forward(came)
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, mask)
        return ours

    def _forward(self, came: bytes) -> None:
        """Write the wake-up bytes of signals other than SIGNALS to the wake-up file set before ours."""
        others = bytes(b for b in came if b not in SIGNALS)
        if others and self._old_fd >= 0:
            try:
                os.write(self._old_fd, others)
            except OSError:  # (full or closed: as Python's own handler, nothing more to do)
                pass

    def _watch(self, sock: socket.socket) -> None:
        while True:
            try:
                data = sock.recv(64)
            except OSError:
                return
            if not data:
                return
            ours = next((b for b in data if b in SIGNALS), None)
            if ours is not None:
                self.flag[0] = ours
            self._forward(data)

    def __enter__(self) -> Interrupts:
        if threading.current_thread() is not threading.main_thread():
            return self
        if Interrupts._active is not None:
            self._outer = Interrupts._active
            self.flag = self._outer.flag
            return self
        page = _wakeup_page()
        if page is not None:
            fd, self.flag = page
            self._fd = fd
            self.flag[0] = 0
            os.lseek(fd, 0, os.SEEK_SET)  # the next signal's byte goes into the flag
        else:
            self._r, self._w = socket.socketpair()
            self._w.setblocking(False)
            fd = self._w.fileno()
        self._old = {s: signal.signal(s, self._handler) for s in SIGNALS}
        self._old_fd = signal.set_wakeup_fd(fd, warn_on_full_buffer=False)
        if page is None:
            self._thread = threading.Thread(target=self._watch, args=(self._r,), daemon=True, name="tocabs-interrupts")
            self._thread.start()
        self._installed = True
        Interrupts._active = self
        return self

    def __exit__(self, *exc: object) -> None:
        if self._outer is not None:
            self.signum = self._outer.signum
            return
        if not self._installed:
            return
        self._installed = False
        Interrupts._active = None
        signal.set_wakeup_fd(self._old_fd)  # first: no byte reaches the page after the pass-on (a SIGUSR1 there
        ours = self._pass_on() if self._thread is None and self.flag[0] else None  # was taken for our signum)
        for s, old in self._old.items():
            signal.signal(s, old)  # (signal.signal first runs the handlers of signals that came)
        if self._thread is not None:
            self._w.close()
            self._thread.join()
            self._r.close()
            self._thread = None
        self.flag = self.flag.copy()  # (the page is the next run's)
        if self.signum is None and self.flag[0]:
            self.signum = ours or int(self.flag[0])  # the signal's number: its wake-up byte


def _leave_in_child() -> None:
    """In a child forked during a run (a process of a progress callback or a controller, a multiprocessing
    worker): the handlers and wake-up file from before the run and a flag of its own, so that a signal to the
    child (Pool.terminate's SIGTERM) does not stop the parent's run through the page (a shared mapping of a
    shared file) or the watcher's socket, as it did ("interrupted at t=0 s")."""
    active = Interrupts._active
    if active is None:
        return
    Interrupts._active = None
    active._installed = False
    active._thread = None  # (not in the child)
    signal.set_wakeup_fd(active._old_fd)
    for s, old in active._old.items():
        signal.signal(s, old)
    active.flag = active.flag.copy()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_leave_in_child)


# (process id, memory file, flag (1,) int64 on its page, the file's (device, inode))
_PAGE: tuple[int, int, np.ndarray | None, tuple[int, int] | None] | None = None


def _still(fd: int, identity: tuple[int, int] | None) -> bool:
    """Whether the descriptor fd still names the file of (device, inode) ``identity``."""
    try:
        st = os.fstat(fd)
    except OSError:
        return False
    return (st.st_dev, st.st_ino) == identity


def _wakeup_page() -> tuple[int, np.ndarray] | None:
    """(file descriptor, flag) of this process's wake-up page: a memory file of one page, non-blocking as
    signal.set_wakeup_fd needs, mapped into memory, the flag (1,) int64 at its start; None where the platform
    has no memory files (os.memfd_create) or refuses one (then not asked again in this process)."""
    global _PAGE
    if not hasattr(os, "memfd_create"):
        return None
    if _PAGE is not None and _PAGE[2] is not None and not _still(_PAGE[1], _PAGE[3]):
        # its file closed by another (a daemon's close-all; before, every later run failed: EBADF, or ValueError
        # where the number named a file of the user's since): a new page, and that number left alone
        _PAGE = None
    if _PAGE is None or _PAGE[0] != os.getpid():
        if _PAGE is not None and _PAGE[1] >= 0:  # a forked child: the inherited file is the parent's (shared)
            os.close(_PAGE[1])
        fd = -1
        try:
            fd = os.memfd_create("tocabs-interrupts", os.MFD_CLOEXEC)
            os.ftruncate(fd, mmap.PAGESIZE)  # (a mapping past the file's end would fault)
            os.set_blocking(fd, False)
            st = os.fstat(fd)
            _PAGE = os.getpid(), fd, np.frombuffer(mmap.mmap(fd, mmap.PAGESIZE), np.int64, 1), (st.st_dev, st.st_ino)
        except OSError:  # (a kernel without memfd, a sandbox that forbids it): the watcher thread
            if fd >= 0:
                os.close(fd)
            _PAGE = os.getpid(), -1, None, None
    flag = _PAGE[2]
    return None if flag is None else (_PAGE[1], flag)


def raise_if_interrupted() -> None:
    """Raise KeyboardInterrupt if a signal came while an :class:`Interrupts` is active (long Python
    loops outside the time loop, such as the steady state's Newton iterations, call this)."""
    active = Interrupts._active
    if active is not None:
        active.raise_if_stopped()
