"""A ship turning through 180 degrees at speed: singularity-free link directions."""

from __future__ import annotations

import numpy as np
import pytest

import tocabs
from _support.systems import one_cable_tow, pendulum
from tocabs import CableType, InitialState, PointBody, Schedule, Ship, SimulationSettings, System


def _tow(heading: Schedule, duration: float) -> System:
    cable_type = CableType("armored", 0.02, 1.0, normal_drag=1.5, tangential_drag=0.01)
    fish = PointBody("fish", mass=300.0, volume=0.05, drag_area=0.3)
    simulation = SimulationSettings(duration=duration, output_interval=1.0)
    return one_cable_tow(cable_type, fish, 200.0, 20, ship=Ship(speed=3.0, heading=heading), simulation=simulation)


@pytest.mark.slow
def test_turn_through_180_degrees_returns_to_the_steady_tow_and_mirrors() -> None:
    """From the steady tow, turn 180 deg in 60 s (to starboard, and to port) and run 540 s more.

    Links pass close to +-y of M (where the paper's angles are singular); the run must complete with
    finite tensions, no slack and links of exact length. References:

    - with no current the steady tow in M does not depend on the heading, so the tow must return to
      ``tocabs.steady_state`` of the straight tow. The turn's transient decays by 4x per minute; 540 s
      after the turn the largest node offset measured is 0.71 mm, the tow-point tension 8.6e-7 and the
      link tensions 8.7e-7 relative, the body depth 3.3e-6 relative: held to 2 mm, 2.5e-6 and 1e-5;
    - the system is symmetric under y -> -y, so the port turn must be the starboard turn mirrored:
      measured equal to the bit (negation commutes with IEEE rounding), held to 1e-9 m and 1e-12.
    Link lengths: measured 3.8e-15 relative from 10 m, held to 1e-14.
    """
    steady = tocabs.steady_state(_tow(Schedule.constant(0.0), 1.0)).dataset
    runs = []
    for turn in (np.pi, -np.pi):
        result = tocabs.simulate(_tow(Schedule((0.0, 60.0), (0.0, turn)), 600.0))  # starts from the steady tow
        assert result.ok, result.status
        runs.append(result.dataset)
    ds = runs[0]
    assert np.all(np.isfinite(ds.tow_tension.values))
    assert not ds.slack.values.any()
    assert np.abs(ds.link_theta2).max() > 60.0  # the cable swung well across the ship's track
    lengths = np.linalg.norm(np.diff(ds.node_position.values, axis=1), axis=2)
    np.testing.assert_allclose(lengths, 10.0, rtol=1e-14)
    end = ds.isel(time=-1)
    np.testing.assert_allclose(end.node_position.values, steady.node_position.values[0], rtol=0, atol=2e-3)
    np.testing.assert_allclose(end.tow_tension.values, steady.tow_tension.values[0], rtol=2.5e-6)
    np.testing.assert_allclose(end.link_tension.values, steady.link_tension.values[0], rtol=2.5e-6)
    np.testing.assert_allclose(end.body_depth.values, steady.body_depth.values[0], rtol=1e-5)
    port = runs[1]
    mirror = np.array([1.0, -1.0, 1.0])
    np.testing.assert_allclose(port.node_position.values * mirror, ds.node_position.values, rtol=0, atol=1e-9)
    np.testing.assert_allclose(port.link_tension.values, ds.link_tension.values, rtol=1e-12)
    np.testing.assert_allclose(port.tow_tension.values, ds.tow_tension.values, rtol=1e-12)


def test_pendulum_through_the_paper_angle_singularity() -> None:
    """REFERENCES V2 pendulum, swinging in the y-z plane of M from horizontal along +y.

    The link starts exactly on the +y axis, where theta2 = -90 deg and the paper's Eq. 6 divides by
    zero; the unit-vector formulation must give the exact period 4 sqrt(l/g) K(sin^2 45 deg) = 1.18034 T0.
    """
    system = pendulum(
        1.0, 1.0, simulation=SimulationSettings(duration=5.0, output_interval=0.001, rtol=1e-11, atol=1e-11)
    )
    result = tocabs.simulate(system, initial=InitialState(np.array([[0.0, 1.0, 0.0]]), np.zeros((1, 3))))
    y = result.dataset.node_position.sel(node=1, axis="y").values
    t = result.dataset.time.values
    i = np.flatnonzero((y[:-1] > 0) & (y[1:] <= 0))
    crossings = t[i] + (t[i + 1] - t[i]) * y[i] / (y[i] - y[i + 1])
    period = np.diff(crossings).mean()  # y falls through zero once per period
    assert period == pytest.approx(2 * np.pi * np.sqrt(1 / 9.81) * 1.1803406, rel=1e-6)
