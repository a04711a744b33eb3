"""linearize(): V1 eigenfrequencies and mass-orthogonal shapes, rigid-body pendulum, finite-difference
steps, static gains against steady states, heave response against the nonlinear simulation."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.linalg import eigh
from scipy.special import roots_laguerre

import tocabs
from _support import moordyn_cases as mc
from _support.systems import G, half_lumped_chain, one_cable_tow, winged_fish
from _support.systems import point_mass_chain as chain_of_point_masses
from tocabs import (
    Cable,
    CableType,
    Environment,
    Harmonic,
    PointBody,
    RigidBody,
    Section,
    Ship,
    System,
)


def point_mass_chain(n: int, m: float, a: float) -> System:
    """REFERENCES V1 exact discrete chain: n point masses m at the lower ends of n massless links of length a."""
    return chain_of_point_masses([m] * n, a)


@pytest.mark.parametrize("n", [2, 3, 5, 10])
def test_v1_exact_discrete_chain_eigenfrequencies(n: int) -> None:
    """REFERENCES V1 "Exact discrete chain": omega_k^2 = (g/a) x_{N,k}, x = zeros of the Laguerre polynomial L_N.

    Each frequency appears twice (swinging along x and along y of M); all undamped. Measured error
    6.1e-11 (the 1e-9 kg/m links), held to 2e-10; damping ratios measured 7e-16 (round-off), held to 1e-13.
    """
    a = 0.8
    modes = tocabs.linearize(point_mass_chain(n, 2.0, a)).modes()
    x, _ = roots_laguerre(n)
    exact = np.repeat(np.sqrt(G / a * x), 2)
    np.testing.assert_allclose(modes.natural_frequency.values, exact, rtol=2e-10)
    np.testing.assert_allclose(modes.damping_ratio.values, 0.0, atol=1e-13)


def test_v1_mode_shapes_orthogonal_in_the_mass_matrix() -> None:
    """REFERENCES V1: the modes of the point-mass chain are real and orthogonal in the mass matrix of its
    point masses (computed here from the node displacements, independently of the model's own mass
    matrix), including the pairs that share a frequency; the model's mass matrix agrees."""
    n, m, a = 6, 2.0, 0.8
    lin = tocabs.linearize(point_mass_chain(n, m, a))
    modes = lin.modes()
    nodes = modes.node_shape.values  # (mode, node, axis); node 0 is the support
    gram = np.einsum("ika,jka->ij", nodes.conj()[:, 1:], nodes[:, 1:]) * m
    diag = np.diag(gram).real
    np.testing.assert_allclose(np.abs(gram - np.diag(diag)), 0.0, atol=1e-8 * diag.max())
    np.testing.assert_allclose(diag, modes.modal_mass.values, rtol=1e-8)
    assert np.abs(modes.shape.values.imag).max() < 1e-12
    np.testing.assert_allclose(np.abs(nodes).max(axis=(1, 2)), 1.0, rtol=1e-12)  # largest displacement 1


@pytest.mark.parametrize(("n", "listed"), [(10, 1.19886), (20, 1.20152), (50, 1.20227)])
def test_v1_half_lumped_chain_fundamental(n: int, listed: float) -> None:
    """REFERENCES V1 "Half-lumped chain": omega_1 sqrt(L/g) = 1.19886 (N=10), 1.20152 (N=20), 1.20227 (N=50).

    L = g metres, so omega_1 sqrt(L/g) is omega_1 in rad/s; listed values are rounded to 5 decimals.
    """
    omega = tocabs.linearize(half_lumped_chain(n, G, 2.0)).modes(count=2).natural_frequency.values
    np.testing.assert_allclose(omega, listed, atol=5e-6)


def test_rigid_body_pendulum_on_a_link() -> None:
    """A rigid body (mass m, inertias Ixx, Iyy, mass centre h below its attachment) on a light link of
    length a in vacuum, the link's half mass m_j lumped at the joint: per swing plane, omega^2 =
    eig(K, M) with M = [[(m + m_j) a^2, m a h], [m a h, m h^2 + I]], K = diag((m + m_j) g a, m g h)
    (classical double pendulum with a distributed body); the yaw is free (zero eigenvalues)."""
    m, a, h, ixx, iyy, ml = 10.0, 1.0, 0.5, 0.7, 2.0, 0.01  # a: link length
    mj = 0.5 * ml * a
    body = RigidBody("bob", mass=m, inertia=(ixx, iyy, 1.5), length=1.5, attachment=(0.0, 0.0, -h))
    wire = CableType("wire", diameter=1e-3, mass_per_length=ml, normal_drag=0.0, tangential_drag=0.0)
    system = System((Cable("wire", (Section("wire", a, 1),), body="bob"),), (wire,), (body,),
                    environment=Environment(fluid="vacuum"))  # fmt: skip
    lin = tocabs.linearize(system)
    expected = []
    for inertia in (ixx, iyy):
        mass = np.array([[(m + mj) * a * a, m * a * h], [m * a * h, m * h * h + inertia]])
        stiffness = np.diag([(m + mj) * G * a, m * G * h])
        expected.extend(np.sqrt(eigh(stiffness, mass, eigvals_only=True)))
    omega = lin.modes().natural_frequency.values
    np.testing.assert_allclose(np.sort(omega[omega > 1e-3]), np.sort(expected), rtol=1e-8)
    assert np.count_nonzero(omega < 1e-3) == 2  # free yaw: a double zero eigenvalue, listed twice as in damp


def winged_tow() -> System:
    """A rigid towed body with a depressor wing, tailplane and fin, in a sheared current."""
    body = winged_fish()
    cable_type = CableType("c", 0.0173, 1.0, normal_drag=1.5, tangential_drag=0.01)
    current = Environment(current=((0.0, 0.3, 0.0, 0.0), (100.0, 0.0, 0.1, 0.0)))
    return one_cable_tow(cable_type, body, 100.0, 12, ship=Ship(speed=3.0), environment=current)


def test_jacobians_agree_at_two_step_sizes() -> None:
    """The central-difference A, B, C, D at steps 1e-5 and 1e-6 agree entry by entry to 1e-6 of the
    larger of the entry's row and column sizes (rows and columns mix units: N, m, rad), for a rigid
    winged body in a sheared current (lift, added mass, derivatives, depth-dependent loads). Observed
    <= 6e-7: round-off of the larger outputs (tensions ~1e3 N) at the 1e-6 step, ~1e-16 T / h."""
    system = winged_tow()
    steady = tocabs.steady_state(system)
    coarse = tocabs.linearize(system, steady=steady, step=1e-5)
    fine = tocabs.linearize(system, steady=steady, step=1e-6)
    for name in ("A", "B", "C", "D"):
        x, y = getattr(coarse, name), getattr(fine, name)
        size = np.maximum(np.abs(y).max(axis=1, keepdims=True), np.abs(y).max(axis=0, keepdims=True))
        assert np.all(np.abs(x - y) <= 1e-6 * size), name


def test_shapes_and_names() -> None:
    """State-space shapes, names, units; the operating point equals the steady state's outputs."""
    system = winged_tow()
    lin = tocabs.linearize(system)
    n, nq = 12, 2 * 12 + 3
    assert lin.n_coordinates == nq
    assert lin.A.shape == (2 * nq + 7, 2 * nq + 7) and lin.B.shape == (2 * nq + 7, 7)
    assert lin.C.shape == (len(lin.output_names), 2 * nq + 7) and lin.D.shape == (len(lin.output_names), 7)
    assert lin.input_names == ("tow_x", "tow_y", "tow_z", "speed", "fish.wing", "fish.tail", "fish.fin")
    assert lin.input_derivative == (2, 2, 2, 1, 0, 0, 0)
    assert lin.state_names[:3] == ("link0.a1", "link0.a2", "link1.a1")
    assert lin.state_names[2 * n : nq] == ("fish.rx", "fish.ry", "fish.rz")
    assert lin.state_names[-7:] == ("tow_x", "tow_y", "tow_z", "tow_x_rate", "tow_y_rate", "tow_z_rate", "speed")
    ds = lin.steady.dataset
    values = dict(zip(lin.output_names, lin.operating_point, strict=True))
    assert values["tow_tension"] == pytest.approx(ds.tow_tension.values[0], rel=1e-12)
    assert values["fish.depth"] == pytest.approx(ds.body_depth.values[0, 0], rel=1e-12)
    assert math.degrees(values["fish.pitch"]) == pytest.approx(ds.body_euler.values[0, 0, 1], rel=1e-12)
    assert values["link_tension.3"] == pytest.approx(ds.link_tension.values[0, 3], rel=1e-12)
    assert values["node_position.12.z"] == pytest.approx(ds.node_position.values[0, 12, 2], rel=1e-12)
    with pytest.raises(ValueError, match=r"inputs: got \[.fish\.elevator.\]"):
        lin.frequency_response("fish.elevator", "tow_tension", [1.0])
    with pytest.raises(ValueError, match="outputs: got"):
        lin.frequency_response("tow_z", "depth", [1.0])


def test_static_gains_equal_derivatives_of_the_steady_state() -> None:
    """At frequency 0 the linear model's gains equal central differences of steady states: speed and
    wing deflection on tension, depth and pitch; a tow-point heave shifts the body by as much (the
    current here is uniform), with no change of tension."""
    base = winged_tow()
    system = dataclasses.replace(base, environment=Environment(current=((0.0, 0.3, 0.1, 0.0),)))
    lin = tocabs.linearize(system)
    outputs = ["tow_tension", "fish.depth", "fish.pitch"]
    gains = lin.frequency_response(["speed", "fish.wing", "tow_z"], outputs, [0.0]).values[0]
    assert np.abs(gains.imag).max() == 0.0

    def steady_outputs(sys: System) -> np.ndarray:
        ds = tocabs.steady_state(sys).dataset
        return np.array(
            [ds.tow_tension.values[0], ds.body_depth.values[0, 0], math.radians(ds.body_euler.values[0, 0, 1])]
        )

    du = 1e-3
    ship = system.ship
    by_speed = (
        steady_outputs(dataclasses.replace(system, ship=dataclasses.replace(ship, speed=3.0 + du)))
        - steady_outputs(dataclasses.replace(system, ship=dataclasses.replace(ship, speed=3.0 - du)))
    ) / (2 * du)
    np.testing.assert_allclose(gains[:, 0].real, by_speed, rtol=1e-5)
    fish = system.bodies[0]
    wing = fish.surfaces[0]
    dd = 1e-4

    def with_wing(delta: float) -> System:
        surfaces = (dataclasses.replace(wing, deflection=wing.deflection(0.0) + delta), *fish.surfaces[1:])
        return dataclasses.replace(system, bodies=(dataclasses.replace(fish, surfaces=surfaces),))

    by_wing = (steady_outputs(with_wing(dd)) - steady_outputs(with_wing(-dd))) / (2 * dd)
    np.testing.assert_allclose(gains[:, 1].real, by_wing, rtol=1e-5)
    np.testing.assert_allclose(gains[:, 2].real, [0.0, 1.0, 0.0], atol=1e-7)


def test_vacuum_chain_tension_follows_tow_point_acceleration() -> None:
    """A chain hanging in vacuum from a heaving support carries T = M (g - a_z): D = -M on the tow
    acceleration, and a heave of unit amplitude at omega gives a tension amplitude M omega^2 in phase."""
    n, length, ml = 8, 4.0, 1.5
    lin = tocabs.linearize(half_lumped_chain(n, length, ml))
    k = lin.output_names.index("tow_tension")
    assert lin.D[k, lin.input_names.index("tow_z")] == pytest.approx(-ml * length, rel=1e-9)
    omega = np.array([0.5, 2.0, 7.0])
    h = lin.frequency_response("tow_z", "tow_tension", omega).values[:, 0, 0]
    np.testing.assert_allclose(h, ml * length * omega**2, rtol=1e-9)


def heaved_tow(amplitude: float = 0.0, period: float = 6.0) -> System:
    motion = (Harmonic("z", amplitude, period),) if amplitude else ()
    cable_type = CableType("c", 0.0173, 1.0, normal_drag=1.5, tangential_drag=0.01)
    fish = PointBody("fish", 500.0, volume=0.1, drag_area=0.5, added_mass_coefficient=0.5)
    return one_cable_tow(cable_type, fish, 100.0, 20, ship=Ship(speed=3.0, tow_point_motion=motion))


def test_heave_response_matches_the_nonlinear_simulation() -> None:
    """A small tow-point heave (1% of the amplitude at which the linear tension swing would reach zero,
    i.e. the cable go slack) gives, once transients have decayed, tension and body-depth oscillations
    whose complex amplitudes (amplitude and phase) match the linear model: measured 1.4e-4 (tension) and
    1.3e-4 (depth) relative, the nonlinear terms at this amplitude; held to 3e-4.

    The simulation starts from the steady state; the slowest mode decays at 0.04 1/s, so after 240 s
    the transient is below 1e-4 of its start; the last 10 periods are fitted."""
    period = 6.0
    omega = 2 * math.pi / period
    steady = tocabs.steady_state(heaved_tow())
    lin = tocabs.linearize(heaved_tow(), steady=steady)
    assert (-lin.modes().eigenvalue.values.real).min() > 0.035
    outputs = ["tow_tension", "fish.depth"]
    h = lin.frequency_response("tow_z", outputs, [omega]).values[0, :, 0]
    slack_amplitude = lin.operating_point[lin.output_names.index("tow_tension")] / abs(h[0])
    amplitude = 0.01 * slack_amplitude
    result = tocabs.simulate(
        heaved_tow(amplitude, period),
        duration=300.0,
        output_interval=0.05,
        rtol=1e-9,
        atol=1e-9,
        initial=steady.initial_state,
    )
    assert result.ok, result.status
    ds = result.dataset
    t = ds.time.values
    last = t >= t[-1] - 10 * period
    basis = np.stack([np.cos(omega * t[last]), np.sin(omega * t[last]), np.ones(last.sum())], axis=1)
    for k, series in enumerate((ds.tow_tension.values, ds.body_depth.values[:, 0])):
        (c, s, _), *_ = np.linalg.lstsq(basis, series[last], rcond=None)
        measured = c - 1j * s  # series = Re(measured exp(i omega t))
        predicted = h[k] * (-1j * amplitude)  # heave = amplitude sin(omega t) = Re(-i amplitude exp(i omega t))
        assert abs(measured - predicted) < 3e-4 * abs(predicted), outputs[k]


def test_model_is_invariant_to_the_heading() -> None:
    """Without current, the heading only turns M in R: eigenvalues and responses to tow-point motion in
    M are the same at headings 0 and 130 deg (the tangent bases, states and outputs are tied to M)."""
    base = heaved_tow()
    turned = dataclasses.replace(base, ship=dataclasses.replace(base.ship, heading=math.radians(130.0)))
    lins = [tocabs.linearize(system) for system in (base, turned)]
    lam = [np.sort_complex(lin.modes().eigenvalue.values) for lin in lins]
    np.testing.assert_allclose(lam[1], lam[0], rtol=1e-7, atol=1e-9 * np.abs(lam[0]).max())
    outputs = ["tow_tension", "fish.x", "fish.y", "fish.depth", "node_position.7.y"]
    h = [lin.frequency_response(["tow_x", "tow_y", "tow_z"], outputs, [0.3, 1.0]).values for lin in lins]
    np.testing.assert_allclose(h[1], h[0], rtol=1e-6, atol=1e-7 * np.abs(h[0]).max())  # FD noise ~2e-8


def test_python_control_state_space() -> None:
    """to_control() gives a python-control StateSpace with the same matrices and signal names ("." -> "_")."""
    control = pytest.importorskip("control")
    lin = tocabs.linearize(heaved_tow())
    sys = lin.to_control()
    assert isinstance(sys, control.StateSpace)
    np.testing.assert_array_equal(sys.A, lin.A)
    np.testing.assert_array_equal(sys.D, lin.D)
    assert sys.input_labels[:4] == ["tow_x_ddot", "tow_y_ddot", "tow_z_ddot", "speed_dot"]
    assert sys.output_labels == [n.replace(".", "_") for n in lin.output_names]
    assert "fish_depth" in sys.output_labels


def test_zigzag_mode_damped_as_the_continuum() -> None:
    """The least-damped oscillatory mode of the 100 m, 20-link tow at 3 m/s (tests/_support/moordyn_cases
    TOWED) is the node-to-node zig-zag out of the tow plane. With each half-link's drag from its own
    node's velocity (tocabs.core.loads) its decay rate sigma = zeta omega lies in the continuum's
    linearised out-of-plane drag damping, sigma = 0.5 rho Cn d V |sin phi| / (2 (m_l + m_a)), m_a the
    cable's normal added mass, over the cable's steady angles phi to the flow (measured 4.68 1/s in
    4.43..8.28 1/s with Can = 1; 5.80 in 5.50..10.27 without added mass; in-plane modes pair with it
    at ~2x, as the continuum's in-plane damping is twice). With the link-centred drag it was 0.10 1/s
    (omega 22.0 rad/s, zeta 0.0045): nearly undamped."""
    case = dataclasses.replace(mc.TOWED, speed=3.0)
    system = mc.tocabs_system(case, motion=False)
    p = tocabs.steady_state(system).dataset.node_position.values.reshape(-1, case.links + 1, 3)[0]
    u = np.diff(p, axis=0)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    sigma = 0.5 * mc.RHO * case.normal_drag * case.diameter * case.speed * np.sqrt(1.0 - u[:, 0] ** 2)
    sigma /= 2.0 * (case.mass_per_length + case.normal_added_mass * mc.RHO * np.pi * case.diameter**2 / 4)
    modes = tocabs.linearize(system).modes()
    f, z = modes.natural_frequency.values, modes.damping_ratio.values
    osc = (f > 1e-6) & (z < 1.0)
    k = np.argmin(z[osc])
    assert sigma.min() <= f[osc][k] * z[osc][k] <= sigma.max()
