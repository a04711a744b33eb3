"""Mode-shape figures: the steady cable and the cable displaced along a mode, side and top views of M."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure


def plot_mode_shape(steady: xr.Dataset, shape: np.ndarray, scale: float, title: str) -> Figure:
    """Figure of the steady shape (grey) and the shape displaced by +-scale * shape (nodes, 3) in M."""
    base = steady["node_position"].isel(time=0).values
    up = steady["link_up"].values
    fig = Figure(figsize=(10, 4.2), layout="constrained")
    views = (("x", "z", "side view (x-z of M)"), ("x", "y", "top view (x-y of M)"))
    for ax, (h, v, label) in zip(fig.subplots(1, 2), views, strict=True):
        i, j = "xyz".index(h), "xyz".index(v)
        for nodes, style, name in ((base, dict(color="0.6", lw=2), "steady"),
                                   (base + scale * shape, dict(color="C0"), "+ mode"),
                                   (base - scale * shape, dict(color="C3", ls="--"), "- mode")):  # fmt: skip
            for link, top in enumerate(up):
                ax.plot([nodes[top, i], nodes[link + 1, i]], [nodes[top, j], nodes[link + 1, j]], **style,
                        label=name if link == 0 else None)  # fmt: skip
        ax.set_xlabel(f"{h} (m)")
        ax.set_ylabel(f"{v} (m)" + (", depth positive down" if v == "z" else ""))
        low, high = ax.get_ylim()
        if abs(high - low) < 1e-6 * scale:  # a mode in the other plane: keep the view readable
            ax.set_ylim(-scale, scale)
        if v == "z":
            ax.invert_yaxis()
        ax.set_title(label)
        ax.grid(alpha=0.3)
    fig.axes[0].legend(loc="best")
    fig.suptitle(f"{title} (displacement scale {scale:.3g} m)")
    return fig
