"""A body towed in air under a moving tow point (helicopter tow)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import tocabs
from _support.references import towed_chain_statics
from _support.signals import measure_frequency
from _support.systems import helicopter_statics_data, helicopter_tow
from tocabs import Harmonic


def test_air_tow_settles_at_drag_weight_angle() -> None:
    """The bottom link settles at atan(W / D) below the horizontal (W, D of the body, plus the half
    link lumped at the body), and the whole shape equals the exact lumped statics (REFERENCES V3
    equations, ``towed_chain_statics``).

    Air damps the last swing lightly: after 120 s the residuals measured are 2.1e-6 rad in the bottom
    angle, 1.0e-9 in depth and 7.8e-6 in tension, held to 5e-6 rad, 3e-9 and 2e-5. The half link lumped
    at the body turns the bottom link by -0.31 deg from atan(W / D) of the body alone (held to 0.5 deg).
    """
    result = tocabs.simulate(helicopter_tow(), duration=120.0, output_interval=1.0)
    assert result.ok
    ds = result.dataset
    data = helicopter_statics_data()
    exact = towed_chain_statics(**data)
    pos = ds.node_position.values[-1]
    bottom = pos[-1] - pos[-2]
    angle = np.arctan2(bottom[2], -bottom[0])
    assert angle == pytest.approx(exact.bottom_angle, abs=5e-6)
    assert np.degrees(angle) == pytest.approx(np.degrees(np.arctan(data["body_weight"] / data["body_drag"])), abs=0.5)
    assert ds.body_depth.values[-1, 0] == pytest.approx(-50.0 + exact.depth, rel=3e-9)
    assert ds.tow_tension.values[-1] == pytest.approx(exact.tow_force, rel=2e-5)


def test_air_tow_follows_oscillating_tow_point() -> None:
    """A 1 m, 4 s vertical oscillation of the tow point: the run stays taut, the tow tension
    oscillates at the forcing frequency, and the mean depth stays at the steady one.

    Reference: the forced response of a damped system is at the forcing frequency 0.25 Hz. A sine
    fitted by least squares to the tension from 40 s to 120 s (800 samples, 20 periods) gives it to
    2.5e-6 (measured; the residual is the decaying transient and the 2% second harmonic), held to
    6e-6. The mean depth over those 20 periods is 2.2 cm below the steady state's (measured; the
    second-order shift of the quadratic drag under a 1 m heave, depth standard deviation 0.48 m),
    held to 5 cm.
    """
    result = tocabs.simulate(helicopter_tow((Harmonic("z", 1.0, 4.0),)), duration=120.0, output_interval=0.1)
    assert result.ok
    ds = result.dataset.sel(time=slice(40.0, None))
    assert not ds.slack.values.any()
    omega = measure_frequency(ds.time.values, ds.tow_tension.values)
    assert omega == pytest.approx(2 * math.pi * 0.25, rel=6e-6)
    steady = tocabs.steady_state(helicopter_tow()).dataset
    assert ds.body_depth.values[:, 0].mean() == pytest.approx(steady.body_depth.values[0, 0], abs=0.05)
    assert np.all(np.diff(ds.node_position.sel(node=0, axis="z").values) != 0.0)
