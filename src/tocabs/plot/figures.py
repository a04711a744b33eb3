"""Time series of result variables and snapshots of the cable shape.

Figures are made with :class:`matplotlib.figure.Figure` directly, so no GUI backend or global pyplot
state is involved; save them with ``fig.savefig(path)`` (rendered by Agg).
"""

from __future__ import annotations

import textwrap
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import xarray as xr
from matplotlib import colormaps
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure

from tocabs.plot.style import display_scale, payout_periods, short_label
from tocabs.results.ncfile import open_result as read_result

Source = xr.Dataset | str | Path
MAX_LINES = 12  # lines one variable may draw per result; select entries of larger dimensions
VIEWS = {"side": ("x", "z"), "top": ("x", "y")}
AXIS_LABELS = {"x": "x, forward in M (m)", "y": "y, to starboard in M (m)", "z": "z, depth (m)"}


def open_result(source: Source) -> tuple[xr.Dataset, str]:
    """A result dataset (loaded into memory) and a label for it: the file's stem or the dataset's title."""
    if isinstance(source, xr.Dataset):
        return source, source.attrs.get("title") or "result"
    path = Path(source)
    return read_result(path), path.stem


def plot_timeseries(
    sources: Source | Sequence[Source],
    var: str,
    *,
    select: Mapping[str, int | str] | None = None,
    labels: Sequence[str] | None = None,
    ax: Axes | None = None,
) -> Figure:
    """Plot ``var`` against time for one or several results, overlaid with a legend.

    ``select`` picks entries of the other dimensions: an int is an index (negative from the end), a
    string a label, e.g. ``{"link": 0}`` or ``{"node": -1, "axis": "z"}``. What remains may have one
    dimension besides time with at most ``MAX_LINES`` entries (one line each). Depths are drawn
    increasing downward. Raises ValueError for an unknown variable or selection.
    """
    items = [sources] if isinstance(sources, (xr.Dataset, str, Path)) else list(sources)
    opened = [open_result(s) for s in items]
    names = list(labels) if labels is not None else [name for _, name in opened]
    fig, ax = _figure(ax)
    selected = [_select(ds, var, select or {}, name) for (ds, _), name in zip(opened, names, strict=True)]
    factor, unit = display_scale(selected)
    single = all(d.sizes["time"] == 1 for d in selected)
    style = {"marker": "o"} if single else {}
    for da, name in zip(selected, names, strict=True):
        if da.ndim == 1:
            ax.plot(da["time"], da * factor, label=name, **style)
        else:
            other = next(d for d in da.dims if d != "time")
            for value in da[other].values:
                entry = value if isinstance(value, str) else f"{other} {value}"
                ax.plot(da["time"], da.sel({other: value}) * factor, label=f"{name}: {entry}", **style)
    shade_payout(ax, opened[0][0])
    ax.set_xlabel("time (s)")
    ax.set_ylabel(short_label(selected[0], unit))
    if _is_depth(selected[0]):
        ax.invert_yaxis()
    title = da.attrs.get("long_name", var) + _selection_text(opened[0][0], select)
    ax.set_title("\n".join(textwrap.wrap(title, 70)), fontsize="medium")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return fig


def shade_payout(ax: Axes, ds: xr.Dataset) -> None:
    """Shade the pay-out (and reel-in) periods of ``ds`` on a time axis, labelled once."""
    for k, (t0, t1) in enumerate(payout_periods(ds)):
        ax.axvspan(t0, t1, color="0.92", zorder=0, label="pay-out" if k == 0 else None)


def plot_shapes(
    dataset: Source,
    *,
    times: Sequence[float] | None = None,
    view: str = "side",
    ax: Axes | None = None,
) -> Figure:
    """Snapshots of the cable shape in the mean ship frame M at ``times`` (s; default six, first to last).

    view "side" draws x-z (depth downward), "top" draws x-y as seen from above (starboard downward).
    Bodies are marked with circles, the tow point with a triangle; lengths are to scale. The side view
    draws the free surface and the seabed: flat at the water depth, or a slope or bathymetry along the
    cable's track below its nodes (``seabed_depth``) at the last snapshot.
    """
    if view not in VIEWS:
        raise ValueError(f"view: got {view!r}, expected one of {', '.join(map(repr, VIEWS))}")
    ds, name = open_result(dataset)
    if times is None:
        times = np.unique(np.linspace(0, ds.sizes["time"] - 1, 6).round().astype(int))
        snaps = ds.isel(time=times)
    else:
        snaps = ds.sel(time=list(times), method="nearest")
    up = upper_nodes(ds)
    colours = _colours(snaps.sizes["time"])
    fig, ax = _figure(ax)
    bodies = "body_position" in snaps and snaps.sizes.get("body", 0)
    for k in range(snaps.sizes["time"]):
        p = snaps["node_position"].values[k]
        b = snaps["body_position"].values[k] if bodies else np.zeros((0, 3))
        label = (
            "steady state" if ds.sizes["time"] == 1 and "analysis" in ds.attrs else f"t = {float(snaps['time'][k]):g} s"
        )
        draw_shape(ax, p, b, up, view, colour=colours[k], label=label)
    h, v = ("xyz".index(a) for a in VIEWS[view])
    ax.plot([p[0, h]], [p[0, v]], "k^", markersize=8, label="tow point")
    if "body_position" in snaps and snaps.sizes.get("body", 0):
        for body_name, b in zip(snaps["body"].values, snaps["body_position"].values[-1], strict=True):
            ax.annotate(str(body_name), (b[h], b[v]), textcoords="offset points", xytext=(6, -12), fontsize="small")
    if view == "side":
        shaped = "seabed_depth" in snaps
        if shaped:  # a slope or bathymetry: the seabed below the cable at the last snapshot, along its x
            x, zb = snaps["node_position"].values[-1, :, 0], snaps["seabed_depth"].values[-1]
            order = np.argsort(x)
            ax.plot(x[order], zb[order], color="saddlebrown", lw=1.2, ls="--", label="seabed below the cable")
        for key, label, colour in (("free_surface", "free surface", "C0"), ("water_depth", "seabed", "saddlebrown")):
            if key in ds.attrs and not (shaped and key == "water_depth"):
                ax.axhline(
                    float(ds.attrs[key]),
                    color=colour,
                    lw=1.2,
                    ls="--",
                    label=f"{label} (z = {float(ds.attrs[key]):g} m)",
                )
    ax.set_aspect("equal", adjustable="datalim")
    ax.autoscale_view()
    ax.invert_yaxis()
    ax.set_xlabel(AXIS_LABELS[VIEWS[view][0]])
    ax.set_ylabel(AXIS_LABELS[VIEWS[view][1]])
    ax.set_title("\n".join(textwrap.wrap(f"{name}: cable shape, {view} view", 70)), fontsize="medium")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return fig


def draw_shape(
    ax: Axes,
    nodes: np.ndarray,
    bodies: np.ndarray,
    up: np.ndarray,
    view: str = "side",
    *,
    colour: str,
    label: str,
    style: str = "-",
    width: float = 1.5,
) -> None:
    """Links (lines) and bodies (circles) of one instant in the plane of ``view`` ("side": x-z, "top": x-y).

    nodes: (n_nodes, 3) and bodies: (n_bodies, 3) positions in M, m; up: (n_links,) upper node of each
    link (``upper_nodes``).
    """
    h, v = ("xyz".index(a) for a in VIEWS[view])
    segments = np.stack([nodes[up][:, [h, v]], nodes[1:, [h, v]]], axis=1)
    ax.add_collection(LineCollection(segments, colors=[colour], linewidths=width, linestyles=style, label=label))
    ax.plot(bodies[:, h], bodies[:, v], "o", color=colour, markersize=6)


def upper_nodes(ds: xr.Dataset) -> np.ndarray:
    """Upper node of each link, (N,) ints, from a result dataset.

    Links are numbered cable by cable, top down, so a link hangs from the node above it (its index)
    unless it is the first link of a cable. That one hangs from the tow point or from a node of an
    earlier cable: the one that stays exactly one link length from its lower node at every sample
    (links are rigid), which identifies the branch point without the case file.
    """
    cable = ds["link_cable"].values
    up = np.arange(len(cable))
    pos = ds["node_position"].values
    length = ds["link_length"].values
    for j in np.flatnonzero(cable[1:] != cable[:-1]) + 1:
        dist = np.linalg.norm(pos[:, : j + 1] - pos[:, [j + 1]], axis=2)
        with np.errstate(invalid="ignore"):
            up[j] = np.nanargmin(np.nanmax(np.abs(dist - length[:, [j]]), axis=0))
    if len(up):
        up[0] = 0
    return up


def _select(ds: xr.Dataset, var: str, select: Mapping[str, int | str], name: str) -> xr.DataArray:
    if var not in ds.data_vars:
        raise ValueError(f"{name} has no variable {var!r}; it has {', '.join(sorted(map(str, ds.data_vars)))}")
    da = ds[var]
    for dim, value in select.items():
        if dim not in da.dims:
            raise ValueError(f"{var} has no dimension {dim!r}; its dimensions are {', '.join(map(str, da.dims))}")
        try:
            da = da.isel({dim: value}) if isinstance(value, int) else da.sel({dim: value})
        except (IndexError, KeyError):
            raise ValueError(f"{var}: no {dim} {value!r} in {name} (it has {da.sizes[dim]})") from None
    if "time" not in da.dims:
        raise ValueError(f"{var} does not vary in time")
    extra = [str(d) for d in da.dims if d != "time"]
    if len(extra) > 1 or (extra and da.sizes[extra[0]] > MAX_LINES):
        sizes = ", ".join(f"{d} ({da.sizes[d]})" for d in extra)
        raise ValueError(f"{var} has too many entries to draw over {sizes}: select some, e.g. {var}:{extra[0]}=0")
    return da


def _is_depth(da: xr.DataArray) -> bool:
    return "depth" in da.attrs.get("long_name", "") or (
        "axis" in da.coords and da["axis"].size == 1 and da["axis"].item() == "z"
    )


def _selection_text(ds: xr.Dataset, select: Mapping[str, int | str] | None) -> str:
    """The selection in words: a link at a body is named by the body ("link at fish"), others by cable and index."""
    if not select:
        return ""
    parts = []
    for dim, value in select.items():
        if dim == "link" and isinstance(value, int) and "link_cable" in ds.coords:
            k = range(ds.sizes["link"])[value]
            body = str(ds["link_body"].values[k]) if "link_body" in ds.coords else ""
            parts.append(f"link at {body}" if body else f"link {k} of {ds['link_cable'].values[k]}")
        elif dim == "node" and isinstance(value, int):
            k = range(ds.sizes["node"])[value]
            parts.append("tow point" if k == 0 else f"node {k}")
        else:
            parts.append(f"{dim} {value}")
    return ", " + ", ".join(parts)


def _colours(n: int) -> np.ndarray:
    return colormaps["viridis"](np.linspace(0.0, 0.9, max(n, 1)))


def _figure(ax: Axes | None) -> tuple[Figure, Axes]:
    if ax is not None:
        return ax.figure, ax
    fig = Figure(figsize=(8, 5), layout="constrained")
    return fig, fig.subplots()
