"""Point bodies on the seabed (docs/seabed.md): a 1 m sphere of 1 t hung on a vertical rope from a
fixed point so that its lowest point is pressed into the seabed by half its wet weight's worth of
spring (the rope is rigid: the penetration is the geometry's). By hand: the seabed pushes
k_b p with k_b = kBot d * d (MoorDyn's default kBot = 3e6 Pa/m, a piece of cable of the body's
diameter and length), and the rope carries the rest of the wet weights."""

from __future__ import annotations

import math

import numpy as np
import pytest

import tocabs
from _support.systems import RHO, G
from tocabs import Cable, CableType, Environment, InitialState, PointBody, Section, Ship, System

DEPTH, LENGTH, N, D, MASS = 100.0, 50.0, 10, 1.0, 1000.0
ROPE_D, ROPE_MASS = 0.02, 0.5
K_BODY = 3e6 * D * D  # N/m


def resting(body: PointBody, penetration: float, extent: float) -> System:
    rope = CableType("rope", ROPE_D, ROPE_MASS)
    return System(
        cables=(Cable("line", (Section("rope", LENGTH, N),), body=body.name),),
        cable_types=(rope,),
        bodies=(body,),
        environment=Environment(water_depth=DEPTH),
        ship=Ship(speed=0.0, tow_point=(0.0, 0.0, DEPTH - extent - LENGTH + penetration)),
    )


def test_sphere_resting_on_the_seabed() -> None:
    """The contact force k_b p and the tow force (rope and sphere wet weights less it), from a run
    held at rest on the vertical and from the steady solver: measured to round-off (1e-12), held to
    1e-9."""
    wet_body = (MASS - RHO * math.pi * D**3 / 6) * G
    wet_rope = (ROPE_MASS - RHO * math.pi * ROPE_D**2 / 4) * G * LENGTH
    pen = 0.5 * wet_body / K_BODY
    system = resting(PointBody("ball", MASS, shape="sphere", diameter=D), pen, 0.5 * D)
    vertical = InitialState(np.tile([0.0, 0.0, 1.0], (N, 1)), np.zeros((N, 3)))
    run = tocabs.simulate(system, duration=1.0, output_interval=0.5, initial=vertical).dataset
    steady = tocabs.steady_state(system).dataset
    for ds in (run, steady):
        assert ds["seabed_contact_force"].values[:, -1] == pytest.approx(K_BODY * pen, rel=1e-9)
        assert ds["tow_force"].values[:, 2] == pytest.approx(wet_rope + wet_body - K_BODY * pen, rel=1e-9)
        assert ds["contact_length"].values.max() == 0.0  # the rope itself is off the seabed


def test_body_without_shape_touches_with_the_sphere_of_its_volume() -> None:
    """A body without a shape reaches down by the radius of the sphere of its volume; one without
    volume is a point and does not touch until its node does (then as the cable)."""
    volume = math.pi * D**3 / 6
    wet_body = (MASS - RHO * volume) * G
    pen = 0.5 * wet_body / K_BODY
    vertical = InitialState(np.tile([0.0, 0.0, 1.0], (N, 1)), np.zeros((N, 3)))
    system = resting(PointBody("ball", MASS, volume=volume), pen, 0.5 * D)
    ds = tocabs.simulate(system, duration=0.5, output_interval=0.5, initial=vertical).dataset
    assert ds["seabed_contact_force"].values[:, -1] == pytest.approx(K_BODY * pen, rel=1e-9)
    point = resting(PointBody("weight", MASS), pen, 0.5 * D)
    ds = tocabs.simulate(point, duration=0.5, output_interval=0.5, initial=vertical).dataset
    assert (ds["seabed_contact_force"].values == 0.0).all()
