"""A winged rigid body towed at constant speed: steady pitch from the balance of moments about its attachment.

Paper Eqs. 17-19 and 27-29 (towed body K with control surfaces; the paper's example body 1 has a
depressor wing and "the cable attachment point is above and in front of the mass center"); body
force laws of tocabs.model.rigid (SNAME derivatives, lifting surfaces) and the Kirchhoff terms of
REFERENCES V4 (the Munk moment of a body moving at an angle of attack).

In steady towing at speed U the body moves at constant velocity without turning, so the force of
the cable, which acts at the attachment point, balances every other load on the body, and the
moments of those loads about the attachment point cancel. :func:`attachment_pitch_moment` writes
the loads independently of the engine from the documented force laws -- weight at the mass centre,
buoyancy at the centre of buoyancy, the hydrodynamic derivatives, the lifting surfaces and the
ideal-fluid (Munk) moment -(v x A v) -- and brentq solves for the pitch at which the moment
vanishes. The simulation starts from ``start = "straight"`` and must settle there; the cable force
it reports must equal minus the sum of the loads. Flipping the wing deflection reverses its lift.
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import pytest
from scipy.optimize import brentq

import tocabs
from tocabs import Cable, CableType, LiftingSurface, RigidBody, Section, Ship, System

RHO, G = 1025.0, 9.81
SPEED = 3.0  # m/s
MASS = 50.0
WET_WEIGHT = 50.0  # N
VOLUME = (MASS * G - WET_WEIGHT) / (RHO * G)
INERTIA = (2.0, 8.0, 8.0)
LENGTH, DIAMETER = 1.5, 0.25  # m; Lamb's prolate-spheroid added mass
ATTACHMENT = (0.25, 0.0, -0.2)  # above and forward of the mass centre
BUOYANCY_CENTRE = (0.0, 0.0, -0.03)
HYDRODYNAMICS = {
    "X_uu": -10.0,
    "Y_vv": -100.0,
    "Z_ww": -100.0,
    "Z_uw": -30.0,
    "Y_uv": -30.0,
    "M_uw": 5.0,
    "N_uv": -5.0,
    "M_q": -20.0,
    "N_r": -20.0,
    "K_p": -2.0,
}
DEFLECTION = 0.08  # rad
# no cable added mass: the settling tolerances below were measured without it (with Can = 1 the wire settles
# more slowly: joint force 7.8e-10 from its balance after 60 s); the equilibrium does not depend on it
CABLE = CableType("wire", diameter=0.01, mass_per_length=0.2, normal_drag=1.2, tangential_drag=0.01,
                  normal_added_mass=0.0)  # fmt: skip


def surfaces(span_y: float, deflection: float) -> tuple[LiftingSurface, ...]:
    """The main wing (span along span_y * y, zero incidence, deflection in rad), a horizontal tail and a fin."""
    at = ("bodies", "fish", "surfaces")
    return (
        LiftingSurface("wing", area=0.04, position=(-0.1, 0.0, 0.0), span_axis=(0.0, span_y, 0.0),
                       deflection=deflection, induced_drag=0.05, location=at),
        LiftingSurface("tail", area=0.03, position=(-0.6, 0.0, 0.0), span_axis=(0.0, 1.0, 0.0), location=at),
        LiftingSurface("fin", area=0.03, position=(-0.6, 0.0, -0.1), span_axis=(0.0, 0.0, -1.0), location=at),
    )  # fmt: skip


def towed_system(span_y: float, deflection: float) -> System:
    body = RigidBody(
        "fish",
        mass=MASS,
        inertia=INERTIA,
        length=LENGTH,
        volume=VOLUME,
        centre_of_buoyancy=BUOYANCY_CENTRE,
        attachment=ATTACHMENT,
        spheroid_diameter=DIAMETER,
        hydrodynamics=tuple(HYDRODYNAMICS.items()),
        surfaces=surfaces(span_y, deflection),
    )
    cable = Cable("tow", (Section("wire", 3.0, 3),), body="fish")
    return System((cable,), (CABLE,), (body,), ship=Ship(speed=SPEED))


# ---------------------------------------------------------------- independent steady-state loads (numpy)
MOTION = "uvwpqr"
FORCE = "XYZKMN"


def lamb_added_mass() -> np.ndarray:
    """Translational added mass diag(k1, k2, k2) m_f of the spheroid, Lamb's coefficients from their integrals."""
    from scipy.integrate import quad

    a, b = LENGTH / 2, DIAMETER / 2
    alpha0 = a * b * b * quad(lambda s: 1 / ((a * a + s) ** 1.5 * (b * b + s)), 0, np.inf, epsrel=1e-13)[0]
    beta0 = a * b * b * quad(lambda s: 1 / ((a * a + s) ** 0.5 * (b * b + s) ** 2), 0, np.inf, epsrel=1e-13)[0]
    mf = 4 / 3 * math.pi * RHO * a * b * b
    return np.diag([alpha0 / (2 - alpha0), beta0 / (2 - beta0), beta0 / (2 - beta0)]) * mf


ADDED_TRANSLATION = lamb_added_mass()


def surface_force(srf: LiftingSurface, v: np.ndarray, deflection: float) -> np.ndarray:
    """Lift and drag (body axes) of a surface whose centre moves at v through the fluid (LiftingSurface docs)."""
    span, chord = np.array(srf.span_axis), np.array(srf.chord_axis)
    vp = v - (v @ span) * span
    speed = np.linalg.norm(vp)
    normal = np.cross(chord, span)
    alpha = math.atan2(vp @ normal, vp @ chord) + deflection
    cl = srf.lift_slope * float(np.clip(alpha, -srf.stall_angle, srf.stall_angle))
    cd = srf.zero_lift_drag + srf.induced_drag * cl * cl
    q = 0.5 * RHO * srf.area * speed * speed
    return q * (cl * np.cross(span, vp / speed) - cd * vp / speed)


def steady_loads(
    pitch: float, span_y: float, deflection: float, skip: tuple[str, ...] = ()
) -> tuple[np.ndarray, np.ndarray]:
    """Force and moment about the mass centre (body axes) of everything but the cable (and the surfaces named in
    skip), in steady towing at pitch (rad).
    """
    c, s = math.cos(pitch), math.sin(pitch)
    body_to_r = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])  # pitch about y, nose up positive
    v = body_to_r.T @ np.array([SPEED, 0.0, 0.0])  # velocity relative to still water, body axes
    down = body_to_r.T @ np.array([0.0, 0.0, 1.0])
    force = MASS * G * down - RHO * VOLUME * G * down
    moment = np.cross(BUOYANCY_CENTRE, -RHO * VOLUME * G * down)
    motion = np.concatenate([v, np.zeros(3)])  # (u, v, w, p, q, r); no rotation in steady towing
    loads = np.zeros(6)
    for name, coefficient in HYDRODYNAMICS.items():
        a = motion[MOTION.index(name[2])]
        if len(name) == 3:  # F_a: linear
            term = coefficient * a
        elif name[2] == name[3]:  # F_aa: a |a|
            term = coefficient * a * abs(a)
        else:  # F_ab: a b
            term = coefficient * a * motion[MOTION.index(name[3])]
        loads[FORCE.index(name[0])] += term
    force = force + loads[:3]
    moment = moment + loads[3:]
    for srf in surfaces(span_y, deflection):
        if srf.name in skip:
            continue
        f = surface_force(srf, v, srf.deflection(0.0))
        force = force + f
        moment = moment + np.cross(srf.position, f)
    moment = moment - np.cross(v, ADDED_TRANSLATION @ v)  # Munk moment of the ideal fluid
    return force, moment


def attachment_pitch_moment(pitch: float, span_y: float, deflection: float) -> float:
    """Pitching moment about the attachment point of all loads but the cable's (N m)."""
    force, moment = steady_loads(pitch, span_y, deflection)
    return float((moment - np.cross(ATTACHMENT, force))[1])


def equilibrium_pitch(span_y: float, deflection: float) -> float:
    """The pitch (rad) where the moments about the attachment point balance, in the stable branch near level."""
    grid = np.radians(np.linspace(-40.0, 40.0, 161))
    values = np.array([attachment_pitch_moment(p, span_y, deflection) for p in grid])
    # a stable equilibrium: the moment falls through zero as the pitch rises
    k = [i for i in range(len(grid) - 1) if values[i] > 0 >= values[i + 1]]
    assert len(k) == 1, "expected one stable pitch equilibrium"
    return brentq(attachment_pitch_moment, grid[k[0]], grid[k[0] + 1], args=(span_y, deflection), xtol=1e-14)


@cache
def settled(span_y: float, deflection: float):
    """The dataset of a 60 s run from the straight start (links along -x of M, body level, at rest in M)."""
    result = tocabs.simulate(
        towed_system(span_y, deflection), duration=60.0, output_interval=0.5, rtol=1e-9, atol=1e-9, start="straight"
    )
    assert result.ok, result.status
    return result.dataset


CASES = [(-1.0, DEFLECTION), (-1.0, -DEFLECTION), (-1.0, 0.0), (1.0, DEFLECTION)]


@pytest.mark.parametrize(("span_y", "deflection"), CASES)
def test_settles_at_pitch_balancing_moments_about_attachment(span_y, deflection):
    """From the straight start the body settles at the pitch where moments about its attachment vanish.

    Measured over the four cases after 60 s: pitch within 4.6e-9 deg of the independent moment
    balance, still moving by 1.3e-7 deg over the last 10 s, joint force within 2.3e-10 of the other
    loads (relative), speed through the water within 1.2e-10 m/s: held to 1.5e-8 deg, 4e-7 deg,
    6e-10 and 4e-10 m/s.
    """
    ds = settled(span_y, deflection)
    pitch = ds.body_euler.sel(body="fish", angle="pitch").values
    euler = ds.body_euler.sel(body="fish").values
    assert np.abs(pitch[-21:] - pitch[-1]).max() < 4e-7, "not settled over the last 10 s"
    assert np.abs(euler[:, [0, 2]]).max() < 1e-9  # symmetric: no yaw, no roll
    expected = math.degrees(equilibrium_pitch(span_y, deflection))
    assert pitch[-1] == pytest.approx(expected, abs=1.5e-8), f"pitch {pitch[-1]:.7f} deg vs equilibrium {expected:.7f}"
    # the cable force on the body balances all other loads (body axes)
    force, _ = steady_loads(math.radians(expected), span_y, deflection)
    joint = ds.joint_force.sel(body="fish").values[-1]
    assert joint == pytest.approx(-force, abs=6e-10 * np.linalg.norm(force))
    # its speed through the water is the ship's, along the body axes at that pitch
    u = ds.body_velocity.sel(body="fish").values[-1]
    p = math.radians(expected)
    assert u == pytest.approx([SPEED * math.cos(p), 0.0, SPEED * math.sin(p)], abs=4e-10)
    assert ds.surface_deflection.sel(surface="fish.wing").values == pytest.approx(math.degrees(deflection))


def test_reversing_deflection_reverses_lift():
    """Deflection +d and -d (zero incidence) give wing lifts of opposite sign: the depressor (span -y) pulls the body
    down for +d and up for -d, so it runs deeper and the cable carries more vertical load. A wing with span +y is its
    mirror: span +y at +d is the same wing as span -y at -d.
    """
    lift = {}
    engine_lift = {}
    vertical = {}
    depth = {}
    for d in (DEFLECTION, 0.0, -DEFLECTION):
        ds = settled(-1.0, d)
        pitch = math.radians(float(ds.body_euler.sel(body="fish", angle="pitch").values[-1]))
        v = ds.body_velocity.sel(body="fish").values[-1]
        wing = surfaces(-1.0, d)[0]
        f = surface_force(wing, v, math.radians(float(ds.surface_deflection.sel(surface="fish.wing").values[-1])))
        c, s = math.cos(pitch), math.sin(pitch)
        lift[d] = -(-s * f[0] + c * f[2])  # upward (-Z of R) component of the wing force
        joint = ds.joint_force.sel(body="fish").values[-1]
        # the engine's wing force: what the cable balances beyond all the other (independently computed) loads
        others, _ = steady_loads(pitch, -1.0, d, skip=("wing",))
        engine_wing = -joint - others
        engine_lift[d] = -(-s * engine_wing[0] + c * engine_wing[2])
        vertical[d] = -s * joint[0] + c * joint[2]  # Z (down) component in R of the cable's pull on the body
        depth[d] = float(ds.body_depth.sel(body="fish").values[-1])
    assert lift[DEFLECTION] < 0 < lift[-DEFLECTION], lift
    assert engine_lift[DEFLECTION] < 0 < engine_lift[-DEFLECTION], engine_lift
    for d in lift:
        assert engine_lift[d] == pytest.approx(lift[d], abs=1e-6 * abs(lift[DEFLECTION])), d
    assert vertical[DEFLECTION] < vertical[0.0] < vertical[-DEFLECTION], vertical
    assert depth[DEFLECTION] > depth[0.0] > depth[-DEFLECTION], depth
    # the mirror wing
    mirror = settled(1.0, DEFLECTION)
    same = settled(-1.0, -DEFLECTION)
    for name in ("body_euler", "body_depth", "joint_force", "link_tension"):
        assert np.allclose(mirror[name].values, same[name].values, rtol=1e-9, atol=1e-9), name
