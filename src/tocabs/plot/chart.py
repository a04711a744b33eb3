"""Charts of sweeps (tocabs.sweeps datasets): the tow chart, and line or contour plots of any summary.

Sweep coordinates are stored in SI; axes show them in the unit the values were given in (e.g. kn),
read from the coordinate's ``given`` attribute. Depths are drawn increasing downward.
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from tocabs.case.units import _registry

SPEED = "ship.speed"
MAX_LINES = 12  # lines in one panel
DOWNWARD = ("depth",)  # summaries drawn increasing downward


def display(ds: xr.Dataset, dim: str) -> tuple[np.ndarray, str]:
    """The values of coordinate ``dim`` in the unit they were given in, and an axis label."""
    coord = ds[dim]
    values = np.asarray(coord.values)
    si = coord.attrs.get("units")
    unit = _given_unit(coord)
    if si and unit and unit != si:
        try:
            values = _registry().Quantity(values.astype(float), si).to(unit).magnitude
        except Exception:  # a unit pint cannot convert back: keep SI
            unit = si
    shown = unit or si
    return values, f"{dim} ({shown})" if shown and shown != "1" else dim


def _given_unit(coord: xr.DataArray) -> str | None:
    given = json.loads(coord.attrs.get("given", "[]"))
    units = {v.split(maxsplit=1)[1] for v in given if isinstance(v, str) and len(v.split(maxsplit=1)) == 2}
    return units.pop() if len(units) == 1 else None


def _label(da: xr.DataArray) -> str:
    long, unit = da.attrs.get("long_name", da.name), da.attrs.get("units", "")
    short = long.split(":")[0].split(" (")[0]
    return f"{short} ({unit})" if unit and unit != "1" else short


def _entry(ds: xr.Dataset, dim: str, k: int) -> str:
    values, label = display(ds, dim)
    unit = label[len(dim) + 2 : -1] if label != dim else ""
    v = values[k]
    return f"{dim} = {v:.4g} {unit}".rstrip() if isinstance(v, (int, float, np.number)) else f"{dim} = {v}"


def plot_lines(ds: xr.Dataset, var: str, x: str, *, lines: str | None = None, ax: Axes | None = None) -> Figure:
    """``var`` against sweep dimension ``x``, one line per value of dimension ``lines``.

    Other dimensions of ``var`` (body, cable, mode, other sweep keys) must have been selected away or be
    of length 1. Failed points are gaps. Raises ValueError for an unknown variable or dimension."""
    da = _pick(ds, var, [x] + ([lines] if lines else []))
    fig, ax = _axes(ax)
    xs, xlabel = display(ds, x)
    if lines is None:
        ax.plot(xs, da.transpose(x).values, marker="o")
    else:
        for k in range(min(ds.sizes[lines], MAX_LINES)):
            ax.plot(xs, da.isel({lines: k}).transpose(x).values, marker="o", label=_entry(ds, lines, k))
        ax.legend(fontsize="small")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(_label(da))
    if any(w in var for w in DOWNWARD):
        ax.invert_yaxis()
    ax.grid(True, alpha=0.3)
    return fig


def plot_contour(ds: xr.Dataset, var: str, x: str, y: str, *, ax: Axes | None = None) -> Figure:
    """Filled contours of ``var`` over sweep dimensions ``x`` and ``y``, with a colour bar."""
    da = _pick(ds, var, [x, y])
    fig, ax = _axes(ax)
    xs, xlabel = display(ds, x)
    ys, ylabel = display(ds, y)
    filled = ax.contourf(xs, ys, da.transpose(y, x).values, levels=12)
    ax.contour(xs, ys, da.transpose(y, x).values, levels=filled.levels, colors="k", linewidths=0.4)
    fig.colorbar(filled, ax=ax, label=_label(da))
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    return fig


def tow_chart(ds: xr.Dataset, *, speed: str = SPEED, scope: str | None = None, body: str | None = None) -> Figure:
    """The tow chart: depth, tension at the tow point and layback against ship speed, one line per scope.

    ``scope``: the dimension drawn as separate lines (default: the sweep's other dimension, if any);
    ``body``: the towed body (default the first; without bodies, the first cable's lower end)."""
    if speed not in ds.dims:
        raise ValueError(f"tow chart: the sweep has no dimension {speed!r} (its dimensions: {', '.join(ds.dims)})")
    others = [d for d in ds["status"].dims if d != speed]
    if scope is None and len(others) > 1:
        raise ValueError(f"tow chart: name the dimension drawn as lines (one of {', '.join(others)})")
    scope = scope if scope is not None else (others[0] if others else None)
    where, depth, layback = _body_vars(ds, body)
    fig = Figure(figsize=(7.0, 9.0), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
    for ax, var in zip(axes, [depth, "tow_tension", layback], strict=True):
        plot_lines(ds.sel(where), var, speed, lines=scope, ax=ax)
    for ax in axes[:-1]:
        ax.set_xlabel("")
    for ax in axes[1:]:
        legend = ax.get_legend()
        if legend is not None:
            legend.remove()
    title = ds.attrs.get("title") or "tow chart"
    name = next(iter(where.values()), None)
    fig.suptitle(f"{title}\n{'body ' + name if 'body' in where else 'cable end ' + str(name)}", fontsize="medium")
    return fig


def _body_vars(ds: xr.Dataset, body: str | None) -> tuple[dict[str, str], str, str]:
    if "body" in ds.dims and ds.sizes["body"]:
        name = body if body is not None else str(ds["body"].values[0])
        if name not in ds["body"].values:
            raise ValueError(f"tow chart: no body {name!r} (bodies: {', '.join(map(str, ds['body'].values))})")
        return {"body": name}, "body_depth", "body_layback"
    return {"cable": str(ds["cable"].values[0])}, "cable_end_depth", "cable_end_layback"


def _pick(ds: xr.Dataset, var: str, keep: list[str]) -> xr.DataArray:
    if var not in ds.data_vars or var == "status":
        names = [v for v in ds.data_vars if v != "status"]
        raise ValueError(f"no summary {var!r} in the sweep (it has {', '.join(names)})")
    for d in keep:
        if d not in ds[var].dims:
            raise ValueError(f"{var} has no dimension {d!r} (its dimensions: {', '.join(ds[var].dims)})")
    da = ds[var]
    rest = [d for d in da.dims if d not in keep]
    extra = [d for d in rest if da.sizes[d] > 1]
    if extra:
        raise ValueError(f"{var}: select one entry of {', '.join(extra)} (e.g. --select {extra[0]}=...)")
    return da.isel({d: 0 for d in rest})


def _axes(ax: Axes | None) -> tuple[Figure, Axes]:
    if ax is not None:
        return ax.figure, ax
    fig = Figure(figsize=(7.0, 4.5), layout="constrained")
    return fig, fig.add_subplot()
