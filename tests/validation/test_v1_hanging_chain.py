"""REFERENCES V1: hanging chain in vacuum (fixed top, free bottom).

Two discretisations of a chain hanging from a fixed tow point:

* the *exact discrete chain*: N equal point masses at the lower ends of N (nearly) massless links,
  built as a tree of N one-link cables, each starting at the end node of the previous one and
  carrying a point body at its end;
* the *half-lumped chain*: one cable of N links whose own mass is lumped half to each end of every
  link (m_l a at the interior nodes, m_l a / 2 at the free end, the top half on the support).

Checked: static tensions (released at rest from the vertical equilibrium), and the small-oscillation
frequencies measured from simulated time series against the exact discrete values.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import eigh
from scipy.special import roots_laguerre

import tocabs
from _support.signals import measure_frequency
from _support.systems import MASSLESS, G, half_lumped_chain, point_mass_chain
from tocabs import Cable, CableType, Environment, InitialState, Section, System


def alternating_chain(n: int, m: float, a: float) -> System:
    """The exact discrete chain as ONE cable of n one-link sections, without bodies.

    Links alternate, from the bottom up, between 2 m / a kg/m and ~0 kg/m; since each link's mass is
    lumped half to each end, every node 1..N then carries m (interior ones m + 5e-10 a, from the light
    half-link). The top link's lumped half at node 0 sits on the support. Independent of how point
    bodies are attached, and a test of section-by-section mass lumping.
    """
    heavy = CableType("heavy", diameter=1e-3, mass_per_length=2 * m / a, normal_drag=0.0, tangential_drag=0.0)
    light = CableType("light", diameter=1e-3, mass_per_length=MASSLESS, normal_drag=0.0, tangential_drag=0.0)
    types = ["heavy" if (n - 1 - k) % 2 == 0 else "light" for k in range(n)]  # link k = 0 at the top
    sections = tuple(Section(t, a, 1, location=("cables", "chain", "sections", k)) for k, t in enumerate(types))
    return System((Cable("chain", sections),), (heavy, light), environment=Environment(fluid="vacuum"))


EXACT_CHAIN_BUILDERS = {
    "point_bodies": lambda n, m, a: point_mass_chain([m] * n, a),
    "alternating_sections": alternating_chain,
}


def directions_from_offsets(x: np.ndarray, a: float) -> np.ndarray:
    """Link unit vectors (N, 3) of a chain of links of length ``a`` whose nodes 1..N sit at horizontal offsets x."""
    dx = np.diff(np.concatenate([[0.0], x]))
    return np.stack([dx, np.zeros_like(dx), np.sqrt(a * a - dx * dx)], axis=1) / a


def chain_stiffness(tension: np.ndarray, a: float) -> np.ndarray:
    """Linear lateral stiffness matrix (N, N) of a vertical chain of links of length a with tensions (top first)."""
    n = len(tension)
    k = np.zeros((n, n))
    for i in range(n):
        k[i, i] = tension[i] + (tension[i + 1] if i + 1 < n else 0.0)
        if i + 1 < n:
            k[i, i + 1] = k[i + 1, i] = -tension[i + 1]
    return k / a


# ---------------------------------------------------------------------------------------------- static


def test_static_tension_point_mass_chain() -> None:
    """REFERENCES V1, "Static": tension of link k = g * (masses below it), exact discrete chain (point masses).

    Unequal masses, so a wrong mass below (off by a node, or lumping a body wrongly) cannot pass.
    """
    masses = [1.0, 2.0, 3.0, 0.5, 4.0]
    a = 0.7
    n = len(masses)
    system = point_mass_chain(masses, a)
    down = np.tile([0.0, 0.0, 1.0], (n, 1))
    result = tocabs.simulate(system, duration=1.0, output_interval=0.1, initial=InitialState(down, np.zeros((n, 3))))
    assert result.ok, result.status
    ds = result.dataset
    # each link also carries half of its own (1e-9 kg/m) mass and all of the cable mass below it
    cable_below = MASSLESS * (n * a - (np.arange(n) + 0.5) * a)
    expected = G * (np.cumsum(masses[::-1])[::-1] + cable_below)
    # round-off: an O(N) elimination of O(1) numbers; 1e-9 relative is far above 1e-16 and far below any physics
    np.testing.assert_allclose(ds.link_tension.values, np.broadcast_to(expected, (ds.time.size, n)), rtol=1e-9)
    # in equilibrium nothing moves: the chain stays vertical
    z_expected = a * np.arange(n + 1)
    np.testing.assert_allclose(
        ds.node_position.values[:, :, 2], np.broadcast_to(z_expected, (ds.time.size, n + 1)), rtol=0, atol=1e-12
    )
    np.testing.assert_array_equal(ds.node_position.values[:, :, :2], 0.0)


def test_static_tension_half_lumped_chain_with_end_weight() -> None:
    """REFERENCES V1, "Static": tension of link k = g * (mass below it) + end weight, half-lumped cable chain.

    The mass below link k is the lumped cable mass of the nodes under it, i.e. the cable below the
    link's midpoint, m_l (L - (k + 1/2) a), plus the end body.
    """
    n, length, ml, end_mass = 12, 30.0, 1.7, 25.0
    a = length / n
    system = half_lumped_chain(n, length, ml, end_mass)
    down = np.tile([0.0, 0.0, 1.0], (n, 1))
    result = tocabs.simulate(system, duration=1.0, output_interval=0.25, initial=InitialState(down, np.zeros((n, 3))))
    assert result.ok, result.status
    ds = result.dataset
    expected = G * ml * (length - (np.arange(n) + 0.5) * a) + G * end_mass
    np.testing.assert_allclose(ds.link_tension.values, np.broadcast_to(expected, (ds.time.size, n)), rtol=1e-9)
    # the force on the tow point adds the half link lumped there: g (m_l L + end mass), straight up (z down)
    np.testing.assert_allclose(ds.tow_tension.values, G * (ml * length + end_mass), rtol=1e-9)
    np.testing.assert_allclose(ds.tow_force.sel(axis="z").values, G * (ml * length + end_mass), rtol=1e-9)


# ------------------------------------------------------------------------------------------- dynamics


@pytest.mark.parametrize("build", sorted(EXACT_CHAIN_BUILDERS))
@pytest.mark.parametrize(("n", "mode"), [(2, 0), (2, 1), (3, 0), (3, 1), (3, 2)])
def test_exact_discrete_chain_frequencies(n: int, mode: int, build: str) -> None:
    """REFERENCES V1, "Exact discrete chain": omega_k^2 = (g/a) x_{N,k}, x = zeros of the Laguerre polynomial L_N.

    Released at rest in mode ``mode`` of the linearised chain (largest link angle 1e-4 rad), simulated
    for 10 periods of the slowest mode; the frequency is measured on the modal coordinate q = phi . x,
    the projection of the node offsets onto the mode shape, in which a single frequency dominates.
    The chain is built two ways: point bodies on a tree of one-link cables, and one cable of
    alternating heavy and (nearly) massless links (see ``alternating_chain``).
    """
    a, m = 1.0, 1.0
    x_laguerre, _ = roots_laguerre(n)
    omega_exact = math.sqrt(G / a * x_laguerre[mode])
    # mode shape of equal masses: eigenvectors of the lateral stiffness with link tensions (N - k) m g
    stiffness = chain_stiffness(m * G * np.arange(n, 0, -1, dtype=float), a)
    lam, shapes = np.linalg.eigh(stiffness)
    np.testing.assert_allclose(lam * a / (m * G), x_laguerre, rtol=1e-12)  # the reference itself (derived in V1)
    phi = shapes[:, mode]
    offsets = phi / np.max(np.abs(np.diff(np.concatenate([[0.0], phi])))) * 1e-4 * a  # largest link angle 1e-4 rad
    initial = InitialState(directions_from_offsets(offsets, a), np.zeros((n, 3)))
    duration = round(10 * 2 * math.pi / math.sqrt(G / a * x_laguerre[0]))
    result = tocabs.simulate(
        EXACT_CHAIN_BUILDERS[build](n, m, a),
        duration=float(duration),
        output_interval=0.01,
        rtol=1e-11,
        atol=1e-13,
        initial=initial,
    )
    assert result.ok, result.status
    ds = result.dataset
    q = ds.node_position.values[:, 1:, 0] @ phi
    omega = measure_frequency(ds.time.values, q)
    # measured errors 3.6e-10 to 1.5e-8 (the amplitude-dependent, nonlinear shift is O(theta^2) ~ 1e-8;
    # the integration at rtol 1e-11 and the fit over 10+ periods contribute less): held to 4e-8
    assert omega / omega_exact - 1 == pytest.approx(0.0, abs=4e-8)


@pytest.mark.parametrize(("n", "listed"), [(10, 1.19886), (20, 1.20152)])
def test_half_lumped_chain_fundamental(n: int, listed: float) -> None:
    """REFERENCES V1, "Half-lumped chain": omega_1 sqrt(L/g) = 1.19886 (N=10), 1.20152 (N=20).

    Length L = g metres so that omega_1 sqrt(L/g) is omega_1 in rad/s. Released at rest in the
    fundamental mode of the linearised lumped chain (largest link angle 1e-4 rad); the frequency is
    measured on the modal coordinate q = phi^T M x over ~10 periods. It is compared with the listed
    value and with this test's own linear eigen-solution of the same lumped chain.
    """
    length, ml = G, 2.0
    a = length / n
    masses = np.full(n, ml * a)
    masses[-1] = ml * a / 2
    tension = G * np.cumsum(masses[::-1])[::-1]
    lam, shapes = eigh(chain_stiffness(tension, a), np.diag(masses))
    omega_linear = math.sqrt(lam[0])
    phi = shapes[:, 0]
    offsets = phi / np.max(np.abs(np.diff(np.concatenate([[0.0], phi])))) * 1e-4 * a
    initial = InitialState(directions_from_offsets(offsets, a), np.zeros((n, 3)))
    result = tocabs.simulate(
        half_lumped_chain(n, length, ml), duration=54.0, output_interval=0.02, rtol=1e-11, atol=1e-13, initial=initial
    )
    assert result.ok, result.status
    ds = result.dataset
    q = ds.node_position.values[:, 1:, 0] @ (masses * phi)
    omega = measure_frequency(ds.time.values, q)
    scaled = omega * math.sqrt(length / G)
    # the listed values are rounded to 5 decimals (+-5e-6); observed |scaled - listed| <= 3.3e-6
    assert abs(scaled - listed) < 5e-6 + 1e-6
    # against the exact linear eigenvalue of the same discrete chain: measured -1.2e-9 (N=10) and
    # -2.9e-9 (N=20) (nonlinear shift ~theta^2, integration at rtol 1e-11): held to 8e-9
    assert omega / omega_linear - 1 == pytest.approx(0.0, abs=8e-9)
