"""A partly submerged rigid body (docs/floating.md): a 10 m spar of 1 m diameter and 5 t floating upright
(body x up), its mass centre 2 m above its bottom and its hull's middle 3 m above that, heave added mass
X_udot = -1000 kg for the whole hull (scaled by the submerged part), moored by a neutrally buoyant rope
held level with it 5 m down (no pull at rest, none to first order in heave).

By hand (Archimedes with the air above): the draft s solves rho g A s + rho_a g A (L - s) = m g,
s = (m - rho_a A L) / ((rho - rho_a) A) = 6.2064 m; the heave frequency is REFERENCES V13's
sqrt(rho g A_wp / (m + a33)) with a33 = (s / L) 1000 kg (the air's buoyancy lowers it by 0.06 %).

Which existing results change: rigid bodies crossing the free surface (their buoyancy, added mass and
drag now follow the submerged part of the hull instead of switching at the mass centre); no other test
or example has one there. A fully submerged body is unchanged. The steady solver now starts a floating
rigid body upright at its draft (tocabs.analysis.floating): the spar has a steady state, in still water
and in a current, and a linearisation about it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import replace

import numpy as np
import pytest
import scipy.optimize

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


def test_steady_state_of_the_floating_spar_is_archimedes() -> None:
    """The steady solver's start for a floating rigid body (docs/floating.md): upright at the draft of
    Archimedes with the air. This test used to check the failure message (the solver had no start for a
    floating rigid body and said a run settles it); it now finds one. The spar on its level neutral
    rope (no pull): the mass centre at the hand draft's depth (measured 9e-16 m off; held to 1e-9 m,
    the solver's tolerance of 1e-10 rad on a 10 m rope), upright (its axis vertical to round-off, held
    to 1e-12: no net moment) and the rope without tension (5e-13 N, held to 1e-6 N); the same with the
    tow point 0.1 m lower (the rope then slopes, still without a pull). The message of a failure still
    names the body, now as one started upright at its draft, and not as one with no shape or hull; a spar
    whose rope cannot reach the surface is named as one the solver does not start at its draft."""
    from tocabs.analysis.initial import quaternion_matrix
    from tocabs.analysis.steady import _causes

    for offset in (0.0, 0.1):
        st = tocabs.steady_state(spar(True, offset))
        assert st.dataset["body_depth"].values[0, 0] == pytest.approx(CG_DEPTH, abs=1e-9)
        axis = quaternion_matrix(st.initial_state.body_attitudes[0])[:, 0]
        assert axis @ (0.0, 0.0, -1.0) == pytest.approx(1.0, abs=1e-12)
        assert np.abs(st.dataset["link_tension"].values).max() < 1e-6
    text = _causes(spar(True, 0.0))
    assert "floating rigid body ('spar')" in text and "starts it at its draft" in text
    assert "no shape or hull" not in text
    deep = replace(spar(True, 0.0), ship=Ship(speed=0.0, tow_point=(0.0, 0.0, 50.0)))  # its rope cannot reach up
    text = _causes(deep)
    assert "('spar') that the steady solver does not start at its draft" in text and "starts it at" not in text



@pytest.mark.parametrize("up", [1.0, -1.0], ids=["body-x-up", "body-x-down"])
def test_neutral_rope_round_off_is_not_compression(up: float) -> None:
    """The spar on its neutral rope carries no pull, so its tension is round-off of either sign (a few
    1e-13 N). The solver used to refuse any tension below -1e-9 of the largest one, itself round-off
    here: with the draft written as f L (f the submerged fraction) and the spar described with body x up,
    the rope came out at -4.9e-13 N and the steady state was refused as compression. Compression is now
    judged against the system's weight too (analysis.steady.COMPRESSION_ROUNDOFF): both descriptions of
    the same spar (body x up, and body x down with its centre of buoyancy and attachment mirrored) find
    the depth of Archimedes (measured 0 m and 9e-16 m off; held to 1e-9 m as above)."""
    fraction = (MASS - RHO_AIR * AREA * L) / ((RHO - RHO_AIR) * AREA * L)
    system = spar(True, 0.0)
    body = system.bodies[0]
    mirrored = replace(body, centre_of_buoyancy=(up * 3.0, 0.0, 0.0), attachment=(up * (fraction * L - 7.0), 0.0, 0.0))
    st = tocabs.steady_state(replace(system, bodies=(mirrored,)))
    assert st.dataset["body_depth"].values[0, 0] == pytest.approx(fraction * L - 2.0, abs=1e-9)
    assert np.abs(st.dataset["link_tension"].values).max() < 1e-6

CURRENT, DAMPING = 0.5, 5000.0  # m/s along X of R; N s/m, the same in every direction


def spar_in_current() -> System:
    """The damped spar in a uniform current, with the same linear damping along and across its axis (its
    drag then lies along the flow: -DAMPING (f + (1 - f) rho_a / rho) v_r at the mass centre) and a
    drag-free rope (straight, its tension the pull at the attachment)."""
    system = spar(True, 0.0)
    body = dataclasses.replace(system.bodies[0], hydrodynamics=(
        ("X_u", -DAMPING), ("Y_v", -DAMPING), ("Z_w", -DAMPING), ("M_q", -2e5), ("N_r", -2e5)))  # fmt: skip
    rope = dataclasses.replace(system.cable_types[0], normal_drag=0.0)
    env = Environment(free_surface=0.0, current=((0.0, CURRENT, 0.0, 0.0),))
    return dataclasses.replace(system, bodies=(body,), cable_types=(rope,), environment=env)


def test_spar_in_a_current_trims_by_hand() -> None:
    """The spar in a 0.5 m/s current leans downstream on its rope; by hand, in the x-z plane, with l the
    hull's length below the surface along its axis and theta its tilt from the vertical: the rope of
    tension T at angle phi above the horizontal (from the tow point 5 m deep to the attachment at
    depth (l - 1.2064) cos(theta)) carries the drag, T cos(phi) = DAMPING sc U with sc = f + (1 - f)
    rho_a / rho, f = l / L; the buoyancy of water and air carries the weight and the rope's downward pull,
    rho g A l + rho_a g A (L - l) = m g + T sin(phi); and the moments about the mass centre balance:
    the rope's T |x_t| cos(theta + phi) (x_t = -0.7936 m the attachment) and the Munk moment of the axial
    added mass, sc a33 U^2 sin(theta) cos(theta), against the restoring (B_w x_w + B_a x_a) sin(theta)
    of the buoyancies at the submerged and emerged parts' centroids on the axis, x_w = l / 2 - 2 and
    x_a = (l + L) / 2 - 2 from the mass centre (docs/floating.md: no waterplane-inertia term).
    Measured: theta 0.0227583 rad (1.30 deg), 1.1e-6 of it from the hand figure (the waterline strip's
    centroid, linear in its submerged fraction; without the Munk moment the hand figure would be 0.29 %
    lower), held to 3e-6; l and T 9e-12 relative (the solver's tolerance), held to 1e-10. A damped run of 20 s
    from it holds it (self-consistency: the depth within 5e-10 m, the pitch 6e-8 deg; held to 1e-8 m
    and 1e-6 deg)."""
    from tocabs.analysis.initial import quaternion_matrix

    st = tocabs.steady_state(spar_in_current())
    ds = st.dataset
    axis = quaternion_matrix(st.initial_state.body_attitudes[0])[:, 0]
    theta = math.atan2(axis[0], -axis[2])  # the top downstream
    draft = ds["body_depth"].values[0, 0] / math.cos(theta) + 2.0  # along the axis, from its bottom
    x_t = DRAFT - 7.0

    def rope(s: float, th: float) -> tuple[float, float, float]:
        """sc, phi and T at the axial draft s, m, and tilt th, rad."""
        sc = s / L + (1 - s / L) * RHO_AIR / RHO
        phi = math.asin((5.0 - (s - 2.0 - x_t) * math.cos(th)) / 10.0)
        return sc, phi, DAMPING * sc * CURRENT / math.cos(phi)

    def balance(v: np.ndarray) -> list[float]:
        s, th = v
        sc, phi, t = rope(s, th)
        wet, dry = RHO * G * AREA * s, RHO_AIR * G * AREA * (L - s)
        munk = sc * A33 * CURRENT**2 * math.sin(th) * math.cos(th)
        return [
            wet + dry - MASS * G - t * math.sin(phi),
            t * abs(x_t) * math.cos(th + phi) + munk - (wet * (s / 2 - 2.0) + dry * ((s + L) / 2 - 2.0)) * math.sin(th),
        ]

    s, th = scipy.optimize.fsolve(balance, [DRAFT, 0.0], xtol=1e-12)
    assert 0.02 < theta < 0.025
    assert theta == pytest.approx(th, rel=3e-6)
    assert draft == pytest.approx(s, rel=1e-10)
    assert ds["link_tension"].values[0, 0] == pytest.approx(rope(s, th)[2], rel=1e-10)
    run = tocabs.simulate(spar_in_current(), duration=20.0, output_interval=1.0, initial=st.initial_state)
    assert run.ok, run.status
    assert np.abs(run.dataset["body_depth"].values[:, 0] - ds["body_depth"].values[0, 0]).max() < 1e-8
    assert np.abs(run.dataset["body_euler"].values[:, 0, 1] - ds["body_euler"].values[0, 0, 1]).max() < 1e-6


def test_linearised_spar_heaves_at_v13() -> None:
    """The undamped spar's linearisation about its steady state: the heave mode (the largest vertical
    motion of the attachment node) at 1.184565 rad/s against V13's sqrt(rho g A / (m + a33)) =
    1.185355 (measured 0.067 % below it, as the free heave of test_spar_heaves_at_v13: the air's
    buoyancy and the rope's mass moving with it); held to 0.2 % (V13 asks 1 %). The waterplane
    stiffness rho g A is the finite difference of the hull's submerged volume in the right-hand side
    and a33 the added mass scaled by the submerged part: the linearisation needs nothing of its own."""
    modes = tocabs.linearize(spar(False, 0.0)).modes()
    k = int(np.argmax(np.abs(modes["node_shape"].values[:, -1, 2])))
    v13 = math.sqrt(RHO * G * AREA / (MASS + DRAFT / L * A33))
    assert modes["natural_frequency"].values[k] == pytest.approx(v13, rel=2e-3)
    assert modes["damping_ratio"].values[k] == pytest.approx(0.0, abs=1e-6)
