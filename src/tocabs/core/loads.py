"""External loads on links and point bodies (compiled).

Per link, from the link's mean velocity relative to the fluid v and its unit vector u (DESIGN §2):
normal drag -0.5 rho Cn d l |v_n| v_n, tangential drag -0.5 rho Ct pi d l |v_t| v_t, lift
0.5 rho CL d l |v_n|^2 along the part of u normal to v, weight m_l l g and buoyancy -rho g A l along Z.
A link crossing the free surface takes each medium's loads in proportion to its length in it (the
current acts below the surface, still air above). Half of each link's load goes to each end node
(the paper's Q of Eqs. 12, 14, 16).
"""

from __future__ import annotations

import math

from numba import njit

from tocabs.core.motion import current_at

ENV_RHO, ENV_RHO_AIR, ENV_G, ENV_HAS_SURFACE, ENV_Z_SURFACE, ENV_SIZE = 0, 1, 2, 3, 4, 5


@njit(cache=True)
def _link_fluid_force(rho, vr, u, length, props, out):
    """Add the drag and lift of one link in fluid of density rho, relative velocity vr, to out."""
    d, cn, ct, cl = props[0], props[2], props[3], props[4]
    vt = vr[0] * u[0] + vr[1] * u[1] + vr[2] * u[2]
    vn0, vn1, vn2 = vr[0] - vt * u[0], vr[1] - vt * u[1], vr[2] - vt * u[2]
    vn2sum = vn0 * vn0 + vn1 * vn1 + vn2 * vn2
    vn = math.sqrt(vn2sum)
    fn = -0.5 * rho * cn * d * length * vn
    ft = -0.5 * rho * ct * math.pi * d * length * abs(vt) * vt
    out[0] += fn * vn0 + ft * u[0]
    out[1] += fn * vn1 + ft * u[1]
    out[2] += fn * vn2 + ft * u[2]
    if cl != 0.0:
        v2 = vt * vt + vn2sum
        if v2 > 0.0:
            # component of u normal to the flow: u - (u.v) v / |v|^2
            e0, e1, e2 = u[0] - vt * vr[0] / v2, u[1] - vt * vr[1] / v2, u[2] - vt * vr[2] / v2
            en = math.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
            if en > 1e-12:
                fl = 0.5 * rho * cl * d * length * vn2sum / en
                out[0] += fl * e0
                out[1] += fl * e1
                out[2] += fl * e2


@njit(cache=True)
def submerged_fraction(za, zb, z_surface):
    """Fraction of a straight segment from depth za to zb lying below z_surface (Z down)."""
    lo, hi = min(za, zb), max(za, zb)
    if lo >= z_surface:
        return 1.0
    if hi <= z_surface:
        return 0.0
    return (hi - z_surface) / (hi - lo)


@njit(cache=True)
def node_loads(
    up, length, link_props, node_body, body_props, env, current, zoff, pos, vel, u, q, mass, mass_g, scratch
):
    """External force q (N+1, 3), inertial mass and gravitational mass (N+1,) of every node.

    pos: node positions relative to the tow point (R axes), zoff: tow-point depth, so depth = zoff +
    pos[:, 2]. vel: node velocities in R. u: link unit vectors (N, 3). scratch: (9,) work array.
    Point bodies add their weight, buoyancy, drag 0.5 rho CdA |v| v and added mass Ca rho V.
    """
    rho, rho_air, g = env[ENV_RHO], env[ENV_RHO_AIR], env[ENV_G]
    has_surface = env[ENV_HAS_SURFACE] > 0.0
    zs = env[ENV_Z_SURFACE]
    n = up.shape[0]
    q[:, :] = 0.0
    mass[:] = 0.0
    vf = scratch[0:3]
    vr = scratch[3:6]
    f = scratch[6:9]
    for j in range(n):
        a = up[j]
        b = j + 1
        lj = length[j]
        za = zoff + pos[a, 2]
        zb = zoff + pos[b, 2]
        frac = 1.0
        if has_surface:
            frac = submerged_fraction(za, zb, zs)
        f[:] = 0.0
        if rho > 0.0 and frac > 0.0:
            current_at(0.5 * (za + zb), current, vf)
            for i in range(3):
                vr[i] = 0.5 * (vel[a, i] + vel[b, i]) - vf[i]
            _link_fluid_force(frac * rho, vr, u[j], lj, link_props[j], f)
        if has_surface and frac < 1.0 and rho_air > 0.0:
            for i in range(3):
                vr[i] = 0.5 * (vel[a, i] + vel[b, i])
            _link_fluid_force((1.0 - frac) * rho_air, vr, u[j], lj, link_props[j], f)
        m = link_props[j, 1] * lj
        rho_mean = frac * rho + (1.0 - frac) * (rho_air if has_surface else rho)
        f[2] += (m - rho_mean * link_props[j, 5] * lj) * g
        for i in range(3):
            q[a, i] += 0.5 * f[i]
            q[b, i] += 0.5 * f[i]
        mass[a] += 0.5 * m
        mass[b] += 0.5 * m
    mass_g[:] = mass
    for node in range(n + 1):
        k = node_body[node]
        if k < 0:
            continue
        mb, vol, cda, ca = body_props[k, 0], body_props[k, 1], body_props[k, 2], body_props[k, 3]
        z = zoff + pos[node, 2]
        rho_b = rho
        if has_surface and z < zs:
            rho_b = rho_air
            vf[:] = 0.0
        else:
            current_at(z, current, vf)
        sp2 = 0.0
        for i in range(3):
            vr[i] = vel[node, i] - vf[i]
            sp2 += vr[i] * vr[i]
        drag = -0.5 * rho_b * cda * math.sqrt(sp2)
        for i in range(3):
            q[node, i] += drag * vr[i]
        q[node, 2] += (mb - rho_b * vol) * g
        mass[node] += mb + ca * rho_b * vol
        mass_g[node] += mb
