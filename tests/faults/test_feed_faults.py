"""Feed-mode faults of issue 12: a reel-in that the case check accepts completes (items 7), and the
slack warning names the true worst tension, not an unused slot's NaN (item 8)."""

from __future__ import annotations

import logging

import numpy as np
import pytest

import tocabs
from tocabs import Cable, CableType, Environment, InitialState, Payout, PointBody, Schedule, Section, System
from tocabs import SimulationSettings as Settings


def _hanging(rate: Schedule, duration: float, links: int = 30, fluid: str = "vacuum") -> System:
    """A 300 m cable of ``links`` links hanging from the tow point with a 100 kg body, fed in feed mode."""
    return System(
        cables=[Cable("c", [Section("w", 300.0, links)], body="b")],
        cable_types=[CableType("w", 0.02, 2.0, normal_drag=1.2, tangential_drag=0.01)],
        bodies=[PointBody("b", 100.0)],
        environment=Environment(fluid=fluid),
        payout=Payout("c", rate, min_length=2.0, max_length=12.0, mode="feed"),
        simulation=Settings(duration=duration, output_interval=0.5),
    )


def _down(n: int) -> InitialState:
    return InitialState(np.tile([0.0, 0.0, 1.0], (n, 1)), np.zeros((n, 3)))


def test_reeling_in_half_the_cable_completes() -> None:
    """150 m of a 300 m cable reeled in at 10 m/s: accepted when loaded, so it must run to the end
    (it raised ModelError from inside simulate at the first merge)."""
    system = _hanging(Schedule([0.0, 15.0, 15.001], [-10.0, -10.0, 0.0]), 16.0)
    result = tocabs.simulate(system, initial=_down(30))
    assert result.ok, result.status
    length = result.dataset["cable_length"].values[:, 0]
    # the cable shortens by the schedule's integral, 150.005 m, to the round-off of the merges
    assert length[0] - length[-1] == pytest.approx(-system.payout.rate.integral(0.0, 16.0), abs=1e-6)
    assert result.stats["n_remesh"] >= 14


def test_feed_mode_slack_warning_names_the_true_worst(caplog) -> None:
    """Paying out fast in water makes the cable go slack; the warning's worst tension is the most
    negative of the dataset, in the link the dataset names (it said "nan N in link 0")."""
    system = _hanging(Schedule([0.0, 1.0, 20.0], [0.0, 30.0, 30.0]), 12.0, fluid="water")
    with caplog.at_level(logging.WARNING, logger="tocabs"):
        result = tocabs.simulate(system, initial=_down(30))
    ten = result.dataset["link_tension"].values
    slack = [r.getMessage() for r in caplog.records if "slack cable" in r.getMessage()]
    if not (ten < 0).any():
        pytest.fail("the case was meant to go slack")
    assert slack and "nan" not in slack[0]
    worst = np.nanmin(ten)
    assert f"most negative tension {worst:.4g} N in link {int(np.nanargmin(ten) % ten.shape[1])}" in " ".join(slack)
