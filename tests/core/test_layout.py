"""The state layout and the prepared problem (tocabs.core.layout, tocabs.core.prepared)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tocabs import Cable, CableType, Payout, PointBody, RigidBody, Schedule, Section, Ship, System
from tocabs.core.layout import (
    body_rates,
    directions,
    quaternions,
    rates,
    response_layout,
    state_layout,
    variable_lengths,
)
from tocabs.core.prepared import prepare


@pytest.mark.parametrize(("n", "nr", "nv"), [(1, 0, 0), (7, 2, 3), (40, 1, 0), (3, 0, 2)])
def test_blocks_tile_the_state_in_order(n: int, nr: int, nv: int) -> None:
    lay = state_layout(n, nr, nv)
    blocks = [(lay.u, 3 * n), (lay.w, 3 * n), (lay.q, 4 * nr), (lay.omega, 3 * nr), (lay.length, nv)]
    start = 0
    for offset, size in blocks:
        assert offset == start
        start += size
    assert lay.size == start
    assert lay.nq == 2 * n + 3 * nr


def test_views_write_through_to_their_blocks() -> None:
    lay = state_layout(4, 2, 1)
    y = np.zeros(lay.size)
    directions(y, lay)[:] = 1.0
    rates(y, lay)[:] = 2.0
    quaternions(y, lay)[:] = 3.0
    body_rates(y, lay)[:] = 4.0
    variable_lengths(y, lay)[:] = 5.0
    assert y.tolist() == [1.0] * 12 + [2.0] * 12 + [3.0] * 8 + [4.0] * 6 + [5.0]


def test_response_record_offsets_follow_each_other() -> None:
    rl = response_layout(5, 2)
    assert (rl.tow_force, rl.tow_tension, rl.tension, rl.position, rl.body) == (0, 3, 4, 9, 27)
    assert rl.size == 27 + 2 * 15


def _system() -> System:
    return System(
        cables=[Cable("main", [Section("c", 100.0, 10)], body="fish")],
        cable_types=[CableType("c", 0.02, 1.0)],
        bodies=[RigidBody("fish", 200.0, inertia=(10.0, 20.0, 20.0), length=2.0, volume=0.1)],
        ship=Ship(speed=3.0),
        payout=Payout(
            "main", rate=Schedule([0.0, 5.0, 10.0], [0.0, 1.0, 0.0]), min_length=1.0, max_length=20.0, variable_links=3
        ),
    )


def test_prepare_builds_read_only_model_arrays_and_a_mutable_drive() -> None:
    pr = prepare(_system())
    assert pr.layout == state_layout(10, 1, pr.arrays.pay_idx.shape[0])
    for name, value in pr.arrays._asdict().items():
        if name not in ("lay", "features"):
            assert not value.flags.writeable, name
    assert isinstance(pr.arrays.features, frozenset)  # the mechanisms the model uses: immutable too
    with pytest.raises(ValueError, match="read-only"):
        pr.arrays.length[0] = 1.0
    pr.drive.tow[0] = 1.0  # the drive is meant to change
    assert pr.work.length.tolist() == pr.topology.length.tolist()


def test_steady_preparation_freezes_the_motion_and_the_pay_out() -> None:
    ship = Ship(speed=Schedule([0.0, 5.0], [3.0, 6.0]), heading=Schedule([0.0, 5.0], [0.2, 0.4]))
    system = dataclasses.replace(_system(), ship=ship)
    m = prepare(system, steady=True).arrays
    assert m.speed_v.tolist() == [3.0] and m.head_v.tolist() == [0.2]
    assert m.harm.shape[0] == 0 and m.pay_v.tolist() == [0.0]
    assert prepare(system).arrays.speed_v.tolist() == [3.0, 6.0]


def test_point_bodies_add_no_state() -> None:
    system = System(
        cables=[Cable("main", [Section("c", 10.0, 3)], body="b")],
        cable_types=[CableType("c", 0.02, 1.0)],
        bodies=[PointBody("b", 5.0)],
    )
    assert prepare(system).layout.size == 18
