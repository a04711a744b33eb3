"""Interactive 3D replay of a result in one self-contained HTML file (``tocabs view``).

The page draws the scene with the browser's Canvas 2D API and a small projection and orbit camera of
its own (``assets/view.html``, about 20 KB): no library, no WebGL, no network. A cable is a few
hundred line segments and a body a few hundred shaded triangles per frame, which Canvas 2D draws in
well under a millisecond, so no 3D library is needed (three.js would add 600 KB, plotly.js 3.5 MB).

Data sent to the page: node positions, link tensions, body positions and attitudes at no more than
``max_frames`` frames (every k-th output sample, k the smallest stride that fits, so frames stay
evenly spaced), as little-endian float32 in base64; the time-series panel (tow tension, body depth)
keeps every output sample. 200 links x 1000 frames is about 4.3 MB of HTML.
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

MAX_FRAMES = 1000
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
        "free_surface": ds.attrs.get("free_surface"),
        "water_depth": ds.attrs.get("water_depth"),
        "series_time": _b64(times),
        "tow_tension": _b64(ds["tow_tension"].values * factor),
        "force_unit": unit,
        "body_depth": _b64(depth),
        "payout": payout_periods(ds),
        "start_frame": start,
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
