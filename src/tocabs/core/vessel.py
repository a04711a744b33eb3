"""The vessel in the sea: the ship's track in R and the tow point's motion from the vessel's RAOs (compiled).

tocabs.model.motion gives the RAO conventions; tocabs.core.waves the wave components (layout WV_*).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from tocabs.core.layout import SEA_TRACK_DT, TRK_POS, TRK_VEL, WV_AMP, WV_COS, WV_K, WV_OMEGA, WV_PHASE, WV_SIN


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


@njit(cache=True)
def vessel_motion(t, psi, psid, speed, wave, sea, track, rao, rao_hdg, ref, tp0):
    """The tow point's displacement, velocity and acceleration in M (9 floats) from the vessel's RAO motion.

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
    mot = np.zeros((3, 6))  # motions, their rates and second derivatives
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
        for j in range(6):
            hr = (1.0 - f) * rao[i, h, 2 * j] + f * rao[i, h + 1, 2 * j]
            hi = (1.0 - f) * rao[i, h, 2 * j + 1] + f * rao[i, h + 1, 2 * j + 1]
            re = a * (hr * cth - hi * sth)
            mot[0, j] += re
            mot[1, j] -= a * thd * (hr * sth + hi * cth)
            mot[2, j] -= thd * thd * re
    dx, dy, dz = tp0[0] - ref[0], tp0[1] - ref[1], tp0[2] - ref[2]
    out = np.zeros(9)
    for o in range(3):
        out[3 * o] = mot[o, 0] + mot[o, 4] * dz - mot[o, 5] * dy
        out[3 * o + 1] = mot[o, 1] + mot[o, 5] * dx - mot[o, 3] * dz
        out[3 * o + 2] = mot[o, 2] + mot[o, 3] * dy - mot[o, 4] * dx
    return out
