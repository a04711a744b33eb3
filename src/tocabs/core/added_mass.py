"""Cable added mass: 3x3 node masses and the tension system built on them (compiled; docs/added-mass.md).

A link of diameter d and length l (unstretched) in fluid of density rho displaces rho A l, A = pi d^2 / 4.
Its added mass acts on its acceleration relative to the fluid, with coefficient Can normal to the link
and Cat along it: the tensor rho A l (Can (I - u u^T) + Cat u u^T), scaled by the link's submerged
fraction: in water only (air above a free surface, and a cable in air, add none). Lumped like the
link's own mass, half goes to each end node, so node i has the symmetric mass matrix

    M_i = m_i I + sum over its links of 0.5 rho A l frac (Can (I - u u^T) + Cat u u^T),

with m_i the scalar node mass of :func:`tocabs.core.loads.node_loads`. Nodes that carry a body take
none of the cable's added mass (the body's own added mass stands for the fluid there), so their mass
stays scalar and the rigid-body joint rows are unchanged. Newton's law a_i = M_i^-1 (Q_i + link forces)
put into the link constraints gives the tension system of :mod:`tocabs.core.tension` with each
mu (u_j . u_k) replaced by u_j . M_i^-1 u_k at the shared node i: the same tree pattern, so the
leaf-to-root factorisation stays O(N); per node one 3x3 symmetric inverse, no dense matrices.

Symmetric 3x3 matrices are stored as 6 numbers (xx, yy, zz, xy, xz, yz).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from tocabs.core.compiling import gated, inner
from tocabs.core.layout import (
    ENV_HAS_SURFACE,
    ENV_RHO,
    ENV_Z_SURFACE,
    LP_AREA,
    LP_CAN,
    LP_CAT,
    SN_ETA,
    TP_POS,
)
from tocabs.core.loads import submerged_fraction


def added_mass_nodes(link_props: np.ndarray, rho: float, n_nodes: int, body_nodes: np.ndarray) -> np.ndarray:
    """(N+1,) 1 where a node takes the cable's added mass (0 at body nodes); empty when no link has any
    (both coefficients 0, or rho = 0: not in water): the kernels then keep their scalar-mass path."""
    if rho <= 0.0 or not np.any(link_props[:, [LP_CAN, LP_CAT]] > 0.0):
        return np.zeros(0)
    on = np.ones(n_nodes)
    on[body_nodes] = 0.0
    return on


def along_inverse_mass(minv: np.ndarray, u: np.ndarray) -> np.ndarray:
    """u_k . M_k^-1 u_k (kg^-1) for rows of packed inverse masses minv (K, 6) and unit vectors u (K, 3)."""
    full = np.stack([minv[:, [0, 3, 4]], minv[:, [3, 1, 5]], minv[:, [4, 5, 2]]], axis=1)
    return np.einsum("ki,kij,kj->k", u, full, u)


@njit(cache=True, inline="always")
def _dot_sym(s, ax, ay, az, bx, by, bz):
    """a . S b for the symmetric S stored as (xx, yy, zz, xy, xz, yz)."""
    return (ax * (s[0] * bx + s[3] * by + s[4] * bz) + ay * (s[3] * bx + s[1] * by + s[5] * bz)
            + az * (s[4] * bx + s[5] * by + s[2] * bz))  # fmt: skip


@inner
def node_added_mass(m, wk, u):
    """wk.madd (N+1, 6): each node's added-mass tensor (kg, R axes); wk.minv (N+1, 6): the inverse of its
    mass matrix m_i I + madd_i for the free nodes 1..N (module docstring). Needs wk.pos, wk.length,
    wk.stretch and wk.mass (tocabs.core.loads.node_loads)."""
    env = m.env
    rho = env[ENV_RHO]
    has_surface = env[ENV_HAS_SURFACE] > 0.0
    zs = env[ENV_Z_SURFACE]
    zoff = wk.tp[TP_POS + 2]
    madd = wk.madd
    madd[:, :] = 0.0
    lp = m.link_props
    for j in range(m.up.shape[0]):
        can, cat = lp[j, LP_CAN], lp[j, LP_CAT]
        if can == 0.0 and cat == 0.0:
            continue
        a, b = m.up[j], j + 1
        zs_j = zs - wk.sea_now[j, SN_ETA] if wk.sea_now.shape[0] > 0 else zs  # under waves: the instantaneous surface
        frac = submerged_fraction(zoff + wk.pos[a, 2], zoff + wk.pos[b, 2], zs_j) if has_surface else 1.0
        half = 0.5 * frac * rho * lp[j, LP_AREA] * (wk.length[j] - wk.stretch[j])
        cn = half * can
        ct = half * cat
        dc = ct - cn
        ux, uy, uz = u[j, 0], u[j, 1], u[j, 2]
        for node in (a, b):
            if m.am_node[node] > 0.0:
                s = madd[node]
                s[0] += cn + dc * ux * ux
                s[1] += cn + dc * uy * uy
                s[2] += cn + dc * uz * uz
                s[3] += dc * ux * uy
                s[4] += dc * ux * uz
                s[5] += dc * uy * uz
    minv = wk.minv
    for node in range(1, m.up.shape[0] + 1):
        s = madd[node]
        mi = wk.mass[node]
        xx, yy, zz, xy, xz, yz = s[0] + mi, s[1] + mi, s[2] + mi, s[3], s[4], s[5]
        c00 = yy * zz - yz * yz
        c01 = xz * yz - xy * zz
        c02 = xy * yz - yy * xz
        inv = 1.0 / (xx * c00 + xy * c01 + xz * c02)
        r = minv[node]
        r[0] = c00 * inv
        r[1] = (xx * zz - xz * xz) * inv
        r[2] = (xx * yy - xy * xy) * inv
        r[3] = c01 * inv
        r[4] = c02 * inv
        r[5] = (xy * xz - xx * yz) * inv


@njit(cache=True)
def assemble_added_mass(up, length, lrate2, u, w, q, minv, acc_tow, pos_parent, sib, diag, val, rhs):
    """:func:`tocabs.core.tension.assemble` with the nodes' 3x3 inverse masses minv (N+1, 6) in place of
    the scalar 1/m: K_jk = u_j . M_i^-1 u_k at the node i that links j and k share."""
    n = up.shape[0]
    val[:] = 0.0
    for j in range(n):
        a = up[j]
        b = j + 1
        uj0, uj1, uj2 = u[j, 0], u[j, 1], u[j, 2]
        mb = minv[b]
        r = length[j] * (w[j, 0] ** 2 + w[j, 1] ** 2 + w[j, 2] ** 2) - lrate2[j]
        r += _dot_sym(mb, uj0, uj1, uj2, q[b, 0], q[b, 1], q[b, 2])
        dj = _dot_sym(mb, uj0, uj1, uj2, uj0, uj1, uj2)
        if a > 0:
            ma = minv[a]
            dj += _dot_sym(ma, uj0, uj1, uj2, uj0, uj1, uj2)
            r -= _dot_sym(ma, uj0, uj1, uj2, q[a, 0], q[a, 1], q[a, 2])
            p = a - 1
            val[pos_parent[j]] = -_dot_sym(ma, uj0, uj1, uj2, u[p, 0], u[p, 1], u[p, 2])
        else:
            r -= uj0 * acc_tow[0] + uj1 * acc_tow[1] + uj2 * acc_tow[2]
        diag[j] = dj
        rhs[j] = r
    for k in range(sib.shape[0]):
        j, s, pos = sib[k, 0], sib[k, 1], sib[k, 2]
        val[pos] = _dot_sym(minv[up[j]], u[j, 0], u[j, 1], u[j, 2], u[s, 0], u[s, 1], u[s, 2])


@njit(cache=True, inline="always")
def apply_inverse_mass(minv, f):
    """f[i] <- M_i^-1 f[i] for the nodes 1..N (f (N+1, 3): net forces in, accelerations out)."""
    for node in range(1, f.shape[0]):
        s = minv[node]
        fx, fy, fz = f[node, 0], f[node, 1], f[node, 2]
        f[node, 0] = s[0] * fx + s[3] * fy + s[4] * fz
        f[node, 1] = s[3] * fx + s[1] * fy + s[5] * fz
        f[node, 2] = s[4] * fx + s[5] * fy + s[2] * fz


@inner
def _added_mass_rows(m, wk, u, w, acc_tow):
    """The node masses with the cable's added mass (:func:`node_added_mass`) and the tension system with them
    (:func:`assemble_added_mass`, into wk.diag, wk.val, wk.rhs); u, w (N, 3) link directions and rates, acc_tow
    (3,) the tow point's acceleration."""
    node_added_mass(m, wk, u)
    assemble_added_mass(m.up, wk.length, wk.lacc, u, w, wk.q, wk.minv, acc_tow, m.pos_parent, m.sib, wk.diag,
                        wk.val, wk.rhs)  # fmt: skip


@inner
def _added_mass_accelerations(m, wk, acc):
    """acc (N+1, 3): the nodes' net forces in, their accelerations with the added mass out (wk.minv)."""
    apply_inverse_mass(wk.minv, acc)


added_mass_rows = gated("added_mass", _added_mass_rows)  # compiled only for a model with cable added mass
added_mass_accelerations = gated("added_mass", _added_mass_accelerations)
