"""The right-hand side of the equations of motion, and output sampling (compiled).

State y (6N,): link unit vectors u (N, 3) then their rates w = u' (N, 3), components in R, positions
relative to the tow point. With node accelerations a from Newton's law and the tensions of
:mod:`tocabs.core.tension`, each link direction obeys the coordinate-free form of paper Eq. 6:
    u'' = (a_b - a_a - l'' u - 2 l' u') / l,
which has no singular orientation (the paper's link angles do, along +-Y of M).
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

from tocabs.core.loads import node_loads
from tocabs.core.motion import TP_ACC, TP_POS, TP_PSI, TP_SIZE, TP_VEL, tow_point
from tocabs.core.tension import assemble, factor_solve

Arrays = namedtuple(
    "Arrays",
    [
        "up",
        "length",
        "lrate",
        "lacc",
        "link_props",
        "child_ptr",
        "child_idx",
        "node_body",
        "body_props",
        "env",
        "current",
        "speed_t",
        "speed_v",
        "head_t",
        "head_v",
        "tp0",
        "harm",
        "row_ptr",
        "row_idx",
        "pos_parent",
        "sib",
        "upd_ptr",
        "upd",
    ],
)
Arrays.__doc__ = "Model arrays for the kernels (see tocabs.core.topology and tocabs.core.arrays)."

Work = namedtuple("Work", ["pos", "vel", "q", "mass", "mass_g", "acc", "diag", "val", "rhs", "t", "tp", "scratch"])
Work.__doc__ = "Scratch arrays of one right-hand-side evaluation; ``t`` holds the link tensions, N."


def make_work(n_links: int, nnz: int) -> Work:
    """Allocate the scratch arrays for a tree of ``n_links`` links with ``nnz`` pattern entries."""
    nn = n_links + 1
    return Work(
        pos=np.zeros((nn, 3)),
        vel=np.zeros((nn, 3)),
        q=np.zeros((nn, 3)),
        mass=np.zeros(nn),
        mass_g=np.zeros(nn),
        acc=np.zeros((nn, 3)),
        diag=np.zeros(n_links),
        val=np.zeros(max(nnz, 1)),
        rhs=np.zeros(n_links),
        t=np.zeros(n_links),
        tp=np.zeros(TP_SIZE),
        scratch=np.zeros(9),
    )


@njit(cache=True)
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
    """dy/dt at time t into dydt; leaves tensions in wk.t and node accelerations in wk.acc."""
    n = m.up.shape[0]
    u = y[: 3 * n].reshape((n, 3))
    w = y[3 * n :].reshape((n, 3))
    tow_point(t, m.speed_t, m.speed_v, m.head_t, m.head_v, m.tp0, m.harm, wk.tp)
    kinematics(m.up, m.length, m.lrate, u, w, wk.tp[TP_VEL : TP_VEL + 3], wk.pos, wk.vel)
    node_loads(
        m.up,
        m.length,
        m.link_props,
        m.node_body,
        m.body_props,
        m.env,
        m.current,
        wk.tp[TP_POS + 2],
        wk.pos,
        wk.vel,
        u,
        wk.q,
        wk.mass,
        wk.mass_g,
        wk.scratch,
    )
    acc_tow = wk.tp[TP_ACC : TP_ACC + 3]
    assemble(m.up, m.length, m.lacc, u, w, wk.q, wk.mass, acc_tow, m.pos_parent, m.sib, wk.diag, wk.val, wk.rhs)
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
    acc[0, :] = acc_tow
    for b in range(1, n + 1):
        mu = 1.0 / wk.mass[b]
        for i in range(3):
            acc[b, i] *= mu
    du = dydt[: 3 * n].reshape((n, 3))
    dw = dydt[3 * n :].reshape((n, 3))
    for j in range(n):
        a = m.up[j]
        b = j + 1
        inv = 1.0 / m.length[j]
        for i in range(3):
            du[j, i] = w[j, i]
            dw[j, i] = (acc[b, i] - acc[a, i] - m.lacc[j] * u[j, i] - 2.0 * m.lrate[j] * w[j, i]) * inv


@njit(cache=True)
def sample(t, y, dydt, m, wk, out_pos, out_ten, out_tow):
    """Outputs at time t: node positions in M (N+1, 3), link tensions (N,), force on the tow point in M (3,).

    The tow-point force is what the cable exerts on the ship: the tensions of the links leaving the
    tow point plus the half-link loads lumped there, less the inertia of that lumped mass. This is
    the quantity that converges as 1/N^2 (REFERENCES V3, "report the force on the tow point").
    """
    evaluate(t, y, dydt, m, wk)
    n = m.up.shape[0]
    u = y[: 3 * n].reshape((n, 3))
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
        if m.up[j] == 0:
            for i in range(3):
                f[i] += wk.t[j] * u[j, i]
    out_tow[0] = c * f[0] + s * f[1]
    out_tow[1] = -s * f[0] + c * f[1]
    out_tow[2] = f[2]
