"""Linearisation with an anchored end (docs/seabed.md): a taut cable between the tow point and an anchor,
with no gravity and no fluid, so that its tension T is uniform and set by the anchor's elastic pin
(the anchor placed L + T / k from the tow point).

References: the lumped chain's transverse modes, exactly (N - 1 interior masses m l and the end node
of mass m l / 2 on the pin's spring k, joined by the tension T / l: a tridiagonal eigenproblem), and the
continuum string's f_n = n / (2 L) sqrt(T / m) with the lumped-string correction of REFERENCES V1
(omega_j = 2 sqrt(T / (m l^2)) sin(j pi / (2 N)) for a chain with both ends fixed).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg

import tocabs
from tocabs import Anchor, Cable, CableType, Environment, Section, Ship, System

L, N, MASS, TENSION, K_PIN = 20.0, 20, 2.0, 5000.0, 1e7  # m, links, kg/m, N, N/m


def taut_line() -> System:
    line = CableType("line", 0.02, MASS, normal_drag=0.0, tangential_drag=0.0)
    reach = L + TENSION / K_PIN
    return System(
        cables=(Cable("line", (Section("line", L, N),), body="anchor"),),
        cable_types=(line,),
        anchors=(Anchor("anchor", (-reach, 0.0, 10.0), stiffness=K_PIN, damping=0.0),),
        environment=Environment(fluid="vacuum", gravity=0.0),
        ship=Ship(tow_point=(0.0, 0.0, 10.0)),
    )


def lumped_frequencies() -> np.ndarray:
    """Transverse natural frequencies (rad/s) of the lumped chain in one plane, ascending."""
    link = L / N
    k = np.zeros((N, N))
    for i in range(N - 1):  # interior nodes 1 .. N - 1 (rows 0 .. N - 2), then the end node
        k[i, i] = 2 * TENSION / link
        k[i, i + 1] = k[i + 1, i] = -TENSION / link
    k[N - 1, N - 1] = TENSION / link + K_PIN
    m = np.diag([MASS * link] * (N - 1) + [0.5 * MASS * link])
    return np.sqrt(scipy.linalg.eigh(k, m, eigvals_only=True))


def test_taut_anchored_line_modes_are_the_lumped_strings() -> None:
    """The steady state carries T (the pin's pull: measured 2.3e-12 relative, held to 1e-9), and the
    linearisation's lowest ten modes (five pairs: the two transverse planes) are the lumped chain's:
    measured 4.0e-10 relative, held to 1e-8 (the linearisation's finite differences). The lumped
    chain's lie within the fixed-fixed chain's 2 sqrt(T / (m l^2)) sin(j pi / 2N) by 2.5e-5 (the pin's
    compliance: T / (k l) = 5e-4 of the end node's stroke; held to 1e-4), so the modes are the
    continuum's j pi / L sqrt(T / m) times V1's lumped-string correction (0.9990 at j = 1 to 0.9745
    at j = 5) to 2.5e-5 (held to 1e-4)."""
    system = taut_line()
    steady = tocabs.steady_state(system).dataset
    np.testing.assert_allclose(steady["link_tension"].values[0], TENSION, rtol=1e-9)
    omega = tocabs.linearize(system).modes()["natural_frequency"].values
    exact = lumped_frequencies()
    low = omega[:10]
    np.testing.assert_allclose(low[0::2], exact[:5], rtol=1e-8)
    np.testing.assert_allclose(low[1::2], exact[:5], rtol=1e-8)
    j = np.arange(1, 6)
    link = L / N
    fixed = 2 * math.sqrt(TENSION / (MASS * link**2)) * np.sin(j * math.pi / (2 * N))
    np.testing.assert_allclose(exact[:5], fixed, rtol=1e-4)
    continuum = j * math.pi / L * math.sqrt(TENSION / MASS)
    correction = fixed / continuum
    np.testing.assert_allclose(low[0::2] / continuum, correction, rtol=1e-4)
    assert correction[-1] < 0.98  # the correction is 100 times the tolerance at j = 5
