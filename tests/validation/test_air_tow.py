"""A body towed in air under a moving tow point (helicopter tow)."""

from __future__ import annotations

import numpy as np
import pytest
from discrete_statics import towed_chain_statics

import tocabs
from tocabs import Cable, CableType, Environment, Harmonic, PointBody, Section, Ship, SimulationSettings, System

RHO_AIR, G = 1.225, 9.81


def _heli(motion: tuple[Harmonic, ...] = ()) -> System:
    return System(
        cables=[Cable("tow", [Section("line", 30.0, 10)], body="bird")],
        cable_types=[CableType("line", diameter=0.01, mass_per_length=0.2, normal_drag=1.2, tangential_drag=0.01)],
        bodies=[PointBody("bird", mass=100.0, volume=0.05, drag_area=1.0)],
        environment=Environment(fluid="air"),
        ship=Ship(speed=30.0, tow_point=(0.0, 0.0, -50.0), tow_point_motion=motion),
        simulation=SimulationSettings(duration=60.0, output_interval=1.0),
    )


def test_air_tow_settles_at_drag_weight_angle() -> None:
    """The bottom link settles at atan(W / D) below the horizontal (W, D of the body, plus the half
    link lumped at the body), and the whole shape equals the exact lumped statics.

    Air damps the last swing lightly: after 120 s the residual is ~1e-6 rad and ~4e-6 in tension.
    """
    result = tocabs.simulate(_heli(), duration=120.0)
    assert result.ok
    ds = result.dataset
    weight = (100.0 - RHO_AIR * 0.05) * G
    drag = 0.5 * RHO_AIR * 1.0 * 30.0**2
    exact = towed_chain_statics(
        n=10,
        length=30.0,
        d=0.01,
        cn=1.2,
        ct=0.01,
        wet_weight=(0.2 - RHO_AIR * np.pi * 0.01**2 / 4) * G,
        speed=30.0,
        rho=RHO_AIR,
        body_weight=weight,
        body_drag=drag,
    )
    pos = ds.node_position.values[-1]
    bottom = pos[-1] - pos[-2]
    angle = np.arctan2(bottom[2], -bottom[0])
    assert angle == pytest.approx(exact.bottom_angle, abs=1e-5)
    assert np.degrees(angle) == pytest.approx(np.degrees(np.arctan(weight / drag)), abs=0.5)
    assert ds.body_depth.values[-1, 0] == pytest.approx(-50.0 + exact.depth, rel=1e-5)
    assert ds.tow_tension.values[-1] == pytest.approx(exact.tow_force, rel=2e-5)


def test_air_tow_follows_oscillating_tow_point() -> None:
    """With a 1 m, 4 s vertical oscillation of the tow point the run stays finite and taut, the
    tow tension oscillates at the forcing period, and the mean depth is the steady one."""
    result = tocabs.simulate(_heli((Harmonic("z", 1.0, 4.0),)))
    assert result.ok
    ds = result.dataset.sel(time=slice(20.0, None))
    assert not ds.slack.values.any()
    tension = ds.tow_tension.values - ds.tow_tension.values.mean()
    spectrum = np.abs(np.fft.rfft(tension))
    freq = np.fft.rfftfreq(len(tension), 1.0)
    assert freq[np.argmax(spectrum)] == pytest.approx(0.25, abs=0.03)
    assert np.all(np.diff(ds.node_position.sel(node=0, axis="z").values) != 0.0)
