"""REFERENCES V3 (Pode 1951): a towed cable with a point body, run from "straight" until settled."""

from __future__ import annotations

import numpy as np
import pytest

import tocabs
from _support.references import towed_chain_statics
from _support.systems import RHO, T2, T2_DEPTH, T2_LAYBACK, T2_TENSION, t1_case, towed_by_weights
from tocabs import SimulationSettings, System


def _towed(n: int, duration: float, **case: float) -> System:
    """The V3 tow of ``n`` links, started straight and run ``duration`` s."""
    settings = SimulationSettings(duration=duration, output_interval=duration / 10, start="straight")
    return towed_by_weights(n, simulation=settings, **case)


def _settled(system: System) -> tuple[float, float, float, float]:
    result = tocabs.simulate(system)
    assert result.ok, result.status
    ds = result.dataset
    depth = ds.body_depth.values[:, 0]
    # settled: the last two outputs agree to well below the tolerances asserted below
    assert abs(depth[-1] - depth[-2]) < 1e-6 * depth[-1]
    return depth[-1], -ds.body_position.values[-1, 0, 0], ds.tow_tension.values[-1], ds.link_tension.values[-1, 0]


@pytest.mark.slow
@pytest.mark.parametrize("n", [20, 50])
def test_t2_weightless_cable_matches_pode_within_discretisation_error(n: int) -> None:
    """REFERENCES V3 T2: depth 126.29139 m, layback 259.06031 m, tension 2061.5528 N.

    The settled simulation must equal the exact statics of the same lumped chain (computed
    independently by ``towed_chain_statics``): measured 5.6e-9 (N = 20) and 8.8e-10 (N = 50) in depth,
    1.4e-9 in layback, held to 1.5e-8 and 5e-9; the tow-point tension is constant along a weightless
    cable, so exact for any N: measured 6.7e-7 (the last of the settling), held to 1e-6. And Pode's
    continuous solution to
    within the lumped chain's discretisation error (V3): measured -0.26/N^2 in depth and +0.099/N^2 in
    layback (N = 10 to 200), held to 0.5/N^2 and 0.2/N^2 (about 2x).
    """
    depth, layback, tow, _ = _settled(_towed(n, duration=3000.0, **T2))
    exact = towed_chain_statics(n=n, rho=RHO, **T2)
    assert depth == pytest.approx(exact.depth, rel=1.5e-8)
    assert layback == pytest.approx(exact.layback, rel=5e-9)
    assert tow == pytest.approx(T2_TENSION, rel=1e-6)
    assert abs(depth / T2_DEPTH - 1) <= 0.5 / n**2
    assert abs(layback / T2_LAYBACK - 1) <= 0.2 / n**2


def test_t2_depth_converges_at_second_order() -> None:
    """REFERENCES V3 discretisation: the lumped chain's depth error falls as 1/N^2 (order 2 +- 0.1)."""
    errs = [towed_chain_statics(n=n, rho=RHO, **T2).depth - T2_DEPTH for n in (20, 40, 80)]
    orders = np.log2(np.abs(np.array(errs[:-1]) / np.array(errs[1:])))
    assert np.all(np.abs(orders - 2.0) < 0.1)


@pytest.mark.slow
def test_t1_straight_critical_cable() -> None:
    """REFERENCES V3 T1: straight cable at the critical angle; depth 288.18091 m, T_top 7479.3168 N.

    Tangential drag Ct is chosen so that F_t = 0.5 rho Ct pi d (U cos phi_c)^2 = 0.02 R on the
    straight cable. The straight solution is reproduced by the lumped chain for any N, so the
    settled depth and tow-point force must match: measured 2.0e-7 and 1.4e-6 (the last of the
    settling), held to 5e-7 and 3e-6. The top link's own tension, lacking the half-link load at the
    tow point, is lower by that load (a 1/N effect): measured 2.7e-7 relative, held to 8e-7.
    """
    case, phi_c = t1_case()
    assert np.degrees(phi_c) == pytest.approx(35.19506, abs=1e-5)
    system = _towed(20, duration=2500.0, **case)
    depth, _, tow, top_link = _settled(system)
    assert depth == pytest.approx(288.18091, rel=5e-7)
    assert tow == pytest.approx(7479.3168, rel=3e-6)
    # half of the top link's load along the cable: weight component plus tangential drag, l = 25 m
    r = 0.5 * RHO * case["cn"] * case["d"] * case["speed"] ** 2
    half_link_load = 0.5 * 25.0 * (case["wet_weight"] * np.sin(phi_c) + 0.02 * r)
    assert tow - top_link == pytest.approx(half_link_load, rel=8e-7)
