"""results.dataset.assemble builds the same dataset as xarray's public constructor (self-consistency)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import tocabs
from tocabs.results.dataset import assemble

ROOT = Path(__file__).parents[2]


def _public(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` rebuilt from its variables by xr.Dataset(...).set_coords (merge, alignment, default indexes)."""
    variables = {name: xr.Variable(v.dims, v.values, v.attrs, v.encoding) for name, v in ds.variables.items()}
    return xr.Dataset(variables, attrs=ds.attrs).set_coords(list(ds.coords))


def _differences(a: xr.Dataset, b: xr.Dataset) -> list[str]:
    """What differs between ``a`` and ``b``: contents, the order of variables, coordinates and dimensions,
    the indexes and their dtypes, each variable's class, dtype and encoding, and the netCDF bytes."""
    out = [] if a.identical(b) else ["contents (identical)"]
    if (list(a.variables), list(a.coords), list(a.dims)) != (list(b.variables), list(b.coords), list(b.dims)):
        out.append("order of variables, coordinates or dimensions")
    if list(a.xindexes) != list(b.xindexes):
        out.append("indexes")
    for name in a.xindexes:
        ia, ib = a.xindexes[name], b.xindexes[name]
        if type(ia) is not type(ib) or not ia.equals(ib) or a.indexes[name].dtype != b.indexes[name].dtype:
            out.append(f"index {name}")
    for name, v in a.variables.items():
        w = b.variables[name]
        if type(v) is not type(w) or v.dtype != w.dtype or v.encoding != w.encoding:
            out.append(f"variable {name}: class, dtype or encoding")
    if bytes(a.to_netcdf()) != bytes(b.to_netcdf()):
        out.append("netCDF bytes")
    return out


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
    assert _differences(ds, _public(ds)) == []


def test_conflicting_sizes_are_refused() -> None:
    variables = {"a": xr.Variable(("time",), [1.0, 2.0]), "b": xr.Variable(("time",), [1.0, 2.0, 3.0])}
    with pytest.raises(ValueError, match="conflicting sizes for dimension 'time'"):
        assemble(variables, [], {})


def test_runs_share_default_indexes_and_stay_the_public_constructors() -> None:
    """Two runs of one model reuse the indexes of its links, nodes, axes and times (results.dataset._default_index),
    which pandas keeps read-only; each dataset stays the public constructor's, and a run of another length gets
    its own time index (self-consistency)."""
    system = tocabs.load_case(ROOT / "examples" / "helicopter_tow.toml")
    first, second = (tocabs.simulate(system, duration=0.5).dataset for _ in range(2))
    other = tocabs.simulate(system, duration=0.3).dataset

    def shared(a: xr.Dataset, b: xr.Dataset, name: str) -> bool:  # (each its own view of a kept index)
        return np.shares_memory(a.indexes[name].values, b.indexes[name].values)

    for name in ("link", "node", "axis", "time"):
        assert shared(second, first, name) and second.indexes[name] is not first.indexes[name]
    assert not shared(other, first, "time") and shared(other, first, "link")
    assert not first.indexes["time"].values.flags.writeable
    for ds in (first, second, other):
        assert _differences(ds, _public(ds)) == []
