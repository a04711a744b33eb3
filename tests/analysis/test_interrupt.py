"""A SIGINT or SIGTERM sent to this process while tocabs.simulate integrates stops the run within the time loop
(status "interrupted", the samples up to then kept), with the flag set from inside the signal handler (the
wake-up page of tocabs.analysis.interrupt) and with the watcher thread used where there is no such page."""

from __future__ import annotations

import os
import signal
import threading
from pathlib import Path

import numpy as np
import pytest

import tocabs
from tocabs.analysis import interrupt
from tocabs.analysis import simulate as simulate_module
from tocabs.analysis.interrupt import Interrupts
from tocabs.analysis.simulate import Run
from tocabs.core.stepper import INTERRUPTED
from tocabs.results import open_result

ROOT = Path(__file__).parents[2]


def _strike_during_the_loop(sig: int) -> tocabs.Result:
    """A run of the towed body far longer than the test, signalled from another thread once its time loop has
    returned a chunk (progress called)."""
    system = tocabs.load_case(ROOT / "examples" / "towed_body.toml")
    tocabs.simulate(system, duration=1.0)  # the kernels loaded before the strike
    sent = threading.Event()

    def progress(t: float, duration: float) -> None:
        if not sent.is_set():
            sent.set()
            threading.Timer(0.05, os.kill, (os.getpid(), sig)).start()

    old = signal.signal(signal.SIGTERM, signal.default_int_handler)
    try:
        return tocabs.simulate(system, duration=20000.0, progress=progress)
    finally:
        signal.signal(signal.SIGTERM, old)


@pytest.mark.parametrize("page", [True, False], ids=["wake-up page", "watcher thread"])
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_signal_in_the_time_loop_interrupts_the_run(monkeypatch, page: bool, sig: int) -> None:
    if not page:
        monkeypatch.setattr(interrupt, "_wakeup_page", lambda: None)
    elif interrupt._wakeup_page() is None:
        pytest.skip("no memory files on this platform")
    before = signal.getsignal(signal.SIGINT)  # (Python's default_int_handler; SIG_IGN in a shell's background job)
    result = _strike_during_the_loop(sig)
    assert result.status.outcome is tocabs.Outcome.INTERRUPTED, result.status
    t = result.dataset.time.values
    assert 0.0 < t[-1] < 20000.0 and np.isfinite(result.dataset.tow_tension.values).all()
    assert signal.getsignal(signal.SIGINT) is before  # the handlers are given back
    assert signal.set_wakeup_fd(-1) == -1


def test_the_page_serves_the_next_run_and_each_keeps_its_flag() -> None:
    """After a signal the outermost keeps its flag (a copy); the next one starts unset, on the same page
    (self-consistency)."""
    if interrupt._wakeup_page() is None:
        pytest.skip("no memory files on this platform")
    with Interrupts() as first:
        signal.raise_signal(signal.SIGINT)
        with Interrupts() as inner:
            assert inner.stopped and inner.flag is first.flag
    assert first.signum == signal.SIGINT and first.flag[0] == signal.SIGINT and inner.signum == signal.SIGINT
    with Interrupts() as second:
        assert not second.stopped and second.flag[0] == 0
        assert np.shares_memory(second.flag, interrupt._wakeup_page()[1])
    assert first.stopped and not second.stopped


@pytest.mark.parametrize("page", [True, False], ids=["wake-up page", "watcher thread"])
def test_the_flag_is_set_while_the_kernel_runs(monkeypatch, page: bool) -> None:
    """One call of the stepper over a whole 2000 s run (some 10 s of computing) returns at the step after a
    SIGINT sent 0.2 s into it: Python's own handler cannot run before the call returns, so only the wake-up
    byte (page or watcher thread) can have set the flag."""
    if not page:
        monkeypatch.setattr(interrupt, "_wakeup_page", lambda: None)
    run = Run(tocabs.load_case(ROOT / "examples" / "towed_body.toml").with_settings(duration=2000.0))
    run.advance_chunk(run.times[:0])  # the kernels loaded first
    with Interrupts() as stop:
        threading.Timer(0.2, os.kill, (os.getpid(), signal.SIGINT)).start()
        code, k, _ = run.advance_chunk(run.times, stop.flag)
    assert code == INTERRUPTED and 0 < k < len(run.times) and stop.signum == signal.SIGINT


def test_a_refused_memory_file_falls_back_to_the_watcher_thread(monkeypatch) -> None:
    """Where os.memfd_create fails (an old kernel, a sandbox), runs use the watcher thread and are not asked to
    make the page again in that process."""
    calls = []

    def refuse(*args):
        calls.append(args)
        raise OSError(38, "Function not implemented")

    monkeypatch.setattr(interrupt, "_PAGE", None)
    monkeypatch.setattr(interrupt.os, "memfd_create", refuse, raising=False)
    for _ in range(2):
        with Interrupts() as stop:
            assert stop._thread is not None and stop._thread.is_alive()
    assert len(calls) == 1 and not stop.stopped  # (monkeypatch gives the process its page back)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_signal_as_the_results_file_is_made_keeps_the_first_output(monkeypatch, tmp_path: Path, sig: int) -> None:
    """A signal while the results file is being created (the last instant before the time loop: its creation
    takes tens of ms, so real strikes land there; CI's hunt met one) stops the run at t = 0 with the first
    output, the state it starts from, in the file and the result; before, the file held no sample at all and
    `tocabs run` said "no results" of a file that existed."""
    made = simulate_module.IncrementalWriter

    def struck(*args, **kwargs):
        writer = made(*args, **kwargs)
        signal.raise_signal(sig)  # (its handler: the run's, which only sets the flag)
        return writer

    monkeypatch.setattr(simulate_module, "IncrementalWriter", struck)
    out = tmp_path / "struck.nc"
    result = tocabs.simulate(tocabs.load_case(ROOT / "examples" / "towed_body.toml"), duration=100.0, output=out)
    assert str(result.status).startswith("interrupted at t=0 s"), result.status
    assert result.dataset.sizes["time"] == 1 and result.saved_until == 0.0
    ds = open_result(out)
    assert ds.attrs["status"] == str(result.status) and ds.time.values.tolist() == [0.0]
    assert np.isfinite(ds.tow_tension.values).all() and float(ds.tow_tension[0]) > 0.0
