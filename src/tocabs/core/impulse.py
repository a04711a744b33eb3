"""Impulse-momentum response of the cable tree to a jump in the tow point's velocity (compiled).

A harmonic of tow-point motion with ramp = 0 starts at full amplitude: at its start time t0 the tow point's
velocity jumps by dv_0. Over the instant of the jump only the impulsive link tensions J_j and joint impulses act
(finite forces give no impulse), and the links stay inextensible, u_j . (dv_b - dv_a) = 0. With the node momentum
balances m_b dv_b = -J_j u_j + sum_c J_c u_c (+ F at a rigid body's joint; the body then takes -F), these are the
tension equations of :mod:`tocabs.core.tension` with no loads, no centripetal or length terms and dv_0 in place
of the tow point's acceleration: the same tree matrix K = G M^-1 G^T (M_b the 3x3 node masses where the cable has
added mass, tocabs.core.added_mass), factored in O(N). Rigid bodies add their
joint rows (mu_b I + R W R^T) F - mu_b u_j J_j = 0, and their velocities change by dnu = -M^-1 C^T R^T F.
The link rates then change by dw_j = (dv_b - dv_a) / l_j; positions, lengths and attitudes are unchanged.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from tocabs.core.added_mass import apply_inverse_mass, assemble_added_mass
from tocabs.core.bodies import _cross, joint_matrix_rows
from tocabs.core.compiling import entry, gated, inner
from tocabs.core.layout import HARM_AMP, HARM_RAMP, HARM_START, JOINT, RB_ATTACH, TP_SIZE, TP_VEL
from tocabs.core.motion import tow_point
from tocabs.core.rhs import evaluate
from tocabs.core.tension import assemble, factor_solve


@njit(cache=True)
def jumps_at(harm, t):
    """Whether a harmonic of tow-point motion (harm (H, HARM_SIZE)) with ramp 0 and an amplitude starts at t: a
    small kernel, so that a caller in Python need not load :func:`apply_jumps` where nothing jumps."""
    for k in range(harm.shape[0]):
        if harm[k, HARM_RAMP] == 0.0 and harm[k, HARM_START] == t and harm[k, HARM_AMP] != 0.0:
            return True
    return False


@inner
def tow_velocity_jump(t, m, dv):
    """dv (3,): the tow point's velocity in R just after t less just before, from the harmonics with ramp 0 starting
    at t (their amplitudes set to zero give the velocity before). Returns whether any starts at t."""
    harm = m.harm
    if not jumps_at(harm, t):
        return False
    masked = harm.copy()
    for k in range(harm.shape[0]):
        if harm[k, HARM_RAMP] == 0.0 and harm[k, HARM_START] == t:
            masked[k, HARM_AMP] = 0.0
    after, before = np.zeros(TP_SIZE), np.zeros(TP_SIZE)
    # (the drive's extra tow-point motion is the same before and after: it cancels)
    tow_point(t, m.speed_t, m.speed_v, m.speed_h, m.head_t, m.head_v, m.head_h, m.tp0, m.harm, after)
    tow_point(t, m.speed_t, m.speed_v, m.speed_h, m.head_t, m.head_v, m.head_h, m.tp0, masked, before)
    for i in range(3):
        dv[i] = after[TP_VEL + i] - before[TP_VEL + i]
    return True


@inner
def _apply_jumps(t, y, m, dr, wk):
    """Apply the impulse of every ramp-0 harmonic starting at t to the state y (in place).

    Leaves the impulsive tensions (N s) and joint impulses (R frame, N s) in wk.t. Returns whether y changed.
    """
    dv0 = np.zeros(3)
    if not tow_velocity_jump(t, m, dv0):
        return False
    lay = m.lay
    n = lay.n_links
    nr = lay.n_rigid
    dydt = np.empty_like(y)
    evaluate(t, y, dydt, m, dr, wk)  # directions, lengths, inertial masses, body attitudes and media at t
    u = wk.un
    zero_q = np.zeros((n + 1, 3))
    added = m.am_node.shape[0] > 0  # evaluate left the 3x3 inverse node masses in wk.minv
    if added:
        assemble_added_mass(m.up, wk.length, np.zeros(n), u, np.zeros((n, 3)), zero_q, wk.minv, dv0, m.pos_parent,
                            m.sib, wk.diag, wk.val, wk.rhs)  # fmt: skip
    else:
        assemble(m.up, wk.length, np.zeros(n), u, np.zeros((n, 3)), zero_q, wk.mass, dv0, m.pos_parent, m.sib,
                 wk.diag, wk.val, wk.rhs)  # fmt: skip
    for r in range(nr):
        joint_matrix_rows(m, wk, r, u, wk.diag, wk.val)
        wk.rhs[n + JOINT * r : n + JOINT * r + 3] = 0.0
    factor_solve(m.row_ptr, m.row_idx, m.upd_ptr, m.upd, wk.diag, wk.val, wk.rhs, wk.t)
    imp = wk.t
    dv = np.zeros((n + 1, 3))
    for j in range(n):  # node momentum balances
        a = m.up[j]
        for i in range(3):
            dv[j + 1, i] -= imp[j] * u[j, i]
            if a > 0:
                dv[a, i] += imp[j] * u[j, i]
    for r in range(nr):
        b = m.rb_node[r]
        c = n + JOINT * r
        rot = wk.rb_rot[r]
        fx, fy, fz = imp[c], imp[c + 1], imp[c + 2]
        dv[b, 0] += fx
        dv[b, 1] += fy
        dv[b, 2] += fz
        f0 = rot[0, 0] * fx + rot[1, 0] * fy + rot[2, 0] * fz
        f1 = rot[0, 1] * fx + rot[1, 1] * fy + rot[2, 1] * fz
        f2 = rot[0, 2] * fx + rot[1, 2] * fy + rot[2, 2] * fz
        t0, t1, t2 = _cross(m.rb_vec[r, RB_ATTACH, 0], m.rb_vec[r, RB_ATTACH, 1], m.rb_vec[r, RB_ATTACH, 2], f0, f1, f2)
        minv = wk.rb_mi[r]
        for i in range(3):  # angular part of dnu = -M^-1 C^T (F_b, r x F_b)
            k = 3 + i
            y[lay.omega + 3 * r + i] -= minv[k, 0] * f0 + minv[k, 1] * f1 + minv[k, 2] * f2
            y[lay.omega + 3 * r + i] -= minv[k, 3] * t0 + minv[k, 4] * t1 + minv[k, 5] * t2
    if added:
        apply_inverse_mass(wk.minv, dv)
    else:
        for b in range(1, n + 1):
            mu = 1.0 / wk.mass[b]
            for i in range(3):
                dv[b, i] *= mu
    dv[0, :] = dv0
    for j in range(n):
        a = m.up[j]
        inv = 1.0 / wk.length[j]
        for i in range(3):
            y[lay.w + 3 * j + i] += (dv[j + 1, i] - dv[a, i]) * inv
    return True


apply_jumps_inner = gated("jumps", _apply_jumps, off=False)  # compiled only where a harmonic jumps


@entry
def apply_jumps(t, y, m, dr, wk):
    """:func:`apply_jumps_inner` called from Python (kernels call apply_jumps_inner, which has no Python entry)."""
    return apply_jumps_inner(t, y, m, dr, wk)
