"""Animated cable shape (GIF): side or top view of M, one frame per output step (or a subset)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr
from matplotlib.animation import FuncAnimation, PillowWriter
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from tocabs.plot.figures import VIEWS


def animate_shapes(
    ds: xr.Dataset, path: str | Path, *, view: str = "side", fps: int = 10, max_frames: int = 200
) -> Path:
    """Write a GIF of the cable tree and bodies over time; returns its path.

    ds: a result dataset (node_position, link_up, body_position). At most ``max_frames`` frames,
    evenly spaced in time; axes fixed to the whole run's extent, depth increasing downward.
    """
    h, v = VIEWS[view]
    i, j = "xyz".index(h), "xyz".index(v)
    pos = ds["node_position"].values
    bodies = ds["body_position"].values
    up = ds["link_up"].values
    times = ds["time"].values
    frames = np.unique(np.linspace(0, len(times) - 1, min(max_frames, len(times))).round().astype(int))
    fig = Figure(figsize=(8, 4.5), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    pts = np.concatenate([pos.reshape(-1, 3), bodies.reshape(-1, 3)])
    pts = pts[np.isfinite(pts).all(axis=1)]
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.05 * max(float((hi - lo).max()), 1.0)
    ax.set_xlim(lo[i] - pad, hi[i] + pad)
    ax.set_ylim(hi[j] + pad, lo[j] - pad) if v == "z" else ax.set_ylim(lo[j] - pad, hi[j] + pad)
    ax.set_xlabel(f"{h} in M (m)")
    ax.set_ylabel("depth z (m)" if v == "z" else f"{v} in M (m)")
    ax.grid(alpha=0.3)
    (cable,) = ax.plot([], [], color="C0", lw=1.5, label="cable")
    (marks,) = ax.plot([], [], "o", color="C3", ms=7, label="bodies")
    label = ax.set_title("")
    ax.legend(loc="upper right")

    def draw(k: int):
        p = pos[k]
        xs = np.column_stack([p[up, i], p[1:, i], np.full(len(up), np.nan)]).ravel()
        ys = np.column_stack([p[up, j], p[1:, j], np.full(len(up), np.nan)]).ravel()
        cable.set_data(xs, ys)
        marks.set_data(bodies[k, :, i], bodies[k, :, j])
        label.set_text(f"{ds.attrs.get('title', '') or 'tocabs'}: t = {times[k]:.1f} s ({view} view)")
        return cable, marks, label

    anim = FuncAnimation(fig, draw, frames=frames, blit=False)
    path = Path(path)
    anim.save(path, writer=PillowWriter(fps=fps))
    return path
