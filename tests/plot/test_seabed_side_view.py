"""The side view draws a sloped seabed along the cable's track (docs/seabed.md, "Outputs"): the result's
``seabed_depth`` is the plane's depth below each node, by hand z_b = D + tan(a) X_R with X_R the node's X
in R (the ship's track, 1 m/s along X from the origin), and the figure's seabed line is that depth."""

from __future__ import annotations

import math

import matplotlib
import numpy as np

import tocabs
from tocabs import Cable, CableType, Environment, Section, Ship, System
from tocabs.model.seabed import Seabed
from tocabs.plot import plot_shapes

matplotlib.use("Agg")

DEPTH, SLOPE, SPEED = 60.0, math.radians(5.0), 1.0


def test_sloped_seabed_below_the_nodes_and_in_the_side_view() -> None:
    chain = CableType("chain", 0.05, 8.0)
    system = System(
        cables=(Cable("line", (Section("chain", 40.0, 8),)),),
        cable_types=(chain,),
        environment=Environment(water_depth=DEPTH, seabed=Seabed(slope=SLOPE)),
        ship=Ship(speed=SPEED),
    )
    ds = tocabs.simulate(system, duration=4.0, output_interval=2.0).dataset
    t = ds["time"].values
    t = t / np.timedelta64(1, "s") if t.dtype.kind == "m" else t.astype(float)
    x_r = SPEED * t[:, None] + ds["node_position"].values[..., 0]  # heading 0: M's x along X of R
    np.testing.assert_allclose(ds["seabed_depth"].values, DEPTH + math.tan(SLOPE) * x_r, rtol=1e-12)
    fig = plot_shapes(ds)
    line = next(ln for ln in fig.axes[0].lines if ln.get_label() == "seabed below the cable")
    order = np.argsort(ds["node_position"].values[-1, :, 0])
    np.testing.assert_allclose(line.get_ydata(), ds["seabed_depth"].values[-1][order])
    assert not any("z = 60" in str(ln.get_label()) for ln in fig.axes[0].lines)  # no flat line at D


def test_flat_seabed_has_no_depth_variable() -> None:
    """A flat seabed stays the line z = D (no per-node variable)."""
    chain = CableType("chain", 0.05, 8.0)
    system = System(
        cables=(Cable("line", (Section("chain", 40.0, 8),)),),
        cable_types=(chain,),
        environment=Environment(water_depth=DEPTH),
        ship=Ship(speed=SPEED),
    )
    ds = tocabs.simulate(system, duration=2.0, output_interval=2.0).dataset
    assert "seabed_depth" not in ds
    labels = [str(ln.get_label()) for ln in plot_shapes(ds).axes[0].lines]
    assert "seabed (z = 60 m)" in labels
