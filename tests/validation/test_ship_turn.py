"""A ship turning through 180 degrees at speed: singularity-free link directions."""

from __future__ import annotations

import numpy as np
import pytest

import tocabs
from tocabs import Cable, CableType, InitialState, PointBody, Schedule, Section, Ship, SimulationSettings, System


def _tow(heading: Schedule, duration: float) -> System:
    return System(
        cables=[Cable("main", [Section("armored", 200.0, 20)], body="fish")],
        cable_types=[CableType("armored", 0.02, 1.0, normal_drag=1.5, tangential_drag=0.01)],
        bodies=[PointBody("fish", mass=300.0, volume=0.05, drag_area=0.3)],
        ship=Ship(speed=3.0, heading=heading),
        simulation=SimulationSettings(duration=duration, output_interval=1.0),
    )


@pytest.mark.slow
def test_turn_through_180_degrees_completes_with_plausible_tensions() -> None:
    """From the settled straight tow, turn 180 deg in 60 s and run 240 s more.

    Links pass close to +-y of M (where the paper's angles are singular); the run must complete with
    finite tensions within [0.5, 1.5] of the straight-tow value, no slack, and end trailing astern
    on the new heading at the straight-tow depth.
    """
    steady = tocabs.simulate(_tow(Schedule.constant(0.0), 400.0))
    assert steady.ok
    tension0 = steady.dataset.tow_tension.values[-1]
    depth0 = steady.dataset.body_depth.values[-1, 0]
    turn = tocabs.simulate(_tow(Schedule((0.0, 60.0), (0.0, np.pi)), 300.0), initial=steady.final_state)
    assert turn.ok, turn.status
    ds = turn.dataset
    tension = ds.tow_tension.values
    assert np.all(np.isfinite(tension))
    assert 0.5 * tension0 < tension.min() and tension.max() < 1.5 * tension0
    assert not ds.slack.values.any()
    assert np.abs(ds.link_theta2).max() > 60.0  # the cable swung well across the ship's track
    lengths = np.linalg.norm(np.diff(ds.node_position.values, axis=1), axis=2)
    np.testing.assert_allclose(lengths, 10.0, rtol=1e-12)
    body = ds.body_position.values[-1, 0]
    assert body[0] < -150.0 and abs(body[1]) < 5.0
    assert ds.body_depth.values[-1, 0] == pytest.approx(depth0, rel=2e-2)


def test_pendulum_through_the_paper_angle_singularity() -> None:
    """REFERENCES V2 pendulum, swinging in the y-z plane of M from horizontal along +y.

    The link starts exactly on the +y axis, where theta2 = -90 deg and the paper's Eq. 6 divides by
    zero; the unit-vector formulation must give the exact period 4 sqrt(l/g) K(sin^2 45 deg) = 1.18034 T0.
    """
    system = System(
        cables=[Cable("p", [Section("c", 1.0, 1)], body="m")],
        cable_types=[CableType("c", 0.01, 1e-9, normal_drag=0.0, tangential_drag=0.0)],
        bodies=[PointBody("m", 1.0)],
        environment=tocabs.Environment(fluid="vacuum"),
        simulation=SimulationSettings(duration=5.0, output_interval=0.001, rtol=1e-11, atol=1e-11),
    )
    result = tocabs.simulate(system, initial=InitialState(np.array([[0.0, 1.0, 0.0]]), np.zeros((1, 3))))
    y = result.dataset.node_position.sel(node=1, axis="y").values
    t = result.dataset.time.values
    i = np.flatnonzero((y[:-1] > 0) & (y[1:] <= 0))
    crossings = t[i] + (t[i + 1] - t[i]) * y[i] / (y[i] - y[i + 1])
    period = np.diff(crossings).mean()  # y falls through zero once per period
    assert period == pytest.approx(2 * np.pi * np.sqrt(1 / 9.81) * 1.1803406, rel=1e-6)
