"""Statistics of result time series: mean, std, extremes, significant and most probable maximum, spectra.

For a (narrow-band, Gaussian) response x(t) of standard deviation sigma, the peaks are Rayleigh
distributed and the most probable largest peak in a duration D is
    MPM = mean + sigma sqrt(2 ln n),   n = D / Tz,
with Tz the mean zero-upcrossing period 2 pi sqrt(m0 / m2) of its spectrum (DNV-RP-C205 section
3.5; Rice). The significant amplitude is 2 sigma (the mean of the highest third of Rayleigh peaks).
Spectra are Welch estimates (scipy.signal.welch, Hann windows), one-sided, per rad/s.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

STATISTICS = ("mean", "std", "min", "max", "significant_amplitude", "mpm")
DEFAULT_VARIABLES = ("tow_tension", "body_depth", "link_tension")


def series_statistics(values: np.ndarray, dt: float, duration: float | None = None) -> dict[str, float]:
    """The STATISTICS of one series sampled every ``dt`` s, and its zero_upcrossing_period (s); the MPM for
    ``duration`` s (default: the record's).

    Tz is taken from the spectral moments of the mean-removed series (spectrum_moments); NaN samples
    (e.g. before a feed-mode link slot was used) are left out.
    """
    x = np.asarray(values, dtype=np.float64)
    x = x[np.isfinite(x)]
    out = dict.fromkeys((*STATISTICS, "zero_upcrossing_period"), math.nan)
    if x.size == 0:
        return out
    mean, std = float(x.mean()), float(x.std())
    out.update(mean=mean, std=std, min=float(x.min()), max=float(x.max()), significant_amplitude=2.0 * std)
    if x.size < 8 or std == 0.0:
        return out
    m0, m2 = spectrum_moments(x - mean, dt)
    tz = 2.0 * math.pi * math.sqrt(m0 / m2) if m2 > 0 else math.nan
    span = duration if duration is not None else dt * (x.size - 1)
    n = span / tz if tz > 0 else math.nan
    out.update(zero_upcrossing_period=tz, mpm=mean + std * math.sqrt(2.0 * math.log(n)) if n > 1 else math.nan)
    return out


def spectrum(x: np.ndarray, dt: float, segments: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """One-sided spectral density of x: (omega (F,) rad/s, density (F,) units^2 s/rad), Welch with Hann windows."""
    import scipy.signal  # a second of imports (scipy.stats): only where a spectrum is asked for

    x = np.asarray(x, dtype=np.float64)
    nper = max(8, x.size // max(1, segments))
    f, p = scipy.signal.welch(x, fs=1.0 / dt, nperseg=min(nper, x.size), detrend="constant")
    return 2.0 * math.pi * f, p / (2.0 * math.pi)


def spectrum_moments(x: np.ndarray, dt: float) -> tuple[float, float]:
    """Spectral moments m0 (the variance) and m2 (the variance of the derivative) of the series x.

    From the periodogram of the whole record (so m0 equals the sample variance exactly).
    """
    n = x.size
    f = np.fft.rfftfreq(n, dt)
    power = np.abs(np.fft.rfft(x)) ** 2 / n**2
    power[1 : (n + 1) // 2] *= 2.0  # one-sided: each frequency but 0 and Nyquist stands for two
    w = 2.0 * math.pi * f
    return float(power.sum()), float((power * w**2).sum())


def statistics(
    dataset: xr.Dataset, variables: tuple[str, ...] | list[str] = DEFAULT_VARIABLES, duration: float | None = None
) -> xr.Dataset:
    """The STATISTICS of each variable of a result over time, as a Dataset with a ``statistic`` dimension.

    Each variable keeps its other dimensions (link, body, ...) and its units; NAME_tz holds its mean
    zero-upcrossing period, s. ``duration`` (s) is the stated duration of the MPM (default: the
    record's). The record must be equally spaced in time.
    """
    times = np.asarray(dataset["time"].values, dtype=np.float64)
    if times.size < 2:
        raise ValueError(f"statistics: the result holds {times.size} time step(s); expected a time series")
    dt = float(times[1] - times[0])
    if not np.allclose(np.diff(times), dt, rtol=1e-9, atol=1e-12):
        raise ValueError("statistics: the time steps are not equally spaced")
    missing = [v for v in variables if v not in dataset]
    if missing:
        raise ValueError(f"statistics: variables {missing} are not in the result; it has {sorted(dataset.data_vars)}")
    out = {}
    for name in variables:
        da = dataset[name].transpose("time", ...)
        flat = np.asarray(da.values, dtype=np.float64).reshape(times.size, -1)
        rows = [series_statistics(flat[:, j], dt, duration) for j in range(flat.shape[1])]
        table = np.array([[r[s] for s in STATISTICS] for r in rows])
        out[name] = xr.DataArray(
            table.reshape(*da.shape[1:], len(STATISTICS)), dims=(*da.dims[1:], "statistic"), attrs=dict(da.attrs)
        )
        tz = np.array([r["zero_upcrossing_period"] for r in rows]).reshape(da.shape[1:])
        out[f"{name}_tz"] = xr.DataArray(
            tz, dims=da.dims[1:], attrs={"units": "s", "long_name": f"mean zero-upcrossing period of {name}"}
        )
    ds = xr.Dataset(out, coords={"statistic": list(STATISTICS)})
    for dim in ds.dims:
        if dim in dataset.coords and dim != "statistic":
            ds = ds.assign_coords({dim: dataset.coords[dim].values})
    ds.attrs.update(duration=duration if duration is not None else float(times[-1] - times[0]), time_step=dt)
    return ds
