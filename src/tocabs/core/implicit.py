"""Linearly implicit time stepping: the Rosenbrock-W method ROS34PW2 with O(N) stage solves (compiled).

The explicit methods of :mod:`tocabs.core.stepper` take steps below 2/omega_max, with omega_max the
frequency of the chain's fastest transverse mode, which grows as the links shorten (cost ~ N^2 for a
given cable). A Rosenbrock-W method solves each stage with a matrix W = (I/(h gamma) - J_W), J_W any
approximation of the Jacobian: its order (3, embedded 2: Rang & Angermann, BIT 45, 2005) holds for
every J_W, and its stability for the stiff modes J_W contains. tocabs' J_W is the Jacobian of the
link directions' accelerations with respect to the directions at frozen tensions and node masses,
the part that sets the transverse modes: with u_j, w_j = u_j' the link's direction and rate,

    d w_j' / d u_k = -(1 / l_j) S_jk T_k I_3,     d u_j' / d w_j = I_3,

where S = G0 M^-1 G0^T is the tension matrix of :mod:`tocabs.core.tension` with every direction
cosine replaced by 1 (G0 the tree's link-node incidence, M the node masses; a node with a rigid
body is held in W) and T_k the tensions at the step's start, floored at 1e-9 of the largest and at
1e-9 m_k l_k g^2 (m_k the reduced mass of the link's end nodes, g below), the tension whose stiffness
over the step is 1e-9 of the link's inertia: a slack link drops out, and every term of W stays finite
however slack the line and short the step. Eliminating the rates leaves, for each of the three components,

    (L g^2 D^-1 + S) z = L g r_w - S D r_u,    x_w = D^-1 z,    x_u = (r_u + x_w) / g,

with g = 1 / (h gamma), L = diag(l), D = diag(T): symmetric positive definite on the tension
matrix's tree pattern, so it is factored leaf to root in O(N) (no dense Jacobian). Rigid-body
attitudes, pay-out lengths and free (slack) links' stretches are treated explicitly (J_W = 0 there).
Steps cross output times: outputs come from the cubic Hermite interpolant of the step's end states
and derivatives (3rd order, as the method), then :func:`tocabs.core.rhs.sample`; but a step at the
step cap (at most the output interval) ends at the next output time it reaches, so that, after at
most one shorter step following a breakpoint, the steps run from output to output and each output
is recorded from the evaluation that starts the next step (:func:`tocabs.core.rhs.record_inner`). Steps end at the
breakpoints of the prescribed motion, at feed-mode remeshing and at events the caller names (control
times, the run's end), never at the end of a chunk of output times: the last step of a chunk runs on
and is kept for the next call, so the steps do not depend on the chunking. Link directions are
projected after each step, as in the explicit stepper.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numba import njit

from tocabs.core.compiling import entry, inner
from tocabs.core.impulse import apply_jumps_inner
from tocabs.core.layout import (
    ENV_RHO,
    LIM_FEED,
    LIM_MAX,
    LIM_MIN,
    LP_CN,
    LP_CT,
    LP_D,
    STAT_REJECTED,
    STAT_RHS,
    TP_POS,
)
from tocabs.core.motion import current_at
from tocabs.core.rhs import evaluate
from tocabs.core.slack import after_step_inner
from tocabs.core.stepper import (
    INTERRUPTED,
    MEM_F,
    MEM_H,
    MEM_JUMP,
    MEM_ROWS,
    MEM_STEP,
    MEM_T,
    MEM_T0,
    MEM_WK,
    NONFINITE,
    OK,
    REMESH,
    STEP_TOO_SMALL,
    TABLEAUS,
    Method,
    accept,
    advance,
    project,
    sample_checked,
    step_factor,
)


def _ros34pw2() -> tuple[float, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """ROS34PW2 (Rang & Angermann 2005, Table 4) in the form without products by W (Hairer & Wanner,
    IV.7): gamma, stage coefficients a (4, 4) and c (4, 4), weights m (4,), error weights e (4,) and
    stage times alpha (4,)."""
    gamma = 0.435866521508459
    alpha = np.array(
        [[0, 0, 0, 0], [0.87173304301691801, 0, 0, 0], [0.84457060015369423, -0.11299064236484185, 0, 0], [0, 0, 1, 0]]
    )
    gam = np.array(
        [
            [gamma, 0, 0, 0],
            [-0.87173304301691801, gamma, 0, 0],
            [-0.90338057013044082, 0.054180672388095326, gamma, 0],
            [0.24212380706095346, -1.2232505839045147, 0.54526025533510214, gamma],
        ]
    )
    b = np.array([0.24212380706095346, -1.2232505839045147, 1.5452602553351020, gamma])
    bhat = np.array([0.37810903145819369, -0.096042292212423178, 0.5, 0.2179332607542295])
    inv = np.linalg.inv(gam)
    a = np.tril(alpha @ inv, -1)
    c = np.tril(np.diag(1.0 / np.diag(gam)) - inv, -1)
    return gamma, a, c, b @ inv, (b - bhat) @ inv, alpha.sum(axis=1)


GAMMA, W_A, W_C, W_M, W_E, W_ALPHA = _ros34pw2()
W_ORDER = 3  # the embedded solution's order is 2: the step controller uses err^(-1/3)
IMPLICIT_METHODS = ("ros34pw2",)


def implicit_method(rtol: float, atol: float, max_step: float) -> Method:
    """ROS34PW2 as a :data:`tocabs.core.stepper.Method` (its tolerances and max step; the tableau in
    the Method is the transformed one, for reference: :func:`advance_implicit` uses the module's)."""
    return Method(W_A, W_M, W_ALPHA, W_E, True, False, W_ORDER, rtol, atol, max_step)


def select_stepper(
    name: str, rtol: float, atol: float, max_step: float, output_interval: float
) -> tuple[Callable, Method]:
    """The compiled stepper (:func:`tocabs.core.stepper.advance` or :func:`advance_implicit`) and its
    :data:`Method` for the method called ``name`` (tocabs.model.settings.METHODS). ros34pw2 steps at
    most one output interval: its outputs come from a cubic interpolant whose error over a longer step
    (stiff components in the end slopes) exceeds the step's own (measured on the 40-link heave case at
    rtol 1e-4: tow-tension second differences 70 N against 8 N with steps up to 0.3 s, 9.5 N capped at
    the 0.1 s output interval, for 10 % more steps)."""
    if name in IMPLICIT_METHODS:
        return advance_implicit, implicit_method(rtol, atol, min(max_step, output_interval))
    return advance, TABLEAUS[name].method(rtol, atol, max_step)


@njit(cache=True)
def _factor(row_ptr, row_idx, upd_ptr, upd, n, diag, val):
    """L D L^T of the first n unknowns of the tension pattern, leaf to root, in place (diag, val)."""
    for j in range(n - 1, -1, -1):
        dj = diag[j]
        for k in range(upd_ptr[j], upd_ptr[j + 1]):
            pa, pb, pq = upd[k, 0], upd[k, 1], upd[k, 2]
            val[pq] -= val[pa] * val[pb] / dj
        for k in range(row_ptr[j], row_ptr[j + 1]):
            v = val[k]
            diag[row_idx[k]] -= v * v / dj
            val[k] = v / dj


@njit(cache=True)
def _solve3(row_ptr, row_idx, n, diag, val, x):
    """Solve the factored system for the three columns of x (n, 3), in place."""
    for j in range(n - 1, -1, -1):
        for k in range(row_ptr[j], row_ptr[j + 1]):
            p = row_idx[k]
            for i in range(3):
                x[p, i] -= val[k] * x[j, i]
    for j in range(n):
        for i in range(3):
            x[j, i] /= diag[j]
        for k in range(row_ptr[j], row_ptr[j + 1]):
            p = row_idx[k]
            for i in range(3):
                x[j, i] -= val[k] * x[p, i]


@inner
def drag_rates(m, wk, kappa, rate, vf):
    """Linearised drag damping of each link's rate, 1/s, into rate (N,), from the evaluation in wk.

    Each half-link's drag (tocabs.core.loads) has the derivative rho d l/2 (Cn |v_n| + Ct pi |v_t|) with
    respect to its node's velocity (in the flow's plane; half that across it); kappa (N+1,) receives
    its sum over a node's half-links divided by the node's mass. d w_j' / d w_j is -kappa_b for a
    link from the tow point (its upper end prescribed) and about -(kappa_a + kappa_b) / 2 otherwise.
    vf (3,) scratch.
    """
    n = m.lay.n_links
    rho = m.env[ENV_RHO]
    kappa[:] = 0.0
    zoff = wk.tp[TP_POS + 2]
    for j in range(n):
        a, b = m.up[j], j + 1
        current_at(zoff + 0.5 * (wk.pos[a, 2] + wk.pos[b, 2]), m.current, vf)
        vt = vn2 = 0.0
        for i in range(3):
            vt += (0.5 * (wk.vel[a, i] + wk.vel[b, i]) - vf[i]) * wk.un[j, i]
        for i in range(3):
            vn = 0.5 * (wk.vel[a, i] + wk.vel[b, i]) - vf[i] - vt * wk.un[j, i]
            vn2 += vn * vn
        lp = m.link_props[j]
        k = 0.5 * rho * lp[LP_D] * wk.length[j] * (lp[LP_CN] * math.sqrt(vn2) + lp[LP_CT] * math.pi * abs(vt))
        kappa[a] += k
        kappa[b] += k
    for b in range(1, n + 1):
        kappa[b] /= wk.mass[b]
    for j in range(n):
        a, b = m.up[j], j + 1
        rate[j] = kappa[b] if a == 0 else 0.5 * (kappa[a] + kappa[b])


@inner
def w_matrix(m, mass, length, ten, damp, g, mu, dten, diag, val):
    """Factor (L g (g + C) D^-1 + S) for the step's g = 1/(h gamma) (module docstring) into diag (N,), val.

    mass (N+1,): node masses, length, ten, damp (N,): link lengths (m), tensions (N) and drag rates C
    (1/s, :func:`drag_rates`) at the step's start. Leaves the inverse node masses of W in mu (N+1,)
    and the floored tensions in dten (N,).
    """
    n = m.lay.n_links
    tmax = 0.0
    for j in range(n):
        tmax = max(tmax, ten[j])
    floor = 1e-9 * tmax
    mu[0] = 0.0
    for b in range(1, n + 1):
        mu[b] = 1.0 / mass[b]
    for r in range(m.rb_node.shape[0]):
        mu[m.rb_node[r]] = 0.0
    val[:] = 0.0
    for j in range(n):
        a = m.up[j]
        s = mu[a] + mu[j + 1]
        # a link whose tension stiffness over the step is below 1e-9 of its inertia, T < 1e-9 m l g^2 with m its
        # ends' reduced mass, is slack in W: every term stays finite however slack the line and short the step
        inertia = length[j] * g * g * (1.0 / s if s > 0.0 else mass[j + 1])
        tj = max(ten[j], floor, 1e-9 * inertia)
        dten[j] = tj
        diag[j] = length[j] * g * (g + damp[j]) / tj + mu[a] + mu[j + 1]
        if a > 0:
            val[m.pos_parent[j]] = -mu[a]
    for k in range(m.sib.shape[0]):
        val[m.sib[k, 2]] = mu[m.up[m.sib[k, 0]]]
    _factor(m.row_ptr, m.row_idx, m.upd_ptr, m.upd, n, diag, val)


@inner
def w_solve(m, g, length, mu, dten, diag, val, r, x, fnode, z):
    """x = (g I - J_W)^-1 r for one stage (r, x: (lay.size,)); fnode (N+1, 3), z (N, 3) scratch."""
    lay = m.lay
    n = lay.n_links
    fnode[:, :] = 0.0
    for j in range(n):  # S D r_u through node sums: G0^T, M^-1, G0
        a, b = m.up[j], j + 1
        for i in range(3):
            v = dten[j] * r[lay.u + 3 * j + i]
            fnode[b, i] += v
            fnode[a, i] -= v
    for j in range(n):
        a, b = m.up[j], j + 1
        for i in range(3):
            z[j, i] = length[j] * g * r[lay.w + 3 * j + i] - (mu[b] * fnode[b, i] - mu[a] * fnode[a, i])
    _solve3(m.row_ptr, m.row_idx, n, diag, val, z)
    for j in range(n):
        for i in range(3):
            xw = z[j, i] / dten[j]
            x[lay.w + 3 * j + i] = xw
            x[lay.u + 3 * j + i] = (r[lay.u + 3 * j + i] + xw) / g
    for i in range(lay.q, r.shape[0]):
        x[i] = r[i] / g


@njit(cache=True)
def _feed_limit(length, rate, lo, hi):
    """Longest step (s) after which a tow-point link of ``length`` (m) paid out at ``rate`` (m/s) has
    just left [lo, hi] (by 1 % of the range), so that feed-mode remeshing splits or merges it in time."""
    margin = 0.01 * (hi - lo)
    if rate > 0.0:
        return (max(hi - length, 0.0) + margin) / rate
    if rate < 0.0:
        return (max(length - lo, 0.0) + margin) / -rate
    return math.inf


@njit(cache=True)
def _hermite(t0, h, y0, f0, y1, f1, tau, yout):
    """Cubic Hermite interpolant at tau of the step from (t0, y0, f0) to (t0 + h, y1, f1)."""
    s = (tau - t0) / h
    h00 = (1.0 + 2.0 * s) * (1.0 - s) ** 2
    h10 = s * (1.0 - s) ** 2
    h01 = s * s * (3.0 - 2.0 * s)
    h11 = s * s * (s - 1.0)
    for i in range(y0.shape[0]):
        yout[i] = h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i]


@inner
def _remesh_due(y, m):
    """Whether the tow-point link of a feed-mode pay-out has left its length range (Python remeshes)."""
    lv = y[m.lay.length]
    return lv > m.pay_lim[LIM_MAX] or lv < m.pay_lim[LIM_MIN]


@inner
def _records(m, wk, mem, kappa, vf):
    """Keep the W matrix's inputs from the evaluation just made (wk) in mem (:data:`Memory`)."""
    mem.mass[:] = wk.mass
    mem.length[:] = wk.length
    mem.ten[:] = wk.t[: m.lay.n_links]
    drag_rates(m, wk, kappa, mem.damp, vf)


@inner
def _sample_at(t_o, t, y, r, m, dr, wk, out, i, stats, sc):
    """Sample the state y at time t into row i at the output time t_o <= t (:func:`sample_checked`), from the
    evaluation wk holds where it is that of y at t (sc[MEM_WK] set, t_o = t); then wk holds it."""
    ok = sample_checked(t_o, y, r, m, dr, wk, out, i, stats, sc, t_o == t and sc[MEM_WK] > 0.0)
    sc[MEM_WK] = 1.0 if t_o == t and m.lay.n_slack == 0 else 0.0
    return ok


@entry(nogil=True)
def advance_implicit(t, y, h, t_out, stops, meth, m, dr, wk, out, stats, stop, t_event, mem):
    """Integrate y from t through every time of t_out with ROS34PW2, sampling outputs there.

    The contract of :func:`tocabs.core.stepper.advance` (arguments, returns, statuses); meth supplies
    rtol, atol and max_step; stop (1,) int64 is read before every step (nonzero: INTERRUPTED). Steps
    cross output times and end only at stops, at a feed-mode remesh and at t_event (the next control
    time or the run's end). The step that crosses the last of t_out runs on: the call returns at its end
    (t beyond the last output) and keeps it in mem (:data:`tocabs.core.stepper.Memory`), with the step
    size and the derivative at its end, so that the next call first samples that step's interpolant
    and then goes on as one call would have: the steps, and so the outputs, do not depend on how the
    output times are split into calls. Call with a fresh mem after anything that changes the state or
    the model between calls (remeshing); reaching t_event leaves the derivative to be evaluated again
    (controllers act there, between calls).
    """
    ny = y.shape[0]
    lay = m.lay
    n_norm = lay.slack
    feed = lay.n_variable > 0 and m.pay_lim[LIM_FEED] > 0.0
    rtol, atol = meth.rtol, meth.atol
    sc = mem.sc
    sc[MEM_ROWS] = 0.0
    stage = np.zeros((4, ny))
    f0 = mem.f
    f1 = np.empty(ny)
    r = np.empty(ny)
    ytmp = np.empty(ny)
    ynew = np.empty(ny)
    kappa = np.empty(lay.n_links + 1)
    vf = np.empty(3)
    mu = np.empty(lay.n_links + 1)
    dten = np.empty(lay.n_links)
    diag = np.empty(lay.n_links)
    val = np.empty(wk.val.shape[0])
    fnode = np.empty((lay.n_links + 1, 3))
    z = np.empty((lay.n_links, 3))
    n_out = t_out.shape[0]
    i_out = 0
    if sc[MEM_STEP] > 0.0:  # outputs inside the step the last call ended with
        while i_out < n_out and t_out[i_out] < t:
            _hermite(sc[MEM_T0], sc[MEM_H], mem.ya, mem.fa, mem.yb, mem.fb, t_out[i_out], ytmp)
            project(ytmp, lay)
            sc[MEM_WK] = 0.0
            if not sample_checked(t_out[i_out], ytmp, r, m, dr, wk, out, i_out, stats, sc):
                return NONFINITE, t, h, i_out
            i_out += 1
    if sc[MEM_JUMP] > 0.0 and i_out < n_out:  # the kept step's outputs are sampled: its end's impulses
        sc[MEM_JUMP] = 0.0
        if apply_jumps_inner(t, y, m, dr, wk):
            sc[MEM_F] = sc[MEM_WK] = 0.0
    while i_out < n_out and t_out[i_out] <= t:
        if not _sample_at(t_out[i_out], t, y, r, m, dr, wk, out, i_out, stats, sc):
            return NONFINITE, t, h, i_out
        i_out += 1
    if i_out == n_out:
        return OK, t, h, n_out
    if feed and _remesh_due(y, m):  # the step that ran past the last call's outputs left the link's range
        return REMESH, t, h, i_out
    ist = 0
    nan_seen = False
    have_f0 = sc[MEM_F] > 0.0
    while i_out < n_out:
        if stop[0] != 0:
            return INTERRUPTED, t, h, i_out
        sc[MEM_T] = t
        if not have_f0:
            evaluate(t, y, f0, m, dr, wk)
            stats[STAT_RHS] += 1
            _records(m, wk, mem, kappa, vf)
            have_f0 = True
        while ist < stops.shape[0] and stops[ist] <= t:
            ist += 1
        t_end = t_event
        if ist < stops.shape[0] and stops[ist] < t_end:
            t_end = stops[ist]
        hs = min(h, meth.max_step)
        if feed:  # end the step soon after the tow-point link leaves its range
            hs = min(hs, _feed_limit(y[lay.length], f0[lay.length], m.pay_lim[LIM_MIN], m.pay_lim[LIM_MAX]))
        last = hs * 1.01 >= t_end - t
        if last:
            hs = t_end - t
        t_snap = t_out[i_out]  # a step at the cap ends at the next output it reaches (module docstring)
        snap = not last and hs >= meth.max_step and t_snap <= t + hs * (1.0 + 1e-9)
        if snap:
            hs = t_snap - t
        if hs < 1e-10 * max(1.0, abs(t)):
            return (NONFINITE if nan_seen else STEP_TOO_SMALL), t, h, i_out
        t_lim = t_end - 1e-12 * max(1.0, abs(t_end)) if t_end < math.inf else math.inf
        g = 1.0 / (hs * GAMMA)
        w_matrix(m, mem.mass, mem.length, mem.ten, mem.damp, g, mu, dten, diag, val)
        for st in range(4):
            if st == 0:
                r[:] = f0
            else:
                for i in range(ny):
                    acc = y[i]
                    for q in range(st):
                        acc += W_A[st, q] * stage[q, i]
                    ytmp[i] = acc
                evaluate(min(t + W_ALPHA[st] * hs, t_lim), ytmp, r, m, dr, wk)
                for i in range(ny):
                    acc = r[i]
                    for q in range(st):
                        acc += W_C[st, q] / hs * stage[q, i]
                    r[i] = acc
            w_solve(m, g, mem.length, mu, dten, diag, val, r, stage[st], fnode, z)
        stats[STAT_RHS] += 3
        sc[MEM_WK] = 0.0
        err = 0.0
        for i in range(ny):
            acc = y[i]
            e = 0.0
            for q in range(4):
                acc += W_M[q] * stage[q, i]
                e += W_E[q] * stage[q, i]
            ynew[i] = acc
            sc_i = atol + rtol * max(abs(y[i]), abs(acc))
            err += (e / sc_i) ** 2
        err = math.sqrt(err / n_norm)
        fac = step_factor(err, W_ORDER)
        if not (err <= 1.0):
            stats[STAT_REJECTED] += 1
            nan_seen = err != err
            h = hs * fac
            continue
        nan_seen = False
        h = max(h, hs * fac) if last or snap else hs * fac
        code = accept(ynew, lay, stats)
        if code != OK:
            return code, t, h, i_out
        t_new = t_end if last else (t_snap if snap else t + hs)
        evaluate(t_new, ynew, f1, m, dr, wk)  # the next step's first stage, and the interpolant's end slope
        stats[STAT_RHS] += 1
        _records(m, wk, mem, kappa, vf)
        changed = lay.n_slack > 0 and after_step_inner(t_new, hs, ynew, m, wk)
        sc[MEM_WK] = 0.0 if lay.n_slack > 0 else 1.0  # wk holds the evaluation of the step's end
        mem.ya[:] = y  # the step, for outputs inside it (this call's, or the next call's)
        mem.fa[:] = f0
        mem.yb[:] = ynew
        mem.fb[:] = f1
        sc[MEM_T0], sc[MEM_H], sc[MEM_STEP] = t, hs, 1.0
        while i_out < n_out and t_out[i_out] < t_new:  # outputs inside the step, from the interpolant
            _hermite(t, hs, mem.ya, mem.fa, ynew, f1, t_out[i_out], ytmp)
            project(ytmp, lay)
            sc[MEM_WK] = 0.0
            if not sample_checked(t_out[i_out], ytmp, r, m, dr, wk, out, i_out, stats, sc):
                return NONFINITE, t, h, i_out
            i_out += 1
        y[:] = ynew
        f0[:] = f1
        t = t_new
        if last and t_out[n_out - 1] < t:  # outputs of the next call lie inside the step: jumps after them
            sc[MEM_JUMP] = 1.0
        elif last and apply_jumps_inner(t, y, m, dr, wk):  # a ramp-0 harmonic starting here: its velocity jump
            changed = True
            sc[MEM_WK] = 0.0
        have_f0 = not changed
        while i_out < n_out and t_out[i_out] <= t:
            if not _sample_at(t_out[i_out], t, y, r, m, dr, wk, out, i_out, stats, sc):
                return NONFINITE, t, h, i_out
            i_out += 1
        if feed and _remesh_due(y, m) and t_out[n_out - 1] >= t:  # else: after the next call's first outputs
            return REMESH, t, h, i_out
    sc[MEM_F] = 1.0 if have_f0 and t < t_event else 0.0
    if not t < t_event:  # controllers act here, between calls
        sc[MEM_WK] = 0.0
    return OK, t, h, i_out
