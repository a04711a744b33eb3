"""Interactive 3D replay of a result in one self-contained HTML file (``tocabs view``).

The page draws the scene with the browser's Canvas 2D API and a small projection and orbit camera of
its own (``assets/view.html``, about 30 KB, 27 KB of it script): no library, no WebGL, no network. A cable is a few
hundred line segments and a body a few hundred shaded triangles per frame, which Canvas 2D draws in
well under a millisecond, so no 3D library is needed (three.js would add 600 KB, plotly.js 3.5 MB).

Data sent to the page: node positions, link tensions, body positions and attitudes at no more than
``max_frames`` frames (every k-th output sample, k the smallest stride that fits, so frames stay
evenly spaced), as little-endian float32 in base64; the time-series panel (tow tension, body depth)
keeps every output sample. 200 links x 1000 frames is about 4.3 MB of HTML.

With a sea state (tocabs.results.sea_outputs) the page also gets the free surface's elevation on a grid
fixed to the scene (axes of R, origin at M's origin: the patch moves with the ship), at every frame:
the cable's horizontal reach over the run, padded by a tenth of its size and at least 0.4 of it wide,
in square cells, at most SEA_POINTS points and SEA_VALUES points x frames (float32). 1000 frames get
400 points, 2.1 MB of base64 beside the cable's 4.3 MB at 200 links (benchmarks/bench_view.py: 6.5 MB);
fewer frames (``max_frames``) get a finer grid (the 600 m survey tow at 301 frames: 51 x 25). The
elevation at each grid point is the model's (:func:`tocabs.results.sea_outputs.surface_grid`: the
same components, ship track and ramp).
"""

from __future__ import annotations

import base64
import json
import math
from importlib.resources import files
from pathlib import Path

import numpy as np
import xarray as xr

from tocabs.plot.style import force_scale, payout_periods
from tocabs.results.sea_outputs import has_sea, surface_grid

MAX_FRAMES = 1000
SEA_POINTS = 2500  # most grid points of the sea surface
SEA_VALUES = 400_000  # most grid points x frames of the sea surface (float32: 1.6 MB, 2.1 MB in base64)
SEA_MARGIN, SEA_WIDTH = 0.1, 0.4  # the patch's padding and least width, in units of the cable's reach
DATA_MARK = "/*TOCABS_DATA*/null"


def _b64(values: np.ndarray) -> str:
    return base64.b64encode(np.ascontiguousarray(values, dtype="<f4").tobytes()).decode("ascii")


def frame_indices(n_samples: int, max_frames: int = MAX_FRAMES) -> np.ndarray:
    """Output samples shown as frames: every k-th, k = ceil(n / max_frames), and always the last."""
    if max_frames < 2:
        raise ValueError(f"max_frames: got {max_frames}, expected at least 2")
    stride = max(1, math.ceil(n_samples / max_frames))
    idx = np.arange(0, n_samples, stride)
    if n_samples and idx[-1] != n_samples - 1:
        idx = np.append(idx[: max_frames - 1], n_samples - 1)
    return idx


def scene_data(ds: xr.Dataset, *, max_frames: int = MAX_FRAMES, start_time: float | None = None) -> dict:
    """The page's data (a JSON-ready dict) from a result dataset; see the module docstring."""
    for name in ("node_position", "link_tension", "link_up"):
        if name not in ds.variables:
            raise ValueError(f"not a tocabs result: it has no {name!r}")
    times = ds["time"].values.astype(float)
    if times.size == 0:
        raise ValueError("the result has no output samples")
    idx = frame_indices(times.size, max_frames)
    pos = ds["node_position"].values[idx]
    ten = ds["link_tension"].values[idx]
    nb = ds.sizes.get("body", 0)
    body_pos = ds["body_position"].values[idx] if nb else np.zeros((len(idx), 0, 3))
    euler = np.nan_to_num(ds["body_euler"].values[idx]) if nb else np.zeros((len(idx), 0, 3))
    heading = ds["ship_heading"].values[idx] if "ship_heading" in ds else None
    factor, unit = force_scale(ds["tow_tension"].values)
    finite = ten[np.isfinite(ten)]
    depth = ds["body_depth"].values if nb else np.zeros((times.size, 0))
    start = 0 if start_time is None else int(np.argmin(np.abs(times[idx] - start_time)))

    def size(name: str, default: float) -> list[float]:
        return [float(v) for v in ds[name].values] if name in ds else [default] * nb

    return {
        "title": str(ds.attrs.get("title", "") or "tocabs result"),
        "status": str(ds.attrs.get("status", "")),
        "frames": len(idx),
        "nodes": ds.sizes["node"],
        "links": ds.sizes["link"],
        "times": [float(t) for t in times[idx]],
        "up": [int(u) for u in ds["link_up"].values],
        "position": _b64(pos),
        "tension": _b64(ten),
        "tension_range": [float(finite.min()), float(finite.max())] if finite.size else [0.0, 1.0],
        "bodies": [str(b) for b in ds["body"].values] if nb else [],
        "body_kind": [str(k) for k in ds["body_kind"].values] if nb else [],
        "body_length": size("body_length", 0.0),
        "body_diameter": size("body_diameter", 0.0),
        "body_position": _b64(body_pos),
        "body_euler": _b64(np.radians(euler)),
        "heading": _b64(np.radians(heading)) if heading is not None else None,
        "body_shape": [str(s) for s in ds["body_shape"].values] if "body_shape" in ds.coords else [],
        "free_surface": ds.attrs.get("free_surface"),
        "water_depth": ds.attrs.get("water_depth"),
        "seabed": _seabed(ds),
        "sea": sea_surface(ds, idx) if has_sea(ds) else None,
        "series_time": _b64(times),
        "tow_tension": _b64(ds["tow_tension"].values * factor),
        "force_unit": unit,
        "body_depth": _b64(depth),
        "payout": payout_periods(ds),
        "start_frame": start,
    }


def _seabed(ds: xr.Dataset) -> float | None:
    """z of the seabed (m, down): water_depth below the mean surface (free_surface, or z = 0)."""
    depth = ds.attrs.get("water_depth")
    return None if depth is None else float(depth) + float(ds.attrs.get("free_surface") or 0.0)


def sea_grid(ds: xr.Dataset, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The sea patch's grid lines (x (nx,), y (ny,)), m, on the axes of R from M's origin, for the frames
    ``idx``: the nodes' horizontal reach over those frames, padded (see the module docstring)."""
    pos = ds["node_position"].values[idx]
    psi = np.radians(ds["ship_heading"].values[idx])[:, None]
    x = np.cos(psi) * pos[..., 0] - np.sin(psi) * pos[..., 1]
    y = np.sin(psi) * pos[..., 0] + np.cos(psi) * pos[..., 1]
    lo, hi = np.array([np.nanmin(x), np.nanmin(y)]), np.array([np.nanmax(x), np.nanmax(y)])
    reach = max(float(np.max(hi - lo)), 1.0)
    half = 0.5 * np.maximum(hi - lo, SEA_WIDTH * reach) + SEA_MARGIN * reach
    mid = 0.5 * (lo + hi)
    points = min(SEA_POINTS, max(4, SEA_VALUES // len(idx)))
    cell = math.sqrt(4.0 * half[0] * half[1] / points)
    n = np.maximum(2, np.floor(2.0 * half / cell).astype(int))  # nx ny <= points
    return tuple(np.linspace(m - h, m + h, k) for m, h, k in zip(mid, half, n, strict=True))


def sea_surface(ds: xr.Dataset, idx: np.ndarray) -> dict:
    """The page's sea: grid lines (sea_grid), the mean surface's z (m, down) and the elevation (m, up) at
    every grid point of every frame ``idx`` (frames, ny, nx), float32 in base64, and its range."""
    gx, gy = sea_grid(ds, idx)
    eta = surface_grid(ds, gx, gy, ds["ship_position"].values[idx, :2], ds["time"].values[idx])
    return {
        "x": [float(v) for v in gx],
        "y": [float(v) for v in gy],
        "z": float(ds.attrs.get("free_surface") or 0.0),
        "elevation": _b64(eta),
        "range": [float(eta.min()), float(eta.max())],
        "components": int(ds.sizes["wave_component"]),
    }


def write_view(
    ds: xr.Dataset, path: str | Path, *, max_frames: int = MAX_FRAMES, start_time: float | None = None
) -> Path:
    """Write the replay page of ``ds`` (a result dataset) to ``path``; returns the path.

    ``start_time`` (s): the frame shown when the page opens (nearest frame; default the first).
    Raises ValueError when ``ds`` is not a tocabs result.
    """
    page = (files("tocabs.plot") / "assets" / "view.html").read_text(encoding="utf-8")
    data = json.dumps(scene_data(ds, max_frames=max_frames, start_time=start_time), allow_nan=False, default=_nan_free)
    path = Path(path)
    path.write_text(page.replace(DATA_MARK, data.replace("</", "<\\/")), encoding="utf-8")
    return path


def _nan_free(value: object) -> object:
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"cannot write {type(value).__name__} into the page")
