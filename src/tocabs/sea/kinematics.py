"""Linear (Airy) wave kinematics in finite and deep water.

A component of amplitude a, frequency w, wavenumber k (dispersion w^2 = g k tanh(k h), water depth
h) travelling towards direction beta in R has, at the point X of R at height z' = -z above the mean
surface (z depth, positive down):
    eta = a cos(k (X cos beta + Y sin beta) - w t + phi),
horizontal velocity a w cosh(k (z' + h)) / sinh(k h) cos(...) along beta, vertical velocity (upwards)
a w sinh(k (z' + h)) / sinh(k h) sin(...), accelerations their time derivatives, dynamic pressure
rho g a cosh(k (z' + h)) / cosh(k h) cos(...). Deep water (h = inf): the depth factors are e^{k z'}.
Above the mean surface (z' > 0) the kinematics are held at their z' = 0 values (constant
extrapolation), the simpler of the two usual treatments (the other being Wheeler stretching).
"""

from __future__ import annotations

import math

import numpy as np

DEEP = math.inf


def wavenumber(omega: np.ndarray | float, depth: float = DEEP, gravity: float = 9.80665) -> np.ndarray:
    """Wavenumber k (1/m) of frequency omega (rad/s) in water of ``depth`` m: w^2 = g k tanh(k h).

    Newton iterations from the deep- or shallow-water value, to a relative residual below 1e-14.
    """
    w = np.asarray(omega, dtype=np.float64)
    k_deep = w * w / gravity
    if not math.isfinite(depth):
        return k_deep
    h = float(depth)
    # start: the larger of the deep and shallow-water values, from which Newton converges monotonically
    k = np.maximum(k_deep, w / math.sqrt(gravity * h))
    for _ in range(60):
        th = np.tanh(k * h)
        f = gravity * k * th - w * w
        df = gravity * (th + k * h * (1.0 - th * th))
        step = np.divide(f, df, out=np.zeros_like(k), where=df > 0)
        k = k - step
        if np.all(np.abs(step) <= 1e-15 * np.maximum(k, 1e-300)):
            break
    return k


def depth_factors(k: np.ndarray, z: np.ndarray, depth: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(horizontal, vertical, pressure) factors of each wavenumber k (M,) at depths z (..., 1) m.

    Horizontal cosh(k (h - z)) / sinh(k h), vertical sinh(k (h - z)) / sinh(k h), pressure
    cosh(k (h - z)) / cosh(k h); deep water e^{-k z}; above the surface (z < 0) held at z = 0.
    """
    zz = np.maximum(z, 0.0)
    if not math.isfinite(depth):
        e = np.exp(-k * zz)
        return e, e, e
    h = float(depth)
    kh = k * h
    # written with exponentials of -k z and -2 k h, finite where cosh and sinh overflow
    a = np.exp(-k * zz)
    b = np.exp(-k * (2.0 * h - zz))
    c = -np.expm1(-2.0 * kh)
    horizontal = (a + b) / c
    vertical = (a - b) / c
    pressure = (a + b) / (1.0 + np.exp(-2.0 * kh))
    return horizontal, vertical, pressure


def airy_kinematics(
    amplitude: np.ndarray,
    omega: np.ndarray,
    phase: np.ndarray,
    direction: np.ndarray,
    points: np.ndarray,
    t: float,
    depth: float = DEEP,
    gravity: float = 9.80665,
    density: float = 1025.0,
) -> dict[str, np.ndarray]:
    """Sum of M linear wave components at P points of R (rows X, Y, Z with Z the depth) at time t.

    amplitude (M,) m, omega (M,) rad/s, phase (M,) rad, direction (M,) rad (where each travels to,
    from X towards Y of R). Returns elevation (P,) m (upwards) of the surface above each point's
    (X, Y), velocity and acceleration (P, 3) in R (Z down), dynamic pressure (P,) Pa.
    """
    a = np.asarray(amplitude, dtype=np.float64)
    w = np.asarray(omega, dtype=np.float64)
    k = wavenumber(w, depth, gravity)
    cb, sb = np.cos(direction), np.sin(direction)
    p = np.atleast_2d(np.asarray(points, dtype=np.float64))
    arg = k * (p[:, :1] * cb + p[:, 1:2] * sb) - w * t + np.asarray(phase, dtype=np.float64)
    c, s = np.cos(arg), np.sin(arg)
    fh, fv, fp = depth_factors(k, p[:, 2:3], depth)
    uh = a * w * fh * c  # horizontal speed along the component's direction
    up = a * w * fv * s  # upward speed
    ah = a * w * w * fh * s
    ap = -a * w * w * fv * c
    vel = np.stack([(uh * cb).sum(1), (uh * sb).sum(1), -up.sum(1)], axis=1)
    acc = np.stack([(ah * cb).sum(1), (ah * sb).sum(1), -ap.sum(1)], axis=1)
    eta = (a * c).sum(1)
    return {"elevation": eta, "velocity": vel, "acceleration": acc, "pressure": density * gravity * (a * fp * c).sum(1)}
