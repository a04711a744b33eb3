"""`tocabs export`: VTK time series read back with pyvista (an independent VTK reader), and CSV."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import tocabs
from tocabs.results.export import csv_columns, node_velocity, write_csv, write_vtk

ROOT = Path(__file__).parents[2]


@pytest.fixture(scope="module")
def paper() -> xr.Dataset:
    """The paper's example (a branch, two rigid bodies, pay-out), 6 s at 0.5 s, with the velocities
    and heading the run loop adds (here made up: a known field, to see that it is the one exported)."""
    system = tocabs.load_case(ROOT / "examples" / "kamman_huston_fig6.toml")
    ds = tocabs.simulate(system, duration=6.0, output_interval=0.5).dataset
    vel = np.broadcast_to(np.arange(ds.sizes["node"], dtype=float)[None, :, None], ds["node_position"].shape)
    return ds.assign(
        node_velocity=(("time", "node", "axis"), vel + ds["time"].values[:, None, None], {"units": "m/s"}),
        ship_heading=("time", np.full(ds.sizes["time"], 10.0), {"units": "deg"}),
    )


def test_vtk_reads_back_with_pyvista(paper: xr.Dataset, tmp_path: Path) -> None:
    pv = pytest.importorskip("pyvista", reason="pyvista is not installed (test extra)")
    cable, bodies = write_vtk(paper, tmp_path)
    reader = pv.get_reader(str(cable))
    np.testing.assert_allclose(reader.time_values, paper["time"].values)
    up = paper["link_up"].values
    for k in (0, 7, paper.sizes["time"] - 1):
        reader.set_active_time_value(reader.time_values[k])
        mesh = reader.read()[0]
        np.testing.assert_array_equal(mesh.points, paper["node_position"].values[k])
        np.testing.assert_array_equal(mesh.cell_data["tension"], paper["link_tension"].values[k])
        np.testing.assert_array_equal(mesh.cell_data["slack"], paper["link_tension"].values[k] < 0)
        np.testing.assert_array_equal(mesh.point_data["velocity"], paper["node_velocity"].values[k])
        lines = mesh.lines.reshape(-1, 3)  # (2, upper node, lower node) per link
        np.testing.assert_array_equal(lines[:, 1], up)
        np.testing.assert_array_equal(lines[:, 2], np.arange(1, paper.sizes["node"]))
    glyphs = pv.get_reader(str(bodies))
    glyphs.set_active_time_value(glyphs.time_values[-1])
    mesh = glyphs.read()[0]
    np.testing.assert_array_equal(mesh.points, paper["body_position"].values[-1])
    np.testing.assert_array_equal(mesh.point_data["length"], [2.0, 1.5])
    pitch = np.radians(paper["body_euler"].values[-1, :, 1])
    np.testing.assert_allclose(mesh.point_data["axis"][:, 2], -np.sin(pitch), atol=1e-12)


def test_velocity_falls_back_to_differences(paper: xr.Dataset) -> None:
    vel, source = node_velocity(paper.drop_vars("node_velocity"))
    assert "central differences" in source
    pos, t = paper["node_position"].values, paper["time"].values
    np.testing.assert_allclose(vel[3], (pos[4] - pos[2]) / (t[4] - t[2]))


def test_csv_has_a_column_per_series(paper: xr.Dataset, tmp_path: Path) -> None:
    path = write_csv(paper, tmp_path / "series.csv")
    with path.open() as f:
        rows = list(csv.reader(f))
    header = rows[0]
    assert header[:2] == ["time (s)", "tow_tension (N)"]
    assert "body_depth[depressor] (m)" in header and "body_euler[sensor,pitch] (deg)" in header
    assert "ship_heading (deg)" in header and "cable_length[main] (m)" in header
    assert len(rows) == paper.sizes["time"] + 1
    j = header.index("body_depth[sensor] (m)")
    np.testing.assert_array_equal([float(r[j]) for r in rows[1:]], paper["body_depth"].sel(body="sensor").values)
    assert not any(h.startswith(("node_position", "link_tension")) for h, _ in csv_columns(paper))  # per link: VTK
