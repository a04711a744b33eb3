"""Animated cable shape (GIF): side or top view of M, one frame per output step (or a subset).

Matplotlib draws the axes, labels and legend once; each frame is that picture with the cable, the
bodies and the clock drawn on it by Pillow (data mapped to pixels by the axes' own transform), so a
frame costs a few milliseconds instead of a full matplotlib redraw.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr
from matplotlib import colors, font_manager
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from PIL import Image, ImageDraw, ImageFont

from tocabs.plot.figures import VIEWS

CABLE, BODY = "C0", "C3"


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
    fig = Figure(figsize=(8, 4.5), dpi=100, layout="constrained")
    canvas = FigureCanvasAgg(fig)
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
    ax.set_title(f"{ds.attrs.get('title', '') or 'tocabs'} ({view} view)", fontsize="medium", wrap=True)
    handles = [Line2D([], [], color=CABLE, lw=1.5, label="cable"),
               Line2D([], [], color=BODY, marker="o", ls="", label="bodies")]  # fmt: skip
    ax.legend(handles=handles, loc="lower right")
    canvas.draw()
    background = Image.fromarray(np.asarray(canvas.buffer_rgba())[..., :3].copy())
    height = background.height
    to_px = ax.transData.transform
    box = ax.get_window_extent()
    font = ImageFont.truetype(font_manager.findfont("DejaVu Sans"), 13)
    cable = tuple(int(255 * c) for c in colors.to_rgb(CABLE))
    body = tuple(int(255 * c) for c in colors.to_rgb(BODY))
    swatches = background.copy()  # the palette: the background's colours and the drawing colours
    for n, colour in enumerate((cable, body, (0, 0, 0))):
        swatches.paste(colour, (20 * n, 0, 20 * n + 20, 40))
    palette = swatches.quantize(colors=250, dither=Image.Dither.NONE)
    images = []
    for k in frames:
        img = background.copy()
        draw = ImageDraw.Draw(img)
        p = to_px(pos[k][:, [i, j]])
        p[:, 1] = height - p[:, 1]
        ok = np.isfinite(p).all(axis=1)
        for link, top in enumerate(up):
            if ok[top] and ok[link + 1]:
                draw.line([tuple(p[top]), tuple(p[link + 1])], fill=cable, width=2)
        b = to_px(bodies[k][:, [i, j]])
        for x, y in b[np.isfinite(b).all(axis=1)]:
            y = height - y
            draw.ellipse([x - 4, y - 4, x + 4, y + 4], fill=body)
        draw.text((box.x0 + 8, height - box.y1 + 6), f"t = {times[k]:.1f} s", fill=(0, 0, 0), font=font)
        images.append(img.quantize(palette=palette, dither=Image.Dither.NONE))
    path = Path(path)
    images[0].save(path, save_all=True, append_images=images[1:], duration=round(1000 / fps), loop=0)
    return path
