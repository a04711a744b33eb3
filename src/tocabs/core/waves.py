"""The sea state in the kernels: linear wave kinematics at the cable's links and the bodies (compiled).

Each component (layout WV_*) of amplitude a, frequency w, wavenumber k, phase phi, travelling towards
(cos b, sin b) in R has the phase theta = k (X cos b + Y sin b) - w t + phi at the horizontal position
(X, Y) in R, and at depth d = z - z_mean below the mean surface (held at d = 0 above it: constant
extrapolation) the Airy kinematics of tocabs.sea.kinematics: elevation a cos(theta), horizontal velocity
a w f_h cos(theta), upward velocity a w f_v sin(theta), accelerations their time derivatives, with
f_h = cosh(k (h - d)) / sinh(k h), f_v = sinh(k (h - d)) / sinh(k h) (water depth h), e^{-k d} in deep water.

A point's horizontal position in R is the ship's track (M's origin, :func:`track_at`) plus the tow point in M
turned by the heading plus the point's position relative to the tow point, so no kilometres of track enter
the state. The kinematics are evaluated at a grid of times (spacing SEA_INTERVAL) at each point's position
predicted along its velocity, with their rates along that path, and interpolated in between by cubic
Hermite polynomials: one evaluation of the M x P field per grid time instead of per right-hand side (a ring
of the last SEA_RING grid times is kept, so evaluations that go back within it evaluate nothing).
The ramp r(t / SEA_RAMP) multiplies elevation and velocity; the acceleration is that of the ramped field,
r a + r' u. Components whose depth factor at a point is below DECAY are skipped (the rest are deeper still).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from tocabs.core.compiling import gated, inner
from tocabs.core.layout import (
    LP_AREA,
    RB_ATTACH,
    SC_RATE,
    SEA_DEPTH,
    SEA_INTERVAL,
    SEA_RAMP,
    SEA_RING,
    SEA_TRACK_DT,
    SEA_Z,
    SN_ACC,
    SN_ETA,
    SN_SIZE,
    SN_VEL,
    ST_EVALS,
    ST_T0,
    TP_POS,
    TP_PSI,
    TRK_POS,
    TRK_VEL,
    WV_AMP,
    WV_C,
    WV_COS,
    WV_E2,
    WV_K,
    WV_OMEGA,
    WV_PHASE,
    WV_SIN,
    WV_SIZE,
)
from tocabs.core.motion import blended, smootherstep
from tocabs.core.vessel import VESSEL_COLUMNS, _hermite, track_at, vessel_exact
from tocabs.sea.kinematics import wavenumber

DECAY = 1e-6  # depth factor below which a component (and every shorter one) is left out at a point


@njit(cache=True)
def ship_track(dt, count, speed_t, speed_v, speed_h, head_t, head_v, head_h, out):
    """M's origin in R on the grid t = i dt, i < count, from (0, 0) at t = 0, into out (count, TRK_SIZE).

    The track is the integral of U(t) (cos psi(t), sin psi(t)) of the blended schedules, by Simpson's rule
    on 16 sub-intervals of each grid interval (the integrand is smooth between blend-window ends).
    """
    sub = 16
    x = y = 0.0
    for i in range(count):
        t = i * dt
        u = blended(t, speed_t, speed_v, speed_h)[0]
        psi = blended(t, head_t, head_v, head_h)[0]
        out[i, TRK_POS], out[i, TRK_POS + 1] = x, y
        out[i, TRK_VEL], out[i, TRK_VEL + 1] = u * math.cos(psi), u * math.sin(psi)
        h = dt / sub
        for s in range(sub):
            ta = t + s * h
            sx = sy = 0.0
            for wq, tq in ((1.0, ta), (4.0, ta + 0.5 * h), (1.0, ta + h)):
                uq = blended(tq, speed_t, speed_v, speed_h)[0]
                pq = blended(tq, head_t, head_v, head_h)[0]
                sx += wq * uq * math.cos(pq)
                sy += wq * uq * math.sin(pq)
            x += h / 6.0 * sx
            y += h / 6.0 * sy


@njit(cache=True)
def wave_field(wave, z_mean, depth, tau, x, y, z, vx, vy, vz, out):
    """Kinematics at time tau of the point at (x, y) in R, depth z, moving at (vx, vy, vz), into out (SC_SIZE,).

    out[:SN_SIZE]: elevation, velocity (3), acceleration (3) in R (Z down); out[SC_RATE:]: their rates along
    the point's path, d/dt = partial/partial t + v . grad. depth: water depth below the mean surface (0: deep).
    """
    out[:] = 0.0
    d = z - z_mean
    moving = d > 0.0  # above the mean surface the kinematics are held at d = 0: no vertical gradient
    if d < 0.0:
        d = 0.0
    if depth > 0.0 and d > depth:
        d = depth
    count = wave.shape[0]
    if d > 0.0:  # components in increasing k: those with e^{-k d} < DECAY and all after are left out
        count = np.searchsorted(wave[:, WV_K], -math.log(DECAY) / d)
    for i in range(count):
        k = wave[i, WV_K]
        ea = math.exp(-k * d)
        eb = wave[i, WV_E2] / ea
        fh = (ea + eb) * wave[i, WV_C]
        fv = (ea - eb) * wave[i, WV_C]
        a, w = wave[i, WV_AMP], wave[i, WV_OMEGA]
        cb, sb = wave[i, WV_COS], wave[i, WV_SIN]
        th = k * (x * cb + y * sb) - w * tau + wave[i, WV_PHASE]
        c, s = math.cos(th), math.sin(th)
        thd = k * (vx * cb + vy * sb) - w
        fhd = fvd = 0.0
        if moving:
            fhd, fvd = -k * fv * vz, -k * fh * vz
        aw = a * w
        aww = aw * w
        uh = aw * fh * c
        uhd = aw * (fhd * c - fh * s * thd)
        up = aw * fv * s
        upd = aw * (fvd * s + fv * c * thd)
        ah = aww * fh * s
        ahd = aww * (fhd * s + fh * c * thd)
        ap = -aww * fv * c
        apd = -aww * (fvd * c - fv * s * thd)
        out[SN_ETA] += a * c
        out[SN_VEL] += uh * cb
        out[SN_VEL + 1] += uh * sb
        out[SN_VEL + 2] -= up
        out[SN_ACC] += ah * cb
        out[SN_ACC + 1] += ah * sb
        out[SN_ACC + 2] -= ap
        out[SC_RATE + SN_ETA] -= a * s * thd
        out[SC_RATE + SN_VEL] += uhd * cb
        out[SC_RATE + SN_VEL + 1] += uhd * sb
        out[SC_RATE + SN_VEL + 2] -= upd
        out[SC_RATE + SN_ACC] += ahd * cb
        out[SC_RATE + SN_ACC + 1] += ahd * sb
        out[SC_RATE + SN_ACC + 2] -= apd


@njit(cache=True)
def _points(t, y, lay_q, up, node_body, n_point, rb_node, rb_vec, track, sea, tp, pos, vel, pts):
    """Positions (x, y in R; z depth) and velocities in R of the kinematics points into pts (P, 6): link
    midpoints, point bodies (their nodes), rigid-body mass centres (from the joint and the quaternion in y)."""
    n = up.shape[0]
    psi = tp[TP_PSI]
    c, s = math.cos(psi), math.sin(psi)
    ox, oy = track_at(t, track, sea[SEA_TRACK_DT])
    p0, p1 = tp[TP_POS], tp[TP_POS + 1]
    ox += c * p0 - s * p1
    oy += s * p0 + c * p1
    zoff = tp[TP_POS + 2]
    for j in range(n):
        a, b = up[j], j + 1
        for i in range(3):
            pts[j, i] = 0.5 * (pos[a, i] + pos[b, i])
            pts[j, 3 + i] = 0.5 * (vel[a, i] + vel[b, i])
    for node in range(n + 1):
        k = node_body[node]
        if k >= 0:
            for i in range(3):
                pts[n + k, i] = pos[node, i]
                pts[n + k, 3 + i] = vel[node, i]
    row = n + n_point
    for r in range(rb_node.shape[0]):
        b = rb_node[r]
        kq = lay_q + 4 * r
        qn = 1.0 / math.sqrt(y[kq] ** 2 + y[kq + 1] ** 2 + y[kq + 2] ** 2 + y[kq + 3] ** 2)
        q0, q1, q2, q3 = y[kq] * qn, y[kq + 1] * qn, y[kq + 2] * qn, y[kq + 3] * qn
        ax, ay, az = rb_vec[r, RB_ATTACH, 0], rb_vec[r, RB_ATTACH, 1], rb_vec[r, RB_ATTACH, 2]
        # mass centre = joint - R attachment (R the body -> R rotation of the quaternion)
        pts[row + r, 0] = pos[b, 0] - ((1 - 2 * (q2 * q2 + q3 * q3)) * ax + 2 * (q1 * q2 - q0 * q3) * ay
                                       + 2 * (q1 * q3 + q0 * q2) * az)  # fmt: skip
        pts[row + r, 1] = pos[b, 1] - (2 * (q1 * q2 + q0 * q3) * ax + (1 - 2 * (q1 * q1 + q3 * q3)) * ay
                                       + 2 * (q2 * q3 - q0 * q1) * az)  # fmt: skip
        pts[row + r, 2] = pos[b, 2] - (2 * (q1 * q3 - q0 * q2) * ax + 2 * (q2 * q3 + q0 * q1) * ay
                                       + (1 - 2 * (q1 * q1 + q2 * q2)) * az)  # fmt: skip
        for i in range(3):
            pts[row + r, 3 + i] = vel[b, i]
    for p in range(pts.shape[0]):
        pts[p, 0] += ox
        pts[p, 1] += oy
        pts[p, 2] += zoff


@njit(cache=True)
def _evaluate_node(t, tau, wave, sea, pts, node, stats):
    """The field at grid time tau, at each point's position predicted from t along its velocity, into node."""
    dt = tau - t
    for p in range(pts.shape[0]):
        vx, vy, vz = pts[p, 3], pts[p, 4], pts[p, 5]
        wave_field(wave, sea[SEA_Z], sea[SEA_DEPTH], tau, pts[p, 0] + vx * dt, pts[p, 1] + vy * dt,
                   pts[p, 2] + vz * dt, vx, vy, vz, node[p])  # fmt: skip
    stats[ST_EVALS] += 1.0


@njit(cache=True)
def _sea_now(t, wave, sea, pts, nodes, stats, now):
    """The sea at the points at t into now (P, SN_SIZE): exact (SEA_INTERVAL = 0) or interpolated between the
    grid times i h and (i + 1) h around t, kept in the ring nodes (SEA_RING, P, SC_SIZE) at slots i and i + 1
    modulo SEA_RING (stats[ST_T0 + slot]: the grid time a slot holds), each evaluated when first needed; ramp
    applied."""
    h = sea[SEA_INTERVAL]
    npts = now.shape[0]
    if h == 0.0:
        _evaluate_node(t, t, wave, sea, pts, nodes[0], stats)
        for p in range(npts):
            for i in range(SN_SIZE):
                now[p, i] = nodes[0, p, i]
    else:
        i0 = math.floor(t / h)
        t0 = i0 * h
        s0 = int(i0) % SEA_RING
        s1 = (s0 + 1) % SEA_RING
        for slot, tau in ((s0, t0), (s1, (i0 + 1) * h)):
            if stats[ST_T0 + slot] != tau:
                _evaluate_node(t, tau, wave, sea, pts, nodes[slot], stats)
                stats[ST_T0 + slot] = tau
        h00, h10, h01, h11 = _hermite((t - t0) / h)
        n0, n1 = nodes[s0], nodes[s1]
        for p in range(npts):
            for i in range(SN_SIZE):
                now[p, i] = (h00 * n0[p, i] + h10 * h * n0[p, SC_RATE + i] + h01 * n1[p, i]
                             + h11 * h * n1[p, SC_RATE + i])  # fmt: skip
    ramp = sea[SEA_RAMP]
    if ramp > 0.0 and t < ramp:
        r, rd, _ = smootherstep(max(t, 0.0) / ramp)
        rd /= ramp
        for p in range(npts):
            for i in range(3):
                now[p, SN_ACC + i] = r * now[p, SN_ACC + i] + rd * now[p, SN_VEL + i]
                now[p, SN_VEL + i] *= r
            now[p, SN_ETA] *= r


@inner
def _sea_state(t, y, m, wk):
    """The sea at every kinematics point at time t into wk.sea_now (P, SN_SIZE) (layout SN_*, ramp applied).

    Needs wk.pos, wk.vel and wk.tp of this evaluation. With SEA_INTERVAL = h > 0 the grid times are kept in the
    ring wk.sea_node / wk.sea_t (the last SEA_RING of them, by grid index): each is evaluated once, when first
    needed, and reused by later evaluations at earlier or later times (outputs inside a step, stages, the
    steps after a rejection).
    """
    _points(t, y, m.lay.q, m.up, m.node_body, m.body_props.shape[0], m.rb_node, m.rb_vec, m.track, m.sea, wk.tp,
            wk.pos, wk.vel, wk.sea_pts)  # fmt: skip
    _sea_now(t, m.wave, m.sea, wk.sea_pts, wk.sea_node, wk.sea_t, wk.sea_now)


sea_state = gated("waves", _sea_state)  # compiled only for a model with waves


@njit(cache=True, inline="always")
def link_inertia(rho, link_props, j, l0, can, ux, uy, uz, sea, row):
    """Froude-Krylov and added-mass force (3 floats, N) of the wave acceleration on link j of unstretched length
    l0 in fluid of density rho: rho A l0 (1 + can) a_n, a_n the part of the water's acceleration normal to u."""
    ax, ay, az = sea[row, SN_ACC], sea[row, SN_ACC + 1], sea[row, SN_ACC + 2]
    at = ax * ux + ay * uy + az * uz
    f = rho * link_props[j, LP_AREA] * l0 * (1.0 + can)
    return f * (ax - at * ux), f * (ay - at * uy), f * (az - at * uz)


def wave_arrays(components, depth: float | None, gravity: float) -> np.ndarray:
    """Packed components (M, WV_SIZE), in increasing frequency, of tocabs.sea.WaveComponents in water of
    ``depth`` m below the mean surface (None: deep)."""
    order = np.argsort(components.omega, kind="stable")
    w = components.omega[order]
    k = wavenumber(w, math.inf if depth is None else depth, gravity)
    out = np.zeros((len(w), WV_SIZE))
    out[:, WV_AMP] = components.amplitude[order]
    out[:, WV_OMEGA] = w
    out[:, WV_K] = k
    out[:, WV_PHASE] = components.phase[order]
    out[:, WV_COS] = np.cos(components.direction[order])
    out[:, WV_SIN] = np.sin(components.direction[order])
    e2 = np.zeros_like(k) if depth is None else np.exp(-2.0 * k * depth)
    out[:, WV_E2] = e2
    out[:, WV_C] = 1.0 if depth is None else 1.0 / -np.expm1(-2.0 * k * depth)
    return out


@njit(cache=True)
def vessel_grid(h, speed_t, speed_v, speed_h, head_t, head_v, head_h, wave, sea, track, rao, rao_hdg, ref, tp0, out):
    """The tow point's RAO motion (tocabs.core.vessel.vessel_exact, unramped) at t = i h into the rows of out
    (G, VESSEL_COLUMNS), with the blended speed and heading schedules at each t (as tocabs.core.motion.tow_point)."""
    for i in range(out.shape[0]):
        t = i * h
        psi, psid, _ = blended(t, head_t, head_v, head_h)
        u = blended(t, speed_t, speed_v, speed_h)[0]
        e = vessel_exact(t, psi, psid, u, wave, sea, track, rao, rao_hdg, ref, tp0)
        for q in range(VESSEL_COLUMNS):
            out[i, q] = e[q]
