"""Warnings about results that the model cannot make physical (logged, not raised)."""

from __future__ import annotations

import logging

import numpy as np
import xarray as xr

from tocabs.model import System

log = logging.getLogger("tocabs")


def warn_above_surface(system: System, ds: xr.Dataset) -> None:
    """In water with no free surface the fluid has no top: a body that rises above z = 0 (the sea
    surface of the case's frame) keeps its buoyancy there. Log one warning per such body."""
    env = system.environment
    if env.fluid != "water" or env.free_surface is not None or "body_depth" not in ds or not ds.sizes["time"]:
        return
    depth = ds.variables["body_depth"].values  # (the Variables: a DataArray costs some 0.1 ms to make)
    for k, name in enumerate(ds.variables["body"].values):
        with np.errstate(invalid="ignore"):
            above = np.flatnonzero(depth[:, k] < 0.0)
        if above.size:
            i = int(above[np.argmin(depth[above, k])])
            log.warning(
                "body %r is above the sea surface (z = %.4g m at t=%.6g s): with no environment.free_surface the "
                "water has no top and the body keeps its buoyancy there; give environment.free_surface to model one",
                str(name), float(depth[i, k]), float(ds["time"][i]),
            )  # fmt: skip
