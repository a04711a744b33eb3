"""Figures: labels with units, legends for overlaid results, depth downward, shapes of a branched tree."""

from __future__ import annotations

import numpy as np
import pytest

import tocabs
from tocabs.case import load_case_text
from tocabs.plot import plot_shapes, plot_timeseries
from tocabs.plot.figures import upper_nodes

TREE = """
[simulation]
duration = "4 s"
output_interval = "0.5 s"
[ship]
speed = "4 kn"
[cable_types.c]
diameter = "20 mm"
mass_per_length = "1.5 kg/m"
[[cables]]
name = "main"
sections = [{ type = "c", length = "100 m", links = 10 }]
to = "fish"
[[cables]]
name = "side"
from = "main@50 m"
sections = [{ type = "c", length = "20 m", links = 4 }]
to = "drogue"
[bodies.fish]
kind = "point"
mass = "200 kg"
drag_area = "0.3 m^2"
[bodies.drogue]
kind = "point"
mass = "20 kg"
drag_area = "1 m^2"
"""


@pytest.fixture(scope="module")
def tree():
    return tocabs.simulate(load_case_text(TREE))


def test_upper_nodes_recover_the_branch_point(tree) -> None:
    assert np.array_equal(upper_nodes(tree.dataset), tree.topology.up)


def test_timeseries_overlays_results_with_units_and_legend(tree) -> None:
    fig = plot_timeseries([tree.dataset, tree.dataset], "tow_tension", labels=["a", "b"])
    ax = fig.axes[0]
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["a", "b"]
    assert ax.get_ylabel().endswith("(N)") and ax.get_xlabel() == "time (s)"
    assert not ax.yaxis_inverted()


def test_depths_increase_downward(tree) -> None:
    ax = plot_timeseries(tree.dataset, "body_depth").axes[0]
    assert ax.yaxis_inverted()
    assert len(ax.get_lines()) == 2  # one line per body
    ax = plot_timeseries(tree.dataset, "node_position", select={"node": -1, "axis": "z"}).axes[0]
    assert ax.yaxis_inverted()


def test_too_many_lines_ask_for_a_selection(tree) -> None:
    with pytest.raises(ValueError, match="link_tension:link=0"):
        plot_timeseries(tree.dataset, "link_tension")


@pytest.mark.parametrize(("view", "vertical"), [("side", "depth"), ("top", "starboard")])
def test_shapes_views(tree, view: str, vertical: str) -> None:
    ax = plot_shapes(tree.dataset, times=[0.0, 4.0], view=view).axes[0]
    assert vertical in ax.get_ylabel() and "forward" in ax.get_xlabel()
    assert ax.yaxis_inverted()
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["t = 0 s", "t = 4 s", "tow point"]
    segments = ax.collections[0].get_segments()
    assert len(segments) == tree.topology.n_links


def test_unknown_view_is_refused(tree) -> None:
    with pytest.raises(ValueError, match="view"):
        plot_shapes(tree.dataset, view="front")
