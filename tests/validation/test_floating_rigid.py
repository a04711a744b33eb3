"""A partly submerged rigid body (docs/floating.md): a 10 m spar of 1 m diameter and 5 t floating upright
(body x up), its mass centre 2 m above its bottom and its hull's middle 3 m above that, heave added mass
X_udot = -1000 kg for the whole hull (scaled by the submerged part), moored by a neutrally buoyant rope
held level with it 5 m down (no pull at rest, none to first order in heave).

By hand (Archimedes with the air above): the draft s solves rho g A s + rho_a g A (L - s) = m g,
s = (m - rho_a A L) / ((rho - rho_a) A) = 6.2064 m; the heave frequency is REFERENCES V13's
sqrt(rho g A_wp / (m + a33)) with a33 = (s / L) 1000 kg (the air's buoyancy lowers it by 0.06 %).

Which existing results change: rigid bodies crossing the free surface (their buoyancy, added mass and
drag now follow the submerged part of the hull instead of switching at the mass centre); no other test
or example has one there. A fully submerged body is unchanged.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import tocabs
from _support.systems import RHO, RHO_AIR, G
from tocabs import Cable, CableType, Environment, InitialState, RigidBody, Section, Ship, System
from tocabs.core.floating import hull_submergence
from tocabs.model.seabed import rigid_contact_law

L, DIA, MASS, A33 = 10.0, 1.0, 5000.0, 1000.0
AREA = math.pi * DIA**2 / 4
DRAFT = (MASS - RHO_AIR * AREA * L) / ((RHO - RHO_AIR) * AREA)
CG_DEPTH = DRAFT - 2.0  # the mass centre 2 m above the bottom


def spar(damped: bool, offset: float) -> System:
    """The spar, its rope's tow point ``offset`` m below where the rope lies level at the draft."""
    side = MASS * (3 * DIA**2 / 4 + L * L) / 12 + MASS * 9.0
    damping = (("X_u", -13000.0), ("Y_v", -5000.0), ("Z_w", -5000.0), ("M_q", -2e5), ("N_r", -2e5))
    body = RigidBody("spar", MASS, (MASS * DIA**2 / 8, side, side), L, volume=AREA * L,
                     centre_of_buoyancy=(3.0, 0.0, 0.0), attachment=(DRAFT - 2.0 - 5.0, 0.0, 0.0), diameter=DIA,
                     added_mass_coefficients=(("X_udot", -A33),), hydrodynamics=damping if damped else ())  # fmt: skip
    rope = CableType("rope", 0.02, RHO * math.pi * 0.02**2 / 4, tangential_drag=0.0)
    return System(
        cables=(Cable("line", (Section("rope", 10.0, 5),), body="spar"),),
        cable_types=(rope,),
        bodies=(body,),
        environment=Environment(free_surface=0.0),
        ship=Ship(speed=0.0, tow_point=(0.0, 0.0, 5.0 + offset)),
    )


def upright() -> InitialState:
    start = InitialState.straight(5, 1)
    start.body_attitudes[0] = (math.cos(math.pi / 4), 0.0, math.sin(math.pi / 4), 0.0)  # body x up
    return start


def test_spar_floats_at_its_draft() -> None:
    """Released 0.1 m deep and damped in every direction, the spar settles at the draft of Archimedes
    with the air, upright: over the last 20 s of 60 s within 5e-6 m of it (the neutral rope's slack links
    keep moving by a few micrometres; without the air's buoyancy it would sit 4.5 mm deeper)."""
    ds = tocabs.simulate(spar(True, 0.1), duration=60.0, output_interval=0.5, initial=upright()).dataset
    depth = ds["body_depth"].values[-40:, 0]
    assert np.abs(depth - CG_DEPTH).max() < 1e-5
    assert depth.mean() == pytest.approx(CG_DEPTH, abs=3e-6)
    assert ds["body_euler"].values[-1, 0, 1] == pytest.approx(90.0, abs=1e-4)  # pitch, deg


def test_spar_heaves_at_v13() -> None:
    """Undamped free heave from 0.1 m: the period of the zero crossings over 60 s against V13's
    sqrt(rho g A / (m + a33)) (measured 0.07 % below it: 0.06 % the air's buoyancy, the rest the rope's
    mass moving with it); required within 1 %, held to 0.2 %."""
    ds = tocabs.simulate(spar(False, 0.1), duration=60.0, output_interval=0.02, initial=upright()).dataset
    z = ds["body_depth"].values[:, 0] - CG_DEPTH
    t = ds["time"].values
    t = t / np.timedelta64(1, "s") if t.dtype.kind == "m" else t.astype(float)
    i = np.flatnonzero((z[:-1] > 0) & (z[1:] <= 0))
    crossings = t[i] - z[i] * (t[i + 1] - t[i]) / (z[i + 1] - z[i])
    omega = 2 * math.pi / np.diff(crossings).mean()
    v13 = math.sqrt(RHO * G * AREA / (MASS + DRAFT / L * A33))
    assert omega == pytest.approx(v13, rel=2e-3)


def test_hull_submergence_by_hand() -> None:
    """The hull's submerged fraction and centroids against geometry: vertical (the draft's share, the
    centroid of the submerged length), level (a circle's segment) and out of the water."""
    body = RigidBody("b", 10.0, (1.0, 1.0, 1.0), 2.0, volume=0.1, diameter=0.2)
    hull = np.array(rigid_contact_law(None, body))
    cw, ca = np.empty(3), np.empty(3)
    up = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])  # body x up
    assert hull_submergence(hull, up, 0.3, 0.0, cw, ca) == pytest.approx(0.65, rel=1e-12)
    assert cw[0] == pytest.approx(-1.0 + 0.65, rel=1e-12) and ca[0] == pytest.approx(0.65, rel=1e-12)
    level = np.eye(3)
    h = 0.05  # the axis 5 cm below the surface: the circle of radius 0.1 m submerged below a chord
    u = h / 0.1
    assert hull_submergence(hull, level, h, 0.0, cw, ca) == pytest.approx(
        (math.acos(-u) + u * math.sqrt(1 - u * u)) / math.pi, rel=1e-12
    )
    assert hull_submergence(hull, level, -0.2, 0.0, cw, ca) == 0.0
    assert hull_submergence(hull, level, 0.2, 0.0, cw, ca) == 1.0


def test_steady_failure_names_the_floating_rigid_body() -> None:
    """Where the steady solver fails with a floating rigid body its message says that the solver has no
    start for one and that a run settles it, not that the body changes medium at once (that is said
    only of buoyant bodies with no shape or hull)."""
    from tocabs.analysis.steady import _causes

    text = _causes(spar(True, 0.0))
    assert "floating rigid body ('spar')" in text and "a dynamic run settles it" in text
    assert "no shape or hull" not in text
