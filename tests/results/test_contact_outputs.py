"""Seabed-contact outputs from a sampled bed record (tocabs.results.contact), by hand: a chain of
three 2 m links hanging from node 0 whose two lower nodes touch the seabed."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import tocabs
from _support.systems import one_cable_tow
from tocabs import CableType, Environment, PointBody, Ship
from tocabs.results.contact import contact_variables, link_contact_fraction

UP = np.array([0, 1, 2])
LENGTHS = np.full((1, 3), 2.0)


def _bed(penetration: list[float], force: list[float]) -> np.ndarray:
    bed = np.zeros((1, 4, 5))
    bed[0, :, 0] = force
    bed[0, :, 3] = penetration
    return bed


def test_touchdown_inside_the_link_that_crosses_the_seabed() -> None:
    """Node 1 is 0.3 m above the seabed, node 2 0.1 m into it: link 1 lies on it over 0.1 / 0.4 of its
    2 m, so 0.5 m; link 2 wholly (2 m); the touchdown is 1.5 m down link 1, at 3.5 m from the top."""
    bed = _bed([-1.0, -0.3, 0.1, 0.05], [0.0, 0.0, 40.0, 20.0])
    pos = np.array([[[0.0, 0.0, 0.0], [0.0, 0.0, 2.0], [2.0, 0.0, 2.0], [4.0, 0.0, 2.0]]])
    assert link_contact_fraction(bed, UP)[0].tolist() == pytest.approx([0.0, 0.25, 1.0])
    v = contact_variables(bed, pos, LENGTHS, UP, (np.arange(3),))
    assert v["contact_length"][1][0, 0] == pytest.approx(2.5)
    assert v["touchdown_arc"][1][0, 0] == pytest.approx(3.5)
    assert v["touchdown_position"][1][0, 0].tolist() == pytest.approx([1.5, 0.0, 2.0])
    assert v["seabed_contact_force"][1][0].tolist() == [0.0, 0.0, 40.0, 20.0]


def test_a_cable_that_starts_on_the_seabed_touches_down_where_it_lifts_off() -> None:
    """A chain from a tow point on the seabed (a moored buoy's anchor): node 0 at zero penetration
    (the prescribed tow point takes no contact force), node 1 in contact, node 2 0.1 m into the
    seabed, node 3 0.3 m above it: links 0 and 1 lie on the seabed, link 2 over 0.1 / 0.4 of its
    2 m from its upper end, so it lifts off 4.5 m from the top."""
    bed = _bed([0.0, 0.05, 0.1, -0.3], [0.0, 20.0, 40.0, 0.0])
    pos = np.array([[[0.0, 0.0, 2.0], [2.0, 0.0, 2.0], [4.0, 0.0, 2.0], [6.0, 0.0, 0.0]]])
    v = contact_variables(bed, pos, LENGTHS, UP, (np.arange(3),))
    assert v["contact_length"][1][0, 0] == pytest.approx(4.5)
    assert v["touchdown_arc"][1][0, 0] == pytest.approx(4.5)
    assert v["touchdown_position"][1][0, 0].tolist() == pytest.approx([4.5, 0.0, 1.5])


def test_a_node_below_the_seabed_that_lifts_off_counts_its_whole_link() -> None:
    """A node below the seabed that the seabed no longer pushes (lifting off faster than the damping
    allows) is not in contact, but its link from a node in contact lies wholly below the seabed."""
    bed = _bed([-1.0, 0.02, 0.1, 0.05], [0.0, 0.0, 40.0, 20.0])
    assert link_contact_fraction(bed, UP)[0].tolist() == pytest.approx([0.0, 1.0, 1.0])


def test_no_contact_gives_nan_touchdown_and_zero_length() -> None:
    bed = _bed([-3.0, -2.0, -1.0, -0.5], [0.0, 0.0, 0.0, 0.0])
    v = contact_variables(bed, np.zeros((1, 4, 3)), LENGTHS, UP, (np.arange(3),))
    assert v["contact_length"][1][0, 0] == 0.0
    assert np.isnan(v["touchdown_arc"][1][0, 0]) and np.isnan(v["touchdown_position"][1][0, 0]).all()


def test_each_row_is_the_same_whether_computed_alone_or_among_others() -> None:
    """The file written while running builds each commit's variables from that commit's rows: a row computed
    alone must equal the same row among many, bit for bit (numpy's pairwise sum over a K-row array rounded
    otherwise than over one row: contact_length 3.6e-15 m off in the file of a moored buoy)."""
    rng = np.random.default_rng(7)
    k, n = 40, 57
    bed = np.zeros((k, n + 1, 5))
    bed[:, :, 3] = rng.uniform(-0.2, 0.3, (k, n + 1))
    bed[:, :, 0] = np.where(bed[:, :, 3] > 0, 100.0, 0.0)
    pos = rng.normal(size=(k, n + 1, 3))
    lengths = rng.uniform(0.5, 2.0, (k, n))
    up = np.arange(n)
    many = contact_variables(bed, pos, lengths, up, (np.arange(n),))
    for i in range(k):
        one = contact_variables(bed[i : i + 1], pos[i : i + 1], lengths[i : i + 1], up, (np.arange(n),))
        for name, (_, values, *_) in one.items():
            np.testing.assert_array_equal(values[0], many[name][1][i], err_msg=name)


def test_a_result_without_seabed_has_no_contact_outputs() -> None:
    """Contact variables come only with seabed contact (water_depth given, contact on)."""
    cable = CableType("wire", 0.02, 1.0, normal_drag=1.2, tangential_drag=0.01)
    system = one_cable_tow(cable, PointBody("weight", 100.0), 100.0, 10, ship=Ship(speed=2.0))
    ds = tocabs.steady_state(system).dataset
    assert "contact_length" not in ds and "seabed_contact_force" not in ds
    deep = dataclasses.replace(system, environment=Environment(water_depth=1000.0))
    ds = tocabs.steady_state(deep).dataset
    assert ds["contact_length"].values.tolist() == [[0.0]]
    assert np.isnan(ds["touchdown_arc"].values).all()
    assert (ds["seabed_contact_force"].values == 0.0).all()
