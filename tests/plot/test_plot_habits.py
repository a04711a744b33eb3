"""Figures a user expects: kN above 10 kN, pay-out shaded, short labels with units, titles inside the
figure, surface and seabed lines, body names for links at bodies, a steady state drawn as its shape,
and every figure type written with content (not blank)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from matplotlib.backends.backend_agg import FigureCanvasAgg
from PIL import Image
from typer.testing import CliRunner

import tocabs
from tocabs.cli.main import app
from tocabs.plot import animate_shapes, plot_mode_shape, plot_shapes, plot_timeseries

ROOT = Path(__file__).parents[2]
PAPER = ROOT / "examples" / "kamman_huston_fig6.toml"


@pytest.fixture(scope="module")
def paper() -> xr.Dataset:
    """The paper's example, 30 s at 0.5 s (the 26 s pay-out and the start of the settling)."""
    return tocabs.simulate(tocabs.load_case(PAPER), duration=30.0, output_interval=0.5).dataset


def _drawn(fig) -> float:
    """Fraction of the figure's pixels that are not white."""
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    rgb = np.asarray(canvas.buffer_rgba())[..., :3]
    return float((rgb.min(axis=2) < 240).mean())


def _inside(fig) -> bool:
    """Every axes title lies within the figure (not clipped)."""
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    box = fig.bbox
    renderer = canvas.get_renderer()
    for ax in fig.axes:
        t = ax.title.get_window_extent(renderer)
        if t.x0 < box.x0 - 0.5 or t.x1 > box.x1 + 0.5 or t.y1 > box.y1 + 0.5:
            return False
    return True


def test_tension_in_kilonewtons_above_10_kN(paper: xr.Dataset) -> None:
    ax = plot_timeseries(paper, "tow_tension").axes[0]
    assert ax.get_ylabel() == "tow tension (N)"  # 7-9 kN
    heavy = paper.assign(tow_tension=paper["tow_tension"] * 10)
    ax = plot_timeseries(heavy, "tow_tension").axes[0]
    assert ax.get_ylabel() == "tow tension (kN)"
    line = ax.get_lines()[0]
    np.testing.assert_allclose(line.get_ydata(), heavy["tow_tension"].values / 1000)


def test_payout_is_shaded_in_time_plots(paper: xr.Dataset) -> None:
    for var, select in (("tow_tension", {}), ("body_depth", {"body": "depressor"}), ("body_euler", {"angle": "pitch"})):
        ax = plot_timeseries(paper, var, select=select).axes[0]
        spans = [p for p in ax.patches if p.get_label() == "pay-out"]
        assert len(spans) == 1, var
        start, width = spans[0].get_x(), spans[0].get_width()
        assert start == pytest.approx(0.0) and start + width == pytest.approx(26.0, abs=0.6)


def test_labels_are_short_with_units_and_titles_fit(paper: xr.Dataset) -> None:
    fig = plot_timeseries(paper, "body_euler", select={"body": "depressor", "angle": "pitch"})
    assert fig.axes[0].get_ylabel() == "pitch (deg)"
    assert _inside(fig)
    fig = plot_timeseries(paper, "node_position", select={"node": -1, "axis": "z"})
    assert fig.axes[0].get_ylabel() == "depth z (m)"
    assert _inside(plot_shapes(paper, view="side")) and _inside(plot_shapes(paper, view="top"))


def test_links_at_bodies_are_named_by_the_body(paper: xr.Dataset) -> None:
    assert "link at sensor" in plot_timeseries(paper, "link_tension", select={"link": -1}).axes[0].get_title()
    top = plot_timeseries(paper, "link_tension", select={"link": 0}).axes[0].get_title()
    assert "link 0 of main" in top


def test_shape_views_draw_surface_and_seabed(paper: xr.Dataset) -> None:
    ds = paper.copy()
    ds.attrs.update(free_surface=0.0, water_depth=120.0)
    ax = plot_shapes(ds, view="side").axes[0]
    labels = [line.get_label() for line in ax.get_lines()]
    assert "free surface (z = 0 m)" in labels and "seabed (z = 120 m)" in labels
    assert {t.get_text() for t in ax.texts} >= {"depressor", "sensor"}
    assert ax.get_title().startswith("Kamman & Huston Fig. 6")  # the run, not a body


def test_steady_file_plots_its_shape(tmp_path: Path) -> None:
    out = tmp_path / "steady.nc"
    done = CliRunner().invoke(app, ["steady", str(PAPER), "-o", str(out), "-q"])
    assert done.exit_code == 0, done.output
    done = CliRunner().invoke(app, ["plot", str(out), "-o", str(tmp_path / "fig")])
    assert done.exit_code == 0, done.output
    written = sorted(p.name for p in (tmp_path / "fig").iterdir())
    assert written == ["steady_shape_side.png", "steady_shape_top.png"]
    with Image.open(tmp_path / "fig" / "steady_shape_side.png") as img:
        rgb = np.asarray(img.convert("RGB"))
    assert (rgb.min(axis=2) < 200).mean() > 0.01  # a drawn shape, not a blank frame


def test_every_figure_type_has_content(paper: xr.Dataset, tmp_path: Path) -> None:
    assert _drawn(plot_timeseries(paper, "tow_tension")) > 0.02
    assert _drawn(plot_shapes(paper, view="side")) > 0.02
    assert _drawn(plot_shapes(paper, view="top")) > 0.02
    shape = np.zeros((paper.sizes["node"], 3))
    shape[:, 2] = np.linspace(0.0, 1.0, paper.sizes["node"])
    assert _drawn(plot_mode_shape(paper.isel(time=[0]), shape, 5.0, "a shape")) > 0.02
    path = animate_shapes(paper, tmp_path / "a.gif", max_frames=5)
    with Image.open(path) as gif:
        gif.seek(4)
        rgb = np.asarray(gif.convert("RGB"))
    assert (rgb.min(axis=2) < 200).mean() > 0.01
