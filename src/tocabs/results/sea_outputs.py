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


def sea_variables(system, times: np.ndarray) -> tuple[dict[str, tuple], dict[str, float]]:
    """The sea state of ``system`` (the variables and attribute above) for its result at ``times`` (K,) s,
    as (variables as name -> (dims, values, unit, long name), attributes); both empty without ``[waves]``."""
    if system.waves is None:
        return {}, {}
    arrays = sea_arrays(system)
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
    return data, {"wave_ramp": float(arrays["sea"][SEA_RAMP])}


def has_sea(ds: xr.Dataset) -> bool:
    """Whether ``ds`` holds a sea state (the variables of :func:`sea_variables`)."""
    return "wave_amplitude" in ds and "ship_position" in ds and "wave_ramp" in ds.attrs


def surface_elevation(ds: xr.Dataset, x: np.ndarray, y: np.ndarray, t: float) -> np.ndarray:
    """Elevation (m, upwards from the mean surface) of the sea of result ``ds`` at time ``t`` (s) at the
    points (x, y) of R (arrays of one shape, m); raises KeyError without a sea state."""
    a, k, w, phase, cb, sb = _components(ds)
    xx, yy = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
    arg = k * (xx[..., None] * cb + yy[..., None] * sb) - w * t + phase
    return (np.cos(arg) @ a) * _ramp(ds, np.array([t]))[0]


def surface_grid(ds: xr.Dataset, x: np.ndarray, y: np.ndarray, origins: np.ndarray, times: np.ndarray) -> np.ndarray:
    """Elevation (F, ny, nx), m, of :func:`surface_elevation` at the points (origins[f] + (x[j], y[i])) of R at
    times[f]: x (nx,), y (ny,), origins (F, 2) m, times (F,) s. The same sum, split as cos(g + c) = cos g cos c -
    sin g sin c (g = k (x cos b + y sin b) on the grid, c the rest per frame): two matrix products."""
    a, k, w, phase, cb, sb = _components(ds)
    xx, yy = np.meshgrid(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64))
    g = k * (xx.reshape(-1, 1) * cb + yy.reshape(-1, 1) * sb)  # (P, M)
    o = np.asarray(origins, dtype=np.float64)
    t = np.asarray(times, dtype=np.float64)
    c = k * (o[:, :1] * cb + o[:, 1:2] * sb) - np.outer(t, w) + phase  # (F, M)
    eta = (a * np.cos(c)) @ np.cos(g).T - (a * np.sin(c)) @ np.sin(g).T
    return (eta * _ramp(ds, t)[:, None]).reshape(len(t), *xx.shape)


def _components(ds: xr.Dataset) -> tuple[np.ndarray, ...]:
    """amplitude, wavenumber, frequency, phase (rad), cos and sin of the direction of the stored components."""
    if not has_sea(ds):
        raise KeyError("the result has no sea state (no [waves] in its case)")
    b = np.radians(ds["wave_direction"].values)
    return (ds["wave_amplitude"].values, ds["wave_number"].values, ds["wave_frequency"].values,
            np.radians(ds["wave_phase"].values), np.cos(b), np.sin(b))  # fmt: skip


def _ramp(ds: xr.Dataset, times: np.ndarray) -> np.ndarray:
    """The build-up factor r(t / wave_ramp) at each time (the kernels' smootherstep; 1 after the ramp)."""
    ramp = float(ds.attrs["wave_ramp"])
    if ramp <= 0.0:
        return np.ones(len(times))
    return np.array([smootherstep(max(float(t), 0.0) / ramp)[0] if t < ramp else 1.0 for t in times])
