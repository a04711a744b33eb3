"""Only SIGINT and SIGTERM stop a run (tocabs.analysis.interrupt): Python writes the wake-up byte of every signal
that has a Python handler, so a SIGUSR1, SIGALRM or SIGCHLD handled elsewhere also sets the stepper's flag on the
wake-up page; before the fix such a signal ended the run as "interrupted ... stopped by a signal (Ctrl-C: SIGINT,
or SIGTERM)" (raised KeyboardInterrupt before the time loop), and its byte never reached the wake-up file set
before the run (asyncio's loop.add_signal_handler never called its callback)."""

from __future__ import annotations

import asyncio
import os
import select
import signal
import socket
import threading
from pathlib import Path

import numpy as np
import pytest

import tocabs
from tocabs.analysis import interrupt
from tocabs.analysis.interrupt import Interrupts

ROOT = Path(__file__).parents[2]
MODES = pytest.mark.parametrize("page", [True, False], ids=["wake-up page", "watcher thread"])


@pytest.fixture
def usr1():
    """SIGUSR1 handled in Python (its calls listed), the handler given back after."""
    came: list[int] = []
    old = signal.signal(signal.SIGUSR1, lambda signum, frame: came.append(signum))
    yield came
    signal.signal(signal.SIGUSR1, old)


def _mode(monkeypatch, page: bool) -> None:
    if not page:
        monkeypatch.setattr(interrupt, "_wakeup_page", lambda: None)
    elif interrupt._wakeup_page() is None:
        pytest.skip("no memory files on this platform")


@MODES
def test_another_signal_does_not_stop_and_reaches_the_wakeup_file_before(monkeypatch, usr1, page: bool) -> None:
    _mode(monkeypatch, page)
    before, reader = socket.socketpair()
    before.setblocking(False)
    old_fd = signal.set_wakeup_fd(before.fileno())
    try:
        with Interrupts() as stop:
            signal.raise_signal(signal.SIGUSR1)
            assert not stop.stopped and stop.flag[0] == 0
            stop.raise_if_stopped()  # (raised KeyboardInterrupt)
            signal.raise_signal(signal.SIGINT)
            assert stop.stopped
        assert stop.signum == signal.SIGINT and usr1 == [signal.SIGUSR1]
        assert signal.set_wakeup_fd(old_fd) == before.fileno()  # ours given back
        assert select.select([reader], [], [], 5.0)[0]
        assert reader.recv(64) == bytes([signal.SIGUSR1])  # passed on; SIGINT was ours
    finally:
        before.close()
        reader.close()


def _towed_body() -> tocabs.System:
    system = tocabs.load_case(ROOT / "examples" / "towed_body.toml")
    tocabs.simulate(system, duration=1.0)  # the kernels loaded before the signals
    return system


def _signal_soon(sig: int):
    """A progress callback that sends ``sig`` to this process 0.05 s after the first chunk, once."""
    sent = threading.Event()

    def progress(t: float, duration: float) -> None:
        if not sent.is_set():
            sent.set()
            threading.Timer(0.05, os.kill, (os.getpid(), sig)).start()

    return progress, sent


@MODES
def test_a_run_goes_on_through_another_signal(monkeypatch, usr1, page: bool) -> None:
    _mode(monkeypatch, page)
    system = _towed_body()
    progress, _ = _signal_soon(signal.SIGUSR1)
    result = tocabs.simulate(system, duration=150.0, progress=progress)
    assert result.ok, result.status  # (was: interrupted at t=69.6 s: stopped by a signal)
    assert result.dataset.time.values[-1] == 150.0 and usr1 == [signal.SIGUSR1]


def test_asyncio_handlers_get_the_signals_that_come_during_a_run() -> None:
    """tocabs.simulate called in a coroutine: a SIGUSR1 of loop.add_signal_handler that comes during the run
    neither stops it nor is lost to the loop; the loop's wake-up file is given back."""
    system = _towed_body()

    async def main() -> tuple[tocabs.Result, list[str]]:
        loop = asyncio.get_running_loop()
        came: list[str] = []
        loop.add_signal_handler(signal.SIGUSR1, came.append, "usr1")
        try:
            progress, _ = _signal_soon(signal.SIGUSR1)
            result = tocabs.simulate(system, duration=150.0, progress=progress)
            for _ in range(100):  # the loop reads the byte on its next turns
                if came:
                    break
                await asyncio.sleep(0.05)
            return result, came
        finally:
            loop.remove_signal_handler(signal.SIGUSR1)

    result, came = asyncio.run(main())
    assert result.ok, result.status
    assert came == ["usr1"]


def test_another_thread_asking_leaves_the_page_to_the_main_thread(usr1) -> None:
    """raise_if_interrupted may be called from a run in another thread (it reads the main thread's Interrupts):
    there only Python's handler answers (SIGINT and SIGTERM set signum), and the page's bytes wait for the main
    thread, whose signals are the ones to block while they are sorted."""
    if interrupt._wakeup_page() is None:
        pytest.skip("no memory files on this platform")
    with Interrupts() as stop:
        signal.raise_signal(signal.SIGUSR1)
        assert stop.flag[0] == signal.SIGUSR1  # the byte, on the page
        seen = []
        thread = threading.Thread(target=lambda: seen.append((stop.stopped, int(stop.flag[0]))))
        thread.start()
        thread.join()
        assert seen == [(False, signal.SIGUSR1)]
        assert not stop.stopped and stop.flag[0] == 0


@MODES
def test_a_child_forked_during_a_run_does_not_stop_it(monkeypatch, page: bool) -> None:
    """A child forked from a progress callback (a plotting process, a multiprocessing worker) and sent SIGTERM
    (Pool.terminate) dies of it; the parent's run goes on. Before, the child's signal reached the parent's run
    through the shared page or the watcher's socket: "interrupted at t=0 s"."""
    _mode(monkeypatch, page)
    system = _towed_body()
    ended: list[int] = []

    def progress(t: float, duration: float) -> None:
        if not ended:
            pid = os.fork()
            if pid == 0:  # the child
                try:
                    os.kill(os.getpid(), signal.SIGTERM)
                finally:
                    os._exit(0)
            ended.append(os.waitpid(pid, 0)[1])

    old = signal.signal(signal.SIGTERM, signal.SIG_DFL)
    try:
        result = tocabs.simulate(system, duration=20.0, progress=progress)
    finally:
        signal.signal(signal.SIGTERM, old)
    assert result.ok, result.status
    assert os.WIFSIGNALED(ended[0]) and os.WTERMSIG(ended[0]) == signal.SIGTERM  # the child's own default


def test_a_page_whose_file_another_closed_is_made_again(tmp_path: Path) -> None:
    """The page's file closed by another (a daemon's close-all) and its number given to a file of the user's:
    the next run makes a new page, and the user's file is neither moved in, written to nor closed (before:
    OSError EBADF, then ValueError 'the fd must be in non-blocking mode', in every later run)."""
    if interrupt._wakeup_page() is None:
        pytest.skip("no memory files on this platform")
    os.close(interrupt._PAGE[1])
    with open(tmp_path / "user.log", "w+") as user:  # (most likely the page's number)
        user.write("user data")
        user.flush()
        with Interrupts() as stop:
            signal.raise_signal(signal.SIGINT)
        assert stop.signum == signal.SIGINT and stop.flag[0] == signal.SIGINT
        assert user.tell() == len("user data") and (tmp_path / "user.log").read_text() == "user data"
        with Interrupts() as again:
            assert np.shares_memory(again.flag, interrupt._wakeup_page()[1]) and not again.stopped
        os.fstat(user.fileno())  # (still open)


@pytest.mark.parametrize("method", ["dopri5", "ros34pw2"])
def test_a_run_struck_by_other_signals_takes_the_steps_of_an_unstruck_one(usr1, method: str) -> None:
    """SIGUSR1 every 2 ms through a 100 s towed-body run: each one returns the stepper mid-chunk (its flag set),
    and the run goes on from there; the outputs and the step counts are those of the same run with no signal,
    bit for bit. Before, a call resumed with the derivative at the end of the call before (the stepper had not
    kept its first stage on that return) and without the explicit stepper's no-growth-after-a-rejection rule:
    2025 steps where the unstruck run took 2012."""
    system = _towed_body()
    quiet = tocabs.simulate(system, duration=100.0, method=method)
    done = threading.Event()

    def strike() -> None:
        while not done.wait(0.002):
            os.kill(os.getpid(), signal.SIGUSR1)

    striker = threading.Thread(target=strike)
    striker.start()
    try:
        struck = tocabs.simulate(system, duration=100.0, method=method)
    finally:
        done.set()
        striker.join()
    assert struck.ok and len(usr1) >= 20, (struck.status, len(usr1))  # (about 0.3 s of computing: 100+ signals)
    for key in ("n_steps", "n_rejected", "n_rhs"):
        assert struck.stats[key] == quiet.stats[key], (key, struck.stats[key], quiet.stats[key])
    for name, var in quiet.dataset.data_vars.items():
        assert np.array_equal(struck.dataset[name].values, var.values, equal_nan=True), name
