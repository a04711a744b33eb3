"""One run's dataset, changed by its user, changes no other run's: the default indexes that
results.dataset keeps and shares between runs of a model are pandas indexes, whose values are read-only but
whose name is not (``ds.get_index("link").name = ...`` is legal pandas)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

import tocabs
from tocabs.results.dataset import assemble

ROOT = Path(__file__).parents[2]


def _variables() -> dict[str, xr.Variable]:
    return {
        "tension": xr.Variable(("time", "link"), np.ones((3, 2))),
        "time": xr.Variable("time", np.array([0.0, 0.5, 1.0]), {"units": "s"}),
        "link": xr.Variable("link", np.array([0, 1])),
    }


def test_renaming_one_datasets_index_leaves_the_next_ones_alone() -> None:
    first = assemble(_variables(), ["time", "link"], {})
    second = assemble(_variables(), ["time", "link"], {})
    first.get_index("link").name = "segment"  # the user's own pandas index, renamed in place
    first.indexes["time"].name = "link"  # (the name of another variable)
    third = assemble(_variables(), ["time", "link"], {})
    for ds in (second, third):
        assert ds.get_index("link").name == "link" and ds.get_index("time").name == "time"
        assert list(ds.variables) == ["tension", "time", "link"]
        np.testing.assert_array_equal(ds["link"].values, [0, 1])
        assert ds.identical(xr.Dataset(_variables()).set_coords(["time", "link"]))


def test_a_run_after_a_renamed_index_of_an_earlier_run_of_the_model() -> None:
    """Before the fix the second run raised RuntimeError (dictionary changed size during iteration): the kept
    index, renamed, made a variable of its new name."""
    system = tocabs.load_case(ROOT / "examples" / "helicopter_tow.toml")
    first = tocabs.simulate(system, duration=0.3).dataset
    first.get_index("link").name = "segment"
    second = tocabs.simulate(system, duration=0.3).dataset
    assert second.get_index("link").name == "link" and "segment" not in second.variables
    assert list(second.variables) == list(first.variables)
    np.testing.assert_array_equal(second["link"].values, np.arange(second.sizes["link"]))
