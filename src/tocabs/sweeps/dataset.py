"""A sweep's points -> one xarray.Dataset with the sweep keys as dimensions.

Dimensions: one per swept key (named by the key path; zipped keys share the first key's dimension,
the others are coordinates along it) and ``draw`` for Monte Carlo draws, then ``body``, ``cable`` or
``mode`` as the summaries need. Coordinates hold the keys' values in SI (``units`` attribute) and, in
``given``, the values as written (e.g. "2 kn"). ``status`` (sweep dims): "completed", "failed: reason"
or "not computed"; summaries are NaN where a point has no value. With draws, ``NAME_draw_mean`` and
``NAME_draw_sem`` (mean over the completed draws and its standard error s/sqrt(n)) for every summary.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import xarray as xr

from tocabs._version import __version__
from tocabs.results.dataset import spec_variables
from tocabs.sweeps.evaluate import COMPLETED, NOT_COMPUTED
from tocabs.sweeps.plan import Plan
from tocabs.sweeps.spec import DRAW


def make_sweep_dataset(plan: Plan, done: dict[int, dict[str, Any]]) -> xr.Dataset:
    """Assemble the dataset of ``plan`` from the finished points ``done`` (point index -> result)."""
    sweep = plan.sweep
    shape = sweep.shape
    dims = tuple(d.name for d in sweep.dimensions)
    extra = {"body": list(plan.bodies), "cable": list(plan.cables), "mode": list(range(plan.task.modes))}
    status = np.full(sweep.size, NOT_COMPUTED, dtype=object)
    arrays: dict[str, np.ndarray] = {}
    specs = plan.task.variables()
    for name, (more, _, _) in specs.items():
        arrays[name] = np.full((sweep.size, *(len(extra[m]) for m in more)), np.nan)
    for index, result in done.items():
        status[index] = result["status"]
        for name, value in result["values"].items():
            arrays[name][index] = value
    data = spec_variables(
        {
            name: (dims + more, arrays[name].reshape(*shape, *arrays[name].shape[1:]), unit, long)
            for name, (more, unit, long) in specs.items()
        }
    )
    data["status"] = xr.Variable(dims, status.reshape(shape).astype(str), {"long_name": "outcome of each point"})
    coords: dict[str, Any] = {}
    for d in sweep.dimensions:
        if d.name == DRAW:
            coords[DRAW] = (DRAW, np.arange(d.size), {"long_name": f"Monte Carlo draw (generator seed {sweep.seed})"})
        for key, given in zip(d.keys, d.values, strict=True):
            unit = plan.units[key]
            attrs = {"long_name": f"case key {key}", "given": json.dumps(list(given))}
            if unit is not None:
                attrs["units"] = unit
            coords[key] = (d.name, np.asarray(plan.coords[key]), attrs)
    for m, labels in extra.items():
        if any(m in specs[n][0] for n in specs):
            coords[m] = (m, labels)
    ds = xr.Dataset(data, coords=coords)
    if DRAW in dims:
        ds = ds.assign(_draw_statistics(ds, list(specs)))
    completed = int(np.sum(status == COMPLETED))
    missing = int(np.sum(status == NOT_COMPUTED))
    ds.attrs.update(
        title=str(plan.base.get("title", "")),
        analysis=f"sweep of {plan.task.compute}",
        tocabs_version=__version__,
        points=sweep.size,
        completed=completed,
        failed=sweep.size - completed - missing,
        not_computed=missing,
        sweep=json.dumps(sweep.describe()),
        task=json.dumps(plan.task.describe()),
        case=plan.text,
    )
    return ds


def _draw_statistics(ds: xr.Dataset, names: list[str]) -> dict[str, xr.DataArray]:
    ok = ds["status"] == COMPLETED
    n = ok.sum(DRAW)
    out = {}
    for name in names:
        v = ds[name].where(ok)
        attrs = dict(ds[name].attrs)
        out[f"{name}_draw_mean"] = v.mean(DRAW).assign_attrs(attrs, long_name=f"mean over draws: {attrs['long_name']}")
        sem = v.std(DRAW, ddof=1) / np.sqrt(n)
        out[f"{name}_draw_sem"] = sem.assign_attrs(attrs, long_name="standard error s/sqrt(n) of that mean")
    return out
