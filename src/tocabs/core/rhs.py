"""The right-hand side of the equations of motion, and output sampling (compiled).

State y: link unit vectors u (N, 3), their rates w = u' (N, 3), then per rigid body the attitude
quaternion (R, 4) and the body-axes angular velocity (R, 3), then the lengths of the K variable
(pay-out) links; link components in R, positions relative to the tow point. With node
accelerations a from Newton's law and the tensions and joint forces of :mod:`tocabs.core.tension`,
each link direction obeys the coordinate-free form of paper Eq. 6:
    u'' = (a_b - a_a - l'' u - 2 l' u') / l,
which has no singular orientation (the paper's link angles do, along +-Y of M).
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

from tocabs.core.bodies import body_accelerations, body_forces, body_joint_rows
from tocabs.core.loads import node_loads
from tocabs.core.motion import TP_ACC, TP_POS, TP_PSI, TP_SIZE, TP_VEL, tow_point
from tocabs.core.payout import payout_rates
from tocabs.core.tension import assemble, factor_solve

ARRAY_FIELDS = (
    "up length lrate lacc link_props child_ptr child_idx node_body body_props env current speed_t speed_v speed_h "
    "head_t head_v head_h tp0 harm row_ptr row_idx pos_parent sib upd_ptr upd rb_node rb_pos rb_scal rb_vec "
    "rb_inertia rb_ma rb_minv rb_w hyd_ptr hyd_idx hyd_c srf_ptr srf defl_ptr defl_t defl_v srf_cmd pay_idx pay_t "
    "pay_v pay_lim"
)
Arrays = namedtuple("Arrays", ARRAY_FIELDS)
Arrays.__doc__ = "Model arrays for the kernels (built by tocabs.core.arrays.build_arrays)."

WORK_FIELDS = (
    "pos vel q mass mass_g acc diag val rhs t tp scratch un wn rb_rot rb_cg rb_vg rb_vr rb_f0 rb_pa rb_nudot rb_k "
    "rb_fb rb_medium srf_defl pay_rate pay_acc"
)
Work = namedtuple("Work", WORK_FIELDS)
Work.__doc__ = "Scratch of one right-hand-side evaluation; ``t`` holds tensions (N) then joint forces (3R)."

# per-rigid-body output record: mass centre in M (3), yaw pitch roll rel. M (3, rad), velocity rel.
# fluid in body axes (3), angular velocity in body axes (3), force of the cable on the body (3, body axes)
RB_OUT = 15


def make_work(n_links: int, nnz: int, n_rigid: int = 0, n_surfaces: int = 0, n_variable: int = 0) -> Work:
    """Scratch arrays for ``n_links`` links, ``nnz`` pattern entries, rigid bodies, surfaces, variable links."""
    nn = n_links + 1
    nu = n_links + 3 * n_rigid
    return Work(
        pos=np.zeros((nn, 3)), vel=np.zeros((nn, 3)), q=np.zeros((nn, 3)), mass=np.zeros(nn), mass_g=np.zeros(nn),
        acc=np.zeros((nn, 3)), diag=np.zeros(nu), val=np.zeros(max(nnz, 1)), rhs=np.zeros(nu), t=np.zeros(nu),
        tp=np.zeros(TP_SIZE), scratch=np.zeros(9), un=np.zeros((n_links, 3)), wn=np.zeros((n_links, 3)),
        rb_rot=np.zeros((n_rigid, 3, 3)), rb_cg=np.zeros((n_rigid, 3)),
        rb_vg=np.zeros((n_rigid, 3)), rb_vr=np.zeros((n_rigid, 3)), rb_f0=np.zeros((n_rigid, 6)),
        rb_pa=np.zeros((n_rigid, 6)), rb_nudot=np.zeros((n_rigid, 6)), rb_k=np.zeros((n_rigid, 3, 3)),
        rb_fb=np.zeros((n_rigid, 3)), rb_medium=np.zeros(n_rigid, dtype=np.int64), srf_defl=np.zeros(n_surfaces),
        pay_rate=np.zeros(n_variable), pay_acc=np.zeros(n_variable),
    )  # fmt: skip


@njit(cache=True, inline="always")
def kinematics(up, length, lrate, u, w, vel_tow, pos, vel):
    """Node positions relative to the tow point and node velocities in R (paper Eqs. 1-4), (N+1, 3)."""
    pos[0, :] = 0.0
    vel[0, :] = vel_tow
    for j in range(up.shape[0]):
        a = up[j]
        b = j + 1
        lj, ld = length[j], lrate[j]
        for i in range(3):
            pos[b, i] = pos[a, i] + lj * u[j, i]
            vel[b, i] = vel[a, i] + ld * u[j, i] + lj * w[j, i]


@njit(cache=True)
def evaluate(t, y, dydt, m, wk):
    """dy/dt at time t into dydt; leaves tensions and joint forces in wk.t, node accelerations in wk.acc."""
    n = m.up.shape[0]
    # evaluate on the constraint manifold: unit directions, rates normal to them, unit quaternions, so
    # that departures from it (removed by the projection after each step) neither grow nor stiffen
    u = wk.un
    w = wk.wn
    for j in range(n):
        k = 3 * j
        kw = 3 * n + k
        inv = 1.0 / math.sqrt(y[k] ** 2 + y[k + 1] ** 2 + y[k + 2] ** 2)
        u0, u1, u2 = y[k] * inv, y[k + 1] * inv, y[k + 2] * inv
        d = u0 * y[kw] + u1 * y[kw + 1] + u2 * y[kw + 2]
        u[j, 0], u[j, 1], u[j, 2] = u0, u1, u2
        w[j, 0], w[j, 1], w[j, 2] = y[kw] - d * u0, y[kw + 1] - d * u1, y[kw + 2] - d * u2
    nv = m.pay_idx.shape[0]
    if nv > 0:
        base = 6 * n + 7 * m.rb_node.shape[0]
        lv = y[base : base + nv]
        payout_rates(t, lv, m.pay_t, m.pay_v, m.pay_lim, wk.pay_rate, wk.pay_acc)
        for i in range(nv):
            j = m.pay_idx[i]
            m.length[j] = lv[i]
            m.lrate[j] = wk.pay_rate[i]
            m.lacc[j] = wk.pay_acc[i]
            dydt[base + i] = wk.pay_rate[i]
    tow_point(t, m.speed_t, m.speed_v, m.speed_h, m.head_t, m.head_v, m.head_h, m.tp0, m.harm, wk.tp)
    kinematics(m.up, m.length, m.lrate, u, w, wk.tp[TP_VEL : TP_VEL + 3], wk.pos, wk.vel)
    node_loads(m.up, m.length, m.link_props, m.node_body, m.body_props, m.env, m.current, wk.tp[TP_POS + 2],
               wk.pos, wk.vel, u, wk.q, wk.mass, wk.mass_g, wk.scratch)  # fmt: skip
    acc_tow = wk.tp[TP_ACC : TP_ACC + 3]
    assemble(m.up, m.length, m.lacc, u, w, wk.q, wk.mass, acc_tow, m.pos_parent, m.sib, wk.diag, wk.val, wk.rhs)
    if m.rb_node.shape[0] > 0:
        body_forces(t, m, wk, y, n)
        body_joint_rows(m, wk, y, n, u, wk.diag, wk.val, wk.rhs)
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
        body_accelerations(m, wk, y, dydt, n, ten)
    acc[0, :] = acc_tow
    for b in range(1, n + 1):
        mu = 1.0 / wk.mass[b]
        for i in range(3):
            acc[b, i] *= mu
    du = dydt[: 3 * n].reshape((n, 3))
    dw = dydt[3 * n : 6 * n].reshape((n, 3))
    for j in range(n):
        a = m.up[j]
        b = j + 1
        inv = 1.0 / m.length[j]
        for i in range(3):
            du[j, i] = w[j, i]
            dw[j, i] = (acc[b, i] - acc[a, i] - m.lacc[j] * u[j, i] - 2.0 * m.lrate[j] * w[j, i]) * inv


@njit(cache=True)
def sample(t, y, dydt, m, wk, out_pos, out_ten, out_len, out_tow, out_body, out_defl):
    """Outputs at time t: node positions in M (N+1, 3), link tensions and lengths (N,), force on the
    tow point in M (3,), rigid-body records (R, RB_OUT) and surface deflections (S,).

    The tow-point force is what the cable exerts on the ship: the tensions of the links leaving the
    tow point plus the half-link loads lumped there, less the inertia of that lumped mass. This is
    the quantity that converges as 1/N^2 (REFERENCES V3, "report the force on the tow point").
    Body angles: z-y-x yaw, pitch, roll of the body axes relative to M (the paper's Eqs. 7-9 angles).
    """
    evaluate(t, y, dydt, m, wk)
    n = m.up.shape[0]
    u = wk.un
    psi = wk.tp[TP_PSI]
    c, s = math.cos(psi), math.sin(psi)
    p0, p1, p2 = wk.tp[TP_POS], wk.tp[TP_POS + 1], wk.tp[TP_POS + 2]
    for k in range(n + 1):
        x, yy = wk.pos[k, 0], wk.pos[k, 1]
        out_pos[k, 0] = p0 + c * x + s * yy
        out_pos[k, 1] = p1 - s * x + c * yy
        out_pos[k, 2] = p2 + wk.pos[k, 2]
    f = np.zeros(3)
    for i in range(3):
        f[i] = wk.q[0, i] - wk.mass[0] * wk.acc[0, i]
    for j in range(n):
        out_ten[j] = wk.t[j]
        out_len[j] = m.length[j]
        if m.up[j] == 0:
            for i in range(3):
                f[i] += wk.t[j] * u[j, i]
    out_tow[0] = c * f[0] + s * f[1]
    out_tow[1] = -s * f[0] + c * f[1]
    out_tow[2] = f[2]
    base_w = 6 * n + 4 * m.rb_node.shape[0]
    for r in range(m.rb_node.shape[0]):
        rec = out_body[r]
        x, yy = wk.rb_cg[r, 0], wk.rb_cg[r, 1]
        rec[0] = p0 + c * x + s * yy
        rec[1] = p1 - s * x + c * yy
        rec[2] = p2 + wk.rb_cg[r, 2]
        rot = wk.rb_rot[r]  # body -> M: Rz(psi)^T R
        r00 = c * rot[0, 0] + s * rot[1, 0]
        r10 = -s * rot[0, 0] + c * rot[1, 0]
        r20, r21, r22 = rot[2, 0], rot[2, 1], rot[2, 2]
        rec[3] = math.atan2(r10, r00)
        rec[4] = math.asin(min(1.0, max(-1.0, -r20)))
        rec[5] = math.atan2(r21, r22)
        for i in range(3):
            rec[6 + i] = wk.rb_vr[r, i]
            rec[9 + i] = y[base_w + 3 * r + i]
            rec[12 + i] = wk.rb_fb[r, i]
    out_defl[:] = wk.srf_defl
