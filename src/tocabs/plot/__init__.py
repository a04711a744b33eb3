"""Figures of results (matplotlib, no pyplot state: each function returns its own Figure)."""

from tocabs.plot.figures import open_result, plot_shapes, plot_timeseries

__all__ = ["open_result", "plot_shapes", "plot_timeseries"]
