"""REFERENCES V3 (Pode 1951): a towed cable with a point body, run from "straight" until settled."""

from __future__ import annotations

import numpy as np
import pytest
from discrete_statics import towed_chain_statics

import tocabs
from tocabs import Cable, CableType, PointBody, Section, Ship, SimulationSettings, System

RHO, G = 1025.0, 9.81


def _towed(
    n: int,
    *,
    length: float,
    d: float,
    cn: float,
    ct: float,
    wet_weight: float,
    speed: float,
    body_weight: float,
    body_drag: float,
    duration: float,
) -> System:
    mass_per_length = (wet_weight + RHO * G * np.pi * d**2 / 4) / G
    body = PointBody("fish", mass=body_weight / G, drag_area=2 * body_drag / (RHO * speed**2))
    return System(
        cables=[Cable("main", [Section("c", length, n)], body="fish")],
        cable_types=[CableType("c", d, mass_per_length, normal_drag=cn, tangential_drag=ct)],
        bodies=[body],
        ship=Ship(speed=speed),
        simulation=SimulationSettings(duration=duration, output_interval=duration / 10, start="straight"),
    )


T2 = dict(length=300.0, d=0.02, cn=1.5, ct=0.0, wet_weight=0.0, speed=1.5, body_weight=2000.0, body_drag=500.0)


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
    independently by ``towed_chain_statics``) to 1e-6 relative, and Pode's continuous solution to
    within the discretisation error bound of V3 (|relative depth error| <= 1.6/N^2; the lumped chain's
    actual error is about 0.26/N^2, measured -6.4e-4 at N = 20, -1.0e-4 at N = 50).
    """
    depth, layback, tow, _ = _settled(_towed(n, duration=3000.0, **T2))
    exact = towed_chain_statics(n=n, rho=RHO, **T2)
    assert depth == pytest.approx(exact.depth, rel=1e-6)
    assert layback == pytest.approx(exact.layback, rel=1e-6)
    assert tow == pytest.approx(2061.5528, rel=1e-6)  # weightless cable: tension constant, exact for any N
    assert abs(depth / 126.29139 - 1) <= 1.6 / n**2
    assert abs(layback / 259.06031 - 1) <= 1.6 / n**2


def test_t2_depth_converges_at_second_order() -> None:
    """REFERENCES V3 discretisation: the lumped chain's depth error falls as 1/N^2 (order 2 +- 0.1)."""
    errs = [towed_chain_statics(n=n, rho=RHO, **T2).depth - 126.29139 for n in (20, 40, 80)]
    orders = np.log2(np.abs(np.array(errs[:-1]) / np.array(errs[1:])))
    assert np.all(np.abs(orders - 2.0) < 0.1)


@pytest.mark.slow
def test_t1_straight_critical_cable() -> None:
    """REFERENCES V3 T1: straight cable at the critical angle; depth 288.18091 m, T_top 7479.3168 N.

    Tangential drag Ct is chosen so that F_t = 0.5 rho Ct pi d (U cos phi_c)^2 = 0.02 R on the
    straight cable. The straight solution is reproduced by the lumped chain for any N, so the
    settled depth and tow-point force must match to 1e-5 (observed ~1e-6); the top link's own
    tension, lacking the half-link load at the tow point, is lower by that load (a 1/N effect).
    """
    d, speed, cn, w = 0.02, 2.0, 1.2, 20.0
    r = 0.5 * RHO * cn * d * speed**2
    k = w / r
    phi_c = np.arccos((np.sqrt(k * k + 4) - k) / 2)
    assert np.degrees(phi_c) == pytest.approx(35.19506, abs=1e-5)
    ct = 0.02 * cn / (np.pi * np.cos(phi_c) ** 2)
    system = _towed(
        20,
        length=500.0,
        d=d,
        cn=cn,
        ct=ct,
        wet_weight=w,
        speed=speed,
        body_weight=1000.0 * np.tan(phi_c),
        body_drag=1000.0,
        duration=2500.0,
    )
    depth, _, tow, top_link = _settled(system)
    assert depth == pytest.approx(288.18091, rel=1e-5)
    assert tow == pytest.approx(7479.3168, rel=1e-5)
    # half of the top link's load along the cable: weight component plus tangential drag, l = 25 m
    half_link_load = 0.5 * 25.0 * (w * np.sin(phi_c) + 0.02 * r)
    assert tow - top_link == pytest.approx(half_link_load, rel=1e-2)
