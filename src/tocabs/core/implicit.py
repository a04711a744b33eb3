"""Linearly implicit time stepping: the Rosenbrock-W method ROS34PW2 with O(N) stage solves (compiled).

The explicit methods of :mod:`tocabs.core.stepper` take steps below 2/omega_max, with omega_max the
frequency of the chain's fastest transverse mode, which grows as the links shorten (cost ~ N^2 for a
given cable). A Rosenbrock-W method solves each stage with a matrix W = (I/(h gamma) - J_W), J_W any
approximation of the Jacobian: its order (3, embedded 2: Rang & Angermann, BIT 45, 2005) holds for
every J_W, and its stability for the stiff modes J_W contains; but its error constants grow with
what J_W leaves out of the stiff part (on the 500 m tow a W that damped each link's rate by its own
drag alone lost the order to h^2 at the steps the tow takes: benchmarks/bench_w_jacobian.py).
tocabs' J_W is that of the node masses under the tensions' geometric stiffness at frozen tensions,
their drag and the link constraints, written in node coordinates: node positions x = B u and
velocities v = B w relative to the tow point, B the path sums of l_k times the links' directions
u_k and rates w_k above a node,

    x' = v,    v' = -P M^-1 (K x + C v),    P = I - M^-1 G^T (G M^-1 G^T)^-1 G,

with M the node masses, C_b the 3x3 derivative of node b's drag with respect to its velocity
(:func:`node_drag`), K = G0^T diag(T / l) G0 the geometric stiffness of the tensions T at the
step's start (G0 the tree's link-node incidence; T floored at 1e-9 of the largest and at
1e-9 m_j l_j g^2, m_j the reduced mass of the link's end nodes, g below: a slack link drops out, and
every term of W stays finite however slack the line and short the step) and G the constraint rows
u_j^T (x_b - x_a) of the links (P: the tensions' response, which keeps the accelerations on the
constraints). Each node's velocity sums the rates of the links above it, so that every link's
acceleration depends on the rates above it; the drag acts along the flow, the tensions carry it
across the links: both are in W. With g = 1 / (h gamma), x_u = (r_u + x_w) / g and X = B x_w, a
stage (g I - J_W) x = r is the saddle-point system

    (g^2 M + g C + K) X + G^T mu = g M B r_w - G0^T D r_u,    G X = G B r_w / g,

(D = diag(T)), whose unknowns (X_b, mu_j) for node b = j + 1 and its link j couple only to those of
the node above (through -T_j / l_j and -u_j): it is eliminated leaf to root in O(N) with one 3x3
block per node (:func:`w_matrix`, :func:`w_solve`; no dense Jacobian), then x_w = B^-1 X. The tow
point and the rigid bodies' nodes are held in W (their X is B r_w / g: J_W = 0 there), and so is a
free (slack) link's length (no constraint row). On the 500 m / 40-link tow (10 s at fixed steps 0.1,
0.05, 0.025 s) the node-position errors are 14.4, 1.69, 0.156 mm (orders 3.1, 3.4), as with the
dense exact Jacobian (16, 1.6, 0.14 mm), against 68, 12.9, 2.2 mm (2.4, 2.6) with each link's rate
damped alone. Rigid-body attitudes, pay-out lengths and free links' stretches are treated
explicitly (J_W = 0 there).
One W serves up to W_KEEP = 3 steps (the order holds for any J_W): its inputs (:func:`_records`: node
masses, link lengths, tensions, drag blocks, free links and directions of the evaluation starting a step)
and its factors are kept after an accepted step at the step cap whose error norm is at most ERR_KEEP =
0.2 (and the controller's next step not shorter; a kept W whose next step a stop, an output time or the
feed limit shortens is factored again at that step from the kept inputs), and formed anew after W_KEEP
steps, after any other step, for the retry of a rejected step (at its own start: one more evaluation),
and wherever the stepper evaluates a step's start again (slack changes, impulses, the run's end and
control times, remeshing). Steps whose
size varies (seabed contact, snapping slack links) so form W at each step, as before: bottom_sled,
mooring_catenary and moored_buoy (examples/, rtol 1e-3 and 1e-5) take the same steps and right-hand
sides. Kept whatever the step size (every k steps), the stale W's rejections cost these 3-7 % more right-
hand sides; kept at the cap up to an error norm of 1 (rtol 1e-3), tethered_buoy rejected 9 steps (0 with
W at every step; right-hand sides +6 %), helicopter_tow 24 (17), survey_tow_sea_state 14 (6); at 0.2: 4,
18 and 6 (+2.5 %, +0.3 %, 0 %), while the 500 m duels below keep W as often (errors unchanged) and
100 m / 40 less often (0.304 %). On the duels of benchmarks/bench_duel.py (ros34pw2 1e-3, 602 steps at
the 0.1 s cap, 0 rejected) the tow-tension error with W kept 1, 3, 5, 10 steps: 500 m / 20 links 0.148,
0.156, 0.169, 0.199 %; 500 m / 40 0.149, 0.151, 0.157, 0.184 %; 500 m / 80 0.144, 0.145, 0.163, 0.243 %;
100 m / 40 0.297, 0.308, 0.353, 0.569 %: 3 keeps the error within 0.011 of W at every step and saves
two thirds of W's cost (node_drag 1.1 us and w_matrix 1.0 us a step at 20 links, of 19 us).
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
    BP_CDA,
    ENV_HAS_SURFACE,
    ENV_RHO,
    ENV_RHO_AIR,
    ENV_Z_SURFACE,
    HARM_AMP,
    HARM_RAMP,
    HARM_START,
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
from tocabs.core.loads import submerged_fraction
from tocabs.core.motion import current_at
from tocabs.core.rhs import evaluate
from tocabs.core.slack import after_step_inner
from tocabs.core.stepper import (
    DRAG_BLOCK,
    INTERRUPTED,
    MEM_F,
    MEM_H,
    MEM_JUMP,
    MEM_NAN,
    MEM_ROWS,
    MEM_STEP,
    MEM_T,
    MEM_T0,
    MEM_WAGE,
    MEM_WG,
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
W_KEEP = 3  # steps that one W serves at most (advance_implicit)
ERR_KEEP = 0.2  # the largest error norm (of 1) of a step after which W is kept (advance_implicit)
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
    the 0.1 s output interval, for 10 % more steps). With W's node-drag coupling the method's own error
    bounds the step too: on the 500 m / 40-link duel (benchmarks/bench_duel.py, rtol 1e-3) steps of 0.2 s
    ending at every other output gave a tow-tension error of 0.98 % (302 steps, 1810 right-hand sides, an
    output inside a step costing its sample's evaluation) and 0.3 s steps 3.7 %, against 0.15 % at the
    0.1 s cap (602 steps, 2410)."""
    if name in IMPLICIT_METHODS:
        return advance_implicit, implicit_method(rtol, atol, min(max_step, output_interval))
    return advance, TABLEAUS[name].method(rtol, atol, max_step)


@inner
def node_drag(m, wk, damp, vf):
    """Each node's drag block C_b = -d q_b / d v_b (N s/m) from the evaluation in wk into damp (DRAG_BLOCK (N+1),).

    A half-link of length l/2 at a node moving at v relative to the fluid (velocity at the link's midpoint; its
    normal part v_n, tangential v_t along u) drags -0.25 rho d l (Cn |v_n| v_n + Ct pi |v_t| v_t u)
    (tocabs.core.loads), of derivative 0.25 rho d l (Cn (|v_n| (I - u u^T) + v_n v_n^T / |v_n|) + 2 Ct pi |v_t| u u^T);
    a point body's drag 0.5 rho CdA |v| v, 0.5 rho CdA (|v| I + v v^T / |v|). Below a free surface a link's rho is
    the water's for its submerged fraction and the air's for the rest, at the mean surface (tocabs.core.loads; the
    air's velocity taken as the water's: exact without current); lift, waves and a point body's surface crossing
    are left out (W needs no exact Jacobian). With the water's density throughout, a tow from 25 m above the
    surface (60 m, 30 links to a 300 kg body at 2 m/s, heaving) took 1798 steps at rtol 1e-6 and was 0.115 mm
    off dopri5, more than the earlier per-link W's 1625; now 1026 steps, 0.0074 mm. vf (3,) scratch.
    """
    n = m.lay.n_links
    rho, rho_air = m.env[ENV_RHO], m.env[ENV_RHO_AIR]
    has_surface = m.env[ENV_HAS_SURFACE] > 0.0
    zs = m.env[ENV_Z_SURFACE]
    damp[: DRAG_BLOCK * (n + 1)] = 0.0
    zoff = wk.tp[TP_POS + 2]
    vel = wk.vel
    for j in range(n):
        a, b = m.up[j], j + 1
        current_at(zoff + 0.5 * (wk.pos[a, 2] + wk.pos[b, 2]), m.current, vf)
        lp = m.link_props[j]
        frac = submerged_fraction(zoff + wk.pos[a, 2], zoff + wk.pos[b, 2], zs) if has_surface else 1.0
        h = 0.25 * (frac * rho + (1.0 - frac) * rho_air) * lp[LP_D] * wk.length[j]
        u0, u1, u2 = wk.un[j, 0], wk.un[j, 1], wk.un[j, 2]
        for e in range(2):
            node = a if e == 0 else b
            v0, v1, v2 = vel[node, 0] - vf[0], vel[node, 1] - vf[1], vel[node, 2] - vf[2]
            vt = v0 * u0 + v1 * u1 + v2 * u2
            n0, n1, n2 = v0 - vt * u0, v1 - vt * u1, v2 - vt * u2
            vn = math.sqrt(n0 * n0 + n1 * n1 + n2 * n2)
            cn = h * lp[LP_CN] * vn
            ct = 2.0 * h * lp[LP_CT] * math.pi * abs(vt) - cn  # along u: the tangential term less the normal one's I
            if vn > 0.0:
                n0, n1, n2 = n0 / vn, n1 / vn, n2 / vn
            k = DRAG_BLOCK * node
            damp[k] += cn * (1.0 + n0 * n0) + ct * u0 * u0
            damp[k + 1] += cn * (1.0 + n1 * n1) + ct * u1 * u1
            damp[k + 2] += cn * (1.0 + n2 * n2) + ct * u2 * u2
            damp[k + 3] += cn * n0 * n1 + ct * u0 * u1
            damp[k + 4] += cn * n0 * n2 + ct * u0 * u2
            damp[k + 5] += cn * n1 * n2 + ct * u1 * u2
    for node in range(1, n + 1):
        kb = m.node_body[node]
        if kb < 0:
            continue
        current_at(zoff + wk.pos[node, 2], m.current, vf)
        v0, v1, v2 = vel[node, 0] - vf[0], vel[node, 1] - vf[1], vel[node, 2] - vf[2]
        sp = math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
        if sp > 0.0:
            c = 0.5 * rho * m.body_props[kb, BP_CDA]
            k = DRAG_BLOCK * node
            damp[k] += c * (sp + v0 * v0 / sp)
            damp[k + 1] += c * (sp + v1 * v1 / sp)
            damp[k + 2] += c * (sp + v2 * v2 / sp)
            damp[k + 3] += c * v0 * v1 / sp
            damp[k + 4] += c * v0 * v2 / sp
            damp[k + 5] += c * v1 * v2 / sp


@inner
def w_matrix(m, mass, length, ten, damp, un, g, free, dten, lk, pmat, pvec, emat, evec, held):
    """Factor the stage system of W (module docstring) for the step's g = 1/(h gamma), leaf to root.

    mass (N+1,): node masses, length, ten (N,): link lengths (m) and tensions (N), damp: the node drag
    blocks (:func:`node_drag`), un (N, 3): the unit link directions, free (N,): 1 for a link without its length
    constraint (a free tension-only link), all of one evaluated state (:func:`_records`). Leaves the floored
    tensions in dten (N,), 1 / l and the stiffness T / l in lk (N, 2), held (N+1,): 1 for the tow point and
    the rigid bodies' nodes, held in W, and per node b = j + 1, with H its reduced block, h = H^-1 u_j and
    s = u_j^T h (1 / s = 0 where link j has no constraint), k = T_j / l_j, v = (u_j - k h) / s: the back
    substitution's X_b = P f + p c in pmat = H^-1 - h h^T / s (N+1, 3, 3) and pvec = h / s (N+1, 3), and the
    elimination's F_a += E f - v c in emat = k H^-1 + v h^T (N+1, 3, 3) and evec = v (N+1, 3).
    """
    lay = m.lay
    n = lay.n_links
    tmax = 0.0
    for j in range(n):
        tmax = max(tmax, ten[j])
    floor = 1e-9 * tmax
    held[:] = 0.0
    held[0] = 1.0
    for r in range(m.rb_node.shape[0]):
        held[m.rb_node[r]] = 1.0
    hmat = pmat  # H_b is reduced in place, then replaced by P
    hmat[:, :, :] = 0.0
    for j in range(n):
        a, b = m.up[j], j + 1
        mua = 0.0 if held[a] > 0.0 else 1.0 / mass[a]
        mub = 0.0 if held[b] > 0.0 else 1.0 / mass[b]
        s = mua + mub
        # a link whose tension stiffness over the step is below 1e-9 of its inertia, T < 1e-9 m l g^2 with m its
        # ends' reduced mass, is slack in W: every term stays finite however slack the line and short the step
        inertia = length[j] * g * g * (1.0 / s if s > 0.0 else mass[b])
        tj = max(ten[j], floor, 1e-9 * inertia)
        dten[j] = tj
        lk[j, 0] = 1.0 / length[j]
        kj = tj * lk[j, 0]
        lk[j, 1] = kj
        c = DRAG_BLOCK * b
        for i in range(3):
            hmat[b, i, i] += g * g * mass[b] + g * damp[c + i] + kj
            hmat[a, i, i] += kj
        hmat[b, 0, 1] += g * damp[c + 3]
        hmat[b, 0, 2] += g * damp[c + 4]
        hmat[b, 1, 2] += g * damp[c + 5]
    for j in range(n - 1, -1, -1):
        a, b = m.up[j], j + 1
        if held[b] > 0.0:  # X_b is known: link j keeps only its stiffness on node a
            continue
        h = hmat[b]
        h[1, 0], h[2, 0], h[2, 1] = h[0, 1], h[0, 2], h[1, 2]
        _inverse3(h)
        u0, u1, u2 = un[j, 0], un[j, 1], un[j, 2]
        hv = pvec[b]
        for i in range(3):
            hv[i] = h[i, 0] * u0 + h[i, 1] * u1 + h[i, 2] * u2
        si = 1.0 / (u0 * hv[0] + u1 * hv[1] + u2 * hv[2]) if free[j] == 0.0 else 0.0
        kj = lk[j, 1]
        if held[a] == 0.0:
            for p in range(3):  # H_a -= C^T D^-1 C: the subtree below a, eliminated with link j's constraint
                for q in range(p, 3):
                    d = kj * kj * (h[p, q] - hv[p] * hv[q] * si)
                    d += (kj * (hv[p] * un[j, q] + un[j, p] * hv[q]) - un[j, p] * un[j, q]) * si
                    hmat[a, p, q] -= d
        ev = evec[b]
        for i in range(3):
            ev[i] = (un[j, i] - kj * hv[i]) * si
        for p in range(3):
            for q in range(3):
                emat[b, p, q] = kj * h[p, q] + ev[p] * hv[q]
        for p in range(3):
            for q in range(3):
                h[p, q] -= hv[p] * hv[q] * si
        for i in range(3):
            hv[i] *= si


@njit(cache=True)
def _inverse3(h):
    """Invert the symmetric 3x3 matrix h in place (cofactors)."""
    c00 = h[1, 1] * h[2, 2] - h[1, 2] * h[1, 2]
    c01 = h[0, 2] * h[1, 2] - h[0, 1] * h[2, 2]
    c02 = h[0, 1] * h[1, 2] - h[0, 2] * h[1, 1]
    c11 = h[0, 0] * h[2, 2] - h[0, 2] * h[0, 2]
    c12 = h[0, 1] * h[0, 2] - h[0, 0] * h[1, 2]
    c22 = h[0, 0] * h[1, 1] - h[0, 1] * h[0, 1]
    d = 1.0 / (h[0, 0] * c00 + h[0, 1] * c01 + h[0, 2] * c02)
    h[0, 0], h[1, 1], h[2, 2] = c00 * d, c11 * d, c22 * d
    h[0, 1] = h[1, 0] = c01 * d
    h[0, 2] = h[2, 0] = c02 * d
    h[1, 2] = h[2, 1] = c12 * d


@inner
def w_solve(m, g, mass, length, dten, lk, un, pmat, pvec, emat, evec, held, r, x, fnode, xnode, cvec):
    """x = W^-1 r for one stage (r, x: (lay.size,)) on the factors of :func:`w_matrix`; fnode, xnode (N+1, 3),
    cvec (N,) scratch (the node right-hand sides F, the node velocity increments X, the constraints' G B r_w / g)."""
    lay = m.lay
    n = lay.n_links
    gi = 1.0 / g
    for i in range(3):
        xnode[0, i] = 0.0
        fnode[0, i] = 0.0
    for j in range(n):  # path sums B r_w (held in xnode), F = g M B r_w - G0^T D r_u, and G B r_w / g
        a, b = m.up[j], j + 1
        kw, ku = lay.w + 3 * j, lay.u + 3 * j
        lj, tj, gm = length[j], dten[j], g * mass[b]
        c = 0.0
        for i in range(3):
            rw = r[kw + i]
            c += un[j, i] * rw
            v = xnode[a, i] + lj * rw
            xnode[b, i] = v
            d = tj * r[ku + i]
            fnode[b, i] = gm * v - d
            fnode[a, i] += d
        cvec[j] = lj * c * gi
    for j in range(n - 1, -1, -1):  # leaf to root: F_a += E F_b - v c, or k X_b for a held node b
        a, b = m.up[j], j + 1
        if held[a] > 0.0:
            continue
        kj = lk[j, 1]
        if held[b] > 0.0:
            for i in range(3):
                fnode[a, i] += kj * xnode[b, i] * gi
            continue
        e, ev, c = emat[b], evec[b], cvec[j]
        f0, f1, f2 = fnode[b, 0], fnode[b, 1], fnode[b, 2]
        for i in range(3):
            fnode[a, i] += e[i, 0] * f0 + e[i, 1] * f1 + e[i, 2] * f2 - ev[i] * c
    for j in range(n):  # root to leaf: X_b = P (F_b + k X_a) + p (c + u.X_a), or B r_w / g for a held node b
        a, b = m.up[j], j + 1
        kw, ku = lay.w + 3 * j, lay.u + 3 * j
        xa0, xa1, xa2 = xnode[a, 0], xnode[a, 1], xnode[a, 2]
        if held[b] > 0.0:
            x0, x1, x2 = xnode[b, 0] * gi, xnode[b, 1] * gi, xnode[b, 2] * gi
        else:
            kj = lk[j, 1]
            f0, f1, f2 = fnode[b, 0] + kj * xa0, fnode[b, 1] + kj * xa1, fnode[b, 2] + kj * xa2
            c = cvec[j] + un[j, 0] * xa0 + un[j, 1] * xa1 + un[j, 2] * xa2
            pb, pv = pmat[b], pvec[b]
            x0 = pb[0, 0] * f0 + pb[0, 1] * f1 + pb[0, 2] * f2 + pv[0] * c
            x1 = pb[1, 0] * f0 + pb[1, 1] * f1 + pb[1, 2] * f2 + pv[1] * c
            x2 = pb[2, 0] * f0 + pb[2, 1] * f1 + pb[2, 2] * f2 + pv[2] * c
        xnode[b, 0], xnode[b, 1], xnode[b, 2] = x0, x1, x2
        inv = lk[j, 0]  # x_w = B^-1 X, x_u = (r_u + x_w) / g
        xw0, xw1, xw2 = (x0 - xa0) * inv, (x1 - xa1) * inv, (x2 - xa2) * inv
        x[kw], x[kw + 1], x[kw + 2] = xw0, xw1, xw2
        x[ku], x[ku + 1], x[ku + 2] = (r[ku] + xw0) * gi, (r[ku + 1] + xw1) * gi, (r[ku + 2] + xw2) * gi
    for i in range(lay.q, r.shape[0]):
        x[i] = r[i] * gi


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
def _next_jump(harm, t):
    """The earliest start after t (s) of a ramp-0 harmonic with an amplitude (harm (H, HARM_SIZE)), whose impulse
    ends a step (inf: none). The run's stops leave out such a start at an output time, where the explicit
    steppers end a step anyway but ros34pw2's steps may cross it or, at the cap, end there as a plain step."""
    t_j = math.inf
    for k in range(harm.shape[0]):
        s = harm[k, HARM_START]
        if harm[k, HARM_RAMP] == 0.0 and harm[k, HARM_AMP] != 0.0 and t < s < t_j:
            t_j = s
    return t_j


@inner
def _remesh_due(y, m):
    """Whether the tow-point link of a feed-mode pay-out has left its length range (Python remeshes)."""
    lv = y[m.lay.length]
    return lv > m.pay_lim[LIM_MAX] or lv < m.pay_lim[LIM_MIN]


@inner
def _records(m, wk, mem, vf):
    """Keep the W matrix's inputs from the evaluation just made (wk) in mem (:data:`Memory`): node masses,
    link lengths and tensions, the node drag blocks (:func:`node_drag`) and, after them, 1 for each free link
    and the link directions (N, 3) (:func:`_directions`); their age (mem.sc[MEM_WAGE], in steps) is 0."""
    n = m.lay.n_links
    mem.mass[:] = wk.mass
    mem.length[:] = wk.length
    mem.ten[:] = wk.t[:n]
    node_drag(m, wk, mem.damp, vf)
    k = DRAG_BLOCK * (n + 1)
    for j in range(n):
        mem.damp[k + j] = 1.0 if m.lay.n_slack > 0 and wk.known[j] > 0.0 else 0.0
    k += n
    for j in range(n):
        for i in range(3):
            mem.damp[k + 3 * j + i] = wk.un[j, i]
    mem.sc[MEM_WAGE] = 0.0


@inner
def _directions(mem, n):
    """The link directions (N, 3) that :func:`_records` keeps in mem.damp (a view)."""
    k = (DRAG_BLOCK + 1) * n + DRAG_BLOCK
    return mem.damp[k : k + 3 * n].reshape((n, 3))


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
    rtol, atol and max_step; stop (1,) int64 is read before every step but a call's first (nonzero:
    INTERRUPTED). Steps cross output times and end only at stops, at the start of a ramp-0 harmonic
    (:func:`_next_jump`), at a feed-mode remesh and at t_event (the next control time or the run's end).
    The step that crosses the last of t_out runs on: the call returns at its end (t beyond the last
    output) and keeps it in mem (:data:`tocabs.core.stepper.Memory`), with the step size and the
    derivative at its end, so that the next call first samples that step's interpolant and then goes on
    as one call would have: the steps, and so the outputs, do not depend on how the output times are
    split into calls. Call with a fresh mem after anything that changes the state or the model between
    calls (remeshing); reaching t_event leaves the derivative to be evaluated again (controllers act
    there, between calls).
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
    vf = np.empty(3)
    nl = lay.n_links
    free = mem.damp[DRAG_BLOCK * (nl + 1) : DRAG_BLOCK * (nl + 1) + nl]
    un = _directions(mem, nl)
    dten = np.empty(nl)
    lk = np.empty((nl, 2))
    pmat = np.empty((nl + 1, 3, 3))
    pvec = np.empty((nl + 1, 3))
    emat = np.empty((nl + 1, 3, 3))
    evec = np.empty((nl + 1, 3))
    held = np.empty(nl + 1)
    fnode = np.empty((nl + 1, 3))
    xnode = np.empty((nl + 1, 3))
    cvec = np.empty(nl)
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
    nan_seen = sc[MEM_NAN] > 0.0  # the last try's error was NaN (a collapse fails as NONFINITE)
    have_f0 = sc[MEM_F] > 0.0
    wfac = False  # pmat, pvec, emat, evec factor W for mem's inputs and g = sc[MEM_WG]
    tried = False  # a try made in this call (the flag is read from the second on: a call makes at least one)
    while i_out < n_out:
        if tried and stop[0] != 0:  # f0 is mem.f: valid or not, as the next call should find it
            sc[MEM_F] = 1.0 if have_f0 else 0.0
            sc[MEM_NAN] = 1.0 if nan_seen else 0.0
            return INTERRUPTED, t, h, i_out
        tried = True
        sc[MEM_T] = t
        if not have_f0:
            evaluate(t, y, f0, m, dr, wk)
            stats[STAT_RHS] += 1
            _records(m, wk, mem, vf)
            wfac = False
            have_f0 = True
        while ist < stops.shape[0] and stops[ist] <= t:
            ist += 1
        t_end = t_event
        if ist < stops.shape[0] and stops[ist] < t_end:
            t_end = stops[ist]
        t_end = min(t_end, _next_jump(m.harm, t))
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
        if sc[MEM_WAGE] == 0.0 or abs(g - sc[MEM_WG]) > 1e-6 * g:
            wfac = wfac and g == sc[MEM_WG]
            sc[MEM_WG] = g
        g = sc[MEM_WG]
        if not wfac:
            w_matrix(m, mem.mass, mem.length, mem.ten, mem.damp, un, g, free, dten, lk, pmat, pvec, emat, evec, held)
            wfac = True
        for st in range(4):
            if st == 0:
                r[:] = f0
            else:  # the stages' sums, one stage at a time: a coefficient per stage, not per entry
                for i in range(ny):
                    ytmp[i] = y[i]
                for q in range(st):
                    a = W_A[st, q]
                    for i in range(ny):
                        ytmp[i] += a * stage[q, i]
                evaluate(min(t + W_ALPHA[st] * hs, t_lim), ytmp, r, m, dr, wk)
                for q in range(st):
                    c = W_C[st, q] / hs
                    for i in range(ny):
                        r[i] += c * stage[q, i]
            w_solve(
                m, g, mem.mass, mem.length, dten, lk, un, pmat, pvec, emat, evec, held, r, stage[st], fnode, xnode, cvec
            )
        stats[STAT_RHS] += 3
        sc[MEM_WK] = 0.0
        for i in range(ny):  # the new state, and its error estimate in f1 (free until the step's end is evaluated)
            ynew[i] = y[i]
            f1[i] = 0.0
        for q in range(4):
            wm, we = W_M[q], W_E[q]
            for i in range(ny):
                ynew[i] += wm * stage[q, i]
                f1[i] += we * stage[q, i]
        err = 0.0
        for i in range(ny):
            err += (f1[i] / (atol + rtol * max(abs(y[i]), abs(ynew[i])))) ** 2
        err = math.sqrt(err / n_norm)
        fac = step_factor(err, W_ORDER)
        if not (err <= 1.0):
            stats[STAT_REJECTED] += 1
            nan_seen = err != err
            h = hs * fac
            if sc[MEM_WAGE] > 0.0:  # W from an earlier state: the retry's is this state's
                evaluate(t, y, r, m, dr, wk)
                stats[STAT_RHS] += 1
                _records(m, wk, mem, vf)
                wfac = False
            continue
        nan_seen = False
        h = max(h, hs * fac) if last or snap else hs * fac
        code = accept(ynew, lay, stats)
        if code != OK:
            return code, t, h, i_out
        t_new = t_end if last else (t_snap if snap else t + hs)
        evaluate(t_new, ynew, f1, m, dr, wk)  # the next step's first stage, and the interpolant's end slope
        stats[STAT_RHS] += 1
        keep = hs * (1.0 + 1e-6) >= meth.max_step and h >= meth.max_step and err <= ERR_KEEP
        if keep and sc[MEM_WAGE] + 1.0 < W_KEEP:
            sc[MEM_WAGE] += 1.0
        else:
            _records(m, wk, mem, vf)
            wfac = False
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
    sc[MEM_NAN] = 1.0 if nan_seen else 0.0
    if not t < t_event:  # controllers act here, between calls
        sc[MEM_WK] = 0.0
    return OK, t, h, i_out
