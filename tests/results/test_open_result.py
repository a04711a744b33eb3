"""tocabs.results.open_result reads back what the writers write: a run's file written while it went on
equals the run's dataset (variables over empty dimensions included), attributes and per-link slack
summaries included; netCDF-4 files (sweeps) open too; anything else is refused naming the path."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import tocabs
from tocabs.results import ResultReadError, open_result

EXAMPLES = Path(__file__).parents[2] / "examples"


def _assert_same(back: xr.Dataset, ds: xr.Dataset) -> None:
    assert set(back.variables) == set(ds.variables)
    assert set(back.coords) == set(ds.coords)
    for name, var in ds.variables.items():
        assert back[name].dims == var.dims, name
        a, b = var.values, back[name].values
        same = np.array_equal(a, b, equal_nan=True) if a.dtype.kind == "f" else (a.shape == b.shape and (a == b).all())
        assert same, name
    assert back.attrs.keys() == ds.attrs.keys()
    for key, value in ds.attrs.items():
        assert back.attrs[key] == value, key  # integer statistics come back as floats of the same value


@pytest.mark.parametrize(("case", "duration"), [("towed_body", 3.0), ("slack_heave", 4.0)])
def test_a_file_written_while_running_reads_back_as_the_result(tmp_path: Path, case: str, duration: float) -> None:
    """towed_body: a point body, no lifting surfaces (empty surface dimension); slack_heave: tension-only
    links, whose slack summaries and slack_links are written as the run goes and at its end."""
    path = tmp_path / "run.nc"
    result = tocabs.simulate(tocabs.load_case(EXAMPLES / f"{case}.toml").with_settings(duration=duration), output=path)
    assert result.ok
    back = open_result(path)
    _assert_same(back, result.dataset)
    if case == "slack_heave":
        assert back.attrs["slack_links"] > 0 and np.isfinite(back["slack_fraction"].values).any()


def test_a_netcdf4_file_opens_too(tmp_path: Path) -> None:
    path = tmp_path / "four.nc"
    ds = xr.Dataset({"x": ("time", [1.0, 2.0])}, coords={"time": [0.0, 1.0]}, attrs={"status": "completed"})
    ds.to_netcdf(path, engine="h5netcdf")
    xr.testing.assert_identical(open_result(path), ds)


@pytest.mark.parametrize("content", [b"", b'title = "x"\n', b"CDF\x02garbage", b"\x89HDF\r\n\x1a\n" + b"\0" * 64])
def test_a_file_that_is_not_a_result_is_refused(tmp_path: Path, content: bytes) -> None:
    path = tmp_path / "bad.nc"
    path.write_bytes(content)
    with pytest.raises(ResultReadError, match=f"cannot read the results file {path}: it is not a readable netCDF"):
        open_result(path)
