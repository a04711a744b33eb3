"""Seabed contact with friction, and anchored ends (compiled).

Seabed (flat, at z = D in R, Z down). Each node carries the lumped length of cable around it (half of
every link meeting there) and, with it, a contact stiffness and damping: k_n = sum of k_j l_j / 2,
c_n likewise (k_j, c_j per unit length of link j: MoorDyn's kBot d, cBot d). A node at depth z > D
is pushed up by f_n = k_n (z - D) + c_n z', never pulled down (f_n >= 0). Friction acts along the
seabed: the node's horizontal velocity splits into an axial part (along the horizontal projection of
the cable's tangent at the node: the sum of the unit vectors of the links meeting there) and a
lateral part, and each is resisted by the regularised Coulomb law
    f = -mu f_n v / max(|v|, v_reg),
proportional to the sliding speed below v_reg (a viscous creep at v_reg F / (mu f_n) under a load F
below mu f_n), mu f_n in magnitude above it.

Point bodies touch with their lowest point (SBB_EXTENT below their node) by the same law, with
their own stiffness and damping (tocabs.model.seabed.body_contact_law) and the lateral friction
coefficient in every direction (a point body has no axis); their force adds to the node's record.

Anchors. The end node of an anchored cable is held at the anchor by an elastic pin (a stiff spring
and damper, -k (r - r_A) - c r'): the rigid-link tension solve then stays the O(N) tree solve, the
pin stretches by the anchor load / k, and steady state and linearisation need nothing else.
Anchored systems have a ship at rest, so R positions are the tow point's (R(psi) p_tp) plus the
node's offset.
"""

from __future__ import annotations

import math

from numba import njit

from tocabs.core.layout import (
    ANC_C,
    ANC_K,
    ANC_NODE,
    ANC_POS,
    SB_DEPTH,
    SB_MU_AXIAL,
    SB_MU_LATERAL,
    SB_ON,
    SB_VREG,
    SBB_C,
    SBB_EXTENT,
    SBB_K,
    SBL_C,
    SBL_K,
    TP_POS,
    TP_PSI,
)


@njit(cache=True, inline="always")
def contact_loads(m, wk, u):
    """Add the seabed's and the anchors' forces to wk.q (N+1, 3); per-node seabed normal force and
    friction into wk.bed (N+1, 4: vertical force up N, friction x, y N in R, penetration z - D m,
    negative above the seabed; all 0 without seabed contact).

    Needs wk.pos, wk.vel (node positions relative to the tow point and velocities, R axes), wk.tp and
    the link unit vectors u (N, 3).
    """
    n = m.lay.n_links
    bed = wk.bed
    bed[:, :] = 0.0
    if m.seabed[SB_ON] > 0.0:
        _seabed(m, wk, u, n, bed)
    if m.anchor.shape[0] > 0:
        _anchors(m, wk)


@njit(cache=True)
def _seabed(m, wk, u, n, bed):
    sb = m.seabed
    lump = wk.bed_lump
    lump[:, :] = 0.0
    for j in range(n):  # lumped stiffness, damping and tangent of every node
        a = m.up[j]
        b = j + 1
        h = 0.5 * wk.length[j]
        kh, ch = h * m.sb_link[j, SBL_K], h * m.sb_link[j, SBL_C]
        for node in (a, b):
            lump[node, 0] += kh
            lump[node, 1] += ch
            lump[node, 2] += u[j, 0]
            lump[node, 3] += u[j, 1]
    depth = sb[SB_DEPTH] - wk.tp[TP_POS + 2]  # seabed depth below the tow point
    bed[0, 3] = -depth
    mu_a, mu_l, vreg = sb[SB_MU_AXIAL], sb[SB_MU_LATERAL], sb[SB_VREG]
    for node in range(1, n + 1):  # node 0 is the tow point: prescribed
        pen = wk.pos[node, 2] - depth
        bed[node, 3] = pen
        if pen <= 0.0:
            continue
        fn = lump[node, 0] * pen + lump[node, 1] * wk.vel[node, 2]
        if fn <= 0.0:
            continue
        vx, vy = wk.vel[node, 0], wk.vel[node, 1]
        tx, ty = lump[node, 2], lump[node, 3]
        tn = math.sqrt(tx * tx + ty * ty)
        if tn > 1e-6:
            ex, ey = tx / tn, ty / tn
            va = vx * ex + vy * ey
            vl = vy * ex - vx * ey
            fa = -mu_a * fn * va / max(abs(va), vreg)
            fl = -mu_l * fn * vl / max(abs(vl), vreg)
            fx, fy = fa * ex - fl * ey, fa * ey + fl * ex
        else:  # a vertical cable at the node: no axis, lateral friction in every direction
            f = -mu_l * fn / max(math.sqrt(vx * vx + vy * vy), vreg)
            fx, fy = f * vx, f * vy
        wk.q[node, 0] += fx
        wk.q[node, 1] += fy
        wk.q[node, 2] -= fn
        bed[node, 0] = fn
        bed[node, 1] = fx
        bed[node, 2] = fy
    for node in range(1, n + 1):  # point bodies: their lowest point, SBB_EXTENT below the node
        k = m.node_body[node]
        if k < 0 or m.sb_body[k, SBB_K] == 0.0:
            continue
        pen = wk.pos[node, 2] + m.sb_body[k, SBB_EXTENT] - depth
        if pen <= 0.0:
            continue
        fn = m.sb_body[k, SBB_K] * pen + m.sb_body[k, SBB_C] * wk.vel[node, 2]
        if fn <= 0.0:
            continue
        vx, vy = wk.vel[node, 0], wk.vel[node, 1]
        f = -mu_l * fn / max(math.sqrt(vx * vx + vy * vy), vreg)  # no axis: lateral friction every way
        wk.q[node, 0] += f * vx
        wk.q[node, 1] += f * vy
        wk.q[node, 2] -= fn
        bed[node, 0] += fn
        bed[node, 1] += f * vx
        bed[node, 2] += f * vy


@njit(cache=True)
def _anchors(m, wk):
    psi = wk.tp[TP_PSI]
    c, s = math.cos(psi), math.sin(psi)
    p0, p1 = wk.tp[TP_POS], wk.tp[TP_POS + 1]
    tow0, tow1, tow2 = c * p0 - s * p1, s * p0 + c * p1, wk.tp[TP_POS + 2]
    for k in range(m.anchor.shape[0]):
        rec = m.anchor[k]
        node = int(rec[ANC_NODE])
        kk, cc = rec[ANC_K], rec[ANC_C]
        wk.q[node, 0] -= kk * (tow0 + wk.pos[node, 0] - rec[ANC_POS]) + cc * wk.vel[node, 0]
        wk.q[node, 1] -= kk * (tow1 + wk.pos[node, 1] - rec[ANC_POS + 1]) + cc * wk.vel[node, 1]
        wk.q[node, 2] -= kk * (tow2 + wk.pos[node, 2] - rec[ANC_POS + 2]) + cc * wk.vel[node, 2]
