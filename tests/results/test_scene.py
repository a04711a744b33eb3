"""What the result dataset carries for views and exports (results.dataset.scene)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import tocabs

ROOT = Path(__file__).parents[2]


def test_body_geometry_and_links_at_bodies() -> None:
    system = tocabs.load_case(ROOT / "examples" / "kamman_huston_fig6.toml")
    ds = tocabs.steady_state(system).dataset
    assert ds["body_length"].values.tolist() == [2.0, 1.5]  # the cases' spheroids
    assert ds["body_diameter"].values.tolist() == pytest.approx([0.45, 0.34])
    np.testing.assert_allclose(ds["body_attachment"].sel(body="depressor"), [0.2, 0.0, -0.3])
    bodies = {str(b): k for k, b in enumerate(ds["link_body"].values) if b}
    assert bodies == {"depressor": 27, "sensor": 31}  # the last link of main (28 links) and of secondary (4)
    assert "free_surface" not in ds.attrs and ds.attrs["fluid"] == "water"


def test_point_body_sphere_surface_and_python_case_text() -> None:
    system = tocabs.load_case(ROOT / "examples" / "helicopter_tow.toml")
    ds = tocabs.simulate(system, duration=0.5).dataset  # no case text: built in Python
    body = system.bodies[0]
    assert ds["body_diameter"].values[0] == pytest.approx((6 * body.volume / np.pi) ** (1 / 3))
    assert ds.attrs["case"].startswith("# built in Python (no case file)")
    assert "PointBody(" in ds.attrs["case"]


def test_free_surface_is_recorded() -> None:
    system = tocabs.load_case(ROOT / "examples" / "towed_body.toml")
    surfaced = replace(system, environment=replace(system.environment, free_surface=-1.0))
    assert tocabs.steady_state(surfaced).dataset.attrs["free_surface"] == -1.0
