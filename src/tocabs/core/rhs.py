"""The right-hand side of the equations of motion, and output sampling (compiled).

State y (layout :mod:`tocabs.core.layout`): link unit vectors u and their rates w = u', rigid-body
quaternions and angular velocities, variable link lengths; link components in R, positions relative
to the tow point. With node
accelerations a from Newton's law and the tensions and joint forces of :mod:`tocabs.core.tension`,
each link direction obeys the coordinate-free form of paper Eq. 6:
    u'' = (a_b - a_a - l'' u - 2 l' u') / l,
which has no singular orientation (the paper's link angles do, along +-Y of M). With cable added mass
the node masses are 3x3 matrices (tocabs.core.added_mass); without it the scalar path runs unchanged.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

from tocabs.core import contact
from tocabs.core.added_mass import added_mass_accelerations, added_mass_rows
from tocabs.core.bodies import body_accelerations, body_forces_inner, body_joint_rows
from tocabs.core.compiling import entry, gated, inner
from tocabs.core.layout import (
    RB_OUT,
    RB_OUT_EULER,
    RB_OUT_FORCE,
    RB_OUT_OMEGA,
    RB_OUT_POS,
    RB_OUT_VEL,
    SHIP_HEADING,
    SHIP_SIZE,
    SHIP_SPEED,
    TP_ACC,
    TP_POS,
    TP_PSI,
    TP_SPEED,
    TP_VEL,
)
from tocabs.core.loads import node_loads
from tocabs.core.motion import frame_motion
from tocabs.core.payout import payout_rates
from tocabs.core.slack import free_lengths, release, stretch_rates
from tocabs.core.tension import assemble, factor_solve
from tocabs.core.waves import sea_state

Outputs = namedtuple("Outputs", "pos vel ten len tow body defl ship bed")
Outputs.__doc__ = (
    "Sampled outputs, K rows (one per output time): pos, vel (K, N+1, 3) node positions and velocities in M "
    "(velocity in R, components on M's axes), ten, len (K, N) link tensions and lengths, tow (K, 3) force of the "
    "cable on the tow point in M, body (K, R, RB_OUT) rigid-body records, defl (K, S) surface deflections, "
    "ship (K, SHIP_SIZE) heading and speed (tocabs.core.layout), bed (K, N+1, 5) per node the seabed's normal "
    "force N, its friction x, y N in M, the penetration below the seabed m and the friction's z N "
    "(tocabs.core.contact)."
)

contact_loads = gated("contact", contact.contact_loads)  # seabed and anchors: compiled only for a model with them


def make_outputs(rows: int, n_links: int, n_rigid: int = 0, n_surfaces: int = 0, fill: float = 0.0) -> Outputs:
    """Output arrays of ``rows`` rows for a tree of ``n_links`` links, filled with ``fill``."""
    n = n_links
    return Outputs(
        pos=np.full((rows, n + 1, 3), fill), vel=np.full((rows, n + 1, 3), fill), ten=np.full((rows, n), fill),
        len=np.full((rows, n), fill), tow=np.full((rows, 3), fill), body=np.full((rows, n_rigid, RB_OUT), fill),
        defl=np.full((rows, n_surfaces), fill), ship=np.full((rows, SHIP_SIZE), fill),
        bed=np.full((rows, n + 1, 5), fill),
    )  # fmt: skip


@njit(cache=True, inline="always")
def kinematics(up, length, lrate, u, w, vel_tow, pos, vel):
    """Node positions relative to the tow point and node velocities in R (paper Eqs. 1-4), (N+1, 3)."""
    pos[0, :] = 0.0
    vel[0, 0], vel[0, 1], vel[0, 2] = vel_tow[0], vel_tow[1], vel_tow[2]
    for j in range(up.shape[0]):
        a = up[j]
        b = j + 1
        lj, ld = length[j], lrate[j]
        for i in range(3):
            pos[b, i] = pos[a, i] + lj * u[j, i]
            vel[b, i] = vel[a, i] + ld * u[j, i] + lj * w[j, i]


@entry(shared=True)
def evaluate(t, y, dydt, m, dr, wk):
    """dy/dt at time t into dydt (model m, drive dr, work wk: tocabs.core.arrays); leaves tensions and
    joint forces in wk.t, node accelerations in wk.acc, link lengths and their rates in wk.length etc."""
    lay = m.lay
    n = lay.n_links
    # evaluate on the constraint manifold: unit directions, rates normal to them, unit quaternions, so
    # that departures from it (removed by the projection after each step) neither grow nor stiffen
    u = wk.un
    w = wk.wn
    for j in range(n):
        k = lay.u + 3 * j
        kw = lay.w + 3 * j
        inv = 1.0 / math.sqrt(y[k] ** 2 + y[k + 1] ** 2 + y[k + 2] ** 2)
        u0, u1, u2 = y[k] * inv, y[k + 1] * inv, y[k + 2] * inv
        d = u0 * y[kw] + u1 * y[kw + 1] + u2 * y[kw + 2]
        u[j, 0], u[j, 1], u[j, 2] = u0, u1, u2
        w[j, 0], w[j, 1], w[j, 2] = y[kw] - d * u0, y[kw + 1] - d * u1, y[kw + 2] - d * u2
    nv = lay.n_variable
    if nv > 0:
        lv = y[lay.length : lay.length + nv]
        payout_rates(t, lv, m.pay_t, m.pay_v, m.pay_lim, wk.pay_rate, wk.pay_acc)
        for i in range(nv):
            j = m.pay_idx[i]
            wk.length[j] = lv[i]
            wk.lrate[j] = wk.pay_rate[i]
            wk.lacc[j] = wk.pay_acc[i]
            dydt[lay.length + i] = wk.pay_rate[i]
    any_free = lay.n_slack > 0 and free_lengths(y, m, wk)
    frame_motion(t, m, dr, wk.tp)
    kinematics(m.up, wk.length, wk.lrate, u, w, wk.tp[TP_VEL : TP_VEL + 3], wk.pos, wk.vel)
    if m.wave.shape[0] > 0:
        sea_state(t, y, m, wk)  # wave kinematics at the links and bodies (tocabs.core.waves)
    node_loads(m.up, wk.length, wk.stretch, m.link_props, m.node_body, m.body_props, m.env, m.current,
               wk.tp[TP_POS + 2], wk.pos, wk.vel, u, wk.q, wk.mass, wk.mass_g, wk.scratch, wk.sea_now)  # fmt: skip
    contact_loads(t, m, wk, u)  # seabed and anchors (tocabs.core.contact)
    acc_tow = wk.tp[TP_ACC : TP_ACC + 3]
    added = m.am_node.shape[0] > 0
    if added:  # 3x3 node masses with the cable's added mass (tocabs.core.added_mass)
        added_mass_rows(m, wk, u, w, acc_tow)
    else:
        assemble(m.up, wk.length, wk.lacc, u, w, wk.q, wk.mass, acc_tow, m.pos_parent, m.sib, wk.diag, wk.val, wk.rhs)
    if m.rb_node.shape[0] > 0:
        body_forces_inner(t, m, dr, wk, y)
        body_joint_rows(m, wk, y, u, wk.diag, wk.val, wk.rhs)
    if any_free:
        release(y, m, wk)
    factor_solve(m.row_ptr, m.row_idx, m.upd_ptr, m.upd, wk.diag, wk.val, wk.rhs, wk.t)
    acc = wk.acc
    ten = wk.t
    for b in range(1, n + 1):  # Newton's law for each lumped mass (paper Eqs. 10-16)
        j = b - 1
        for i in range(3):
            acc[b, i] = wk.q[b, i] - ten[j] * u[j, i]
    for j in range(n):
        a = m.up[j]
        if a > 0:
            for i in range(3):
                acc[a, i] += ten[j] * u[j, i]
    if m.rb_node.shape[0] > 0:
        body_accelerations(m, wk, y, dydt, ten)
    acc[0, 0], acc[0, 1], acc[0, 2] = acc_tow[0], acc_tow[1], acc_tow[2]
    if added:
        added_mass_accelerations(m, wk, acc)
    else:
        for b in range(1, n + 1):
            mu = 1.0 / wk.mass[b]
            for i in range(3):
                acc[b, i] *= mu
    if lay.n_slack > 0:
        stretch_rates(m, wk, w, dydt)
    du = dydt[lay.u : lay.w].reshape((n, 3))
    dw = dydt[lay.w : lay.q].reshape((n, 3))
    for j in range(n):
        a = m.up[j]
        b = j + 1
        inv = 1.0 / wk.length[j]
        for i in range(3):
            du[j, i] = w[j, i]
            dw[j, i] = (acc[b, i] - acc[a, i] - wk.lacc[j] * u[j, i] - 2.0 * wk.lrate[j] * w[j, i]) * inv


@inner
def sample_inner(t, y, dydt, m, dr, wk, out, i):
    """Outputs at time t into row i of out (:data:`Outputs`); dydt receives the derivative.

    The tow-point force is what the cable exerts on the ship: the tensions of the links leaving the
    tow point plus the half-link loads lumped there, less the inertia of that lumped mass. This is
    the quantity that converges as 1/N^2 to the continuous cable's top tension (Pode, 1951); the top
    link's own tension converges only as 1/N.
    Body angles: z-y-x yaw, pitch, roll of the body axes relative to M (the paper's Eqs. 7-9 angles).
    """
    evaluate(t, y, dydt, m, dr, wk)
    record_inner(y, m, wk, out, i)


@inner
def record_inner(y, m, wk, out, i):
    """The outputs of :func:`sample_inner` into row i of out from the evaluation of y that wk holds."""
    n = m.lay.n_links
    u = wk.un
    psi = wk.tp[TP_PSI]
    c, s = math.cos(psi), math.sin(psi)
    p0, p1, p2 = wk.tp[TP_POS], wk.tp[TP_POS + 1], wk.tp[TP_POS + 2]
    pos, vel = out.pos[i], out.vel[i]
    for k in range(n + 1):
        x, yy = wk.pos[k, 0], wk.pos[k, 1]
        pos[k, 0] = p0 + c * x + s * yy
        pos[k, 1] = p1 - s * x + c * yy
        pos[k, 2] = p2 + wk.pos[k, 2]
        vx, vy = wk.vel[k, 0], wk.vel[k, 1]
        vel[k, 0] = c * vx + s * vy
        vel[k, 1] = -s * vx + c * vy
        vel[k, 2] = wk.vel[k, 2]
        fx, fy = wk.bed[k, 1], wk.bed[k, 2]
        out.bed[i, k, 0] = wk.bed[k, 0]
        out.bed[i, k, 1] = c * fx + s * fy
        out.bed[i, k, 2] = -s * fx + c * fy
        out.bed[i, k, 3] = wk.bed[k, 3]
        out.bed[i, k, 4] = wk.bed[k, 4]
    out.ship[i, SHIP_HEADING] = psi
    out.ship[i, SHIP_SPEED] = wk.tp[TP_SPEED]
    f0 = wk.q[0, 0] - wk.mass[0] * wk.acc[0, 0]
    f1 = wk.q[0, 1] - wk.mass[0] * wk.acc[0, 1]
    f2 = wk.q[0, 2] - wk.mass[0] * wk.acc[0, 2]
    if m.am_node.shape[0] > 0:  # the added mass lumped at the tow point moves with it
        a0, a1, a2 = wk.acc[0, 0], wk.acc[0, 1], wk.acc[0, 2]
        s0 = wk.madd[0]
        f0 -= s0[0] * a0 + s0[3] * a1 + s0[4] * a2
        f1 -= s0[3] * a0 + s0[1] * a1 + s0[5] * a2
        f2 -= s0[4] * a0 + s0[5] * a1 + s0[2] * a2
    for j in range(n):
        out.ten[i, j] = wk.t[j]
        out.len[i, j] = wk.length[j]
        if m.up[j] == 0:
            f0 += wk.t[j] * u[j, 0]
            f1 += wk.t[j] * u[j, 1]
            f2 += wk.t[j] * u[j, 2]
    out.tow[i, 0] = c * f0 + s * f1
    out.tow[i, 1] = -s * f0 + c * f1
    out.tow[i, 2] = f2
    for r in range(m.rb_node.shape[0]):
        b = m.rb_node[r]  # the hull's seabed contact adds to its node's record (tocabs.core.contact)
        fx, fy = wk.rb_bed[r, 1], wk.rb_bed[r, 2]
        out.bed[i, b, 0] += wk.rb_bed[r, 0]
        out.bed[i, b, 1] += c * fx + s * fy
        out.bed[i, b, 2] += -s * fx + c * fy
        out.bed[i, b, 4] += wk.rb_bed[r, 3]
        rec = out.body[i, r]
        x, yy = wk.rb_cg[r, 0], wk.rb_cg[r, 1]
        rec[RB_OUT_POS] = p0 + c * x + s * yy
        rec[RB_OUT_POS + 1] = p1 - s * x + c * yy
        rec[RB_OUT_POS + 2] = p2 + wk.rb_cg[r, 2]
        rot = wk.rb_rot[r]  # body -> M: Rz(psi)^T R
        r00 = c * rot[0, 0] + s * rot[1, 0]
        r10 = -s * rot[0, 0] + c * rot[1, 0]
        r20, r21, r22 = rot[2, 0], rot[2, 1], rot[2, 2]
        rec[RB_OUT_EULER] = math.atan2(r10, r00)
        rec[RB_OUT_EULER + 1] = math.asin(min(1.0, max(-1.0, -r20)))
        rec[RB_OUT_EULER + 2] = math.atan2(r21, r22)
        for k in range(3):
            rec[RB_OUT_VEL + k] = wk.rb_vr[r, k]
            rec[RB_OUT_OMEGA + k] = y[m.lay.omega + 3 * r + k]
            rec[RB_OUT_FORCE + k] = wk.rb_fb[r, k]
    for k in range(wk.srf_defl.shape[0]):
        out.defl[i, k] = wk.srf_defl[k]


@entry
def sample(t, y, dydt, m, dr, wk, out, i):
    """:func:`sample_inner` called from Python (kernels call sample_inner, which has no Python entry)."""
    sample_inner(t, y, dydt, m, dr, wk, out, i)
