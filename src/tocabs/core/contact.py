"""Seabed contact with friction, and anchored ends (compiled).

Seabed: z = z_b(X, Y) in R (Z down): flat at z = D, a plane D + g . (X, Y), or bilinear on a bathymetry
grid (:func:`seabed_below`), at the node's horizontal position in R (the ship's track, the tow point turned
by the heading, the node's offset; the frame's t = 0 position in the steady frame). Each node carries
the lumped length of cable around it (half of every link meeting there) and, with it, a contact
stiffness and damping: k_n = sum of k_j l_j / 2, c_n likewise (k_j, c_j per unit length of link j:
MoorDyn's kBot d, cBot d). With n the seabed's unit normal out of it (up; (g_x, g_y, -1) / s,
s = sqrt(1 + |g|^2)) and p = (z - z_b) / s the penetration along it (exact for a plane), a node with
p > 0 is pushed along n by f_n = k_n p + c_n v_in (v_in = -v . n, the speed into the seabed), never
pulled (f_n >= 0). Friction acts in the seabed's tangent plane: the sliding velocity v - (v . n) n
splits into an axial part (along the cable's tangent at the node, the sum of the unit vectors of the
links meeting there, projected on the plane) and a lateral part (axial x n), and each is resisted by
the regularised Coulomb law
    f = -mu f_n v / max(|v|, v_reg),
proportional to the sliding speed below v_reg (a viscous creep at v_reg F / (mu f_n) under a load F
below mu f_n), mu f_n in magnitude above it.

Point bodies touch with their lowest point (SBB_EXTENT from their node along -n) by the same law, with
their own stiffness and damping (tocabs.model.seabed.body_contact_law) and the lateral friction
coefficient in every direction (a point body has no axis); their force adds to the node's record.
Rigid bodies touch over their hull, a cylinder cut into strips along the body axis, each taking the
cable's law for its length (:func:`rigid_contact`, called from tocabs.core.bodies.body_forces): forces
and moments on the body; their totals are the body's record wk.rb_bed, added to its node's outputs.

Anchors. The end node of an anchored cable is held at the anchor by an elastic pin (a stiff spring
and damper, -k (r - r_A) - c r'): the rigid-link tension solve then stays the O(N) tree solve, the
pin stretches by the anchor load / k, and steady state and linearisation need nothing else.
Anchored systems have a ship at rest, so R positions are the tow point's (R(psi) p_tp) plus the
node's offset.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from tocabs.core.compiling import borrowed, inlined, inner
from tocabs.core.layout import (
    ANC_C,
    ANC_K,
    ANC_NODE,
    ANC_POS,
    SB_DEPTH,
    SB_GRID,
    SB_GX,
    SB_GY,
    SB_MU_AXIAL,
    SB_MU_LATERAL,
    SB_ON,
    SB_SHAPE,
    SB_TRACK_DT,
    SB_VREG,
    SBB_C,
    SBB_EXTENT,
    SBB_K,
    SBL_C,
    SBL_K,
    SBR_C,
    SBR_COUNT,
    SBR_K,
    SBR_RADIUS,
    SBR_START,
    SBR_STEP,
    TP_POS,
    TP_PSI,
)
from tocabs.core.vessel import track_at


@inner(fastmath={"contract"})  # a * b + c in one rounding (fused), nothing else relaxed
def contact_loads(t, m, wk, u):
    """Add the seabed's and the anchors' forces to wk.q (N+1, 3) at time t, s; per-node seabed normal force
    and friction into wk.bed (N+1, 5: normal force N, friction x, y N in R, penetration m along the
    normal, negative above the seabed, friction z N; all 0 without seabed contact).

    Needs wk.pos, wk.vel (node positions relative to the tow point and velocities, R axes), wk.tp and
    the link unit vectors u (N, 3). The records' arrays are read as borrowed views (no reference counted:
    tocabs.core.compiling.borrowed), which at 10 links halves the kernel's cost.
    """
    n = m.lay.n_links
    bed = borrowed(wk.bed)
    sb = borrowed(m.seabed)
    if sb[SB_ON] > 0.0:
        _seabed(t, m, wk, u, n, sb, bed)  # writes every row of bed
    else:
        bed[:, :] = 0.0
    if borrowed(m.anchor).shape[0] > 0:
        _anchors(m, wk)


def grid_cells(xs: np.ndarray, ys: np.ndarray, z: np.ndarray) -> np.ndarray:
    """The bilinear patches of the grid z (X, Y) on the increasing axes xs (X,), ys (Y,), m: per cell (i, j)
    (X - 1, Y - 1, 4) the coefficients (a, b, c, d) of z = a + b dx + c dy + d dx dy, dx = x - xs[i] and
    dy = y - ys[j] (a the cell's low corner's z, b and c the slopes of its low edges, d the twist), so that
    the kernels find a depth and its gradient with no division."""
    hx, hy = np.diff(xs)[:, None], np.diff(ys)[None, :]
    z00, z10, z01, z11 = z[:-1, :-1], z[1:, :-1], z[:-1, 1:], z[1:, 1:]
    coef = (z00, (z10 - z00) / hx, (z01 - z00) / hy, (z11 - z10 - z01 + z00) / (hx * hy))
    return np.ascontiguousarray(np.stack(coef, axis=-1), dtype=np.float64)


@njit(cache=True)
def bilinear(gx, gy, gc, x, y):
    """:func:`bilinear_inner` called from Python: (z, d/dx, d/dy) with no cell known."""
    z, dx, dy, _, _ = bilinear_inner(gx, gy, gc, x, y, -1, -1)
    return z, dx, dy


@inlined
def bilinear_inner(gx, gy, gc, x, y, i, j):
    """Bilinear interpolation at (x, y) on the increasing axes gx (X,), gy (Y,) of the grid whose cells are
    gc (:func:`grid_cells`), with its gradient (d/dx, d/dy) and the cell (i, j) it lies in; beyond the grid
    the edge values (gradient 0 across that edge). (i, j): a guess at the cell (a neighbouring node's; -1:
    none), tried before a search: where (x, y) lies in it, nothing is clamped or searched (a node's cell is
    most often the node before it's; measured, the grid's contact cost at 1000 links 0.93 of the clamped
    lookup's)."""
    if 0 <= i < gx.shape[0] - 1 and 0 <= j < gy.shape[0] - 1 and gx[i] < x <= gx[i + 1] and gy[j] < y <= gy[j + 1]:
        return _patch(gx, gy, gc, x, y, i, j, True, True)
    cx, cy = min(max(x, gx[0]), gx[-1]), min(max(y, gy[0]), gy[-1])  # beyond the grid: its edge
    i = _cell(gx, cx, i)
    j = _cell(gy, cy, j)
    return _patch(gx, gy, gc, cx, cy, i, j, cx == x, cy == y)


@inlined
def _patch(gx, gy, gc, x, y, i, j, along_x, along_y):
    """z and gradient (d/dx, d/dy) of cell (i, j)'s bilinear patch at (x, y) (:func:`bilinear_inner`), and the
    cell; the gradient's x (y) part 0 unless along_x (along_y): beyond the grid's edge across that axis."""
    dx, dy = x - gx[i], y - gy[j]
    c = gc[i, j]
    a, b, e, d = c[0], c[1], c[2], c[3]
    z = a + b * dx + (e + d * dx) * dy
    return z, b + d * dy if along_x else 0.0, e + d * dx if along_y else 0.0, i, j


@inlined
def _cell(axis, x, guess):
    """The cell c of x on the increasing axis (X,): axis[c] < x <= axis[c + 1], the first (last) cell below
    (beyond) the axis; ``guess`` (a cell of the axis, or -1: none) is returned where it is that cell, else
    it is searched for (as is x at or below the axis' first point, and a guess that is no cell)."""
    last = axis.shape[0] - 2
    if 0 <= guess <= last and axis[guess] < x <= axis[guess + 1]:
        return guess
    return min(max(np.searchsorted(axis, x) - 1, 0), last)


@inlined
def _origin(t, m, wk):
    """X, Y in R of the tow point, m: the ship's track plus the tow point turned by the heading (nodes and
    bodies lie at their offsets from it)."""
    tp = borrowed(wk.tp)
    ox, oy = track_at(t, borrowed(m.sb_track), borrowed(m.seabed)[SB_TRACK_DT])
    c, s = math.cos(tp[TP_PSI]), math.sin(tp[TP_PSI])
    return ox + (c * tp[TP_POS] - s * tp[TP_POS + 1]), oy + (s * tp[TP_POS] + c * tp[TP_POS + 1])


@inlined
def sliding_friction(tx, ty, tz, wx, wy, wz, nx, ny, nz, fn, mu_a, mu_l, vreg):
    """Regularised Coulomb friction (N, R) at a contact of normal force fn >= 0 (N), unit normal n, sliding
    velocity w in the seabed's plane (m/s) and axis t projected on that plane (any length): mu_a along the
    axis, mu_l across it (axial x normal); with no axis (|t| <= 1e-6: the cable or body normal to the
    seabed) mu_l in every direction. Each part -mu f_n v / max(|v|, v_reg) (module docstring) along its unit
    vector e = d / |t|, d = t or t x n (|t x n| = |t|): with v = w . d / |t|, the force is
    -mu f_n (w . d) d / (|t| max(|w . d|, v_reg |t|)), one division and no unit vector."""
    tl = math.sqrt(tx * tx + ty * ty + tz * tz)
    if tl > 1e-6:
        lx, ly, lz = ty * nz - tz * ny, tz * nx - tx * nz, tx * ny - ty * nx  # lateral: axis x normal
        wa = wx * tx + wy * ty + wz * tz
        wl = wx * lx + wy * ly + wz * lz
        fa = -mu_a * fn * wa / (tl * max(abs(wa), vreg * tl))
        fl = -mu_l * fn * wl / (tl * max(abs(wl), vreg * tl))
        return fa * tx + fl * lx, fa * ty + fl * ly, fa * tz + fl * lz
    f = -mu_l * fn / max(math.sqrt(wx * wx + wy * wy + wz * wz), vreg)
    return f * wx, f * wy, f * wz


@inlined
def seabed_below(sb, grid_x, grid_y, grid_c, x, y, i, j):
    """z of the seabed in R, m, at (x, y) in R, m (flat, plane or grid: m.seabed and m.sb_grid_*), its unit
    normal out of it (up; (g_x, g_y, -1) / s with g the gradient), 1 / s, s = sqrt(1 + |g|^2), and the grid
    cell (i, j) of (x, y) (on a grid; (i, j) a guess at it, -1: none, as :func:`bilinear_inner`)."""
    if sb[SB_SHAPE] == SB_GRID:
        return _grid_below(grid_x, grid_y, grid_c, x, y, i, j)
    gx, gy = sb[SB_GX], sb[SB_GY]
    return _below(_plane(sb[SB_DEPTH], gx, gy, x, y), gx, gy, i, j)


@inlined
def _grid_below(grid_x, grid_y, grid_c, x, y, i, j):
    """:func:`seabed_below` on a bathymetry grid."""
    zb, gx, gy, i, j = bilinear_inner(grid_x, grid_y, grid_c, x, y, i, j)
    return _below(zb, gx, gy, i, j)


@inlined
def _below(zb, gx, gy, i, j):
    """:func:`seabed_below`'s result from the seabed's z, m, and gradient (gx, gy) there, and the cell (i, j)."""
    inv = 1.0 / math.sqrt(1.0 + gx * gx + gy * gy)
    return zb, gx * inv, gy * inv, -inv, inv, i, j


@inlined
def _plane(depth, gx, gy, x, y):
    """z of a flat (gradient 0) or plane seabed in R at (x, y) in R, m: depth at the origin, m, gradient (gx, gy)."""
    return depth + gx * x + gy * y


@inlined
def _seabed(t, m, wk, u, n, sb, bed):
    """The seabed's loads on the nodes (module docstring), one pass over them: each node's lumped stiffness,
    damping and tangent from the link ending there and the links leaving it (m.child_ptr, m.child_idx);
    every row of bed written. Each array is read from the records once, borrowed (no reference counted)."""
    pos, vel, q, length = borrowed(wk.pos), borrowed(wk.vel), borrowed(wk.q), borrowed(wk.length)
    law, cptr, cidx = borrowed(m.sb_link), borrowed(m.child_ptr), borrowed(m.child_idx)
    gxs, gys, gcs = borrowed(m.sb_grid_x), borrowed(m.sb_grid_y), borrowed(m.sb_grid_c)
    ox, oy = _origin(t, m, wk)
    ztow = borrowed(wk.tp)[TP_POS + 2]
    zb, nx, ny, nz, inv, ci, cj = seabed_below(sb, gxs, gys, gcs, ox, oy, -1, -1)  # a flat or plane seabed's normal
    bed[0, :] = 0.0
    bed[0, 3] = (ztow - zb) * inv  # along the normal, as every node's
    grid = sb[SB_SHAPE] == SB_GRID
    d0, g_x, g_y = sb[SB_DEPTH], sb[SB_GX], sb[SB_GY]  # a plane's coefficients, read once
    mu_a, mu_l, vreg = sb[SB_MU_AXIAL], sb[SB_MU_LATERAL], sb[SB_VREG]
    for node in range(1, n + 1):  # node 0 is the tow point: prescribed
        x, y = ox + pos[node, 0], oy + pos[node, 1]
        if grid:  # each node's cell tried first where the node before it lay
            zb, nx, ny, nz, inv, ci, cj = _grid_below(gxs, gys, gcs, x, y, ci, cj)
        else:
            zb = _plane(d0, g_x, g_y, x, y)
        pen = (ztow + pos[node, 2] - zb) * inv  # along the normal (exact for a plane)
        fn = fx = fy = fz = 0.0
        if pen > 0.0:
            fn, fx, fy, fz = _node_contact(node, pen, nx, ny, nz, vel, u, length, law, cptr, cidx, mu_a, mu_l, vreg)
            q[node, 0] += fn * nx + fx
            q[node, 1] += fn * ny + fy
            q[node, 2] += fn * nz + fz
        bed[node, 0] = fn
        bed[node, 1] = fx
        bed[node, 2] = fy
        bed[node, 3] = pen
        bed[node, 4] = fz
    if borrowed(m.sb_body).shape[0] > 0:
        _point_bodies(m, wk, n, bed, ox, oy, ztow)


@inlined
def _node_contact(node, pen, nx, ny, nz, vel, u, length, law, cptr, cidx, mu_a, mu_l, vreg):
    """Normal force (N, >= 0) and friction (x, y, z, N in R) on a node at the penetration pen > 0, m, along
    the seabed's unit normal n (module docstring)."""
    j = node - 1  # the link ending at the node, then those leaving it: half of each
    h = 0.5 * length[j]
    kn, cn = h * law[j, SBL_K], h * law[j, SBL_C]
    tx, ty, tz = u[j, 0], u[j, 1], u[j, 2]
    for c in range(cptr[node], cptr[node + 1]):
        j = cidx[c]
        h = 0.5 * length[j]
        kn += h * law[j, SBL_K]
        cn += h * law[j, SBL_C]
        tx, ty, tz = tx + u[j, 0], ty + u[j, 1], tz + u[j, 2]
    vx, vy, vz = vel[node, 0], vel[node, 1], vel[node, 2]
    vn = vx * nx + vy * ny + vz * nz
    fn = kn * pen - cn * vn
    if fn <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    tn = tx * nx + ty * ny + tz * nz
    tx, ty, tz = tx - tn * nx, ty - tn * ny, tz - tn * nz  # the cable's tangent in the seabed's plane
    wx, wy, wz = vx - vn * nx, vy - vn * ny, vz - vn * nz  # the sliding velocity
    fx, fy, fz = sliding_friction(tx, ty, tz, wx, wy, wz, nx, ny, nz, fn, mu_a, mu_l, vreg)
    return fn, fx, fy, fz


@inner
def _point_bodies(m, wk, n, bed, ox, oy, ztow):
    """Point bodies on the seabed: their lowest point, SBB_EXTENT below the node along the normal."""
    sb = m.seabed
    pos, vel, q = wk.pos, wk.vel, wk.q
    gxs, gys, gcs = m.sb_grid_x, m.sb_grid_y, m.sb_grid_c
    mu_a, mu_l, vreg = sb[SB_MU_AXIAL], sb[SB_MU_LATERAL], sb[SB_VREG]
    for node in range(1, n + 1):
        k = m.node_body[node]
        if k < 0 or m.sb_body[k, SBB_K] == 0.0:
            continue
        zb, nx, ny, nz, inv, _, _ = seabed_below(sb, gxs, gys, gcs, ox + pos[node, 0], oy + pos[node, 1], -1, -1)
        pen = (ztow + pos[node, 2] - zb) * inv + m.sb_body[k, SBB_EXTENT]
        if pen <= 0.0:
            continue
        vx, vy, vz = vel[node, 0], vel[node, 1], vel[node, 2]
        vn = vx * nx + vy * ny + vz * nz
        fn = m.sb_body[k, SBB_K] * pen - m.sb_body[k, SBB_C] * vn
        if fn <= 0.0:
            continue
        wx, wy, wz = vx - vn * nx, vy - vn * ny, vz - vn * nz
        fx, fy, fz = sliding_friction(0.0, 0.0, 0.0, wx, wy, wz, nx, ny, nz, fn, mu_a, mu_l, vreg)  # no axis
        q[node, 0] += fn * nx + fx
        q[node, 1] += fn * ny + fy
        q[node, 2] += fn * nz + fz
        bed[node, 0] += fn
        bed[node, 1] += fx
        bed[node, 2] += fy
        bed[node, 4] += fz


@inner
def rigid_contact(t, m, wk, r, om, tau):
    """Add the seabed's force and moment on rigid body r's hull to tau (6,), body axes about the mass
    centre; its total normal force and friction (R axes) into wk.rb_bed[r] (zeros off the seabed).

    The hull (m.sb_rigid[r], layout SBR_*) is a cylinder of radius a along body x cut into strips, closed
    by its two end faces. With n the seabed's normal (out of it), e the body axis and n_p = n - (n . e) e,
    a strip centred at c touches with the deepest point of its circle, c - a w (w = n_p / |n_p|), at the
    penetration p = (z_c - z_b) / s + a |n_p| along the normal; an end face likewise with the deepest
    point of its rim. Each presses by the Winkler law over its footprint on the seabed's plane (the law's
    kBot, cBot per unit area): a strip 2 a dx |n_p| (f_n = (k |n_p|) p + (c |n_p|) v_in, k and c the strip's
    SBR_K, SBR_C), the face facing the seabed pi a^2 |n . e| (k pi a / (2 dx) |n . e|, likewise), never
    pulling, with regularised Coulomb friction in the seabed's plane, axial along e projected on it,
    lateral across. Needs wk.rb_rot, wk.rb_cg, wk.rb_vg (tocabs.core.bodies.body_forces) and om (3,), the
    angular velocity in body axes.
    """
    rec = m.sb_rigid[r]
    out = wk.rb_bed[r]
    out[:] = 0.0
    if m.seabed[SB_ON] == 0.0 or rec[SBR_K] == 0.0:
        return
    rot = wk.rb_rot[r]
    ox, oy = _origin(t, m, wk)
    g0 = (ox + wk.rb_cg[r, 0], oy + wk.rb_cg[r, 1], wk.tp[TP_POS + 2] + wk.rb_cg[r, 2])  # the mass centre in R
    w0 = rot[0, 0] * om[0] + rot[0, 1] * om[1] + rot[0, 2] * om[2]  # angular velocity in R
    w1 = rot[1, 0] * om[0] + rot[1, 1] * om[1] + rot[1, 2] * om[2]
    w2 = rot[2, 0] * om[0] + rot[2, 1] * om[1] + rot[2, 2] * om[2]
    wr = (w0, w1, w2)
    a, step, count = rec[SBR_RADIUS], rec[SBR_STEP], int(rec[SBR_COUNT])
    face = math.pi * a / (2.0 * step)  # an end face's area over a strip's footprint, pi a^2 / (2 a dx)
    by, bz = rec[SBR_START + 1], rec[SBR_START + 2]
    for i in range(count + 2):  # the strips, then the aft and the fore end faces
        if i < count:
            bx, side = rec[SBR_START] + (i + 0.5) * step, 0.0
        else:
            bx, side = rec[SBR_START] + (i - count) * count * step, 2.0 * (i - count) - 1.0  # -1 aft, +1 fore
        _hull_point(m, wk, r, rot, g0, wr, bx, by, bz, a, side, face, rec[SBR_K], rec[SBR_C], tau, out)


@inlined
def _hull_point(m, wk, r, rot, g0, wr, bx, by, bz, a, side, face, kk, cc, tau, out):
    """One strip (side 0) or end face (side -1 aft, +1 fore) of rigid_contact, centred at (bx, by, bz) from
    the mass centre in body axes: its force and moment into tau, its normal force and friction into out."""
    sb = m.seabed
    ex, ey, ez = rot[0, 0], rot[1, 0], rot[2, 0]  # the body's axis in R
    cx = rot[0, 0] * bx + rot[0, 1] * by + rot[0, 2] * bz  # the centre from the mass centre, R
    cy = rot[1, 0] * bx + rot[1, 1] * by + rot[1, 2] * bz
    cz = rot[2, 0] * bx + rot[2, 1] * by + rot[2, 2] * bz
    zb, nx, ny, nz, sn, _, _ = seabed_below(sb, m.sb_grid_x, m.sb_grid_y, m.sb_grid_c, g0[0] + cx, g0[1] + cy, -1, -1)
    ne = nx * ex + ny * ey + nz * ez
    px, py, pz = nx - ne * ex, ny - ne * ey, nz - ne * ez
    pl = math.sqrt(px * px + py * py + pz * pz)
    weight = pl if side == 0.0 else face * max(-side * ne, 0.0)  # the footprint (docstring of rigid_contact)
    pen = (g0[2] + cz - zb) / sn + a * pl
    if pen <= 0.0 or weight == 0.0:
        return
    if pl > 1e-12:  # the contact point: the circle's (rim's) deepest point along -n
        cx, cy, cz = cx - a * px / pl, cy - a * py / pl, cz - a * pz / pl
    w0, w1, w2 = wr
    vx = wk.rb_vg[r, 0] + w1 * cz - w2 * cy
    vy = wk.rb_vg[r, 1] + w2 * cx - w0 * cz
    vz = wk.rb_vg[r, 2] + w0 * cy - w1 * cx
    vn = vx * nx + vy * ny + vz * nz
    fn = weight * (kk * pen - cc * vn)
    if fn <= 0.0:
        return
    sx, sy, sz = vx - vn * nx, vy - vn * ny, vz - vn * nz  # the sliding velocity
    tx, ty, tz = ex - ne * nx, ey - ne * ny, ez - ne * nz  # the axis in the seabed's plane
    fx, fy, fz = sliding_friction(
        tx, ty, tz, sx, sy, sz, nx, ny, nz, fn, sb[SB_MU_AXIAL], sb[SB_MU_LATERAL], sb[SB_VREG]
    )  # (standing: no axis)
    out[0] += fn
    out[1] += fx
    out[2] += fy
    out[3] += fz
    fx, fy, fz = fx + fn * nx, fy + fn * ny, fz + fn * nz
    f0 = rot[0, 0] * fx + rot[1, 0] * fy + rot[2, 0] * fz  # body axes: R^T times
    f1 = rot[0, 1] * fx + rot[1, 1] * fy + rot[2, 1] * fz
    f2 = rot[0, 2] * fx + rot[1, 2] * fy + rot[2, 2] * fz
    q0 = rot[0, 0] * cx + rot[1, 0] * cy + rot[2, 0] * cz
    q1 = rot[0, 1] * cx + rot[1, 1] * cy + rot[2, 1] * cz
    q2 = rot[0, 2] * cx + rot[1, 2] * cy + rot[2, 2] * cz
    tau[0] += f0
    tau[1] += f1
    tau[2] += f2
    tau[3] += q1 * f2 - q2 * f1
    tau[4] += q2 * f0 - q0 * f2
    tau[5] += q0 * f1 - q1 * f0


@inner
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
