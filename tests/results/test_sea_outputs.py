"""What a result keeps of its sea state (tocabs.results.sea_outputs): the components the run used, the
ship's track, and the surface elevation rebuilt from them."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import tocabs
from _support.sea_cases import towed_case
from tocabs.case import load_case_text
from tocabs.results import open_result
from tocabs.results.sea_outputs import has_sea, surface_elevation, surface_grid
from tocabs.sea import airy_kinematics

KN = 1852.0 / 3600.0
TOW = {  # a short tow in 60 m of water, heading 30 deg
    "title": "tow in regular and irregular waves", "duration": "6 s", "output_interval": "0.5 s",
    "water_depth": "60 m", "speed": "4 kn", "heading": "30 deg", "cable_type": "wire",
    "cable": {"diameter": "0.02 m", "mass_per_length": "1.5 kg/m", "normal_drag": 1.5, "tangential_drag": 0.01},
    "length": "40 m", "links": 4, "body": {"mass": "100 kg", "volume": "0.02 m^3", "drag_area": "0.2 m^2"},
}  # fmt: skip
CASE = towed_case(**TOW, waves={"spectrum": "jonswap", "significant_height": "2 m", "peak_period": "7 s",
                                "direction": "200 deg", "components": 25, "seed": 11, "ramp": "4 s"})  # fmt: skip


@pytest.fixture(scope="module")
def system() -> tocabs.System:
    return load_case_text(CASE)


def test_the_file_keeps_the_runs_sea_and_track(system: tocabs.System, tmp_path: Path) -> None:
    """Components: the realisation of the case's seed (sorted by frequency), their wavenumbers in 60 m of
    water; ship_position: the straight track at 4 kn heading 30 deg (closed form); both survive the file
    written while the run goes on."""
    path = tmp_path / "sea.nc"
    ds = tocabs.simulate(system, output=path).dataset
    comp = system.waves.realise()
    order = np.argsort(comp.omega)
    np.testing.assert_array_equal(ds["wave_amplitude"].values, comp.amplitude[order])
    np.testing.assert_array_equal(ds["wave_frequency"].values, comp.omega[order])
    np.testing.assert_allclose(np.radians(ds["wave_phase"].values), comp.phase[order], rtol=1e-15)
    np.testing.assert_allclose(ds["wave_direction"].values, 200.0 - 360.0, rtol=1e-14)  # (-180, 180]
    k = ds["wave_number"].values
    g = system.environment.gravity
    np.testing.assert_allclose(ds["wave_frequency"].values ** 2, g * k * np.tanh(60.0 * k), rtol=1e-12)
    t = ds["time"].values
    u = 4 * KN
    track = np.stack([u * t * math.cos(math.radians(30)), u * t * math.sin(math.radians(30)), 0 * t], axis=1)
    np.testing.assert_allclose(ds["ship_position"].values, track, rtol=1e-12, atol=1e-12)
    assert ds.attrs["wave_ramp"] == 4.0 and ds["ship_position"].attrs["units"] == "m"
    back = open_result(path)
    assert has_sea(back)
    for name in ("ship_position", "wave_amplitude", "wave_number", "wave_phase", "wave_direction"):
        np.testing.assert_array_equal(back[name].values, ds[name].values)
    back.close()


def test_surface_elevation_is_the_airy_sum_of_the_components(system: tocabs.System) -> None:
    """Against tocabs.sea.airy_kinematics on the case's own realisation (unsorted, its own wavenumbers),
    after the ramp and, scaled by the smootherstep 10 s^3 - 15 s^4 + 6 s^5, during it."""
    ds = tocabs.simulate(system).dataset
    comp = system.waves.realise()
    x, y = np.array([3.0, -120.0, 40.0]), np.array([0.0, 55.0, -7.5])
    points = np.stack([x, y, np.zeros(3)], axis=1)
    for t, ramp in ((5.0, 1.0), (2.0, 10 * 0.5**3 - 15 * 0.5**4 + 6 * 0.5**5)):
        airy = airy_kinematics(comp.amplitude, comp.omega, comp.phase, comp.direction, points, t, depth=60.0,
                               gravity=system.environment.gravity)  # fmt: skip
        np.testing.assert_allclose(surface_elevation(ds, x, y, t), ramp * airy["elevation"], rtol=1e-12, atol=1e-13)
    # the grid form (two matrix products) is the same sum at every point and time
    gx, gy, origins, times = (
        np.array([-30.0, 0.0, 25.0]),
        np.array([-5.0, 8.0]),
        ds["ship_position"].values[:, :2],
        ds["time"].values,
    )
    grid = surface_grid(ds, gx, gy, origins, times)
    assert grid.shape == (len(times), 2, 3)
    for f in (0, 3, len(times) - 1):
        xx, yy = np.meshgrid(gx + origins[f, 0], gy + origins[f, 1])
        np.testing.assert_allclose(grid[f], surface_elevation(ds, xx, yy, times[f]), rtol=1e-12, atol=1e-12)


def test_still_water_results_have_no_sea() -> None:
    ds = tocabs.steady_state(load_case_text(towed_case(**TOW))).dataset
    assert not has_sea(ds) and "ship_position" not in ds
    with pytest.raises(KeyError, match=r"no sea state \(no \[waves\] in its case\)"):
        surface_elevation(ds, np.zeros(1), np.zeros(1), 0.0)
