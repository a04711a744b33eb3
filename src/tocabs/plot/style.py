"""What every figure and view shares: pay-out periods, force units, short axis labels."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr

KILO_ABOVE = 1.0e4  # N: forces whose largest magnitude exceeds this are shown in kN


def payout_periods(ds: xr.Dataset) -> list[tuple[float, float]]:
    """Time intervals (s) during which some cable's length changes (pay-out or reel-in), from ``cable_length``."""
    if "cable_length" not in ds or ds.sizes.get("time", 0) < 2:
        return []
    t = ds["time"].values
    length = np.nan_to_num(ds["cable_length"].values.reshape(len(t), -1))
    scale = max(float(np.abs(length).max()), 1.0)
    moving = (np.abs(np.diff(length, axis=0)) > 1e-9 * scale).any(axis=1)
    periods, start = [], None
    for k, on in enumerate(moving):
        if on and start is None:
            start = t[k]
        if not on and start is not None:
            periods.append((float(start), float(t[k])))
            start = None
    if start is not None:
        periods.append((float(start), float(t[-1])))
    return periods


def force_scale(values: np.ndarray) -> tuple[float, str]:
    """(factor, unit) to show forces in N: kN when the largest magnitude exceeds KILO_ABOVE."""
    finite = np.abs(np.asarray(values, dtype=float))
    peak = float(np.nanmax(finite)) if np.isfinite(finite).any() else 0.0
    return (1.0e-3, "kN") if peak > KILO_ABOVE else (1.0, "N")


def display_scale(arrays: Sequence[xr.DataArray]) -> tuple[float, str]:
    """(factor from the file's unit, unit) in which the series ``arrays`` (one variable) are drawn: forces
    in N or kN (:func:`force_scale`, over all of them), anything else in its own unit."""
    units = arrays[0].attrs.get("units", "")
    if units != "N":
        return 1.0, units
    return force_scale(np.concatenate([np.ravel(a.values) for a in arrays]))


SHORT_NAMES = {
    "tow_tension": "tow tension",
    "tow_force": "tow force",
    "link_tension": "link tension",
    "node_position": "node position",
    "body_position": "body position",
    "body_depth": "depth",
    "body_euler": "angle",
    "body_velocity": "body velocity",
    "body_angular_velocity": "angular velocity",
    "joint_force": "joint force",
    "surface_deflection": "deflection",
    "control_command": "command",
    "link_length": "link length",
    "cable_length": "cable length",
    "link_theta1": "theta1",
    "link_theta2": "theta2",
    "node_velocity": "node velocity",
    "ship_heading": "heading",
}


def short_label(da: xr.DataArray, unit: str | None = None) -> str:
    """An axis label: a short name and the unit, e.g. "tow tension (kN)", "depth (m)"."""
    name = SHORT_NAMES.get(str(da.name), str(da.name).replace("_", " "))
    if "angle" in da.coords and da["angle"].size == 1:
        name = str(da["angle"].item())
    elif "axis" in da.coords and da["axis"].size == 1 and name.endswith("position"):
        name = "depth z" if da["axis"].item() == "z" else f"{da['axis'].item()} in M"
    units = unit if unit is not None else da.attrs.get("units", "")
    return f"{name} ({units})" if units not in ("", "1") else name
