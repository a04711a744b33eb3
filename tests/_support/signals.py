"""Measurements on sampled time series: interpolated zero crossings and the frequency of a sine."""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import minimize_scalar


def zero_crossings(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Times where x changes sign, each from a degree-5 polynomial through the 6 samples around it.

    With ~100+ samples per period the interpolation error is ~ (omega dt)^6 / 720 < 1e-13 of a period.
    """
    s = np.sign(x)
    found = []
    for i in np.flatnonzero(s[:-1] * s[1:] < 0):
        if i < 2 or i + 4 > len(t):
            continue
        window = slice(i - 2, i + 4)
        poly = np.polynomial.Polynomial.fit(t[window], x[window], 5)
        roots = [r.real for r in poly.roots() if abs(r.imag) < 1e-9 and t[i] <= r.real <= t[i + 1]]
        assert len(roots) == 1, f"no unique crossing between t={t[i]} and t={t[i + 1]}"
        found.append(roots[0])
    return np.asarray(found)


def measure_frequency(t: np.ndarray, q: np.ndarray) -> float:
    """Angular frequency (rad/s) of a single-frequency signal q(t) (s).

    A first estimate from the mean spacing of the zero crossings of q - mean(q) (linear interpolation)
    brackets the frequency within 1%; it is refined by least squares on q = A cos(w t) + B sin(w t) + C,
    with A, B, C eliminated linearly (variable projection), which uses every sample rather than the
    crossings only.
    """
    p = q - q.mean()
    s = np.sign(p)
    i = np.flatnonzero(s[:-1] * s[1:] < 0)
    crossings = t[i] - p[i] * (t[i + 1] - t[i]) / (p[i + 1] - p[i])
    if len(crossings) < 10:
        raise AssertionError(f"only {len(crossings)} zero crossings: the signal does not oscillate")
    w0 = math.pi / np.mean(np.diff(crossings))

    def cost(w: float) -> float:
        basis = np.stack([np.cos(w * t), np.sin(w * t), np.ones_like(t)], axis=1)
        coef, *_ = np.linalg.lstsq(basis, q, rcond=None)
        return float(np.sum((q - basis @ coef) ** 2))

    best = minimize_scalar(cost, bounds=(0.99 * w0, 1.01 * w0), method="bounded", options={"xatol": 1e-13 * w0})
    return float(best.x)
