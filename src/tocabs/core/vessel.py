"""The vessel in the sea: the ship's track in R and the tow point's motion from the vessel's RAOs (compiled).

tocabs.model.motion gives the RAO conventions; tocabs.core.waves the wave components (layout WV_*). The tow
point's RAO motion is a prescribed function of time (the schedules and the sea), so it is tabulated once, when
the run is prepared, on a grid of spacing SEA_RAO_DT (displacement, velocity, acceleration and jerk: each the
rate of the one before) and interpolated by cubic Hermite polynomials at every right-hand side; beyond the
table, or with SEA_RAO_DT = 0, it is evaluated exactly.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from tocabs.core.layout import (
    SEA_RAO_DT,
    SEA_TRACK_DT,
    TRK_POS,
    TRK_VEL,
    WV_AMP,
    WV_COS,
    WV_K,
    WV_OMEGA,
    WV_PHASE,
    WV_SIN,
)

VESSEL_COLUMNS = 12  # rao_grid columns: tow-point displacement (3), velocity (3), acceleration (3), jerk (3) in M
VESSEL_ROWS = 200_000  # at most this many grid rows (19 MB; beyond them the motion is evaluated exactly)


@njit(cache=True, inline="always")
def track_at(t, track, dt):
    """M's origin (X, Y) in R at t: cubic Hermite on the track grid, straight lines beyond its ends (where the
    schedules are constant)."""
    g = track.shape[0]
    if t <= 0.0:
        return track[0, TRK_POS] + t * track[0, TRK_VEL], track[0, TRK_POS + 1] + t * track[0, TRK_VEL + 1]
    i = int(t / dt)
    if i >= g - 1:
        tau = t - (g - 1) * dt
        return (track[g - 1, TRK_POS] + tau * track[g - 1, TRK_VEL],
                track[g - 1, TRK_POS + 1] + tau * track[g - 1, TRK_VEL + 1])  # fmt: skip
    s = (t - i * dt) / dt
    h00, h10, h01, h11 = _hermite(s)
    x = h00 * track[i, TRK_POS] + h10 * dt * track[i, TRK_VEL] + h01 * track[i + 1, TRK_POS]
    x += h11 * dt * track[i + 1, TRK_VEL]
    y = h00 * track[i, TRK_POS + 1] + h10 * dt * track[i, TRK_VEL + 1] + h01 * track[i + 1, TRK_POS + 1]
    y += h11 * dt * track[i + 1, TRK_VEL + 1]
    return x, y


@njit(cache=True, inline="always")
def _hermite(s):
    s2 = s * s
    s3 = s2 * s
    return 2.0 * s3 - 3.0 * s2 + 1.0, s3 - 2.0 * s2 + s, -2.0 * s3 + 3.0 * s2, s3 - s2


@njit(cache=True, inline="always")
def _rao_at(rao, i, h, f, j):
    """RAO j (real, imaginary) of component i, linear between headings h and h + 1 (fraction f)."""
    return ((1.0 - f) * rao[i, h, 2 * j] + f * rao[i, h + 1, 2 * j],
            (1.0 - f) * rao[i, h, 2 * j + 1] + f * rao[i, h + 1, 2 * j + 1])  # fmt: skip


@njit(cache=True)
def vessel_exact(t, psi, psid, speed, wave, sea, track, rao, rao_hdg, ref, tp0):
    """The tow point's displacement, velocity, acceleration and jerk in M (12 floats) from the vessel's RAO motion.

    rao (M, H + 1, 12): per component, the RAO (real, imaginary) of surge, sway, heave, roll, pitch, yaw at the
    relative headings rao_hdg (H + 1,) rad (ascending over one turn, closed); ref: the motion reference point
    in M. Component i moves motion j by a Re(H_ij e^{i theta_i}), theta_i its phase at the reference point's
    mean position in R (the ship's track plus ref turned by psi), d theta_i / dt = k b_i . V_ref - w_i (the
    encounter frequency; the heading's change is left out of the RAO's rate). The tow point tp0 moves by
    xi + rot x (tp0 - ref) (REFERENCES V10); the caller ramps it in.
    """
    c, s = math.cos(psi), math.sin(psi)
    ox, oy = track_at(t, track, sea[SEA_TRACK_DT])
    rx, ry = c * ref[0] - s * ref[1], s * ref[0] + c * ref[1]
    x, y = ox + rx, oy + ry
    vx, vy = speed * c - psid * ry, speed * s + psid * rx
    dx, dy, dz = tp0[0] - ref[0], tp0[1] - ref[1], tp0[2] - ref[2]
    d0 = d1 = d2 = v0 = v1 = v2 = a0 = a1 = a2 = j0 = j1 = j2 = 0.0
    nh = rao_hdg.shape[0]
    for i in range(wave.shape[0]):
        a, w, k = wave[i, WV_AMP], wave[i, WV_OMEGA], wave[i, WV_K]
        cb, sb = wave[i, WV_COS], wave[i, WV_SIN]
        th = k * (x * cb + y * sb) - w * t + wave[i, WV_PHASE]
        thd = k * (vx * cb + vy * sb) - w
        cth, sth = math.cos(th), math.sin(th)
        beta = math.atan2(sb, cb) - psi
        beta = rao_hdg[0] + (beta - rao_hdg[0]) % (2.0 * math.pi)
        h = min(max(np.searchsorted(rao_hdg, beta) - 1, 0), nh - 2)
        f = (beta - rao_hdg[h]) / (rao_hdg[h + 1] - rao_hdg[h])
        sr, si = _rao_at(rao, i, h, f, 0)
        wr, wi = _rao_at(rao, i, h, f, 1)
        hr, hi = _rao_at(rao, i, h, f, 2)
        rr, ri = _rao_at(rao, i, h, f, 3)
        pr, pi = _rao_at(rao, i, h, f, 4)
        yr, yi = _rao_at(rao, i, h, f, 5)
        # the tow point's complex amplitude along x, y, z of M: xi + theta x (tp0 - ref)
        xr, xi = sr + pr * dz - yr * dy, si + pi * dz - yi * dy
        er, ei = wr + yr * dx - rr * dz, wi + yi * dx - ri * dz
        zr, zi = hr + rr * dy - pr * dx, hi + ri * dy - pi * dx
        ac, asn, at2 = a * cth, a * sth, a * thd
        p0, p1, p2 = xr * ac - xi * asn, er * ac - ei * asn, zr * ac - zi * asn
        q0, q1, q2 = -at2 * (xr * sth + xi * cth), -at2 * (er * sth + ei * cth), -at2 * (zr * sth + zi * cth)
        t2 = thd * thd
        d0, d1, d2 = d0 + p0, d1 + p1, d2 + p2
        v0, v1, v2 = v0 + q0, v1 + q1, v2 + q2
        a0, a1, a2 = a0 - t2 * p0, a1 - t2 * p1, a2 - t2 * p2
        j0, j1, j2 = j0 - t2 * q0, j1 - t2 * q1, j2 - t2 * q2
    return d0, d1, d2, v0, v1, v2, a0, a1, a2, j0, j1, j2


@njit(cache=True, inline="always")
def _herm(g, i, q, h, h00, h10, h01, h11):
    return h00 * g[i, q] + h10 * h * g[i, q + 3] + h01 * g[i + 1, q] + h11 * h * g[i + 1, q + 3]


@njit(cache=True)
def vessel_motion(t, psi, psid, speed, wave, sea, track, rao, rao_hdg, ref, tp0, grid):
    """The tow point's displacement, velocity and acceleration in M (9 floats) from the vessel's RAO motion: cubic
    Hermite between the rows of grid (G, VESSEL_COLUMNS) at spacing sea[SEA_RAO_DT] (tocabs.core.waves.vessel_grid)
    where t lies
    within them, else vessel_exact. The caller ramps it in."""
    h = sea[SEA_RAO_DT]
    if h > 0.0 and t >= 0.0:
        i = int(t / h)
        if i < grid.shape[0] - 1:
            h00, h10, h01, h11 = _hermite((t - i * h) / h)
            return (_herm(grid, i, 0, h, h00, h10, h01, h11), _herm(grid, i, 1, h, h00, h10, h01, h11),
                    _herm(grid, i, 2, h, h00, h10, h01, h11), _herm(grid, i, 3, h, h00, h10, h01, h11),
                    _herm(grid, i, 4, h, h00, h10, h01, h11), _herm(grid, i, 5, h, h00, h10, h01, h11),
                    _herm(grid, i, 6, h, h00, h10, h01, h11), _herm(grid, i, 7, h, h00, h10, h01, h11),
                    _herm(grid, i, 8, h, h00, h10, h01, h11))  # fmt: skip
    e = vessel_exact(t, psi, psid, speed, wave, sea, track, rao, rao_hdg, ref, tp0)
    return e[0], e[1], e[2], e[3], e[4], e[5], e[6], e[7], e[8]


def vessel_interval(wave: np.ndarray, rao: np.ndarray, ref: np.ndarray, tp0: np.ndarray, speed: float,
                    error: float) -> float:  # fmt: skip
    """The vessel grid's spacing, s: the h whose cubic Hermite error bound of the tow point's acceleration,
    sum A w^2 (w h)^4 / 384, is ``error`` of sum A w^2 (at most a quarter of the shortest period), with A each
    component's largest tow-point amplitude over the headings and w = omega + k speed a bound of its encounter
    frequency (speed: the largest ship speed, m/s)."""
    d = tp0 - ref
    h = rao[:, :, 0::2] + 1j * rao[:, :, 1::2]  # (M, H + 1, 6)
    x = np.stack([h[..., 0] + h[..., 4] * d[2] - h[..., 5] * d[1], h[..., 1] + h[..., 5] * d[0] - h[..., 3] * d[2],
                  h[..., 2] + h[..., 3] * d[1] - h[..., 4] * d[0]], axis=-1)  # fmt: skip
    amp = wave[:, WV_AMP] * np.abs(x).max(axis=(1, 2))
    w = wave[:, WV_OMEGA] + wave[:, WV_K] * abs(speed)
    if not np.any(amp > 0):
        return 0.0
    step = (384.0 * error * np.sum(amp * w**2) / np.sum(amp * w**6)) ** 0.25
    return float(min(step, 0.5 * math.pi / w.max()))
