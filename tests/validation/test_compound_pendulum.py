"""A rigid body on a short link in vacuum: the two-degree-of-freedom compound pendulum.

Extends REFERENCES V2 (pendulum, double pendulum in vacuum) to a rigid body (paper Eqs. 17-19,
22-23, 27-29; REFERENCES V4 without fluid). A link of length l, fixed at its top, carries the lumped
mass mu (half its own mass) at its lower node, where a rigid body (mass m, central moment of inertia
J about the swing axis) hangs by a spherical joint a distance d above its mass centre. In one
vertical plane, with theta the link angle and phi the angle of the line joint -> mass centre, both
from the downward vertical, the Lagrangian is

    T = 1/2 (mu + m) l^2 theta'^2 + m l d cos(theta - phi) theta' phi' + 1/2 (J + m d^2) phi'^2
    V = -(mu + m) g l cos(theta) - m g d cos(phi)

so small oscillations obey M x'' + K x = 0 with
    M = [[(mu + m) l^2, m l d], [m l d, J + m d^2]],   K = diag((mu + m) g l, m g d),
omega^2 the generalized eigenvalues of (K, M). The swing in the x-z plane of M turns the body in
pitch (J = Iyy, phi = pitch), the swing in the y-z plane in roll (J = Ixx, phi = -roll). Each test
starts on one mode shape, at rest, and checks that the motion stays on it at its frequency.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import eigh

import tocabs
from _support.signals import zero_crossings
from tocabs import Cable, CableType, Environment, InitialState, RigidBody, Section, System
from tocabs.analysis.initial import quaternion_from_euler

G = 9.81
MASS, LINK_LENGTH, DROP = 10.0, 1.0, 0.5  # kg, m, m (joint DROP above the mass centre)
INERTIA = (1.5, 2.0, 2.5)  # Ixx, Iyy, Izz, kg m^2
ROD = CableType("rod", diameter=1e-3, mass_per_length=2e-3, normal_drag=0.0, tangential_drag=0.0)
MU = ROD.mass_per_length * LINK_LENGTH / 2  # lumped at the body's node
AMPLITUDE = 1e-4  # rad: nonlinear frequency shift ~ amplitude^2 / 16, far below the tolerance


def compound_pendulum_modes(m: float, j: float, length: float, d: float, mu: float) -> tuple[np.ndarray, np.ndarray]:
    """Natural frequencies (rad/s, ascending) and mode shapes (columns: theta, phi) of the 2-DOF pendulum."""
    mass = np.array([[(mu + m) * length**2, m * length * d], [m * length * d, j + m * d * d]])
    stiffness = np.diag([(mu + m) * G * length, m * G * d])
    w2, shapes = eigh(stiffness, mass)
    return np.sqrt(w2), shapes


def system() -> System:
    body = RigidBody("bob", mass=MASS, inertia=INERTIA, length=1.2, attachment=(0.0, 0.0, -DROP))
    cable = Cable("rod", (Section("rod", LINK_LENGTH, 1),), body="bob")
    return System((cable,), (ROD,), (body,), environment=Environment(fluid="vacuum"))


def test_derivation_matches_quoted_pendulum():
    """The derivation reproduces the frequencies of the issue's quick check (m=10, I=2, l=1, d=0.5, mu=0)."""
    omega, _ = compound_pendulum_modes(10.0, 2.0, 1.0, 0.5, 0.0)
    assert omega == pytest.approx([2.4318, 6.3784], abs=1e-4)
    # limits: a point body (J = 0, d -> 0) is a simple pendulum of length l
    omega, _ = compound_pendulum_modes(10.0, 1e-12, 1.0, 1e-6, 0.0)
    assert omega[0] == pytest.approx(math.sqrt(G / 1.0), rel=1e-6)


@pytest.mark.parametrize("plane", ["pitch", "roll"])
@pytest.mark.parametrize("mode", [0, 1])
def test_compound_pendulum_frequencies(plane, mode):
    """Started on a mode shape at rest, the link and body swing together at the derived frequency."""
    j = INERTIA[1] if plane == "pitch" else INERTIA[0]
    omega, shapes = compound_pendulum_modes(MASS, j, LINK_LENGTH, DROP, MU)
    shape = shapes[:, mode] / np.max(np.abs(shapes[:, mode]))
    theta0, phi0 = AMPLITUDE * shape
    if plane == "pitch":
        direction = [math.sin(theta0), 0.0, math.cos(theta0)]
        attitude = quaternion_from_euler(0.0, phi0, 0.0)
    else:
        direction = [0.0, math.sin(theta0), math.cos(theta0)]
        attitude = quaternion_from_euler(0.0, 0.0, -phi0)
    initial = InitialState(np.array([direction]), np.zeros((1, 3)), attitude[None, :], np.zeros((1, 3)))
    period = 2 * math.pi / omega[mode]
    result = tocabs.simulate(system(), duration=12.0, output_interval=0.005, rtol=1e-11, atol=1e-13, initial=initial)
    assert result.ok, result.status
    ds = result.dataset
    node = ds.node_position.isel(node=1).values
    t = ds.time.values
    euler = np.radians(ds.body_euler.sel(body="bob").values)
    if plane == "pitch":
        theta = np.arctan2(node[:, 0], node[:, 2])
        phi = euler[:, 1]
        off_plane = np.abs(node[:, 1]).max() + np.abs(euler[:, [0, 2]]).max()
    else:
        theta = np.arctan2(node[:, 1], node[:, 2])
        phi = -euler[:, 2]
        off_plane = np.abs(node[:, 0]).max() + np.abs(euler[:, [0, 1]]).max()
    assert off_plane < 1e-12
    # frequency from the zero crossings of the link angle: half periods
    crossings = zero_crossings(t, theta)
    assert len(crossings) >= 4
    measured = math.pi * (len(crossings) - 1) / (crossings[-1] - crossings[0])
    # measured 4.1e-10 to 1.3e-8 (4 cases): held to 3e-8
    assert measured == pytest.approx(omega[mode], rel=3e-8), (
        f"{plane} mode {mode}: {measured:.8f} rad/s vs compound pendulum {omega[mode]:.8f} rad/s"
    )
    assert crossings[0] == pytest.approx(period / 4, rel=1e-5)
    # the motion stays on the mode shape: theta = theta0 cos(omega t), phi = phi0 cos(omega t)
    c = np.cos(omega[mode] * t)
    assert np.abs(theta - theta0 * c).max() < 1e-5 * AMPLITUDE
    assert np.abs(phi - phi0 * c).max() < 1e-5 * AMPLITUDE
    # static part of the link tension: it carries the body and the lumped half link
    assert ds.link_tension.values[:, 0] == pytest.approx((MASS + MU) * G, rel=1e-6)


# ---------------------------------------------------------------- the same pendulum in water, Lamb's spheroid hull
# A spheroid hull (length SPHEROID_LENGTH along body x, diameter SPHEROID_DIAMETER) centred at the centre of
# buoyancy C, a height OFFSET above the mass centre G, so the mass centre lies below the spheroid's centre. C sits
# at N + (d - h) (sin phi, cos phi) (h = OFFSET), and to second order the fluid's kinetic energy is that of the
# spheroid's own added mass at C (Lamb; ideal fluid, no drag):
#     T_f = 1/2 A_t (l theta' + (d - h) phi')^2 + 1/2 A_r phi'^2
# with A_t the spheroid's added mass across the swing (k1 m_f surging in the pitch plane, k2 m_f swaying in the roll
# plane) and A_r its rotary added mass (k' I_f pitching, 0 rolling about its axis). The buoyancy B at C adds
# V_B = B (l cos theta + (d - h) cos phi) and the rod's own buoyancy lowers its lumped node's weight. So
#     M = [[(mu + m + A_t) l^2, m l d + A_t l (d - h)], [., J + m d^2 + A_t (d - h)^2 + A_r]]
#     K = diag(((mu - rho a_rod l / 2) + m) g l - B l, m g d - B (d - h)).
# With A_t taken at G instead (the spheroid's matrix added unchanged about the mass centre), d - h would read d.
RHO = 1025.0
HULL_MASS, HULL_INERTIA = 150.0, (3.0, 8.0, 9.0)  # kg, kg m^2
SPHEROID_LENGTH, SPHEROID_DIAMETER, OFFSET = 1.2, 0.4, 0.15  # m


def hull_pendulum_modes(plane: str, added_at_centre: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Frequencies (rad/s, ascending) and shapes of the hull pendulum in water from the 2x2 Lagrangian above."""
    from tocabs.model.rigid import lamb_spheroid_coefficients

    k1, k2, kp = lamb_spheroid_coefficients(SPHEROID_LENGTH, SPHEROID_DIAMETER)
    a, b = SPHEROID_LENGTH / 2, SPHEROID_DIAMETER / 2
    mf = 4 / 3 * math.pi * RHO * a * b * b
    i_f = mf * (a * a + b * b) / 5
    a_t, a_r, j = (k1 * mf, kp * i_f, HULL_INERTIA[1]) if plane == "pitch" else (k2 * mf, 0.0, HULL_INERTIA[0])
    buoyancy = RHO * G * (4 / 3 * math.pi * a * b * b)
    m, ll, d = HULL_MASS, LINK_LENGTH, DROP
    arm = d - OFFSET if added_at_centre else d
    mu_wet = MU - 0.5 * RHO * math.pi * ROD.diameter**2 / 4 * ll
    coupling = m * ll * d + a_t * ll * arm
    mass = np.array([[(MU + m + a_t) * ll**2, coupling], [coupling, j + m * d * d + a_t * arm**2 + a_r]])
    stiffness = np.diag([(mu_wet + m) * G * ll - buoyancy * ll, m * G * d - buoyancy * (d - OFFSET)])
    w2, shapes = eigh(stiffness, mass)
    return np.sqrt(w2), shapes


def hull_system() -> System:
    volume = 4 / 3 * math.pi * (SPHEROID_LENGTH / 2) * (SPHEROID_DIAMETER / 2) ** 2
    body = RigidBody(
        "bob", mass=HULL_MASS, inertia=HULL_INERTIA, length=SPHEROID_LENGTH, volume=volume,
        centre_of_buoyancy=(0.0, 0.0, -OFFSET), attachment=(0.0, 0.0, -DROP), spheroid_diameter=SPHEROID_DIAMETER,
    )  # fmt: skip
    cable = Cable("rod", (Section("rod", LINK_LENGTH, 1),), body="bob")
    return System((cable,), (ROD,), (body,), environment=Environment(fluid="water", density=RHO))


@pytest.mark.parametrize("plane", ["pitch", "roll"])
@pytest.mark.parametrize("mode", [0, 1])
def test_spheroid_added_mass_about_its_centre(plane, mode):
    """Lamb's spheroid centred at the centre of buoyancy, above the mass centre: the swing frequencies of the
    Lagrangian above (the added mass transferred to the mass centre, A_G = H^T A_C H).

    Measured within 6e-8 (the zero-crossing fit over six periods); tolerance 2e-7. Adding the spheroid's matrix
    unchanged at the mass centre is off by 0.5 % to 21 %.
    """
    omega, shapes = hull_pendulum_modes(plane)
    wrong, _ = hull_pendulum_modes(plane, added_at_centre=False)
    assert abs(wrong[mode] / omega[mode] - 1) > 1e-3  # the test tells the two placements apart by 1000x its tolerance
    shape = shapes[:, mode] / np.max(np.abs(shapes[:, mode]))
    theta0, phi0 = AMPLITUDE * shape
    if plane == "pitch":
        direction = [math.sin(theta0), 0.0, math.cos(theta0)]
        attitude = quaternion_from_euler(0.0, phi0, 0.0)
    else:
        direction = [0.0, math.sin(theta0), math.cos(theta0)]
        attitude = quaternion_from_euler(0.0, 0.0, -phi0)
    initial = InitialState(np.array([direction]), np.zeros((1, 3)), attitude[None, :], np.zeros((1, 3)))
    duration = 6.0 * 2 * math.pi / omega[mode]
    result = tocabs.simulate(
        hull_system(), duration=duration, output_interval=duration / 2400, rtol=1e-11, atol=1e-13, initial=initial
    )
    assert result.ok, result.status
    ds = result.dataset
    node = ds.node_position.isel(node=1).values
    t = ds.time.values
    theta = np.arctan2(node[:, 0], node[:, 2]) if plane == "pitch" else np.arctan2(node[:, 1], node[:, 2])
    crossings = zero_crossings(t, theta)
    assert len(crossings) >= 4
    measured = math.pi * (len(crossings) - 1) / (crossings[-1] - crossings[0])
    assert measured == pytest.approx(omega[mode], rel=2e-7), (
        f"{plane} mode {mode}: {measured:.8f} rad/s vs Lagrangian {omega[mode]:.8f} (at G: {wrong[mode]:.8f})"
    )
