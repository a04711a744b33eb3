"""Smooth tow-point motion and genuine velocity jumps by impulse-momentum (issue 13, item 1; DESIGN §2).

Node velocities are built from rates relative to the tow point, so a jump in the tow point's velocity would move
the whole cable rigidly. tocabs therefore (docs/case-file.md):
- ramps each harmonic in over ``ramp`` (default one period) by r(s) = 10 s^3 - 15 s^4 + 6 s^5, s = (t - start)/ramp,
- blends the speed and heading schedules at each breakpoint with a parabola over a window ``ship.blend`` wide,
  so U' and psi' are continuous, and includes psi'' z x p in the tow point's acceleration,
- takes the velocity jump of a harmonic with ramp = 0 by impulse-momentum through the tension matrix.

References derived here: the tow point's R-frame velocity and acceleration are the time derivatives of its
position O(t) + R(psi) p(t) (checked by central differences); a chain's impulsive tensions J_j satisfy, with
node momenta m_k dv_k = -J_{k-1} u_{k-1} + J_k u_k and inextensible links u_j . (dv_{j+1} - dv_j) = 0, a
tridiagonal system (solved densely here), and for two links by hand (below).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import tocabs
from tocabs import (
    Cable,
    CableType,
    Environment,
    Harmonic,
    InitialState,
    PointBody,
    Schedule,
    Section,
    Ship,
    SimulationSettings,
    System,
)
from tocabs.core.layout import TP_ACC, TP_POS, TP_PSI, TP_SIZE, TP_VEL
from tocabs.core.motion import blended, frame_motion
from tocabs.core.prepared import prepare
from tocabs.model import ModelError


def smootherstep(s: float) -> float:
    s = min(max(s, 0.0), 1.0)
    return s**3 * (10 - 15 * s + 6 * s * s)


def kinematics(system: System, t: float) -> np.ndarray:
    pr = prepare(system)
    out = np.zeros(TP_SIZE)
    frame_motion(t, pr.arrays, pr.drive, out)
    return out


def chain(n_links: int = 1, motion: tuple[Harmonic, ...] = (), **ship) -> System:
    return System(
        cables=[Cable("c", [Section("w", 10.0 * n_links, n_links)], body="b")],
        cable_types=[CableType("w", 0.01, 2.0, normal_drag=0.0, tangential_drag=0.0)],
        bodies=[PointBody("b", mass=30.0)],
        environment=Environment(fluid="vacuum", gravity=0.0),
        ship=Ship(tow_point_motion=motion, **ship),
    )


# ---------------------------------------------------------------- ramps
def test_ramped_harmonic_is_the_documented_displacement_and_c2() -> None:
    """Displacement r((t - start)/ramp) a sin(omega (t - start) + phase); velocity and acceleration are its
    derivatives (central differences, 1e-7), zero at the start, and the plain harmonic after the ramp."""
    h = Harmonic("z", 1.5, 6.0, phase=0.7, start=2.0, ramp=9.0)
    assert Harmonic("z", 1.5, 6.0).ramp == 6.0  # default: one period
    system = chain(motion=(h,))
    om = 2 * math.pi / 6.0
    for t in (1.0, 2.0, 2.3, 5.0, 10.9, 11.0, 15.0):
        k = kinematics(system, t)
        expected = smootherstep((t - 2.0) / 9.0) * 1.5 * math.sin(om * (t - 2.0) + 0.7) if t >= 2.0 else 0.0
        assert k[TP_POS + 2] == pytest.approx(expected, abs=1e-14)
        dt = 1e-5
        zp, zm = kinematics(system, t + dt)[TP_POS + 2], kinematics(system, t - dt)[TP_POS + 2]
        vp, vm = kinematics(system, t + dt)[TP_VEL + 2], kinematics(system, t - dt)[TP_VEL + 2]
        assert k[TP_VEL + 2] == pytest.approx((zp - zm) / (2 * dt), abs=1e-7)
        assert k[TP_ACC + 2] == pytest.approx((vp - vm) / (2 * dt), abs=1e-6)
    start = kinematics(system, 2.0)
    assert start[TP_VEL + 2] == 0.0 and start[TP_ACC + 2] == 0.0
    arg = om * (12.5 - 2.0) + 0.7  # after the ramp: the plain harmonic
    after = kinematics(system, 12.5)[[TP_POS + 2, TP_VEL + 2, TP_ACC + 2]]
    assert after == pytest.approx(1.5 * np.array([math.sin(arg), om * math.cos(arg), -om * om * math.sin(arg)]))


def test_ramp_zero_after_start_refuses_a_displacement_jump() -> None:
    with pytest.raises(ModelError, match=r"tow_point_motion\[0\]\.phase"):
        Harmonic("z", 1.0, 6.0, phase=0.5, start=3.0, ramp=0.0)
    with pytest.raises(ModelError, match=r"tow_point_motion\[0\]\.ramp"):
        Harmonic("z", 1.0, 6.0, ramp=-1.0)
    Harmonic("z", 1.0, 6.0, phase=math.pi, start=3.0, ramp=0.0)  # a velocity jump only: allowed
    Harmonic("z", 1.0, 6.0, phase=0.5, ramp=0.0)  # at t = 0: the initial displacement, no jump


# ---------------------------------------------------------------- schedule blends
def test_schedule_blend_windows_and_parabola() -> None:
    """Windows blend / 2 each side, shortened to half the gap to a neighbour and to start at t >= 0; the blended
    schedule equals the piecewise-linear one outside them, with a continuous slope and the documented parabola."""
    s = Schedule((0.0, 10.0, 11.0, 30.0), (0.0, 5.0, 5.0, -14.0), ("ship", "speed"))
    assert s.blend_half_widths(4.0) == (0.0, 0.5, 0.5, 2.0)
    assert Schedule.constant(3.0).blend_half_widths(4.0) == (0.0,)
    ts, vs = np.asarray(s.times), np.asarray(s.values)
    hw = np.asarray(s.blend_half_widths(4.0))
    for t in (-1.0, 0.0, 5.0, 9.4, 10.5, 20.0, 27.9, 32.1, 40.0):
        assert blended(t, ts, vs, hw)[0] == pytest.approx(s(t), abs=1e-13)
    for tk, h in zip(ts[1:], hw[1:], strict=True):  # slope continuous at the window edges
        for edge in (tk - h, tk + h):
            left, right = blended(edge - 1e-9, ts, vs, hw), blended(edge + 1e-9, ts, vs, hw)
            assert left[0] == pytest.approx(right[0], abs=1e-8) and left[1] == pytest.approx(right[1], abs=1e-7)
    # inside the window of t = 30 s (slopes -1 before, 0 after): v_k + s0 (t - t_k) + (s1 - s0) tau^2 / (4 h)
    t = 29.0
    value, slope, curvature = blended(t, ts, vs, hw)
    assert value == pytest.approx(-14.0 - 1.0 * (t - 30.0) + 1.0 * (t - 28.0) ** 2 / 8.0, abs=1e-13)
    assert (slope, curvature) == pytest.approx((-1.0 + (t - 28.0) / 4.0, 0.25), abs=1e-13)


def test_tow_point_in_a_blended_turn_is_differentiable() -> None:
    """A tow point 40 m aft and 5 m to starboard of M's origin during a blended turn with a speed change: its R-frame
    velocity is the derivative of O(t) + R(psi) p (O from the blended speed and heading), its acceleration the
    derivative of the velocity, including psi'' z x p (1e-6 by central differences; without that term the
    acceleration is off by psi'' |p| = 0.22 m/s^2 here)."""
    heading = Schedule((0.0, 10.0, 40.0), (0.0, 0.0, math.radians(90.0)), ("ship", "heading"))
    speed = Schedule((0.0, 10.0, 20.0), (4.0, 4.0, 2.0), ("ship", "speed"))
    system = chain(speed=speed, heading=heading, tow_point=(-40.0, 5.0, 3.0), blend=6.0)
    p = np.array([-40.0, 5.0])
    dt = 1e-4

    def origin_velocity(t):
        k = kinematics(system, t)
        return k[-1] * np.array([math.cos(k[TP_PSI]), math.sin(k[TP_PSI])])

    def offset(t):
        psi = kinematics(system, t)[TP_PSI]
        c, s = math.cos(psi), math.sin(psi)
        return np.array([[c, -s], [s, c]]) @ p

    for t in (8.0, 9.5, 10.0, 11.0, 12.9, 15.0, 20.0, 38.0, 40.0, 42.5):
        k = kinematics(system, t)
        v = origin_velocity(t) + (offset(t + dt) - offset(t - dt)) / (2 * dt)
        assert k[TP_VEL : TP_VEL + 2] == pytest.approx(v, abs=1e-6)
        vp, vm = kinematics(system, t + dt)[TP_VEL : TP_VEL + 2], kinematics(system, t - dt)[TP_VEL : TP_VEL + 2]
        assert k[TP_ACC : TP_ACC + 2] == pytest.approx((vp - vm) / (2 * dt), abs=1e-6)
    # the heading rate is continuous at the turn's start (t = 10 s): no velocity jump of the offset tow point
    before, after = kinematics(system, 10.0 - 3.0 - 1e-9), kinematics(system, 10.0 + 3.0 + 1e-9)
    assert kinematics(system, 7.0 - 1e-9)[TP_VEL : TP_VEL + 3] == pytest.approx(
        kinematics(system, 7.0 + 1e-9)[TP_VEL : TP_VEL + 3], abs=1e-7
    )
    assert before[1] == 0.0 and after[1] == pytest.approx(math.radians(90.0) / 30.0, rel=1e-12)


# ---------------------------------------------------------------- impulse-momentum
def chain_impulse(u: np.ndarray, masses: np.ndarray, dv0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Impulsive tensions J (N,) and node velocity changes dv (N+1, 3) of a chain, tow point velocity step dv0.

    u: (N, 3) link directions from the tow point down; masses: (N,) inertial masses of nodes 1..N, or (N, 3, 3)
    their mass matrices (with the cable's added mass). Unknowns J_j; equations u_j . (dv_{j+1} - dv_j) = 0 with
    M_k dv_k = -J_{k-1} u_{k-1} + J_k u_k (J_N = 0), dv_0 given: a tridiagonal system, solved densely
    (independently of tocabs' tree elimination).
    """
    n = len(masses)

    def node_dv(jv: np.ndarray) -> np.ndarray:
        dv = np.zeros((n + 1, 3))
        dv[0] = dv0
        for k in range(1, n + 1):
            f = -jv[k - 1] * u[k - 1] + (jv[k] * u[k] if k < n else 0.0)
            dv[k] = f / masses[k - 1] if np.ndim(masses) == 1 else np.linalg.solve(masses[k - 1], f)
        return dv

    def residual(jv: np.ndarray) -> np.ndarray:
        dv = node_dv(jv)
        return np.array([u[j] @ (dv[j + 1] - dv[j]) for j in range(n)])

    r0 = residual(np.zeros(n))
    matrix = np.column_stack([residual(e) - r0 for e in np.eye(n)])  # linear in J: its columns
    jv = np.linalg.solve(matrix, -r0)
    return jv, node_dv(jv)


def after_jump(system: System, t_jump: float, initial: InitialState | None = None) -> np.ndarray:
    """Node velocities relative to the tow point in M (N+1, 3) in the state just after t_jump (a run ending there)."""
    result = tocabs.simulate(system, duration=t_jump, output_interval=t_jump, initial=initial)
    assert result.ok, result.status
    state = result.final_state
    lengths = [s.length / s.links for c in system.cables for s in c.sections for _ in range(s.links)]
    rel = np.vstack([np.zeros(3), np.cumsum(np.asarray(lengths)[:, None] * state.rates, axis=0)])
    return rel


def test_impulse_two_link_chain_by_hand() -> None:
    """Two links (no gravity, no fluid) at 50 deg to each other, at rest; the tow point's velocity steps by
    a omega = 0.5 m/s along z at t = 1 s (ramp 0). By hand: with g = u_0 . dv_0, c = u_0 . u_1, s^2 = 1 - c^2,
        J_0 = -g m_1 (m_1 + m_2) / (m_1 + m_2 s^2),   J_1 = J_0 c m_2 / (m_1 + m_2),
        dv_2 = -J_1 u_1 / m_2,   dv_1 = (-J_0 u_0 + J_1 u_1) / m_1.
    Measured to 2e-16 m/s; tolerance 1e-13. The rigid shift would move both by dv_0."""
    u0 = np.array([math.sin(0.3), 0.0, math.cos(0.3)])
    u1 = np.array([math.sin(0.3 + math.radians(50)), 0.0, math.cos(0.3 + math.radians(50))])
    motion = (Harmonic("z", 0.5 * 4.0 / (2 * math.pi), 4.0, start=1.0, ramp=0.0),)
    system = chain(2, motion)
    initial = InitialState(np.array([u0, u1]), np.zeros((2, 3)))
    m1, m2 = 2.0 * 10.0, 2.0 * 10.0 / 2 + 30.0  # node 1: two half links; node 2: a half link and the body
    dv0 = np.array([0.0, 0.0, 0.5])
    g, c = u0 @ dv0, u0 @ u1
    j0 = -g * m1 * (m1 + m2) / (m1 + m2 * (1 - c * c))
    j1 = j0 * c * m2 / (m1 + m2)
    dv1, dv2 = (-j0 * u0 + j1 * u1) / m1, -j1 * u1 / m2
    rel = after_jump(system, 1.0, initial)
    assert rel[1] + dv0 == pytest.approx(dv1, abs=1e-13)
    assert rel[2] + dv0 == pytest.approx(dv2, abs=1e-13)
    jv, dv = chain_impulse(np.array([u0, u1]), np.array([m1, m2]), dv0)  # the tridiagonal solution agrees
    assert jv == pytest.approx([j0, j1], rel=1e-13)
    assert dv[1:] == pytest.approx(np.array([dv1, dv2]), abs=1e-14)


def towed(motion: tuple[Harmonic, ...], duration: float = 60.0, cable_added_mass: float = 1.0) -> System:
    """A 200 m tow at 2 m/s, 20 links of 10 m, a 400 kg body with added mass (the issue's quoted case's scale);
    the cable's normal added mass ``cable_added_mass``."""
    return System(
        cables=[Cable("main", [Section("c", 200.0, 20)], body="fish")],
        cable_types=[
            CableType("c", 0.02, 1.0, normal_drag=1.2, tangential_drag=0.01, normal_added_mass=cable_added_mass)
        ],
        bodies=[PointBody("fish", mass=400.0, volume=0.1, drag_area=0.4, added_mass_coefficient=0.5)],
        ship=Ship(speed=2.0, tow_point_motion=motion),
        simulation=SimulationSettings(duration=duration, output_interval=0.05),
    )


@pytest.mark.parametrize("can", [0.0, 1.0])
def test_impulse_200_m_tow_against_the_chain_solution(can: float) -> None:
    """Heave 1 m / 6 s switched on at full amplitude at 20 s (ramp 0): the tow point's velocity steps by
    a omega = 1.047 m/s. Every node's velocity step equals the chain's impulse-momentum solution from the state at
    20 s (measured to 7e-14 m/s; tolerance 2e-13): the body's by 0.117 m/s, not the rigid shift of 1.047 m/s.
    With the cable's added mass (Can = 1) each free node's mass is the 3x3 m I + sum of its links' halves of
    Can rho pi d^2 / 4 l (I - u u^T) (docs/added-mass.md; none at the body's node)."""
    motion = (Harmonic("z", 1.0, 6.0, start=20.0, ramp=0.0),)
    before = tocabs.simulate(towed((), cable_added_mass=can), duration=20.0, output_interval=20.0)
    jumped = after_jump(towed(motion, cable_added_mass=can), 20.0)
    state = before.final_state
    lengths = np.full(20, 10.0)
    rel_before = np.vstack([np.zeros(3), np.cumsum(lengths[:, None] * state.rates, axis=0)])
    u = state.directions
    half = 0.5 * can * 1025.0 * math.pi * 0.02**2 / 4 * 10.0
    normal = half * (np.eye(3) - np.einsum("ji,jk->jik", u, u))  # (N, 3, 3): each link's half, normal to it
    masses = np.tile(10.0 * np.eye(3), (20, 1, 1))
    masses[:-1] += normal[:-1] + normal[1:]  # node k = 1..N-1 takes from links k-1 and k
    masses[-1] = (5.0 + 400.0 + 0.5 * 1025.0 * 0.1) * np.eye(3)
    dv0 = np.array([0.0, 0.0, 2 * math.pi / 6.0])
    _, dv = chain_impulse(state.directions, masses, dv0)
    step = jumped - rel_before + dv0
    assert step == pytest.approx(dv, abs=2e-13)
    assert np.linalg.norm(step[-1]) < 0.15 * np.linalg.norm(dv0)


def test_ramped_heave_has_no_velocity_jump_and_a_smooth_tension() -> None:
    """The same heave with the default ramp (one period) from the steady tow at t = 0: the cable starts at rest in M
    and the tow tension changes by 0.2 N over the first 0.05 s (with ramp = 0 it drops by 1420 N at once)."""
    result = tocabs.simulate(towed((Harmonic("z", 1.0, 6.0),), duration=1.0))
    assert result.ok, result.status
    tension = result.dataset.tow_tension.values
    assert abs(tension[1] - tension[0]) < 0.5
    jumped = tocabs.simulate(towed((Harmonic("z", 1.0, 6.0, ramp=0.0),), duration=1.0))
    assert abs(jumped.dataset.tow_tension.values[1] - tension[0]) > 500.0


def test_impulse_on_a_rigid_body_pendulum() -> None:
    """A link (lumped mass mu at its lower node) with a rigid body hanging from it by a joint d above its mass
    centre (the compound pendulum of test_compound_pendulum.py), at rest at link angle theta = 0.4 rad and body
    pitch phi = -0.3 rad (both from the downward vertical), no gravity; the support's velocity steps by dv_0 = 0.3 m/s
    down at t = 1 s (ramp 0). With the support's velocity prescribed, the momenta conjugate to the free coordinates
    are continuous across the impulse (the support's impulse does no work on them); from rest, with
    T = 1/2 mu v_N^2 + 1/2 m v_G^2 + 1/2 J phi'^2, e_theta = (cos theta, -sin theta), e_phi likewise (x, z):
        mu l (dv_0.e_theta + l theta') + m l (dv_0.e_theta + l theta' + d cos(theta - phi) phi') = 0,
        m d (dv_0.e_phi + l cos(theta - phi) theta' + d phi') + J phi' = 0.
    The link rate and the body's pitch rate after the jump match to 1e-13 (measured 1e-16)."""
    from tocabs import RigidBody
    from tocabs.analysis.initial import quaternion_from_euler

    mu, m, j, ll, d, dv0 = 2.0, 10.0, 2.0, 1.0, 0.5, 0.3
    theta, phi = 0.4, -0.3
    rod = CableType("rod", diameter=1e-3, mass_per_length=2 * mu / ll, normal_drag=0.0, tangential_drag=0.0)
    body = RigidBody("bob", mass=m, inertia=(1.5, j, 2.5), length=1.2, attachment=(0.0, 0.0, -d))
    motion = (Harmonic("z", dv0 * 5.0 / (2 * math.pi), 5.0, start=1.0, ramp=0.0),)
    system = System(
        (Cable("rod", (Section("rod", ll, 1),), body="bob"),), (rod,), (body,),
        environment=Environment(fluid="vacuum", gravity=0.0), ship=Ship(tow_point_motion=motion),
    )  # fmt: skip
    direction = np.array([[math.sin(theta), 0.0, math.cos(theta)]])
    attitude = quaternion_from_euler(0.0, phi, 0.0)[None, :]
    initial = InitialState(direction, np.zeros((1, 3)), attitude, np.zeros((1, 3)))
    result = tocabs.simulate(system, duration=1.0, output_interval=1.0, initial=initial)
    assert result.ok, result.status
    e_theta, e_phi = np.array([math.cos(theta), -math.sin(theta)]), np.array([math.cos(phi), -math.sin(phi)])
    v0 = np.array([0.0, dv0])
    c = math.cos(theta - phi)
    a = np.array([[(mu + m) * ll * ll, m * ll * d * c], [m * d * ll * c, m * d * d + j]])
    rates = np.linalg.solve(a, -np.array([(mu + m) * ll * (v0 @ e_theta), m * d * (v0 @ e_phi)]))
    state = result.final_state
    link_rate = rates[0] * np.array([math.cos(theta), 0.0, -math.sin(theta)])
    assert abs(rates[1]) > 0.05  # the body is set turning
    assert state.rates[0] == pytest.approx(link_rate, abs=1e-13)
    assert state.body_rates[0] == pytest.approx([0.0, rates[1], 0.0], abs=1e-13)
