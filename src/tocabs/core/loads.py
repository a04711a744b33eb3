"""External loads on links and point bodies (compiled).

Per half-link, from its end node's velocity relative to the fluid v and the link's unit vector u,
with l the link's length: normal drag -0.25 rho Cn d l |v_n| v_n, tangential drag
-0.25 rho Ct pi d l |v_t| v_t, lift 0.25 rho CL d l |v_n|^2 along the part of u normal to v (each
half of the link's drag, lift at the node, as MoorDyn applies drag at nodes); weight m_l l g and
buoyancy -rho g A l along Z, half to each end node (the paper's Q of Eqs. 12, 14, 16). The fluid
velocity is taken at the link's midpoint. Where both end nodes move alike this is the link-centred
drag of the link's mean velocity; unlike it, it damps node-to-node (zig-zag) motion, as the
continuum's drag damps every wavelength. A link crossing the free surface takes each medium's loads
in proportion to its length in it (the current acts below the surface, still air above).
"""

from __future__ import annotations

import math

from numba import njit

from tocabs.core.compiling import inner
from tocabs.core.floating import submerged_fraction_of_body
from tocabs.core.layout import (
    BP_CA,
    BP_CDA,
    BP_MASS,
    BP_VOLUME,
    ENV_G,
    ENV_HAS_SURFACE,
    ENV_RHO,
    ENV_RHO_AIR,
    ENV_Z_SURFACE,
    LP_AREA,
    LP_CAN,
    LP_CL,
    LP_CN,
    LP_CT,
    LP_D,
    LP_MASS,
    SN_ACC,
    SN_ETA,
    SN_VEL,
)
from tocabs.core.motion import current_at
from tocabs.core.waves import link_inertia


@njit(cache=True)
def _link_fluid_force(rho, vx, vy, vz, ux, uy, uz, length, d, cn, ct, cl):
    """Drag and lift (3 floats, N) of one link in fluid of density rho at relative velocity v (m/s)."""
    vt = vx * ux + vy * uy + vz * uz
    nx, ny, nz = vx - vt * ux, vy - vt * uy, vz - vt * uz
    vn2 = nx * nx + ny * ny + nz * nz
    fn = -0.5 * rho * cn * d * length * math.sqrt(vn2)
    ft = -0.5 * rho * ct * math.pi * d * length * abs(vt) * vt
    fx, fy, fz = fn * nx + ft * ux, fn * ny + ft * uy, fn * nz + ft * uz
    if cl != 0.0:
        v2 = vt * vt + vn2
        if v2 > 0.0:
            # component of u normal to the flow: u - (u.v) v / |v|^2
            ex, ey, ez = ux - vt * vx / v2, uy - vt * vy / v2, uz - vt * vz / v2
            en = math.sqrt(ex * ex + ey * ey + ez * ez)
            if en > 1e-12:
                fl = 0.5 * rho * cl * d * length * vn2 / en
                fx, fy, fz = fx + fl * ex, fy + fl * ey, fz + fl * ez
    return fx, fy, fz


@njit(cache=True, inline="always")
def _half_link_forces(rho, vel, a, b, cx, cy, cz, u, j, length, d, cn, ct, cl):
    """Fluid forces (6 floats, N) on the halves of link j at its end nodes a and b (vel (N+1, 3), m/s),
    each from that node's velocity relative to the fluid velocity c at the link, along the link's u."""
    ux, uy, uz = u[j, 0], u[j, 1], u[j, 2]
    h = 0.5 * length
    ax, ay, az = _link_fluid_force(rho, vel[a, 0] - cx, vel[a, 1] - cy, vel[a, 2] - cz, ux, uy, uz, h, d, cn, ct, cl)
    bx, by, bz = _link_fluid_force(rho, vel[b, 0] - cx, vel[b, 1] - cy, vel[b, 2] - cz, ux, uy, uz, h, d, cn, ct, cl)
    return ax, ay, az, bx, by, bz


@njit(cache=True)
def submerged_fraction(za, zb, z_surface):
    """Fraction of a straight segment from depth za to zb lying below z_surface (Z down)."""
    lo, hi = min(za, zb), max(za, zb)
    if lo >= z_surface:
        return 1.0
    if hi <= z_surface:
        return 0.0
    return (hi - z_surface) / (hi - lo)


@inner(shared=True)  # evaluate, the steady sweep and its one-link half-loads: compiled once
def node_loads(
    up, length, stretch, link_props, node_body, body_props, env, current, zoff, pos, vel, u, q, mass, mass_g, scratch,
    sea,
):
    """External force q (N+1, 3), inertial mass and gravitational mass (N+1,) of every node.

    length (N,): link (chord) lengths, m; stretch (N,): the elastic part of each (tocabs.core.slack; 0
    for rigid links): mass, weight and buoyancy go with the unstretched length, drag with the chord.
    pos: node positions relative to the tow point (R axes), zoff: tow-point depth, so depth = zoff +
    pos[:, 2]. vel: node velocities in R. u: link unit vectors (N, 3). scratch: (9,) work array.
    Point bodies add their weight, buoyancy, drag 0.5 rho CdA |v| v and added mass Ca rho V, the
    water's for their submerged fraction and the air's for the rest (tocabs.core.floating).
    sea (P, SN_SIZE): the waves at the link midpoints then the point bodies (tocabs.core.waves; no rows without
    waves): their velocity adds to the current, the surface is displaced by their elevation, and their
    acceleration gives the Froude-Krylov and added-mass force rho A l (1 + Can) a_n on links, (1 + Ca) f rho V a
    on point bodies (f their submerged fraction).
    """
    rho, rho_air, g = env[ENV_RHO], env[ENV_RHO_AIR], env[ENV_G]
    has_surface = env[ENV_HAS_SURFACE] > 0.0
    zs = env[ENV_Z_SURFACE]
    n = up.shape[0]
    q[:, :] = 0.0
    mass[:] = 0.0
    vf = scratch[0:3]
    vr = scratch[3:6]
    no_current = current.shape[0] == 0
    has_sea = sea.shape[0] > 0
    for j in range(n):
        a = up[j]
        b = j + 1
        lj = length[j]
        d, cn, ct, cl = link_props[j, LP_D], link_props[j, LP_CN], link_props[j, LP_CT], link_props[j, LP_CL]
        za = zoff + pos[a, 2]
        zb = zoff + pos[b, 2]
        frac = submerged_fraction(za, zb, zs - sea[j, SN_ETA] if has_sea else zs) if has_surface else 1.0
        fa0 = fa1 = fa2 = fb0 = fb1 = fb2 = 0.0
        if rho > 0.0 and frac > 0.0:
            cx = cy = cz = 0.0  # fluid velocity at the link
            if not no_current:
                current_at(0.5 * (za + zb), current, vf)
                cx, cy, cz = vf[0], vf[1], vf[2]
            if has_sea:
                cx, cy, cz = cx + sea[j, SN_VEL], cy + sea[j, SN_VEL + 1], cz + sea[j, SN_VEL + 2]
            fa0, fa1, fa2, fb0, fb1, fb2 = _half_link_forces(frac * rho, vel, a, b, cx, cy, cz, u, j, lj, d, cn, ct, cl)
            if has_sea:  # Froude-Krylov and the cable's added mass (Can) on the water's acceleration
                l0, ux, uy, uz = lj - stretch[j], u[j, 0], u[j, 1], u[j, 2]
                gx, gy, gz = link_inertia(frac * rho, link_props, j, l0, link_props[j, LP_CAN], ux, uy, uz, sea, j)
                fa0, fa1, fa2 = fa0 + 0.5 * gx, fa1 + 0.5 * gy, fa2 + 0.5 * gz
                fb0, fb1, fb2 = fb0 + 0.5 * gx, fb1 + 0.5 * gy, fb2 + 0.5 * gz
        if has_surface and frac < 1.0 and rho_air > 0.0:
            air = (1.0 - frac) * rho_air  # still air above the surface
            g0, g1, g2, g3, g4, g5 = _half_link_forces(air, vel, a, b, 0.0, 0.0, 0.0, u, j, lj, d, cn, ct, cl)
            fa0, fa1, fa2, fb0, fb1, fb2 = fa0 + g0, fa1 + g1, fa2 + g2, fb0 + g3, fb1 + g4, fb2 + g5
        l0 = lj - stretch[j]
        m = link_props[j, LP_MASS] * l0
        rho_mean = frac * rho + (1.0 - frac) * (rho_air if has_surface else rho)
        wz = 0.5 * (m - rho_mean * link_props[j, LP_AREA] * l0) * g
        q[a, 0] += fa0
        q[a, 1] += fa1
        q[a, 2] += fa2 + wz
        q[b, 0] += fb0
        q[b, 1] += fb1
        q[b, 2] += fb2 + wz
        mass[a] += 0.5 * m
        mass[b] += 0.5 * m
    for i in range(mass.shape[0]):  # element by element (tocabs.core.compiling: copies)
        mass_g[i] = mass[i]
    for node in range(n + 1):
        k = node_body[node]
        if k < 0:
            continue
        mb, vol, cda, ca = body_props[k, BP_MASS], body_props[k, BP_VOLUME], body_props[k, BP_CDA], body_props[k, BP_CA]
        z = zoff + pos[node, 2]
        zs_k = zs - sea[n + k, SN_ETA] if has_sea else zs  # the instantaneous surface above the body
        f = submerged_fraction_of_body(body_props[k], z, zs_k) if has_surface else 1.0  # tocabs.core.floating
        if f > 0.0:  # the submerged part: water, relative to the current (at the surface when above it)
            current_at(max(z, zs_k) if has_surface else z, current, vf)
            if has_sea:  # the waves' velocity, and their Froude-Krylov and added-mass force
                fk = (1.0 + ca) * f * rho * vol
                for i in range(3):
                    vf[i] += sea[n + k, SN_VEL + i]
                    q[node, i] += fk * sea[n + k, SN_ACC + i]
            _body_drag(f * rho, cda, vel[node], vf, vr, q[node])
        if f < 1.0:  # the part in still air
            vf[:] = 0.0
            _body_drag((1.0 - f) * rho_air, cda, vel[node], vf, vr, q[node])
        rho_b = f * rho + (1.0 - f) * rho_air if has_surface else rho
        q[node, 2] += (mb - rho_b * vol) * g
        mass[node] += mb + ca * rho_b * vol
        mass_g[node] += mb


@njit(cache=True, inline="always")
def _body_drag(rho, cda, vel, vf, vr, q):
    """Add a point body's drag -0.5 rho CdA |v| v (v = vel - vf, m/s; vr (3,) scratch) to its load q (3,)."""
    sp2 = 0.0
    for i in range(3):
        vr[i] = vel[i] - vf[i]
        sp2 += vr[i] * vr[i]
    drag = -0.5 * rho * cda * math.sqrt(sp2)
    for i in range(3):
        q[i] += drag * vr[i]
