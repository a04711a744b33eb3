"""results.dataset.assemble builds the same dataset as xarray's public constructor (self-consistency)."""

from __future__ import annotations

from pathlib import Path

import pytest
import xarray as xr

import tocabs
from tocabs.results.dataset import assemble

ROOT = Path(__file__).parents[2]


def _public(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` rebuilt from its variables by xr.Dataset(...).set_coords (merge, alignment, default indexes)."""
    variables = {name: xr.Variable(v.dims, v.values, v.attrs, v.encoding) for name, v in ds.variables.items()}
    return xr.Dataset(variables, attrs=ds.attrs).set_coords(list(ds.coords))


def _same(a: xr.Dataset, b: xr.Dataset) -> None:
    assert a.identical(b)
    assert list(a.variables) == list(b.variables) and list(a.coords) == list(b.coords)
    assert list(a.dims) == list(b.dims)
    assert list(a.xindexes) == list(b.xindexes)
    for name in a.xindexes:
        assert type(a.xindexes[name]) is type(b.xindexes[name]) and a.xindexes[name].equals(b.xindexes[name])
        assert a.indexes[name].dtype == b.indexes[name].dtype
    for name, v in a.variables.items():
        assert type(v) is type(b.variables[name]) and v.dtype == b.variables[name].dtype, name
        assert v.encoding == b.variables[name].encoding, name
    assert bytes(a.to_netcdf()) == bytes(b.to_netcdf())


@pytest.mark.parametrize(
    "run",
    [
        lambda: tocabs.steady_state(tocabs.load_case(ROOT / "examples" / "kamman_huston_fig6.toml")).dataset,
        lambda: tocabs.simulate(tocabs.load_case(ROOT / "examples" / "helicopter_tow.toml"), duration=0.5).dataset,
    ],
    ids=["rigid-bodies-steady", "point-body-run"],
)
def test_result_dataset_is_the_public_constructors(run) -> None:
    ds = run()
    _same(ds, _public(ds))


def test_conflicting_sizes_are_refused() -> None:
    variables = {"a": xr.Variable(("time",), [1.0, 2.0]), "b": xr.Variable(("time",), [1.0, 2.0, 3.0])}
    with pytest.raises(ValueError, match="conflicting sizes for dimension 'time'"):
        assemble(variables, [], {})
