"""REFERENCES V13 (first bullet) and V1: cable added mass (docs/added-mass.md).

* Hanging chain in water: the transverse frequencies take the inertia m + m_a, m_a = Can rho pi d^2 / 4,
  and the tension w' s: omega_n = (j_0n / 2) sqrt(w' / ((m + m_a) L)) (continuum).
* One link with an exact discrete answer: the along-link (tangential) mass sets its tension under a
  tow-point acceleration, the normal mass its angular acceleration.
* Without added mass (both coefficients 0, or not in water) the kernels keep their scalar-mass path;
  the 3x3 path with zero coefficients gives the same right-hand side and runs (self-consistency).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import eigh
from scipy.special import jn_zeros

import tocabs
import tocabs.analysis.simulate as simulate_module
import tocabs.core.arrays as core_arrays
from _support.signals import measure_frequency
from _support.systems import RHO, G
from tocabs import Cable, CableType, Environment, InitialState, PointBody, Section, Ship, SimulationSettings, System
from tocabs.core.layout import TOW_ACC
from tocabs.core.prepared import prepare
from tocabs.core.rhs import evaluate, make_outputs, sample

D, ML, L = 0.0173, 1.0, 50.0  # m, kg/m, m: the 17 mm, 1 kg/m cable
AREA = math.pi * D**2 / 4


def chain(n: int, can: float, cat: float = 0.0, fluid: str = "water") -> System:
    ct = CableType("c", D, ML, normal_drag=0.0, tangential_drag=0.0, normal_added_mass=can, tangential_added_mass=cat)
    return System((Cable("c", (Section("c", L, n),)),), (ct,), environment=Environment(fluid=fluid))


def transverse_frequencies(system: System, count: int) -> np.ndarray:
    """The first ``count`` distinct transverse frequencies (rad/s): the modes come in x, y pairs."""
    return tocabs.linearize(system).modes(count=2 * count).natural_frequency.values[::2]


def test_hanging_chain_in_water_matches_v13_continuum() -> None:
    """V13: omega_n sqrt((m + m_a) L / w') = j_0n / 2. The lumped chain has the lumping error of V1's
    half-lumped chain (V1: 1.20152 at N = 20 against 1.20241, -7.4e-4); with the transverse added mass
    lumped like the mass, the discrete chain in water is V1's with g -> w' / (m + m_a), so the first
    mode is V1's N = 20 value to its 5 digits, and every mode scales from Can = 0 to Can = 1 by
    sqrt(m / (m + m_a)) (measured 1.4e-12: the finite-difference linearisation; held to 1e-10)."""
    n = 20
    ma = 1.0 * RHO * AREA
    wet = (ML - RHO * AREA) * G
    with_am = transverse_frequencies(chain(n, 1.0), 3)
    without = transverse_frequencies(chain(n, 0.0), 3)
    scaled = with_am * math.sqrt((ML + ma) * L / wet)
    continuum = jn_zeros(0, 3) / 2
    assert scaled[0] == pytest.approx(1.20152, abs=1e-5)  # V1 half-lumped, N = 20
    # lumping error measured -7.4e-4, -9.6e-3, -3.7e-2 (modes 1-3; as V1's): bounds 2-3x
    np.testing.assert_array_less(np.abs(scaled / continuum - 1), [2e-3, 2.5e-2, 8e-2])
    np.testing.assert_allclose(with_am / without, math.sqrt(ML / (ML + ma)), rtol=1e-10)
    assert with_am[0] / without[0] < 0.91  # the issue's ~10 % for this cable


def test_hanging_chain_in_water_converges_to_v13_with_n() -> None:
    """The first-mode error against the V13 continuum falls like V1's half-lumped chain (~1/N^2):
    measured -7.4e-4 (N = 20) and -1.2e-4 (N = 50)."""
    ma = RHO * AREA
    wet = (ML - RHO * AREA) * G
    errors = []
    for n in (20, 50):
        omega = transverse_frequencies(chain(n, 1.0), 1)[0]
        errors.append(omega * math.sqrt((ML + ma) * L / wet) / (jn_zeros(0, 1)[0] / 2) - 1)
    assert abs(errors[1]) < abs(errors[0]) / 4
    assert abs(errors[1]) < 3e-4


def one_link(can: float, cat: float) -> System:
    """One link of L m hanging from a fixed tow point in still water, no drag, no body."""
    ct = CableType("c", D, ML, normal_drag=0.0, tangential_drag=0.0, normal_added_mass=can, tangential_added_mass=cat)
    return System((Cable("c", (Section("c", L, 1),)),), (ct,), environment=Environment(fluid="water"))


@pytest.mark.parametrize(("can", "cat"), [(1.0, 0.0), (0.0, 0.7), (1.3, 0.4)])
def test_one_link_normal_and_tangential_added_mass(can: float, cat: float) -> None:
    """Exact discrete answer. The lower node carries m_1 = m l / 2 and the wet weight W = w' l / 2; its
    added mass is Can rho A l / 2 normal to the link and Cat rho A l / 2 along it. At rest, tilted by
    theta, with the tow point accelerating downwards at a: the tension is t = (W - M_t a) cos theta
    (M_t = m_1 + Cat rho A l / 2) and the link's angular acceleration u'' = (W / M_n - a) (e_z - cos theta u) / l
    (M_n = m_1 + Can rho A l / 2); the tow force is t plus the upper half-link's weight less its inertia
    (m_1 + the half-link's added mass along Z) a. Checked to round-off (1e-12 relative)."""
    theta, acc = 0.4, 3.0
    pr = prepare(one_link(can, cat))
    m, dr, wk = pr.arrays, pr.drive, pr.work
    u = np.array([math.sin(theta), 0.0, math.cos(theta)])
    y = InitialState(u[None, :], np.zeros((1, 3))).state_vector(pr.layout, 0.0, 0.0)
    dr.tow[TOW_ACC + 2] = acc
    dydt = np.zeros_like(y)
    evaluate(0.0, y, dydt, m, dr, wk)
    m1 = 0.5 * ML * L
    w_node = 0.5 * (ML - RHO * AREA) * L * G
    mt = m1 + cat * RHO * AREA * L / 2
    mn = m1 + can * RHO * AREA * L / 2
    assert wk.t[0] == pytest.approx((w_node - mt * acc) * math.cos(theta), rel=1e-12)
    ez = np.array([0.0, 0.0, 1.0])
    expected = (w_node / mn - acc) * (ez - math.cos(theta) * u) / L
    np.testing.assert_allclose(dydt[pr.layout.w : pr.layout.w + 3], expected, rtol=1e-12, atol=1e-15)
    out = make_outputs(1, 1)
    sample(0.0, y, dydt, m, dr, wk, out, 0)
    a0 = np.array([0.0, 0.0, acc])
    inertia = m1 * a0 + 0.5 * RHO * AREA * L * (can * (a0 - (u @ a0) * u) + cat * (u @ a0) * u)
    np.testing.assert_allclose(out.tow[0], wk.t[0] * u + w_node * ez - inertia, rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize(
    ("can", "cat", "fluid", "on"),
    [(0.0, 0.0, "water", False), (1.0, 0.0, "vacuum", False), (1.0, 0.0, "air", False), (1.0, 0.0, "water", True),
     (0.0, 0.2, "water", True)],
)  # fmt: skip
def test_scalar_path_without_added_mass(can: float, cat: float, fluid: str, on: bool) -> None:
    """The 3x3 node masses are used only where the cable has added mass in water (docs/added-mass.md)."""
    assert (prepare(chain(4, can, cat, fluid)).arrays.am_node.shape[0] > 0) is on


def towed(can: float = 0.0) -> System:
    """A towed cable with a point body, heaving: every term of the tension solve is active."""
    ct = CableType("c", D, ML, normal_drag=1.5, tangential_drag=0.01, normal_added_mass=can)
    return System(
        cables=[Cable("main", [Section("c", 100.0, 12)], body="fish")],
        cable_types=[ct],
        bodies=[PointBody("fish", 200.0, volume=0.05, drag_area=0.5, added_mass_coefficient=0.5)],
        ship=Ship(speed=2.0, tow_point_motion=(tocabs.Harmonic("z", 1.0, 6.0),)),
        simulation=SimulationSettings(duration=12.0, output_interval=0.5, method="rk4", step=0.01),
    )


def _forced_on(link_props, rho, n_nodes, body_nodes):
    on = np.ones(n_nodes)
    on[body_nodes] = 0.0
    return on


def test_zero_coefficients_on_the_3x3_path_give_the_scalar_run(monkeypatch: pytest.MonkeyPatch) -> None:
    """Self-consistency: the added-mass kernels with both coefficients 0 reduce to the scalar ones; a
    heaving tow run through them matches the scalar run to 1e-9 relative (measured 1.0e-13)."""
    scalar = tocabs.simulate(towed()).dataset
    monkeypatch.setattr(core_arrays, "added_mass_nodes", _forced_on)
    monkeypatch.setattr(simulate_module, "_ARRAYS", {})  # else the run reuses the scalar run's arrays (prepare_run)
    assert simulate_module.prepare_run(towed()).arrays.am_node.shape[0] > 0  # the forced run takes the 3x3 path
    forced = tocabs.simulate(towed()).dataset
    for name in ("link_tension", "node_position", "tow_tension"):
        a, b = forced[name].values, scalar[name].values
        assert np.max(np.abs(a - b)) <= 1e-9 * np.max(np.abs(b)), name


def test_hanging_chain_in_water_free_decay() -> None:
    """V13 in the time domain: the chain (N = 10, Can = 1) released at rest in its first mode (largest
    link angle 1e-4 rad) swings at the eigenfrequency of the lumped chain with the transverse inertia
    m + m_a per length and the wet-weight tension (this test's own eigen-solution; V1's method), and at
    V13's continuum frequency within V1's N = 10 lumping error (1.19886 / 1.20241 - 1 = -2.95e-3)."""
    n = 10
    a = L / n
    ma = RHO * AREA
    inertia = np.full(n, (ML + ma) * a)
    inertia[-1] /= 2
    tension = (ML - RHO * AREA) * G * (L - (np.arange(n) + 0.5) * a)
    k = np.diag(np.append(tension[:-1] + tension[1:], tension[-1])) - np.diag(tension[1:], 1) - np.diag(tension[1:], -1)
    lam, shapes = eigh(k / a, np.diag(inertia))
    omega_linear = math.sqrt(lam[0])
    phi = shapes[:, 0]
    x = phi / np.max(np.abs(np.diff(np.concatenate([[0.0], phi])))) * 1e-4 * a
    dx = np.diff(np.concatenate([[0.0], x]))
    d = np.stack([dx, np.zeros(n), np.sqrt(a * a - dx * dx)], axis=1) / a
    result = tocabs.simulate(chain(n, 1.0), duration=160.0, output_interval=0.1, rtol=1e-10, atol=1e-12,
                             initial=InitialState(d, np.zeros((n, 3))))  # fmt: skip
    assert result.ok, result.status
    ds = result.dataset
    omega = measure_frequency(ds.time.values, ds.node_position.values[:, 1:, 0] @ (inertia * phi))
    # against the same discrete chain: measured -1.8e-10; held to 1e-9 (nonlinear shift ~theta^2, rtol 1e-10)
    assert omega / omega_linear - 1 == pytest.approx(0.0, abs=1e-9)
    continuum = jn_zeros(0, 1)[0] / 2 * math.sqrt((ML - RHO * AREA) * G / ((ML + ma) * L))
    # measured -2.9541e-3 against V1's -2.9524e-3 (listed to 5 digits: +-4e-6)
    assert omega / continuum - 1 == pytest.approx(1.19886 / 1.20241 - 1, abs=1e-5)
