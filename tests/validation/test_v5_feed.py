"""REFERENCES V5 in feed mode: links inserted and removed at the tow point, any length deployed."""

from __future__ import annotations

import numpy as np
import pytest

import tocabs
from _support.references import pode_towed_cable
from tocabs import (
    Cable,
    CableType,
    Environment,
    InitialState,
    Payout,
    PointBody,
    Schedule,
    Section,
    Ship,
    SimulationSettings,
    System,
)

G, ML, M = 9.81, 2.0, 100.0


def _lowering(rate: Schedule, duration: float) -> System:
    """A 95 m cable hanging in vacuum whose tow-point link (5 m) is fed between 2 and 12 m."""
    return System(
        cables=[Cable("c", [Section("w", 5.0, 1), Section("w", 90.0, 9)], body="b")],
        cable_types=[CableType("w", 0.02, ML, normal_drag=0.0, tangential_drag=0.0)],
        bodies=[PointBody("b", M)],
        environment=Environment(fluid="vacuum"),
        payout=Payout("c", rate, min_length=2.0, max_length=12.0, mode="feed"),
        simulation=SimulationSettings(duration=duration, output_interval=0.05, rtol=1e-10, atol=1e-10),
    )


def _run(rate: Schedule, duration: float) -> tocabs.Result:
    result = tocabs.simulate(
        _lowering(rate, duration), initial=InitialState(np.tile([0.0, 0.0, 1.0], (10, 1)), np.zeros((10, 3)))
    )
    assert result.ok, result.status
    return result


def _slope(rate: Schedule, t: np.ndarray) -> np.ndarray:
    """dP/dt of the piecewise-linear schedule (central difference, exact within a segment)."""
    return np.array([rate(x + 1e-3) - rate(x - 1e-3) for x in t]) / 2e-3


def test_vertical_lowering_tension_exact() -> None:
    """REFERENCES V5: with new cable leaving the tow point at the pay-out speed, the top tension is
    T = (M + m_l L)(g - dP/dt); the half link lumped at the tow point does not accelerate, so the force
    on the tow point is that plus m_0 dP/dt (m_0 = m_l l_0 / 2). Exact at every output (schedule
    kinks excluded, where dP/dt is one-sided), across two link insertions."""
    rate = Schedule((0.0, 1.0, 11.0, 12.0), (0.0, 2.0, 2.0, 0.0))
    result = _run(rate, 20.0)
    ds = result.dataset
    t = ds.time.values
    assert result.stats["n_remesh"] == 2
    length = ds.cable_length.values[:, 0]
    paid = np.array([rate.integral(0.0, x) for x in t])
    np.testing.assert_allclose(length, 95.0 + paid, atol=1e-9)
    top = np.array([row[~np.isnan(row)][0] for row in ds.link_length.values])
    pdot = _slope(rate, t)
    expected = (M + ML * length) * (G - pdot) + ML * top / 2 * pdot
    away = ~np.isin(t, rate.times)
    np.testing.assert_allclose(ds.tow_tension.values[away], expected[away], rtol=1e-10)


def test_no_jump_at_insertion_or_removal() -> None:
    """Pay out 22 m then reel in 22 m: two insertions and two removals; node accelerations (second
    differences of positions of nodes that exist at all three instants) stay within the schedule's
    |dP/dt| = 2 m/s^2, and the cable ends at its first length."""
    rate = Schedule((0.0, 1.0, 11.0, 12.0, 14.0, 15.0, 25.0, 26.0), (0.0, 2.0, 2.0, 0.0, 0.0, -2.0, -2.0, 0.0))
    result = _run(rate, 30.0)
    ds = result.dataset
    assert result.stats["n_remesh"] == 4
    assert ds.cable_length.values[-1, 0] == pytest.approx(95.0, abs=1e-9)
    z = ds.node_position.sel(axis="z").values
    exists = ~np.isnan(np.concatenate([np.zeros((ds.sizes["time"], 1)), ds.link_length.values], axis=1))
    acc = np.abs(z[2:] - 2 * z[1:-1] + z[:-2]) / 0.05**2
    assert acc[exists[2:] & exists[1:-1] & exists[:-2]].max() < 2.0 + 1e-6
    np.testing.assert_allclose(ds.tow_tension.values[-1], (M + ML * 95.0) * G, rtol=1e-9)


@pytest.mark.slow
def test_deploy_200_to_1000_m_ends_at_the_1000_m_steady_tow() -> None:
    """Feed mode, 200 m to 1000 m at 2 m/s with a point body, then settled: depth and tow tension of
    the 1000 m steady tow by the V3 equations, within the V3 discretisation bound 1.6/N^2 for the N
    links of the final cable (10 + 40 inserted = 50; bound 6.4e-4; measured -5.0e-4 in depth). V3 states
    the bound for depth; the tension's error is of the same order (measured -6.5e-4), held to twice it."""
    d, cn, ct, speed, w = 0.02, 1.5, 0.01, 2.0, 8.0
    wb, db = 3000.0, 600.0
    cable_type = CableType("c", d, (w + 1025.0 * G * np.pi * d * d / 4) / G, cn, ct)
    body = PointBody("fish", mass=wb / G, drag_area=2 * db / (1025.0 * speed**2))
    base = dict(cables=[Cable("main", [Section("c", 200.0, 10)], body="fish")], cable_types=[cable_type],
                bodies=[body], ship=Ship(speed=speed))  # fmt: skip
    settle = tocabs.simulate(System(**base, simulation=SimulationSettings(duration=600.0, output_interval=10.0)))
    rate = Schedule((0.0, 10.0, 400.0, 410.0), (0.0, 2.0, 2.0, 0.0))
    deploy = System(
        **base,
        payout=Payout("main", rate, min_length=5.0, max_length=25.0, mode="feed"),
        simulation=SimulationSettings(duration=3000.0, output_interval=10.0),
    )
    result = tocabs.simulate(deploy, initial=settle.final_state)
    assert result.ok, result.status
    ds = result.dataset
    n_links = int(np.count_nonzero(~np.isnan(ds.link_length.values[-1])))
    assert ds.cable_length.values[-1, 0] == pytest.approx(1000.0, abs=1e-6)
    depth, tension = pode_towed_cable(1000.0, w=w, d=d, cn=cn, ct=ct, speed=speed, wb=wb, db=db)
    bound = 1.6 / n_links**2
    assert abs(ds.body_depth.values[-1, 0] / depth - 1) < bound
    assert abs(ds.tow_tension.values[-1] / tension - 1) < 2 * bound
    assert n_links == 50
    assert abs(ds.body_depth.values[-1, 0] - ds.body_depth.values[-2, 0]) < 1e-4  # settled
