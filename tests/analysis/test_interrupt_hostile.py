"""The stepper's returns at the flag (another signal than SIGINT or SIGTERM: the run goes on with the next call)
leave the run as it would have been, placed deterministically: the stepper's stop flag is aliased to a counter
of a private statistics record (a float64 that turns nonzero as the kernel counts), so the stepper returns
INTERRUPTED at its first check after the counter moves, as if a SIGUSR1 had landed there, and the run loop goes
on (no SIGINT). Self-consistency: struck and unstruck runs are compared, bit for bit and status for status."""

from __future__ import annotations

import math
import signal
from pathlib import Path

import numpy as np
import pytest

import tocabs
import tocabs.analysis.simulate as simulate_module
from tocabs.analysis import interrupt
from tocabs.analysis.actuators import Actuators
from tocabs.analysis.interrupt import Interrupts
from tocabs.control import Controller
from tocabs.core.layout import STAT_DRIFT, STAT_REJECTED, STAT_RHS, STAT_STEPS
from tocabs.core.stepper import INTERRUPTED

ROOT = Path(__file__).parents[2]


def _struck_after(monkeypatch: pytest.MonkeyPatch, counter: int) -> list[int]:
    """Make every later run's stepper return INTERRUPTED at its first check after stats[counter] moves (a
    rejection: STAT_REJECTED; any try: STAT_RHS); returns the list the strikes are counted in."""
    real = simulate_module.select_stepper
    strikes: list[int] = []

    def select(*args):
        stepper, method = real(*args)

        def struck(t, y, h, t_out, stops, meth, m, dr, wk, out, stats, stop, t_event, mem):
            own = np.zeros_like(stats)
            own[STAT_DRIFT] = stats[STAT_DRIFT]
            flag = own.view(np.int64)[counter : counter + 1]  # nonzero once the kernel counts one
            code, t, h, k = stepper(t, y, h, t_out, stops, meth, m, dr, wk, out, own, flag, t_event, mem)
            for i in (STAT_STEPS, STAT_REJECTED, STAT_RHS):
                stats[i] += own[i]
            stats[STAT_DRIFT] = own[STAT_DRIFT]
            strikes.extend([1] if code == INTERRUPTED else [])
            return code, t, h, k

        return struck, method

    monkeypatch.setattr(simulate_module, "select_stepper", select)
    return strikes


def _assert_same(struck: tocabs.Result, quiet: tocabs.Result) -> None:
    assert str(struck.status) == str(quiet.status)
    for key in ("n_steps", "n_rejected", "n_rhs"):
        assert struck.stats[key] == quiet.stats[key], (key, struck.stats[key], quiet.stats[key])
    for name, var in quiet.dataset.data_vars.items():
        assert np.array_equal(struck.dataset[name].values, var.values, equal_nan=True), name


@pytest.mark.parametrize("method", ["dopri5", "bs32", "ros34pw2"])
def test_a_strike_after_each_rejection_keeps_a_collapse_on_a_non_finite_state(monkeypatch, method: str) -> None:
    """On the paper's autopilot case, a wing deflection of NaN from t = 1 s (planted in the actuators: a
    controller's NaN is refused before, tocabs.control.runtime) makes every try non-finite: the steps shrink until
    they fall below 1e-10 s, and the run fails on a non-finite state. Struck after each rejection, the run failed
    instead with "the step fell below 1e-10 s; the motion is too violent or stiff", a wrong diagnosis: the
    stepper kept that its last try was non-finite in a local (nan_seen) that each call began afresh."""
    system = tocabs.load_case(ROOT / "examples" / "kamman_huston_autopilot.toml")
    start = tocabs.steady_state(system).initial_state
    apply = Actuators.apply

    def planted(self, srf_cmd, k, value, t, period) -> None:
        apply(self, srf_cmd, k, math.nan if t > 1.0 else value, t, period)

    monkeypatch.setattr(Actuators, "apply", planted)

    def run() -> tocabs.Result:
        law = Controller("zero", 0.35, lambda s: {"depressor.wing": 0.0})
        return tocabs.simulate(system, initial=start, method=method, controllers=[law], duration=3.0)

    quiet = run()
    assert "non-finite" in str(quiet.status), quiet.status
    strikes = _struck_after(monkeypatch, STAT_REJECTED)
    struck = run()
    assert len(strikes) >= 10, len(strikes)  # (one per rejection of the collapse)
    _assert_same(struck, quiet)


@pytest.mark.parametrize(
    ("case", "duration", "settings"),
    [
        ("towed_body.toml", 10.0, {"method": "dopri5"}),
        ("towed_body.toml", 10.0, {"method": "bs32"}),
        ("towed_body.toml", 2.0, {"method": "rk4", "step": 0.002}),
        ("towed_body.toml", 10.0, {"method": "ros34pw2"}),
        ("slack_heave.toml", 1.0, {"method": "dopri5"}),
        ("slack_heave.toml", 1.0, {"method": "ros34pw2"}),
    ],
    ids=["dopri5", "bs32", "rk4", "ros34pw2", "slack-dopri5", "slack-ros34pw2"],
)
def test_a_strike_at_every_step_leaves_the_run_as_it_was(monkeypatch, case: str, duration: float, settings) -> None:
    """Every try in a call of its own (the stepper returns at its first check after any evaluation): the steps,
    the outputs and the status are those of the unstruck run, bit for bit, for every method and with slack links
    (tension-only links that go slack and snap). A deterministic form of
    test_interrupt_other_signals.py's SIGUSR1 striker, whose strikes land where the clock puts them: here
    269-2039 strikes per run (towed_body dopri5: 269 for 270 steps; slack_heave ros34pw2: 2039 for 1919)."""
    system = tocabs.load_case(ROOT / "examples" / case)
    quiet = tocabs.simulate(system, duration=duration, **settings)
    assert quiet.ok, quiet.status
    strikes = _struck_after(monkeypatch, STAT_RHS)
    struck = tocabs.simulate(system, duration=duration, **settings)
    assert len(strikes) >= quiet.stats["n_steps"] // 2, (len(strikes), quiet.stats["n_steps"])  # (about one a try)
    _assert_same(struck, quiet)


@pytest.mark.parametrize("method", ["dopri5", "rk4", "ros34pw2"])
def test_signals_faster_than_a_call_do_not_stall_the_run(monkeypatch, method: str) -> None:
    """Other signals that come faster than the run loop's round trip (the flag found set at every call's first
    check) must not stall the run: each call makes at least one try, and the run takes the unstruck run's steps.
    Before, the stepper returned at its first check, before any try, so a flag set at every call (here, by the
    wrapper) stalled the run: no try in 1000 calls. (A real SIGUSR1 storm, every 200 us from another process,
    first met the flag's race in Interrupts.stopped: test_a_signal_after_the_pass_on_is_not_a_stop.)"""
    system = tocabs.load_case(ROOT / "examples" / "towed_body.toml")
    settings = {"method": method, "step": 0.005} if method == "rk4" else {"method": method}
    quiet = tocabs.simulate(system, duration=5.0, **settings)
    real = simulate_module.select_stepper
    idle = [0]

    def select(*args):
        stepper, meth = real(*args)

        def stormed(t, y, h, t_out, stops, m_, m, dr, wk, out, stats, stop, t_event, mem):
            before = (stats[STAT_STEPS] + stats[STAT_REJECTED], t)
            code, t1, h1, k = stepper(t, y, h, t_out, stops, m_, m, dr, wk, out, stats, np.ones(1, np.int64),
                                      t_event, mem)  # fmt: skip
            idle[0] = idle[0] + 1 if (stats[STAT_STEPS] + stats[STAT_REJECTED], t1) == before and k == 0 else 0
            assert idle[0] < 1000, "no try in 1000 calls: the run is stalled"
            return code, t1, h1, k

        return stormed, meth

    monkeypatch.setattr(simulate_module, "select_stepper", select)
    _assert_same(tocabs.simulate(system, duration=5.0, **settings), quiet)


class _Sneaky(np.ndarray):
    """The flag, with a SIGUSR1 raised just after each read of it (its byte lands on the page)."""

    def __getitem__(self, index):
        value = super().__getitem__(index)
        signal.raise_signal(signal.SIGUSR1)
        return value


def test_a_signal_after_the_pass_on_is_not_a_stop(monkeypatch) -> None:
    """Another signal whose wake-up byte lands on the page just after Interrupts.stopped has sorted the bytes
    (signals are unblocked again: a storm of them) sets the flag again; stopped read that flag as a stop, so
    the run ended "interrupted ... stopped by a signal (Ctrl-C: SIGINT, or SIGTERM)" for a SIGUSR1, and on
    leaving, the context took the SIGUSR1 for its signum (tocabs run then exits 1, "interrupted after the run
    had completed"); stopped also read the flag twice (0, then a byte landed: a stop). Found with SIGUSR1
    every 200 us from another process: a towed-body run ended "interrupted at t=0 s" after 0.03 s, and, the
    pass-on fixed, at t=20.4 and 37.6 s (the second read); now its 300 s complete. Here a SIGUSR1 is raised
    right after each pass-on and after each read of the flag, deterministically."""
    if interrupt._wakeup_page() is None:
        pytest.skip("no memory files on this platform")
    came: list[int] = []
    old = signal.signal(signal.SIGUSR1, lambda signum, frame: came.append(signum))
    real = Interrupts._pass_on

    def then_another(self):
        ours = real(self)
        signal.raise_signal(signal.SIGUSR1)  # (its byte goes on the page: the flag is set again)
        return ours

    monkeypatch.setattr(Interrupts, "_pass_on", then_another)
    try:
        with Interrupts() as stop:
            signal.raise_signal(signal.SIGUSR1)
            assert not stop.stopped
            assert not stop.stopped
            stop.flag[0] = 0
            plain, stop.flag = stop.flag, stop.flag.view(_Sneaky)  # (a SIGUSR1 after each read of the flag)
            assert not stop.stopped  # (read the flag twice: 0, then the new byte, taken for a stop)
            stop.flag = plain
        assert stop.signum is None and not stop.stopped
        with Interrupts() as stop:
            signal.raise_signal(signal.SIGUSR1)
            signal.raise_signal(signal.SIGINT)
            assert stop.stopped
        assert stop.signum == signal.SIGINT
    finally:
        signal.signal(signal.SIGUSR1, old)
    assert len(came) >= 3
