"""A branched tree hanging in still water: static tensions from the free-body balance."""

from __future__ import annotations

import numpy as np
import pytest

import tocabs
from tocabs import BranchPoint, Cable, CableType, InitialState, PointBody, Section, SimulationSettings, System

RHO, G = 1025.0, 9.81
CABLE = CableType("c", diameter=0.02, mass_per_length=1.0, normal_drag=1.5, tangential_drag=0.01)
BODIES = (PointBody("a", 100.0, volume=0.02, drag_area=0.2), PointBody("b", 50.0, volume=0.01, drag_area=0.1))
WET = (1.0 - RHO * np.pi * 0.02**2 / 4) * G  # N/m
WET_A, WET_B = (100.0 - RHO * 0.02) * G, (50.0 - RHO * 0.01) * G


def _tree(duration: float) -> System:
    return System(
        cables=[
            Cable("main", [Section("c", 100.0, 10)], body="a"),
            Cable("side", [Section("c", 30.0, 5)], origin=BranchPoint("main", 40.0), body="b"),
        ],
        cable_types=[CABLE],
        bodies=BODIES,
        simulation=SimulationSettings(duration=duration, output_interval=duration / 4),
    )


def _free_body_tensions() -> np.ndarray:
    """Tension at the midpoint of each link = wet weight of everything hanging below that point."""
    t = np.empty(15)
    for j in range(10):  # main cable links, 10 m each; the side branch hangs from the node at 40 m
        below = 100.0 - 10.0 * j - 5.0
        t[j] = WET * below + WET_A + (WET * 30.0 + WET_B if j < 4 else 0.0)
    for j in range(5):  # side branch links, 6 m each
        t[10 + j] = WET * (30.0 - 6.0 * j - 3.0) + WET_B
    return t


def test_vertical_tree_holds_free_body_tensions() -> None:
    """Released at rest hanging vertically, every link tension equals the free-body balance to round-off."""
    down = np.tile([0.0, 0.0, 1.0], (15, 1))
    result = tocabs.simulate(_tree(20.0), initial=InitialState(down, np.zeros((15, 3))))
    assert result.ok
    np.testing.assert_allclose(result.dataset.link_tension.values, np.tile(_free_body_tensions(), (5, 1)), rtol=1e-10)
    total = WET * 130.0 + WET_A + WET_B
    np.testing.assert_allclose(result.dataset.tow_tension.values, total, rtol=1e-10)
    np.testing.assert_allclose(result.dataset.node_position.sel(axis="x").values, 0.0, atol=1e-9)


@pytest.mark.slow
def test_tilted_tree_settles_to_free_body_tensions() -> None:
    """Released tilted (23 deg, both branches to opposite sides), drag settles it onto the same tensions.

    Quadratic drag damps the last swing slowly (amplitude ~ 1/t): measured 5.4e-6 after 600 s, held to 1.5e-5.
    """
    d = np.tile([0.8 * np.sin(0.4), 0.6 * np.sin(0.4), np.cos(0.4)], (15, 1))
    d[10:, 0] *= -1
    result = tocabs.simulate(_tree(600.0), initial=InitialState(d, np.zeros((15, 3))))
    assert result.ok
    np.testing.assert_allclose(result.dataset.link_tension.values[-1], _free_body_tensions(), rtol=1.5e-5)
