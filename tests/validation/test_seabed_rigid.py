"""Rigid bodies on the seabed (docs/seabed.md): a 4 m cylinder of 0.5 m diameter and 2 t (wet weight
W' = 11.72 kN) lying on a flat seabed at the end of a neutrally buoyant rope held level with its axis.
Its hull is cut into K = 20 strips, each pressing with k dx (k = kBot d = 1.5e6 N/m per m, MoorDyn's
default kBot = 3e6 Pa/m times d; dx = L / K). By hand (a rigid body on a Winkler foundation):

* level (mass centre over the centre of buoyancy): the seabed carries W', the hull sinks W' / (k L);
* mass centre e forward of the centre of buoyancy (the hull's middle): the weight W = m g puts a moment
  W e on the hull, which tilts nose down by theta = W e / (k dx sum x_i^2), the strips' version of
  12 W e / (k L^3) (larger by 1 / (1 - 1 / K^2)), while the whole hull stays in contact
  (e < W' L / (6 W) = 0.40 m);
* beyond that the hull rests on its nose: a triangle of contact of length c = 3 (L / 2 - W e / W')
  from the nose, theta = 2 W' / (k c^2);
* dragged along the seabed at V (steady state): the friction is mu N above the regularisation speed,
  mu N V / v_reg below it, and the pull at the axis, a above the contact line, tilts the hull nose down
  by mu N a / (k dx sum x_i^2).

* standing on its end: the end face presses over its area, stiffness k pi d / 4 (kBot pi d^2 / 4); the
  face rests W' / (k pi d / 4) deep.

The strips press over their footprint on the seabed, d dx |n_p| (|n_p| = cos(tilt) for a body lying
tilted), and the face facing the seabed over pi d^2 / 4 |n . e|. Which existing results change and why:
the standing body rested dx / 2 = 0.1 m deeper (on its lowest strip's centre, with that strip's
stiffness k dx) before the end faces were seen; the tilted bodies above take the nose's face too, k pi d
/ 4 sin(theta) (2e-4 of the contact stiffness at theta = 1.7e-3 rad) and their strips cos(theta) of
theirs (1 - 1.5e-6): their measured figures move by less than 1e-4, within the tolerances as before. No
other test or example has a rigid body near a seabed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import tocabs
from _support.systems import RHO, G
from tocabs import Cable, CableType, Environment, InitialState, RigidBody, Section, Ship, System
from tocabs.model.errors import ModelError
from tocabs.model.seabed import RIGID_STRIPS, Seabed, rigid_contact_law

DEPTH, L, DIA, MASS, ROPE = 50.0, 4.0, 0.5, 2000.0, 10.0
A = DIA / 2
VOLUME = math.pi * DIA**2 / 4 * L
WET = (MASS - RHO * VOLUME) * G  # W', N
K = 3e6 * DIA  # N/m per m of hull
DX = L / RIGID_STRIPS
X = -L / 2 + DX * (np.arange(RIGID_STRIPS) + 0.5)  # strip centres from the hull's middle
PITCH_STIFFNESS = K * DX * np.sum(X**2)  # N m/rad


def lying(e: float = 0.0, mu: float = 0.5, speed: float = 0.0) -> System:
    """The cylinder, its mass centre e forward of its middle, on a rope from a tow point level with its axis."""
    inertia = (MASS * A * A / 2, MASS * (3 * A * A + L * L) / 12, MASS * (3 * A * A + L * L) / 12)
    body = RigidBody("sled", MASS, inertia, L, volume=VOLUME, centre_of_buoyancy=(-e, 0.0, 0.0),
                     attachment=(L / 2 - e, 0.0, 0.0), diameter=DIA)  # fmt: skip
    rope = CableType("rope", 0.02, RHO * math.pi * 0.02**2 / 4, tangential_drag=0.0)  # no wet weight, no drag along
    return System(
        cables=(Cable("line", (Section("rope", ROPE, 5),), body="sled"),),
        cable_types=(rope,),
        bodies=(body,),
        environment=Environment(water_depth=DEPTH, seabed=Seabed(friction_axial=mu, friction_lateral=mu)),
        ship=Ship(speed=speed, tow_point=(0.0, 0.0, DEPTH - A)),
    )


def settle(system: System) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Contact force N, pitch rad and mass-centre depth m over the last 2 s of a 10 s run from rest (the
    hull's contact damping is supercritical; friction damps the sliding)."""
    ds = tocabs.simulate(system, duration=10.0, output_interval=0.25, initial=InitialState.straight(5, 1)).dataset
    last = slice(-8, None)
    return (ds["seabed_contact_force"].values[last, -1], np.radians(ds["body_euler"].values[last, 0, 1]),
            ds["body_depth"].values[last, 0])  # fmt: skip


def test_level_body_rests_on_its_hull() -> None:
    """Contact force W' (measured within 3e-6 relative: the rope's own small motions), penetration
    W' / (k L) (1.95 mm; measured to 1e-9 m) and no tilt."""
    force, pitch, depth = settle(lying())
    assert force == pytest.approx(WET, rel=2e-5)
    assert depth + A - DEPTH == pytest.approx(WET / (K * L), abs=1e-7)
    assert np.abs(pitch).max() < 1e-7


def test_off_centre_weight_tilts_the_hull() -> None:
    """e = 0.2 m: theta = W e / (k dx sum x_i^2) = 4.917e-4 rad nose down (measured 4e-4 relative off:
    the contact points lie a sin(theta) aft of the strips' centres, a lever the formula leaves out),
    contact force W' (measured within 5e-5)."""
    e = 0.2
    force, pitch, _ = settle(lying(e))
    assert -pitch == pytest.approx(MASS * G * e / PITCH_STIFFNESS, rel=1e-3)
    assert MASS * G * e / PITCH_STIFFNESS == pytest.approx(12 * MASS * G * e / (K * L**3) / (1 - RIGID_STRIPS**-2))
    assert force == pytest.approx(WET, rel=2e-4)


def test_heavy_nose_rests_on_its_end() -> None:
    """e = 0.6 m (> 0.40 m): the hull lifts off aft and rests on a triangle of contact from the nose;
    theta = 2 W' / (k c^2) with c = 3 (L / 2 - W e / W') = 2.99 m (measured 0.5 % off: 15 strips of
    0.2 m carry the triangle), the contact ends within a strip of c from the nose, and the seabed
    carries W' (measured within 3e-5)."""
    e = 0.6
    c = 3 * (L / 2 - MASS * G * e / WET)
    force, pitch, depth = settle(lying(e))
    theta = -pitch[-1]
    assert theta == pytest.approx(2 * WET / (K * c * c), rel=1.5e-2)
    # the hull's bottom line at x forward of the mass centre: at depth z_cg + x sin(theta) + a cos(theta)
    bottom_nose = depth[-1] + (L / 2 - e) * math.sin(theta) + A * math.cos(theta) - DEPTH
    assert bottom_nose > 0.0
    contact = bottom_nose / math.sin(theta)  # from the nose to where the bottom leaves the seabed
    assert contact == pytest.approx(c, abs=DX)
    assert force == pytest.approx(WET, rel=1e-4)


@pytest.mark.parametrize("speed", [0.2, 0.008])
def test_dragged_body_needs_mu_n(speed: float) -> None:
    """Steady state dragged at V: friction mu N at V = 0.2 m/s above v_reg = 0.01 m/s and mu N V / v_reg at
    0.008 m/s (the regularised law; to round-off), the rope pulling that much (its drag along is 0), N = W'
    less the rope's small vertical pull (measured 1e-4 relative) and the tilt mu N a / (k dx sum x_i^2)
    (measured 0.3 % off: that pull's moment at the nose)."""
    mu = 0.5
    ds = tocabs.steady_state(lying(mu=mu, speed=speed)).dataset
    normal = ds["seabed_contact_force"].values[0, -1]
    friction = ds["seabed_friction_force"].values[0, -1]
    assert normal == pytest.approx(WET, rel=3e-4)
    assert -friction[0] == pytest.approx(mu * normal * min(1.0, speed / 0.01), rel=1e-9)
    assert abs(friction[1]) < 1e-6
    assert ds["joint_force"].values[0, 0, 0] == pytest.approx(-friction[0], rel=1e-6)
    pitch = math.radians(ds["body_euler"].values[0, 0, 1])
    assert -pitch == pytest.approx(-friction[0] * A / PITCH_STIFFNESS, rel=1e-2)


def test_body_without_volume_or_diameter_does_not_touch() -> None:
    """A hull diameter: given, else the spheroid's, else the cylinder of the volume and length; without
    any the body is a point on its cable and its hull does not touch (no strips)."""
    body = RigidBody("b", 10.0, (1.0, 1.0, 1.0), 2.0)
    assert body.hull_diameter == 0.0
    assert RigidBody("b", 10.0, (1.0, 1.0, 1.0), 2.0, volume=math.pi / 2).hull_diameter == pytest.approx(1.0)
    assert RigidBody("b", 10.0, (1.0, 1.0, 1.0), 2.0, volume=1.0, spheroid_diameter=0.4).hull_diameter == 0.4
    assert rigid_contact_law(Seabed(), body)[4:] == (0.0, 0.0, 0.0, 0.0)


def test_bad_hull_diameter() -> None:
    """A hull wider than it is long is refused, naming the key."""
    with pytest.raises(ModelError, match=r"bodies\.b\.diameter.*at most the length"):
        RigidBody("b", 10.0, (1.0, 1.0, 1.0), 2.0, diameter=3.0)


def standing(rise: float = 1.5) -> tuple[System, InitialState]:
    """The cylinder standing on its aft end (body x up), its centre of buoyancy ``rise`` above its mass
    centre (upright: the buoyancy V rho g at L / 2 above the face outweighs the weight's lever), on the
    rope from its top end, level with it; and its start: standing with the face on the seabed."""
    inertia = (MASS * A * A / 2, MASS * (3 * A * A + L * L) / 12, MASS * (3 * A * A + L * L) / 12)
    body = RigidBody("post", MASS, inertia, L, volume=VOLUME, centre_of_buoyancy=(rise, 0.0, 0.0),
                     attachment=(rise + L / 2, 0.0, 0.0), diameter=DIA)  # fmt: skip
    rope = CableType("rope", 0.02, RHO * math.pi * 0.02**2 / 4, tangential_drag=0.0)
    system = System(
        cables=(Cable("line", (Section("rope", ROPE, 5),), body="post"),),
        cable_types=(rope,),
        bodies=(body,),
        environment=Environment(water_depth=DEPTH, seabed=Seabed(friction_axial=0.5, friction_lateral=0.5)),
        ship=Ship(speed=0.0, tow_point=(0.0, 0.0, DEPTH - L)),
    )
    start = InitialState.straight(5, 1)
    start.body_attitudes[0] = [math.cos(math.pi / 4), 0.0, math.sin(math.pi / 4), 0.0]  # pitch 90 deg: nose up
    return system, start


def test_standing_body_rests_on_its_end_face() -> None:
    """A body standing on end presses with its end face, pi a^2 of kBot: stiffness k pi d / 4 (k = kBot d),
    the face W' / (k pi d / 4) = 19.9 mm deep (held to 1 um, as the level body's 0.1 um; before the faces
    were seen it rested on the lowest strip's centre, dx / 2 = 0.1 m deeper, with the strip's stiffness
    k dx), the seabed carrying W' (the rope is weightless and slack)."""
    rise = 1.5
    system, start = standing(rise)
    ds = tocabs.simulate(system, duration=10.0, output_interval=0.25, initial=start).dataset
    force = ds["seabed_contact_force"].values[-8:, -1]
    face = ds["body_depth"].values[-8:, 0] + (L / 2 - rise) - DEPTH  # the face L / 2 - rise below the mass centre
    assert force == pytest.approx(WET, rel=1e-4)
    assert face == pytest.approx(WET / (K * math.pi * DIA / 4), abs=1e-6)
