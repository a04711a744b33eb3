"""REFERENCES V2: pendulum and double pendulum in vacuum.

A pendulum is one cable of one (nearly massless) link with a point body at its end; the double
pendulum is two such cables, the second starting at the end node of the first (and, as a second
construction, one cable of a massless and a heavy link, whose mass is lumped on its two ends). The tow point is
fixed (ship speed 0), so the mean ship frame M is inertial and node positions are in R.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import least_squares
from scipy.signal import find_peaks
from scipy.special import ellipk

import tocabs
from _support.signals import zero_crossings
from _support.systems import MASSLESS, ROD, G, pendulum
from tocabs import BranchPoint, Cable, CableType, Environment, InitialState, PointBody, Section, System


def double_pendulum(length: float, mass: float) -> tuple[System, np.ndarray]:
    """Two one-link cables, the second starting at the end node of the first, a point body at each end.

    Returns the system and its lumped node masses (nodes 1, 2): body plus the halves of the 1e-9 kg/m links.
    """
    upper = Cable("upper", (Section("rod", length, 1),), body="m1")
    lower = Cable("lower", (Section("rod", length, 1),), origin=BranchPoint("upper", length), body="m2")
    bodies = (PointBody("m1", mass), PointBody("m2", mass))
    system = System((upper, lower), (ROD,), bodies, environment=Environment(fluid="vacuum"))
    return system, np.array([mass + MASSLESS * length, mass + MASSLESS * length / 2])


def double_pendulum_sections(length: float, mass: float) -> tuple[System, np.ndarray]:
    """The same double pendulum as ONE cable without bodies: a (nearly) massless upper link and a lower link
    of 2 m / l kg/m, whose mass is lumped half on each of its end nodes. Node masses m + 5e-10 l and m.
    """
    heavy = CableType("heavy", diameter=1e-3, mass_per_length=2 * mass / length, normal_drag=0.0, tangential_drag=0.0)
    sections = (Section("rod", length, 1), Section("heavy", length, 1, location=("cables", "rod", "sections", 1)))
    system = System((Cable("rod", sections),), (ROD, heavy), environment=Environment(fluid="vacuum"))
    return system, np.array([mass + MASSLESS * length / 2, mass])


DOUBLE_PENDULUMS = {"point_bodies": double_pendulum, "alternating_sections": double_pendulum_sections}


def at_angles(*theta: float) -> InitialState:
    """Links in the x-z plane at angles theta (rad) from the downward vertical, at rest."""
    d = np.array([[math.sin(t), 0.0, math.cos(t)] for t in theta])
    return InitialState(d, np.zeros_like(d))


def test_reference_period_ratios() -> None:
    """REFERENCES V2: the tabulated T/T0 follow from T = 4 sqrt(l/g) K(k), k = sin(theta0/2) (checks the table)."""
    for deg, ratio in [(10, 1.0019072), (30, 1.0174088), (90, 1.1803406), (150, 1.7622037), (170, 2.4393627)]:
        k = math.sin(math.radians(deg) / 2)
        # the table is rounded to 8 significant digits
        assert 4 * ellipk(k * k) / (2 * math.pi) == pytest.approx(ratio, rel=1e-7)


@pytest.mark.parametrize("theta0_deg", [10.0, 90.0, 170.0])
def test_pendulum_period_and_tension(theta0_deg: float) -> None:
    """REFERENCES V2, single pendulum: period 4 sqrt(l/g) K(k) and tension m g (3 cos theta - 2 cos theta0).

    Released from rest at theta0 for 5 periods. The period is the slope of the zero-crossing times of
    the bob's x (two crossings per period) against their index. The tension is checked at every output.
    At 170 deg the link is in compression near the top of the swing (the rigid link of the model
    carries it; the output flags it as slack), a direct test of negative tensions in the solve.
    """
    length, mass = 1.3, 2.0
    theta0 = math.radians(theta0_deg)
    k = math.sin(theta0 / 2)
    period = 4 * math.sqrt(length / G) * ellipk(k * k)
    result = tocabs.simulate(
        pendulum(length, mass),
        duration=round(5 * period, 1),
        output_interval=0.002,
        rtol=1e-12,
        atol=1e-12,
        initial=at_angles(theta0),
    )
    assert result.ok, result.status
    ds = result.dataset
    t = ds.time.values
    x = ds.node_position.sel(node=1, axis="x").values
    z = ds.node_position.sel(node=1, axis="z").values
    crossings = zero_crossings(t, x)
    assert len(crossings) >= 9
    measured = 2 * np.polyfit(np.arange(len(crossings)), crossings, 1)[0]
    # measured |error| 0 (10 deg), 5e-14 (90 deg), 6e-12 (170 deg, the slowest and most sensitive) at
    # rtol 1e-12: held to 2e-11
    assert measured / period - 1 == pytest.approx(0.0, abs=2e-11)

    # the bob's lumped mass also holds half of the link's own 1e-9 kg/m
    lumped = mass + MASSLESS * length / 2
    cos_theta = z / length
    expected = lumped * G * (3 * cos_theta - 2 * math.cos(theta0))
    # tension is an algebraic function of the state, so its error is the state error at rtol 1e-12;
    # measured 1.1e-15, 8.9e-13 and 3.2e-12 m g (10, 90, 170 deg): held to 1e-11 m g
    np.testing.assert_allclose(ds.link_tension.sel(link=0).values, expected, rtol=0, atol=1e-11 * mass * G)
    # compression is flagged as slack exactly where the formula says so (away from round-off around zero)
    clear = np.abs(expected) > 1e-9 * mass * G
    np.testing.assert_array_equal(ds.slack.sel(link=0).values[clear], expected[clear] < 0)
    assert bool(ds.slack.values.any()) == (theta0_deg > 90)


def double_pendulum_energy(state: InitialState, length: float, masses: np.ndarray) -> float:
    """Total energy (kinetic + potential, z down) of the double pendulum from its state.

    With a fixed tow point, node velocities are v_1 = l w_0 and v_2 = l (w_0 + w_1) (w: link direction
    rates), positions z_1 = l u_0z, z_2 = l (u_0z + u_1z).
    """
    v = length * np.cumsum(state.rates, axis=0)
    z = length * np.cumsum(state.directions[:, 2])
    return float(0.5 * np.sum(masses * np.sum(v * v, axis=1)) - G * np.sum(masses * z))


@pytest.mark.parametrize("build", sorted(DOUBLE_PENDULUMS))
def test_double_pendulum_energy_and_link_lengths(build: str) -> None:
    """REFERENCES V2, double pendulum from 90/90 deg at rest: |dE|/(m g l) < 1e-8 (V2: 1e-6) over 20 s; exact lengths.

    How the energy is measured: finite differences of sampled positions are far too inaccurate for 1e-6,
    so the 20 s are run as 40 successive 0.5 s runs, each started from the previous one's
    ``final_state`` (link directions and their rates: the exact integrator state, M being inertial
    here). The energy is computed from that state after every run. Chaining only restarts the step
    size controller; any integration error still accumulates in the state and shows in the energy.
    The link lengths are measured as distances between sampled node positions at every output.
    """
    length, mass = 1.0, 1.0
    system, masses = DOUBLE_PENDULUMS[build](length, mass)
    state = at_angles(math.pi / 2, math.pi / 2)
    e0 = double_pendulum_energy(state, length, masses)
    drift = []
    length_error = 0.0
    for _ in range(40):
        result = tocabs.simulate(system, duration=0.5, output_interval=0.05, rtol=1e-10, atol=1e-10, initial=state)
        assert result.ok, result.status
        state = result.final_state
        drift.append(double_pendulum_energy(state, length, masses) - e0)
        p = result.dataset.node_position.values
        link_vectors = p[:, 1:, :] - p[:, [0, 1], :]
        length_error = max(length_error, float(np.max(np.abs(np.linalg.norm(link_vectors, axis=2) - length))))
    # REFERENCES V2 asks 1e-6; measured 3.6e-9 at rtol 1e-10 (both constructions): held to 1e-8
    assert np.max(np.abs(drift)) / (mass * G * length) < 1e-8
    # positions are l * u with u renormalised every step: round-off only (measured 2.2e-16, one ulp of 1 m)
    assert length_error < 1e-15


@pytest.mark.parametrize("build", sorted(DOUBLE_PENDULUMS))
def test_double_pendulum_small_oscillation_frequencies(build: str) -> None:
    """REFERENCES V2, double pendulum: small-oscillation omega = sqrt(g/l) sqrt(2 -+ sqrt 2).

    A generic perturbation (upper link at 1e-4 rad, lower link vertical, at rest) excites both modes.
    Both frequencies are measured together: first estimates from the two highest peaks of a
    zero-padded, Hann-windowed spectrum of the lower bob's x, refined by a least-squares fit of both
    bobs' x(t) to a sum of two sinusoids (amplitudes eliminated linearly).
    """
    length, mass = 0.8, 1.5
    result = tocabs.simulate(
        DOUBLE_PENDULUMS[build](length, mass)[0],
        duration=40.0,
        output_interval=0.02,
        rtol=1e-11,
        atol=1e-13,
        initial=at_angles(1e-4, 0.0),
    )
    assert result.ok, result.status
    ds = result.dataset
    t = ds.time.values
    x = ds.node_position.values[:, 1:, 0]
    x = x / np.max(np.abs(x))
    n = len(t)
    spectrum = np.abs(np.fft.rfft(x[:, 1] * np.hanning(n), 16 * n))
    omegas = 2 * np.pi * np.fft.rfftfreq(16 * n, t[1] - t[0])
    peaks, _ = find_peaks(spectrum)
    first_guess = np.sort(omegas[peaks[np.argsort(spectrum[peaks])[-2:]]])

    def residual(w: np.ndarray) -> np.ndarray:
        basis = np.stack([np.cos(w[0] * t), np.sin(w[0] * t), np.cos(w[1] * t), np.sin(w[1] * t)], axis=1)
        coef, *_ = np.linalg.lstsq(basis, x, rcond=None)
        return (x - basis @ coef).ravel()

    fit = least_squares(residual, first_guess, xtol=1e-14, ftol=1e-14, gtol=1e-14)
    exact = math.sqrt(G / length) * np.sqrt([2 - math.sqrt(2), 2 + math.sqrt(2)])
    np.testing.assert_allclose(first_guess, exact, rtol=5e-3)  # spectral resolution 2 pi / (16 x 40 s)
    # measured 4.5e-9 (amplitude-dependent shift O(theta^2) ~ 1e-8, integration at rtol 1e-11): held to 1.2e-8
    np.testing.assert_allclose(fit.x, exact, rtol=1.2e-8)
