"""REFERENCES V5: pay-out and reel-in in paper mode (fixed number of links, variable tow-end links)."""

from __future__ import annotations

import numpy as np
import pytest

import tocabs
from tocabs import (
    Cable,
    CableType,
    Environment,
    InitialState,
    ModelError,
    Payout,
    PointBody,
    Schedule,
    Section,
    Ship,
    SimulationSettings,
    System,
)

G, ML, M = 9.81, 2.0, 100.0
RATE = Schedule((0.0, 1.0, 11.0, 12.0), (0.0, 2.0, 2.0, 0.0))  # 22 m in 12 s
LO, HI = 0.5, 8.0
DELTA = 0.2 * (HI - LO)  # default hand-over length


def _lowering(rate: Schedule = RATE, duration: float = 16.0) -> System:
    """A 100 m cable hanging in vacuum: 5 variable links of 2 m at the top, then 9 links of 10 m."""
    return System(
        cables=[Cable("c", [Section("w", 10.0, 5), Section("w", 90.0, 9)], body="b")],
        cable_types=[CableType("w", 0.02, ML, normal_drag=0.0, tangential_drag=0.0)],
        bodies=[PointBody("b", M)],
        environment=Environment(fluid="vacuum"),
        payout=Payout("c", rate, variable_links=5, min_length=LO, max_length=HI),
        simulation=SimulationSettings(duration=duration, output_interval=0.01, rtol=1e-10, atol=1e-10),
    )


HANGING = InitialState(np.tile([0.0, 0.0, 1.0], (14, 1)), np.zeros((14, 3)))


@pytest.fixture(scope="module")
def lowering() -> tocabs.Result:
    result = tocabs.simulate(_lowering(), initial=HANGING)
    assert result.ok, result.status
    return result


def test_cable_length_and_mass_follow_the_schedule(lowering: tocabs.Result) -> None:
    """Total cable mass = m_l (L0 + integral of the pay-out rate) at every output (REFERENCES V5)."""
    ds = lowering.dataset
    paid = np.array([RATE.integral(0.0, t) for t in ds.time.values])
    np.testing.assert_allclose(ds.cable_length.sel(cable="c").values, 100.0 + paid, rtol=0, atol=1e-9)
    mass = ML * ds.link_length.sum("link").values
    np.testing.assert_allclose(mass, ML * (100.0 + paid), rtol=1e-12)
    lengths = ds.link_length.values[:, :5]
    # limits hold up to the integration error of the lengths near the end of a hand-over (rtol 1e-10)
    assert lengths.min() >= LO - 1e-8 and lengths.max() <= HI + 1e-8
    np.testing.assert_array_equal(ds.link_length.values[:, 5:], 10.0)


def test_farthest_link_fills_first(lowering: tocabs.Result) -> None:
    """Paper order: the variable link farthest from the tow point reaches max_length first."""
    lengths = lowering.dataset.link_length.values[:, :5]
    first_full = [int(np.argmax(lengths[:, i] >= HI - 1e-9)) if (lengths[:, i] >= HI - 1e-9).any() else 10**9
                  for i in range(5)]  # fmt: skip
    assert first_full[4] < first_full[3] < first_full[2]  # 22 m fills links 4, 3, 2 (6 m each) and part of 1
    assert lengths[-1, 0] == pytest.approx(2.0, abs=1e-12)  # the tow-point link untouched
    assert lengths[-1, 1] == pytest.approx(2.0 + 22.0 - 18.0, abs=1e-6)


def test_vertical_lowering_tension(lowering: tocabs.Result) -> None:
    """REFERENCES V5, vertical lowering in vacuum, in paper mode.

    The nodes below the one active variable link move down with the pay-out speed P, the nodes above
    it stay put, so the force at the tow point is g (M + m_l L) - P' (M + m_l (l_a / 2 + cable below
    link a)). This holds exactly whenever a single link takes the whole pay-out (outside the
    hand-overs); with the whole cable moving (active link at the tow point) it is the V5 formula
    T = (M + m_l L)(g - P') less the tow-point half link, which does not accelerate.
    """
    ds = lowering.dataset
    t = ds.time.values
    lengths = ds.link_length.values
    tension = ds.tow_tension.values
    pdot = np.where((t > 0.0) & (t < 1.0), 2.0, np.where((t > 11.0) & (t < 12.0), -2.0, 0.0))
    checked = 0
    for k in range(len(t)):
        if t[k] in (0.0, 1.0, 11.0, 12.0):
            continue  # slope of the schedule is one-sided there
        var = lengths[k, :5]
        filling = np.flatnonzero(var < HI - 1e-12)
        if filling.size == 0:
            continue
        active = filling.max()  # the farthest link not yet full
        if HI - var[active] < DELTA:
            continue  # a hand-over to the next link is in progress
        moving = M + ML * (var[active] / 2 + lengths[k, active + 1 :].sum())
        expected = G * (M + ML * lengths[k].sum()) - pdot[k] * moving
        assert tension[k] == pytest.approx(expected, rel=1e-9), t[k]
        checked += 1
    assert checked > 800


def test_no_jump_in_node_positions_or_velocities(lowering: tocabs.Result) -> None:
    """At every hand-over the node positions and velocities are continuous: second differences of
    the node positions at 0.01 s stay within the hand-over acceleration P^2 / delta (2.7 m/s^2) and the
    schedule's P' = 2 m/s^2, far from the 200 m/s^2 a velocity jump of 2 m/s would show."""
    z = lowering.dataset.node_position.sel(axis="z").values
    dt = 0.01
    acc = np.abs(z[2:] - 2 * z[1:-1] + z[:-2]) / dt**2
    assert acc.max() < 2.0 + 2.0**2 / DELTA + 0.5


def test_capacity_is_checked_before_the_run() -> None:
    """A schedule that pays out more than the variable links can take is refused up front."""
    too_much = Schedule((0.0, 1.0, 20.0, 21.0), (0.0, 2.0, 2.0, 0.0))  # 40 m > 5 * 8 - 10 = 30 m
    with pytest.raises(ModelError, match=r"payout\.rate.*at most 30 m"):
        _lowering(too_much, duration=30.0)
    reel = Schedule((0.0, 1.0, 10.0, 11.0), (0.0, -1.0, -1.0, 0.0))  # 10 m > 10 - 5 * 0.5 = 7.5 m
    with pytest.raises(ModelError, match=r"payout\.rate.*7\.5 m"):
        _lowering(reel, duration=20.0)


@pytest.mark.slow
def test_pay_out_then_reel_in_returns_to_the_steady_tow() -> None:
    """Towed 150 m cable with a body: settle, pay out 15 m, hold, reel in 15 m, settle again: depth and
    tow tension return to the first steady state, though the link lengths end distributed differently
    (reel-in empties the tow-end link first): measured 8.5e-10 in depth and 8.5e-8 in tension, held to
    3e-9 and 2.5e-7."""
    rate = Schedule((0.0, 1.0, 15.0, 16.0, 60.0, 61.0, 75.0, 76.0), (0, 1.0, 1.0, 0, 0, -1.0, -1.0, 0))
    system = System(
        cables=[Cable("main", [Section("c", 15.0, 5), Section("c", 135.0, 9)], body="fish")],
        cable_types=[CableType("c", 0.02, 1.2, normal_drag=1.5, tangential_drag=0.01)],
        bodies=[PointBody("fish", 300.0, volume=0.05, drag_area=0.3)],
        ship=Ship(speed=2.5),
        payout=Payout("main", rate, variable_links=5, min_length=1.0, max_length=9.0),
        simulation=SimulationSettings(duration=400.0, output_interval=1.0),
    )
    settle = tocabs.simulate(system, duration=400.0, output_interval=10.0, initial=None)
    steady = system.with_settings(duration=400.0)
    before = settle.dataset.isel(time=-1)
    after = tocabs.simulate(steady, initial=settle.final_state).dataset
    assert after.cable_length.values[-1, 0] == pytest.approx(150.0, abs=1e-9)
    assert after.body_depth.values[-1, 0] == pytest.approx(before.body_depth.values[0], rel=3e-9)
    assert after.tow_tension.values[-1] == pytest.approx(before.tow_tension.values, rel=2.5e-7)
    assert after.cable_length.values.max() == pytest.approx(165.0, abs=1e-6)
