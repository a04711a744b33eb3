"""Figures of results (matplotlib, no pyplot state: each function returns its own Figure)."""

from tocabs.plot.animate import animate_shapes
from tocabs.plot.figures import open_result, plot_shapes, plot_timeseries
from tocabs.plot.modes import plot_mode_shape

__all__ = ["animate_shapes", "open_result", "plot_mode_shape", "plot_shapes", "plot_timeseries"]
