"""What a result keeps of its sea state, and the free-surface elevation rebuilt from it.

A run with ``[waves]`` gets, from the arrays its kernels ran on (tocabs.core.arrays.sea_arrays: the
same components in the same order, the same ship track): ``wave_amplitude`` (m), ``wave_frequency``
(rad/s), ``wave_number`` (rad/m), ``wave_phase`` and ``wave_direction`` (deg, where each component
travels to, from X towards Y of R) on the dimension ``wave_component``; the attribute ``wave_ramp``
(s, the build-up time); and ``ship_position`` (time, axis): the origin of M in R (X, Y; Z = 0), the
ship's track that the waves' phases use. :func:`surface_elevation` evaluates the elevation of that
sea from them: eta = r(t / ramp) sum a cos(k (X cos b + Y sin b) - w t + phi), the formula of the
kernels' ``tocabs.core.waves.wave_field`` with the smootherstep ramp r of ``tocabs.core.waves._sea_now``.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from tocabs.core.arrays import sea_arrays
from tocabs.core.layout import SEA_RAMP, SEA_TRACK_DT, WV_AMP, WV_COS, WV_K, WV_OMEGA, WV_PHASE, WV_SIN
from tocabs.core.motion import smootherstep
from tocabs.core.vessel import track_at

COMPONENT = "wave_component"


def add_sea(ds: xr.Dataset, system) -> None:
    """Add in place the sea state of ``system`` (the variables and attribute above) to its result ``ds``
    (a dataset with a ``time`` coordinate, s); nothing without ``[waves]``."""
    if system.waves is None:
        return
    arrays = sea_arrays(system)
    times = ds["time"].values
    wave, track, dt = arrays["wave"], arrays["track"], arrays["sea"][SEA_TRACK_DT]
    ship = np.zeros((len(times), 3))
    for i, t in enumerate(np.asarray(times, dtype=np.float64)):
        ship[i, 0], ship[i, 1] = track_at(float(t), track, dt)
    c = (COMPONENT,)
    data = {
        "ship_position": (("time", "axis"), ship, "m", "origin of M in R (X, Y; Z = 0): the ship's track"),
        "wave_amplitude": (c, wave[:, WV_AMP], "m", "wave component amplitude"),
        "wave_frequency": (c, wave[:, WV_OMEGA], "rad/s", "wave component frequency"),
        "wave_number": (c, wave[:, WV_K], "rad/m", "wave component wavenumber"),
        "wave_phase": (c, np.degrees(wave[:, WV_PHASE]), "deg", "wave component phase"),
        "wave_direction": (
            c,
            np.degrees(np.arctan2(wave[:, WV_SIN], wave[:, WV_COS])),
            "deg",
            "wave component direction of travel, from X towards Y of R",
        ),
    }
    for name, (dims, values, unit, long) in data.items():
        ds[name] = xr.Variable(dims, values, {"units": unit, "long_name": long})
    ds.attrs["wave_ramp"] = float(arrays["sea"][SEA_RAMP])


def has_sea(ds: xr.Dataset) -> bool:
    """Whether ``ds`` holds a sea state (the variables of :func:`add_sea`)."""
    return "wave_amplitude" in ds and "ship_position" in ds and "wave_ramp" in ds.attrs


def surface_elevation(ds: xr.Dataset, x: np.ndarray, y: np.ndarray, t: float) -> np.ndarray:
    """Elevation (m, upwards from the mean surface) of the sea of result ``ds`` at time ``t`` (s) at the
    points (x, y) of R (arrays of one shape, m); raises KeyError without a sea state."""
    if not has_sea(ds):
        raise KeyError("the result has no sea state (no [waves] in its case)")
    a = ds["wave_amplitude"].values
    k = ds["wave_number"].values
    w = ds["wave_frequency"].values
    phase = np.radians(ds["wave_phase"].values)
    b = np.radians(ds["wave_direction"].values)
    xx, yy = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
    arg = k * (xx[..., None] * np.cos(b) + yy[..., None] * np.sin(b)) - w * t + phase
    eta = np.cos(arg) @ a
    ramp = float(ds.attrs["wave_ramp"])
    if ramp > 0.0 and t < ramp:
        eta *= smootherstep(max(t, 0.0) / ramp)[0]
    return eta
