"""Prescribed motion: schedules, the tow point in R, the current profile (compiled)."""

from __future__ import annotations

import math

from numba import njit

from tocabs.core.compiling import entry, gated, inner
from tocabs.core.layout import (
    HARM_AMP,
    HARM_AXIS,
    HARM_OMEGA,
    HARM_PHASE,
    HARM_RAMP,
    HARM_START,
    SEA_RAMP,
    SPEED_RATE,
    SPEED_VALUE,
    TOW_ACC,
    TOW_POS,
    TOW_VEL,
    TP_ACC,
    TP_POS,
    TP_PSI,
    TP_PSIDOT,
    TP_SPEED,
    TP_VEL,
)
from tocabs.core.vessel import vessel_motion


@njit(cache=True)
def bisect(ts, t, right):
    """np.searchsorted(ts, t, side="right" if right else "left") for ascending ``ts`` (a NaN ``t``
    after every value, as numpy's): a loop, where numpy's generic search compiles some 0.3 s per caller."""
    lo, hi = 0, ts.shape[0]
    while lo < hi:
        mid = (lo + hi) // 2
        if (not t < ts[mid]) if right else (not ts[mid] >= t):
            lo = mid + 1
        else:
            hi = mid
    return lo


@njit(cache=True)
def piecewise_linear(t, ts, vs):
    """Value and slope at ``t`` of the piecewise-linear schedule (ts, vs), constant beyond the ends."""
    n = ts.shape[0]
    if n == 1 or t <= ts[0]:
        return vs[0], 0.0
    if t >= ts[n - 1]:
        return vs[n - 1], 0.0
    k = bisect(ts, t, True) - 1
    slope = (vs[k + 1] - vs[k]) / (ts[k + 1] - ts[k])
    return vs[k] + slope * (t - ts[k]), slope


@njit(cache=True, inline="always")
def smootherstep(s):
    """Ramp r(s) = 10 s^3 - 15 s^4 + 6 s^5 on [0, 1] and its first two derivatives (zero at both ends: C2)."""
    if s >= 1.0:
        return 1.0, 0.0, 0.0
    return s**3 * (10.0 - 15.0 * s + 6.0 * s * s), 30.0 * s * s * (1.0 - s) ** 2, 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s)


@njit(cache=True)
def blended(t, ts, vs, hw):
    """Value, slope and curvature at ``t`` of a piecewise-linear schedule blended at its breakpoints.

    Around breakpoint k (slopes s0 before, s1 after) a parabola over [t_k - h_k, t_k + h_k] (hw[k] = h_k, 0 for
    none) joins the two lines with a continuous slope: f = v_k + s0 (t - t_k) + (s1 - s0) (t - t_k + h_k)^2 / (4 h_k),
    curvature (s1 - s0) / (2 h_k). Outside the windows the schedule is the piecewise-linear one.
    """
    n = ts.shape[0]
    if n == 1:
        return vs[0], 0.0, 0.0
    k = bisect(ts, t, False)  # the breakpoints nearest t are k - 1 and k
    for b in (k - 1, k):
        if 0 <= b < n and hw[b] > 0.0 and abs(t - ts[b]) < hw[b]:
            s0 = 0.0 if b == 0 else (vs[b] - vs[b - 1]) / (ts[b] - ts[b - 1])
            s1 = 0.0 if b == n - 1 else (vs[b + 1] - vs[b]) / (ts[b + 1] - ts[b])
            tau = t - ts[b] + hw[b]
            return (
                vs[b] + s0 * (t - ts[b]) + (s1 - s0) * tau * tau / (4.0 * hw[b]),
                s0 + (s1 - s0) * tau / (2.0 * hw[b]),
                (s1 - s0) / (2.0 * hw[b]),
            )
    v, slope = piecewise_linear(t, ts, vs)
    return v, slope, 0.0


@njit(cache=True, inline="always")
def tow_point(t, speed_t, speed_v, speed_h, head_t, head_v, head_h, tp0, harm, out):
    """Tow-point kinematics at time ``t`` into ``out`` (layout TP_*).

    M translates with speed U(t) along heading psi(t) and turns at psi'(t) about Z (down); speed and heading are
    piecewise-linear schedules blended at their breakpoints (:func:`blended`, half-widths speed_h, head_h). The tow
    point sits at tp0 + sum of harmonics in M (harm rows: HARM_SIZE columns), each ramped in over its ramp time by
    :func:`smootherstep`. R-frame velocity and acceleration follow from the moving-frame formulas (paper Eqs. 3-5),
    omega = psi' Z: v = v_O + R(psi) (p' + omega x p), a = a_O + R(psi) (p'' + 2 omega x p' + omega x (omega x p)
    + omega' x p).
    """
    psi, psid, psidd = blended(t, head_t, head_v, head_h)
    u, ud, _ = blended(t, speed_t, speed_v, speed_h)
    p0, p1, p2 = tp0[0], tp0[1], tp0[2]
    pd0 = pd1 = pd2 = 0.0
    pdd0 = pdd1 = pdd2 = 0.0
    for k in range(harm.shape[0]):
        t0 = harm[k, HARM_START]
        if t >= t0:
            ax = int(harm[k, HARM_AXIS])
            a, om, ph, ramp = harm[k, HARM_AMP], harm[k, HARM_OMEGA], harm[k, HARM_PHASE], harm[k, HARM_RAMP]
            arg = om * (t - t0) + ph
            b, bd, bdd = a * math.sin(arg), a * om * math.cos(arg), -a * om * om * math.sin(arg)
            r, rd, rdd = 1.0, 0.0, 0.0
            if ramp > 0.0:
                r, rd, rdd = smootherstep((t - t0) / ramp)
                rd /= ramp
                rdd /= ramp * ramp
            d, dd, ddd = r * b, rd * b + r * bd, rdd * b + 2.0 * rd * bd + r * bdd
            if ax == 0:
                p0, pd0, pdd0 = p0 + d, pd0 + dd, pdd0 + ddd
            elif ax == 1:
                p1, pd1, pdd1 = p1 + d, pd1 + dd, pdd1 + ddd
            else:
                p2, pd2, pdd2 = p2 + d, pd2 + dd, pdd2 + ddd
    vm0 = pd0 - psid * p1
    vm1 = pd1 + psid * p0
    am0 = pdd0 - 2.0 * psid * pd1 - psid * psid * p0 - psidd * p1
    am1 = pdd1 + 2.0 * psid * pd0 - psid * psid * p1 + psidd * p0
    c, s = math.cos(psi), math.sin(psi)
    out[TP_PSI] = psi
    out[TP_PSIDOT] = psid
    out[TP_POS] = p0
    out[TP_POS + 1] = p1
    out[TP_POS + 2] = p2
    out[TP_VEL] = u * c + c * vm0 - s * vm1
    out[TP_VEL + 1] = u * s + s * vm0 + c * vm1
    out[TP_VEL + 2] = pd2
    out[TP_ACC] = ud * c - u * psid * s + c * am0 - s * am1
    out[TP_ACC + 1] = ud * s + u * psid * c + s * am0 + c * am1
    out[TP_ACC + 2] = pdd2
    out[TP_SPEED] = u


@inner
def _vessel_offsets(t, m, out, d0, d1, d2, v0, v1, v2, a0, a1, a2):
    """The extra tow-point displacement d, velocity v and acceleration a (M axes) with the vessel's motion in the
    sea from its RAOs (tocabs.core.vessel), ramped in, added (as given without RAOs); out: the tow point's record
    (TP_*) at t."""
    if m.rao.shape[0] == 0:
        return d0, d1, d2, v0, v1, v2, a0, a1, a2
    e = vessel_motion(t, out[TP_PSI], out[TP_PSIDOT], out[TP_SPEED], m.wave, m.sea, m.track, m.rao, m.rao_hdg,
                      m.rao_ref, m.tp0, m.rao_grid)  # fmt: skip
    r, rd, rdd = 1.0, 0.0, 0.0
    ramp = m.sea[SEA_RAMP]
    if ramp > 0.0 and t < ramp:
        r, rd, rdd = smootherstep(max(t, 0.0) / ramp)
        rd, rdd = rd / ramp, rdd / (ramp * ramp)
    return (d0 + r * e[0], d1 + r * e[1], d2 + r * e[2],
            v0 + r * e[3] + rd * e[0], v1 + r * e[4] + rd * e[1], v2 + r * e[5] + rd * e[2],
            a0 + (r * e[6] + 2.0 * rd * e[3] + rdd * e[0]), a1 + (r * e[7] + 2.0 * rd * e[4] + rdd * e[1]),
            a2 + (r * e[8] + 2.0 * rd * e[5] + rdd * e[2]))  # fmt: skip


def _as_given(*args):
    """:func:`vessel_offsets` without waves: the offsets d, v, a (its 4th to 12th arguments) as given."""
    return args[3:]


vessel_offsets = gated("waves", _vessel_offsets, off=_as_given)  # only for a model with waves


@entry
def frame_motion(t, m, dr, out):
    """Tow-point kinematics of the model m (tocabs.core.arrays.Arrays) at t with the drive's extra
    tow-point motion dr.tow (in M), the vessel's RAO motion (tocabs.core.vessel.vessel_motion) and extra
    speed dr.speed added, into out (layout TP_*)."""
    tow_point(t, m.speed_t, m.speed_v, m.speed_h, m.head_t, m.head_v, m.head_h, m.tp0, m.harm, out)
    psi, psid = out[TP_PSI], out[TP_PSIDOT]
    c, s = math.cos(psi), math.sin(psi)
    p0, p1 = out[TP_POS], out[TP_POS + 1]
    d0, d1, d2 = dr.tow[TOW_POS], dr.tow[TOW_POS + 1], dr.tow[TOW_POS + 2]
    v0, v1, v2 = dr.tow[TOW_VEL], dr.tow[TOW_VEL + 1], dr.tow[TOW_VEL + 2]
    a0, a1, a2 = dr.tow[TOW_ACC], dr.tow[TOW_ACC + 1], dr.tow[TOW_ACC + 2]
    du, dud = dr.speed[SPEED_VALUE], dr.speed[SPEED_RATE]
    d0, d1, d2, v0, v1, v2, a0, a1, a2 = vessel_offsets(t, m, out, d0, d1, d2, v0, v1, v2, a0, a1, a2)
    # the same moving-frame formulas as tow_point, for the extra displacement d (M axes)
    vm0 = v0 - psid * d1
    vm1 = v1 + psid * d0
    am0 = a0 - 2.0 * psid * v1 - psid * psid * d0
    am1 = a1 + 2.0 * psid * v0 - psid * psid * d1
    out[TP_POS] = p0 + d0
    out[TP_POS + 1] = p1 + d1
    out[TP_POS + 2] += d2
    out[TP_VEL] += du * c + c * vm0 - s * vm1
    out[TP_VEL + 1] += du * s + s * vm0 + c * vm1
    out[TP_VEL + 2] += v2
    out[TP_ACC] += dud * c - du * psid * s + c * am0 - s * am1
    out[TP_ACC + 1] += dud * s + du * psid * c + s * am0 + c * am1
    out[TP_ACC + 2] += a2
    out[TP_SPEED] += du


@njit(cache=True)
def current_at(z, current, out):
    """Fluid velocity in R at depth ``z`` into ``out`` (3,); rows of current: z, vx, vy, vz."""
    n = current.shape[0]
    if n == 0:
        out[0] = out[1] = out[2] = 0.0
        return
    if z <= current[0, 0] or n == 1:
        out[0], out[1], out[2] = current[0, 1], current[0, 2], current[0, 3]
        return
    if z >= current[n - 1, 0]:
        out[0], out[1], out[2] = current[n - 1, 1], current[n - 1, 2], current[n - 1, 3]
        return
    k = 0
    while current[k + 1, 0] < z:
        k += 1
    f = (z - current[k, 0]) / (current[k + 1, 0] - current[k, 0])
    for i in range(3):
        out[i] = current[k, i + 1] + f * (current[k + 1, i + 1] - current[k, i + 1])
