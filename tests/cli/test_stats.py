"""`tocabs stats` and tocabs.results.statistics on result files: values, JSON, bad input."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from tocabs.cli.main import app
from tocabs.results.statistics import statistics

runner = CliRunner()


def _result(path: Path) -> Path:
    """A result-like file: tow tension 1000 + 50 sin(2 pi t / 10) N, two bodies' depths, 600 s at 0.1 s."""
    t = np.arange(0.0, 600.0 + 1e-9, 0.1)
    ds = xr.Dataset(
        {
            "tow_tension": ("time", 1000.0 + 50.0 * np.sin(2 * math.pi * t / 10.0), {"units": "N"}),
            "body_depth": (("time", "body"), np.stack([40.0 + 0 * t, 60.0 + np.cos(t)], axis=1), {"units": "m"}),
        },
        coords={"time": ("time", t, {"units": "s"}), "body": ["fish", "sled"]},
    )
    ds.to_netcdf(path, engine="h5netcdf")
    return path


def test_statistics_keep_dimensions_and_units(tmp_path: Path) -> None:
    ds = xr.open_dataset(_result(tmp_path / "r.nc"), engine="h5netcdf")
    st = statistics(ds, ["tow_tension", "body_depth"], duration=3600.0)
    tow = st.tow_tension
    assert tow.attrs["units"] == "N"
    assert float(tow.sel(statistic="mean")) == pytest.approx(1000.0, abs=1e-6)
    assert float(tow.sel(statistic="std")) == pytest.approx(50.0 / math.sqrt(2), rel=1e-4)
    assert float(st.tow_tension_tz) == pytest.approx(10.0, rel=1e-3)
    expected_mpm = 1000.0 + 50.0 / math.sqrt(2) * math.sqrt(2 * math.log(3600.0 / 10.0))
    assert float(tow.sel(statistic="mpm")) == pytest.approx(expected_mpm, rel=1e-3)
    assert st.body_depth.dims == ("body", "statistic")
    assert float(st.body_depth.sel(body="fish", statistic="std")) == 0.0
    assert math.isnan(float(st.body_depth.sel(body="fish", statistic="mpm")))  # no motion, no peaks


def test_stats_prints_a_table_and_json(tmp_path: Path) -> None:
    path = _result(tmp_path / "r.nc")
    out = runner.invoke(app, ["stats", str(path), "--duration", "1 h"])
    assert out.exit_code == 0, out.output
    assert "tow_tension" in out.output and "body_depth[sled]" in out.output and "MPM over 3600 s" in out.output
    js = runner.invoke(app, ["stats", str(path), "--json", "--var", "tow_tension", "--skip", "100 s"])
    data = json.loads(js.output)
    (row,) = data["statistics"]
    assert row["variable"] == "tow_tension" and row["max"] == pytest.approx(1050.0, abs=1e-3)
    assert data["duration"] == pytest.approx(500.0)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--var", "nope"], "variables ['nope'] are not in the result"),
        (["--duration", "-3 h"], '--duration: got "-3 h", expected a positive time'),
        (["--duration", "3 kg"], '--duration: got "3 kg", expected a time'),
        (["--skip", "x"], '--skip: got "x", expected a time'),
    ],
)
def test_stats_bad_input_exits_2(tmp_path: Path, args: list[str], message: str) -> None:
    out = runner.invoke(app, ["stats", str(_result(tmp_path / "r.nc")), *args])
    assert out.exit_code == 2
    assert message in out.output
    assert "Traceback" not in out.output


def test_stats_refuses_files_that_are_not_results(tmp_path: Path) -> None:
    text = tmp_path / "case.toml"
    text.write_text('title = "x"\n')
    out = runner.invoke(app, ["stats", str(text)])
    assert out.exit_code == 2 and "cannot be read as a tocabs result file" in out.output
    one = tmp_path / "one.nc"
    xr.Dataset({"tow_tension": ("time", [1.0])}, coords={"time": [0.0]}).to_netcdf(one, engine="h5netcdf")
    out = runner.invoke(app, ["stats", str(one)])
    assert out.exit_code == 2 and "expected a time series" in out.output
