"""Floating point bodies (docs/floating.md): a vertical cylinder and a sphere at the free surface on
a light tether held in a current, against Archimedes and REFERENCES V13 (second bullet).

The buoy floats at the end of a 40 m rope rising from a fixed point 30 m deep (ship at rest); a
0.5 m/s current holds the rope and the buoy downstream. The rope's wet weight, 1.75 N/m, is 5.5e-5
of the cylinder's rho g A_wp (V13 asks below 3e-3), so the heave frequency is the buoy's own.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.optimize

import tocabs
from _support.systems import RHO, RHO_AIR, G
from tocabs import Cable, CableType, Environment, PointBody, Section, Ship, System

D, HEIGHT, MASS, CA = 2.0, 4.0, 6000.0, 0.5  # cylinder: diameter m, height m, mass kg, added-mass coefficient
AREA = math.pi * D**2 / 4  # waterplane area, m^2
ROPE_D, ROPE_MASS, ROPE_LENGTH, N, CN, CT = 0.02, 0.5, 40.0, 20, 1.2, 0.01
CURRENT = 0.5  # m/s along X of R


def moored(body: PointBody) -> System:
    rope = CableType("rope", ROPE_D, ROPE_MASS, normal_drag=CN, tangential_drag=CT)
    return System(
        cables=(Cable("tether", (Section("rope", ROPE_LENGTH, N),), body=body.name),),
        cable_types=(rope,),
        bodies=(body,),
        environment=Environment(free_surface=0.0, current=((0.0, CURRENT, 0.0, 0.0),)),
        ship=Ship(speed=0.0, tow_point=(0.0, 0.0, 30.0)),
    )


def cylinder() -> PointBody:
    return PointBody(
        "buoy", MASS, drag_area=1.0, added_mass_coefficient=CA, shape="vertical_cylinder", diameter=D, height=HEIGHT
    )


def tether_pull(ds) -> float:
    """Downward load of the rope on the buoy's node, N: the last link's tension along it plus half the
    link's weight less buoyancy and half its drag in the current (docs/case-file.md conventions: the
    link's submerged fraction f in water, the rest in still air; the link at rest)."""
    pos = ds["node_position"].values[0]
    top, bottom = pos[-1, 2], pos[-2, 2]  # the buoy's node, the link's other end
    u = (pos[-1] - pos[-2]) / np.linalg.norm(pos[-1] - pos[-2])
    f = 1.0 if top >= 0.0 else (0.0 if bottom <= 0.0 else bottom / (bottom - top))  # the surface at z = 0
    rho = f * RHO + (1 - f) * RHO_AIR
    link = ROPE_LENGTH / N
    wet = (ROPE_MASS - rho * math.pi * ROPE_D**2 / 4) * G * link
    v = np.array([-CURRENT, 0.0, 0.0])  # the link relative to the water
    vt = v @ u
    vn = v - vt * u
    drag = -0.5 * f * RHO * link * ROPE_D * (CN * np.linalg.norm(vn) * vn + CT * math.pi * abs(vt) * vt * u)
    return float(-ds["link_tension"].values[0, -1] * u[2] + 0.5 * (wet + drag[2]))


def test_floating_cylinder_draft_is_archimedes() -> None:
    """Steady state: the cylinder's draft s = z + H/2 balances rho g A s + rho_air g A (H - s) (water
    below the surface, air above) = m g + the tether's pull, exactly (measured 5.8e-14 relative: the
    equilibrium's round-off; held to 1e-9), and within the tether's share (0.17 %) of the bare
    m / (rho A) = 1.8633 m."""
    ds = tocabs.steady_state(moored(cylinder())).dataset
    draft = ds["body_position"].values[0, 0, 2] + HEIGHT / 2
    carried = MASS * G + tether_pull(ds) - RHO_AIR * G * AREA * HEIGHT
    assert draft == pytest.approx(carried / ((RHO - RHO_AIR) * G * AREA), rel=1e-9)
    assert draft == pytest.approx(MASS / (RHO * AREA), rel=2e-3)


def test_buoy_moored_from_above_the_surface_floats_at_archimedes() -> None:
    """The cylinder on its rope from a quay 1 m above the surface (the buoy held 38 m downstream by the
    current, the rope sagging 4.6 m into the water between them): the steady start lays the rope
    straight from the quay to the buoy at its draft (it used to leave it at its start, 45 deg down and
    aft, and the solver failed with the rope in compression); the draft balances the buoyancy of water
    and air with the weight and the rope's pull as in test_floating_cylinder_draft_is_archimedes
    (measured 2e-15 relative, held to 1e-9)."""
    system = dataclasses.replace(moored(cylinder()), ship=Ship(speed=0.0, tow_point=(0.0, 0.0, -1.0)))
    ds = tocabs.steady_state(system).dataset
    draft = ds["body_position"].values[0, 0, 2] + HEIGHT / 2
    assert 0.0 < draft < HEIGHT / 2  # its centre, the rope's end, above the surface
    carried = MASS * G + tether_pull(ds) - RHO_AIR * G * AREA * HEIGHT
    assert draft == pytest.approx(carried / ((RHO - RHO_AIR) * G * AREA), rel=1e-9)


def test_floating_sphere_draft_is_archimedes() -> None:
    """A sphere of 2 m floats with the cap of height h below the surface whose volume V_cap =
    pi h^2 (3 r - h) / 3 carries its weight and the tether's pull, the air's buoyancy on the rest:
    rho V_cap + rho_air (V - V_cap) = m + pull / g (solved here by hand for h; measured 3.1e-14
    relative, held to 1e-9)."""
    r, mass = 1.0, 2000.0
    sphere = PointBody("buoy", mass, drag_area=1.0, shape="sphere", diameter=2 * r)
    ds = tocabs.steady_state(moored(sphere)).dataset
    h = ds["body_position"].values[0, 0, 2] + r
    volume = (mass + tether_pull(ds) / G - RHO_AIR * 4 * math.pi * r**3 / 3) / (RHO - RHO_AIR)
    cap = scipy.optimize.brentq(lambda x: math.pi * x * x * (3 * r - x) / 3 - volume, 0.0, 2 * r, xtol=1e-14)
    assert h == pytest.approx(cap, rel=1e-9)
    assert 0.0 < h < 2 * r


def test_heave_natural_frequency_against_v13() -> None:
    """REFERENCES V13: omega = sqrt(rho g A_wp / (m + a33)), a33 = Ca rho A s the added mass of the
    submerged part (tocabs' model). The linearisation about the steady state has the heave mode (the
    largest vertical motion of the buoy) at 1.87057 rad/s against 1.87297 (measured -0.13 %: the
    rope's mass moving with the buoy, 20 kg of 9000 kg with the added mass, and its own stiffness);
    held to 0.5 % (V13 asks 1 %)."""
    system = moored(cylinder())
    ds = tocabs.steady_state(system).dataset
    draft = ds["body_position"].values[0, 0, 2] + HEIGHT / 2
    modes = tocabs.linearize(system).modes()
    k = int(np.argmax(np.abs(modes["node_shape"].values[:, -1, 2])))
    omega = math.sqrt(RHO * G * AREA / (MASS + CA * RHO * AREA * draft))
    assert modes["natural_frequency"].values[k] == pytest.approx(omega, rel=5e-3)


def test_bodies_without_a_shape_change_medium_at_once() -> None:
    """Today's behaviour, unchanged: a point body without a shape has the water's buoyancy with its
    node just below the surface and the air's just above it, whatever its volume (a vertical
    chain of 5 links in still fluid: the tow force is the cable's and the body's weight less
    buoyancy, to 1e-12)."""
    rope = CableType("rope", ROPE_D, ROPE_MASS)
    area = math.pi * ROPE_D**2 / 4
    for depth, rho_body in ((0.01, RHO), (-0.01, 1.225)):
        system = System(
            cables=(Cable("line", (Section("rope", 10.0, 5),), body="weight"),),
            cable_types=(rope,),
            bodies=(PointBody("weight", 500.0, volume=0.2),),
            environment=Environment(free_surface=10.0 - depth),
            ship=Ship(speed=0.0, tow_point=(0.0, 0.0, 0.0)),
        )
        ds = tocabs.steady_state(system).dataset
        wet = max(depth, 0.0)  # rope below the surface, m
        rope_weight = (ROPE_MASS - 1.225 * area) * G * (10.0 - wet) + (ROPE_MASS - RHO * area) * G * wet
        expected = rope_weight + (500.0 - rho_body * 0.2) * G
        assert ds["tow_force"].values[0, 2] == pytest.approx(expected, rel=1e-12)


def test_free_decay_heave_against_v13_and_the_linearisation() -> None:
    """A run from the steady state of the buoy 5 % heavier (9 cm deeper) with the real mass: the buoy
    heaves about its draft. A fitted damped cosine (plus a slow quadratic drift: the rope's swing)
    gives 1.87082 rad/s, -0.11 % from V13 (held to 0.5 %, as the linearisation), 1.3e-4 from the
    linearisation's heave mode (a self-consistency check: held to 1e-3) and its damping ratio 0.02346
    against the linearisation's 0.02344 (the current's drag on the buoy; held to 5 %)."""
    system = moored(cylinder())
    start = tocabs.steady_state(moored(dataclasses.replace(cylinder(), mass=1.05 * MASS))).initial_state
    run = tocabs.simulate(system, duration=40.0, output_interval=0.05, initial=start)
    assert run.ok, run.status
    t, z = run.dataset["time"].values, run.dataset["body_position"].values[:, 0, 2]
    draft = tocabs.steady_state(system).dataset["body_position"].values[0, 0, 2] + HEIGHT / 2
    omega = math.sqrt(RHO * G * AREA / (MASS + CA * RHO * AREA * draft))

    def decay(t, a, zeta, w, phase, c0, c1, c2):
        return a * np.exp(-zeta * w * t) * np.cos(w * math.sqrt(1 - zeta**2) * t + phase) + c0 + c1 * t + c2 * t * t

    (_, zeta, w, *_), _ = scipy.optimize.curve_fit(decay, t, z, p0=[z[0] - z[-1], 0.01, omega, 0.0, z[-1], 0.0, 0.0])
    assert w == pytest.approx(omega, rel=5e-3)
    modes = tocabs.linearize(system).modes()
    k = int(np.argmax(np.abs(modes["node_shape"].values[:, -1, 2])))
    assert w == pytest.approx(modes["natural_frequency"].values[k], rel=1e-3)
    assert zeta == pytest.approx(modes["damping_ratio"].values[k], rel=0.05)


@pytest.mark.parametrize(
    "waves",
    [
        'spectrum = "regular"\nheight = "6 m"\nperiod = "8 s"\ndirection = "90 deg"',
        'spectrum = "regular"\nheight = "4 m"\nperiod = "4 s"',
        'spectrum = "jonswap"\nsignificant_height = "4 m"\npeak_period = "8 s"\ndirection = "45 deg"',
    ],
)
def test_moored_buoy_steady_state_ignores_the_waves(waves: str, tmp_path: Path) -> None:
    """examples/moored_buoy.toml with a [waves] table: the steady state is the calm sea's. Newton does not
    converge from the first guess there, and the dynamic relaxation that follows ran with the waves (large
    or steep ones left the buoy moving and Newton failed: "no steady state ... buoyant in water but heavy
    in air"); it now runs in a calm sea. Same tow force as without waves (1e-9 relative)."""
    example = Path(__file__).parents[2] / "examples" / "moored_buoy.toml"
    calm = tocabs.steady_state(tocabs.load_case(example)).dataset
    case = tmp_path / "waves.toml"
    case.write_text(example.read_text() + "\n[waves]\n" + waves + "\n")
    ds = tocabs.steady_state(tocabs.load_case(case)).dataset
    np.testing.assert_allclose(ds["tow_force"].values, calm["tow_force"].values, rtol=1e-9)
