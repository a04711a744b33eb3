"""Rigid towed bodies in the compiled core (paper Eqs. 7-9, 17-19, 22-23, 27-29).

Each rigid body hangs from the lumped mass b at the end of its cable through a spherical joint at
``r`` (body axes, from the mass centre). Its state is the attitude quaternion q (body -> R, scalar
first) and the angular velocity omega in body axes; its position follows from node b. With
nu = (v, omega) in body axes, M = M_RB + M_A about the mass centre and C = [I, -[r]x] (so that the
joint's acceleration is C nu' + omega x v + omega x (omega x r)), Kirchhoff's equations read
    M nu' = f0 - C^T F_b,
    f0 = tau_ext - [omega x (m v + P_a); omega x (I omega + Pi_a) + v_r x P_a] - M_A [omega x v_c; 0],
where (P_a, Pi_a) = M_A (v_r, omega), v_r the velocity relative to a current v_c (uniform around the
body), tau_ext the weight, buoyancy, hydrodynamic-derivative, lifting-surface and seabed-contact loads, and F_b the
force of the body on the cable (body axes). Rigidity of the joint (Eq. 22-23) with Newton's law of
node b gives three equations in F = R F_b (Eqs. 27-28):
    (mu_b I + R W R^T) F - mu_b u_j t_j = R (C M^-1 f0 + omega x v + omega x (omega x r)) - mu_b Q_b,
W = C M^-1 C^T constant (the paper's M-tilde less mu_J), coupled to the tension of the body's link j.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from tocabs.core import contact
from tocabs.core.compiling import entry, gated, inner
from tocabs.core.floating import hull_submergence
from tocabs.core.layout import (
    CMD_FROM,
    CMD_T_FROM,
    CMD_T_TO,
    CMD_TO,
    ENV_G,
    ENV_HAS_SURFACE,
    ENV_RHO,
    ENV_RHO_AIR,
    ENV_Z_SURFACE,
    JOINT,
    RB_ATTACH,
    RB_CB,
    RB_MASS,
    RB_VOLUME,
    SBR_RADIUS,
    SN_ACC,
    SN_ETA,
    SN_VEL,
    SRF_AREA,
    SRF_CD0,
    SRF_CDI,
    SRF_CHORD,
    SRF_LIFT_SLOPE,
    SRF_POS,
    SRF_SPAN,
    SRF_STALL,
    TP_POS,
)
from tocabs.core.motion import current_at, piecewise_linear

rigid_contact = gated("contact", contact.rigid_contact)  # the seabed on the hulls: only for a model with contact


@njit(cache=True)
def quat_matrix(q0, q1, q2, q3, out):
    """Rotation matrix (body -> R) of the unit quaternion (q0, q1, q2, q3), scalar first, into out (3, 3)."""
    out[0, 0] = 1 - 2 * (q2 * q2 + q3 * q3)
    out[0, 1] = 2 * (q1 * q2 - q0 * q3)
    out[0, 2] = 2 * (q1 * q3 + q0 * q2)
    out[1, 0] = 2 * (q1 * q2 + q0 * q3)
    out[1, 1] = 1 - 2 * (q1 * q1 + q3 * q3)
    out[1, 2] = 2 * (q2 * q3 - q0 * q1)
    out[2, 0] = 2 * (q1 * q3 - q0 * q2)
    out[2, 1] = 2 * (q2 * q3 + q0 * q1)
    out[2, 2] = 1 - 2 * (q1 * q1 + q2 * q2)


@njit(cache=True)
def _cross(a0, a1, a2, b0, b1, b2):
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@njit(cache=True)
def commanded_deflection(cmd, k, t):
    """The actuator's position at time t on the ramp cmd[k] (layout CMD_*): the controller command in
    force, rad (tocabs.core.arrays.Drive.srf_cmd). Used by the kernels and by the run loop alike."""
    span = cmd[k, CMD_T_TO] - cmd[k, CMD_T_FROM]
    f = 1.0 if span <= 0.0 else min(1.0, max(0.0, (t - cmd[k, CMD_T_FROM]) / span))
    return cmd[k, CMD_FROM] + f * (cmd[k, CMD_TO] - cmd[k, CMD_FROM])


@njit(cache=True)
def surface_loads(t, rho, k, srf, defl_ptr, defl_t, defl_v, cmd, vr, om, tau, defl_out):
    """Add lift and drag of surface k (a row of srf, layout SRF_*) to tau (6,), body axes; store its
    deflection: the scheduled one plus the controller command (cmd, :func:`commanded_deflection`).

    vr: mass-centre velocity relative to the fluid, om: angular velocity (body axes).
    """
    area = srf[k, SRF_AREA]
    px, py, pz = srf[k, SRF_POS], srf[k, SRF_POS + 1], srf[k, SRF_POS + 2]
    sx, sy, sz = srf[k, SRF_SPAN], srf[k, SRF_SPAN + 1], srf[k, SRF_SPAN + 2]
    cx, cy, cz = srf[k, SRF_CHORD], srf[k, SRF_CHORD + 1], srf[k, SRF_CHORD + 2]
    wx, wy, wz = _cross(om[0], om[1], om[2], px, py, pz)
    vx, vy, vz = vr[0] + wx, vr[1] + wy, vr[2] + wz
    vs = vx * sx + vy * sy + vz * sz
    vx, vy, vz = vx - vs * sx, vy - vs * sy, vz - vs * sz
    v2 = vx * vx + vy * vy + vz * vz
    d0, _ = piecewise_linear(t, defl_t[defl_ptr[k] : defl_ptr[k + 1]], defl_v[defl_ptr[k] : defl_ptr[k + 1]])
    delta = d0 + commanded_deflection(cmd, k, t)
    defl_out[k] = delta
    if v2 <= 0.0 or rho <= 0.0:
        return
    nx, ny, nz = _cross(cx, cy, cz, sx, sy, sz)
    alpha = math.atan2(vx * nx + vy * ny + vz * nz, vx * cx + vy * cy + vz * cz) + delta
    stall = srf[k, SRF_STALL]
    alpha_eff = min(max(alpha, -stall), stall)
    cl = srf[k, SRF_LIFT_SLOPE] * alpha_eff
    cd = srf[k, SRF_CD0] + srf[k, SRF_CDI] * cl * cl
    vmag = math.sqrt(v2)
    qdyn = 0.5 * rho * area * v2
    lx, ly, lz = _cross(sx, sy, sz, vx / vmag, vy / vmag, vz / vmag)
    fx = qdyn * (cl * lx - cd * vx / vmag)
    fy = qdyn * (cl * ly - cd * vy / vmag)
    fz = qdyn * (cl * lz - cd * vz / vmag)
    mx, my, mz = _cross(px, py, pz, fx, fy, fz)
    tau[0] += fx
    tau[1] += fy
    tau[2] += fz
    tau[3] += mx
    tau[4] += my
    tau[5] += mz


@inner(shared=True)
def body_forces_inner(t, m, dr, wk, y):
    """Kinematics and the cable-free generalized force f0 (body axes) of every rigid body.

    Fills wk.rb_rot (R, 3, 3), wk.rb_cg (mass-centre position from the tow point, R axes), wk.rb_vg
    (its velocity in R), wk.rb_vr (velocity relative to the fluid, body axes), wk.rb_f0 (R, 6) and
    wk.srf_defl. Needs wk.pos, wk.vel of the nodes and wk.tp.
    """
    env = m.env
    g = env[ENV_G]
    has_surface = env[ENV_HAS_SURFACE] > 0.0
    vf = wk.scratch[0:3]
    has_sea = wk.sea_now.shape[0] > 0
    for r in range(m.rb_node.shape[0]):
        b = m.rb_node[r]
        row = m.lay.n_links + m.body_props.shape[0] + r  # the body's row of the sea (tocabs.core.waves)
        kq = m.lay.q + 4 * r
        kw = m.lay.omega + 3 * r
        rot = wk.rb_rot[r]
        qn = 1.0 / math.sqrt(y[kq] ** 2 + y[kq + 1] ** 2 + y[kq + 2] ** 2 + y[kq + 3] ** 2)
        quat_matrix(y[kq] * qn, y[kq + 1] * qn, y[kq + 2] * qn, y[kq + 3] * qn, rot)
        om = y[kw : kw + 3]
        ax, ay, az = m.rb_vec[r, RB_ATTACH, 0], m.rb_vec[r, RB_ATTACH, 1], m.rb_vec[r, RB_ATTACH, 2]
        # mass centre = joint - R r; its velocity = v_joint + omega x (-r), all in R
        dx, dy, dz = _cross(om[0], om[1], om[2], -ax, -ay, -az)
        for i in range(3):
            wk.rb_cg[r, i] = wk.pos[b, i] - (rot[i, 0] * ax + rot[i, 1] * ay + rot[i, 2] * az)
            wk.rb_vg[r, i] = wk.vel[b, i] + rot[i, 0] * dx + rot[i, 1] * dy + rot[i, 2] * dz
        z = wk.tp[TP_POS + 2] + wk.rb_cg[r, 2]
        rho_w, rho_a = env[ENV_RHO], env[ENV_RHO_AIR]
        z_s = env[ENV_Z_SURFACE] - (wk.sea_now[row, SN_ETA] if has_sea else 0.0)
        cw, ca = wk.rb_nudot[r, 0:3], wk.rb_nudot[r, 3:6]  # scratch until body_joint_rows fills it
        frac = 1.0  # submerged part: the hull's against the surface, else all or nothing at the mass centre
        hull = m.sb_rigid[r]
        if has_surface and hull[SBR_RADIUS] > 0.0:
            frac = hull_submergence(hull, rot, z, z_s, cw, ca)
        elif has_surface and z < z_s:
            frac = 0.0
        if frac == 1.0 or frac == 0.0:  # the centre of buoyancy of the whole volume
            for i in range(3):
                cw[i] = ca[i] = m.rb_vec[r, RB_CB, i]
        rho = frac * rho_w + (1.0 - frac) * rho_a
        sc = rho / rho_w if rho_w > 0.0 else 1.0  # added mass and derivatives are given for the main fluid
        medium = 0 if frac > 0.0 else 1
        if frac > 0.0:
            current_at(max(z, z_s) if has_surface else z, m.current, vf)
            if has_sea:
                for i in range(3):
                    vf[i] += wk.sea_now[row, SN_VEL + i]
        else:
            vf[:] = 0.0
        wk.rb_medium[r] = medium
        _mass_matrices(m, wk, r, medium, frac, sc)
        v = wk.scratch[3:6]
        vc = wk.scratch[6:9]
        for i in range(3):  # body-axes components: R^T times
            v[i] = rot[0, i] * wk.rb_vg[r, 0] + rot[1, i] * wk.rb_vg[r, 1] + rot[2, i] * wk.rb_vg[r, 2]
            vc[i] = rot[0, i] * vf[0] + rot[1, i] * vf[1] + rot[2, i] * vf[2]
        vr = wk.rb_vr[r]
        for i in range(3):
            vr[i] = v[i] - vc[i]
        tau = wk.rb_f0[r]
        tau[:] = 0.0
        mass, vol = m.rb_scal[r, RB_MASS], m.rb_scal[r, RB_VOLUME]
        # weight at the mass centre, buoyancy at the centre of buoyancy; Z of R in body axes = row 2 of R
        zb0, zb1, zb2 = rot[2, 0], rot[2, 1], rot[2, 2]
        wgt = mass * g
        buoy = -rho_w * frac * vol * g  # the submerged part's, at its centroid; the emerged part's in air
        air = -rho_a * (1.0 - frac) * vol * g
        tau[0] += (wgt + buoy + air) * zb0
        tau[1] += (wgt + buoy + air) * zb1
        tau[2] += (wgt + buoy + air) * zb2
        mx, my, mz = _cross(cw[0], cw[1], cw[2], buoy * zb0, buoy * zb1, buoy * zb2)
        ex, ey, ez = _cross(ca[0], ca[1], ca[2], air * zb0, air * zb1, air * zb2)
        tau[3] += mx + ex
        tau[4] += my + ey
        tau[5] += mz + ez
        bx, by, bz = cw[0], cw[1], cw[2]
        # hydrodynamic derivatives: F += c a (|b| if a == b else b), motions (u v w p q r) = (vr, omega)
        if sc > 0.0:
            for h in range(m.hyd_ptr[r], m.hyd_ptr[r + 1]):
                f, a, bb = m.hyd_idx[h, 0], m.hyd_idx[h, 1], m.hyd_idx[h, 2]
                xa = vr[a] if a < 3 else om[a - 3]
                term = m.hyd_c[h] * sc * xa
                if bb >= 0:
                    xb = vr[bb] if bb < 3 else om[bb - 3]
                    term *= abs(xb) if bb == a else xb
                tau[f] += term
        for k in range(m.srf_ptr[r], m.srf_ptr[r + 1]):
            surface_loads(t, rho, k, m.srf, m.defl_ptr, m.defl_t, m.defl_v, dr.srf_cmd, vr, om, tau, wk.srf_defl)
        rigid_contact(t, m, wk, r, om, tau)  # the seabed on the hull (tocabs.core.contact)
        # Kirchhoff terms with the added mass of the medium the body is in
        ma = m.rb_ma[r]
        pa = wk.rb_pa[r]
        for i in range(6):
            acc = 0.0
            for k in range(3):
                acc += ma[i, k] * vr[k] + ma[i, k + 3] * om[k]
            pa[i] = sc * acc
        inertia = m.rb_inertia[r]
        ix = inertia[0, 0] * om[0] + inertia[0, 1] * om[1] + inertia[0, 2] * om[2]
        iy = inertia[1, 0] * om[0] + inertia[1, 1] * om[1] + inertia[1, 2] * om[2]
        iz = inertia[2, 0] * om[0] + inertia[2, 1] * om[1] + inertia[2, 2] * om[2]
        c0, c1, c2 = _cross(om[0], om[1], om[2], mass * v[0] + pa[0], mass * v[1] + pa[1], mass * v[2] + pa[2])
        tau[0] -= c0
        tau[1] -= c1
        tau[2] -= c2
        c0, c1, c2 = _cross(om[0], om[1], om[2], ix + pa[3], iy + pa[4], iz + pa[5])
        e0, e1, e2 = _cross(vr[0], vr[1], vr[2], pa[0], pa[1], pa[2])
        tau[3] -= c0 + e0
        tau[4] -= c1 + e1
        tau[5] -= c2 + e2
        o0, o1, o2 = _cross(om[0], om[1], om[2], vc[0], vc[1], vc[2])
        for i in range(6):
            tau[i] -= sc * (ma[i, 0] * o0 + ma[i, 1] * o1 + ma[i, 2] * o2)
        if has_sea and frac > 0.0:  # Froude-Krylov rho V a (at the centre of buoyancy) and added mass A a of the waves
            sa = wk.sea_now[row]
            wx, wy, wz = sa[SN_ACC], sa[SN_ACC + 1], sa[SN_ACC + 2]  # R axes; body axes: R^T times
            a0 = rot[0, 0] * wx + rot[1, 0] * wy + rot[2, 0] * wz
            a1 = rot[0, 1] * wx + rot[1, 1] * wy + rot[2, 1] * wz
            a2 = rot[0, 2] * wx + rot[1, 2] * wy + rot[2, 2] * wz
            fk = rho_w * frac * vol
            tau[0] += fk * a0
            tau[1] += fk * a1
            tau[2] += fk * a2
            mx, my, mz = _cross(bx, by, bz, fk * a0, fk * a1, fk * a2)
            tau[3] += mx
            tau[4] += my
            tau[5] += mz
            for i in range(6):
                tau[i] += frac * (ma[i, 0] * a0 + ma[i, 1] * a1 + ma[i, 2] * a2)


@inner
def _mass_matrices(m, wk, r, medium, frac, sc):
    """wk.rb_mi[r] = (M_RB + sc M_A)^-1 and wk.rb_wj[r] = C M^-1 C^T of rigid body r: the model's own in water
    or air, computed where the hull is partly submerged (0 < frac < 1; sc its density over the water's)."""
    if frac == 0.0 or frac == 1.0:
        for i in range(6):  # element by element (tocabs.core.compiling: copies)
            for k in range(6):
                wk.rb_mi[r, i, k] = m.rb_minv[r, medium, i, k]
        for i in range(3):
            for k in range(3):
                wk.rb_wj[r, i, k] = m.rb_w[r, medium, i, k]
    else:
        partly_submerged(m, wk, r, sc)


@inner
def _partly_submerged(m, wk, r, sc):
    """:func:`_mass_matrices` of a hull partly submerged: (M_RB + sc M_A)^-1 and C M^-1 C^T computed."""
    mm = np.empty((6, 6))
    for i in range(6):
        for k in range(6):
            mm[i, k] = sc * m.rb_ma[r, i, k]
    for i in range(3):
        mm[i, i] += m.rb_scal[r, RB_MASS]
        for k in range(3):
            mm[3 + i, 3 + k] += m.rb_inertia[r, i, k]
    mi = np.linalg.inv(mm)
    wk.rb_mi[r] = mi
    ax, ay, az = m.rb_vec[r, RB_ATTACH, 0], m.rb_vec[r, RB_ATTACH, 1], m.rb_vec[r, RB_ATTACH, 2]
    c = np.zeros((3, 6))  # C = [I, -[r]x]
    for i in range(3):
        c[i, i] = 1.0
    c[0, 4], c[0, 5], c[1, 3], c[1, 5], c[2, 3], c[2, 4] = az, -ay, -az, ax, ay, -ax
    wk.rb_wj[r] = c @ mi @ c.T


partly_submerged = gated("floating", _partly_submerged)  # only for rigid bodies that meet a free surface


@inner
def joint_matrix_rows(m, wk, r, u, diag, val):
    """Matrix part of rigid body r's three joint-force rows: K_FF = mu_b I + R W R^T, coupling -mu_b u_j t_j."""
    b = m.rb_node[r]
    j = b - 1
    c = m.lay.n_links + JOINT * r
    mub = 1.0 / wk.mass[b]
    rot = wk.rb_rot[r]
    w3 = wk.rb_wj[r]
    kk = wk.rb_k[r]
    for i in range(3):
        for k in range(3):
            acc = 0.0
            for p in range(3):
                for q in range(3):
                    acc += rot[i, p] * w3[p, q] * rot[k, q]
            kk[i, k] = acc + (mub if i == k else 0.0)
    diag[c] = kk[0, 0]
    diag[c + 1] = kk[1, 1]
    diag[c + 2] = kk[2, 2]
    pos = m.rb_pos[r]
    val[pos[3]] = kk[1, 0]
    val[pos[4]] = kk[2, 0]
    val[pos[5]] = kk[2, 1]
    for i in range(3):
        val[pos[i]] = -mub * u[j, i]


@inner
def body_joint_rows(m, wk, y, u, diag, val, rhs):
    """Add the three joint-force equations of each rigid body to the tension system (after assemble)."""
    for r in range(m.rb_node.shape[0]):
        b = m.rb_node[r]
        c = m.lay.n_links + JOINT * r
        mub = 1.0 / wk.mass[b]
        rot = wk.rb_rot[r]
        joint_matrix_rows(m, wk, r, u, diag, val)
        # right side: R (C M^-1 f0 + omega x v + omega x (omega x r)) - mu_b Q_b, in body axes first
        om = y[m.lay.omega + 3 * r : m.lay.omega + 3 * r + 3]
        minv = wk.rb_mi[r]
        f0 = wk.rb_f0[r]
        nud = wk.rb_nudot[r]
        for i in range(6):
            acc = 0.0
            for k in range(6):
                acc += minv[i, k] * f0[k]
            nud[i] = acc
        ax, ay, az = m.rb_vec[r, RB_ATTACH, 0], m.rb_vec[r, RB_ATTACH, 1], m.rb_vec[r, RB_ATTACH, 2]
        rx, ry, rz = _cross(nud[3], nud[4], nud[5], ax, ay, az)
        vb = wk.scratch[3:6]
        for i in range(3):
            vb[i] = rot[0, i] * wk.rb_vg[r, 0] + rot[1, i] * wk.rb_vg[r, 1] + rot[2, i] * wk.rb_vg[r, 2]
        s0, s1, s2 = _cross(om[0], om[1], om[2], vb[0], vb[1], vb[2])
        o0, o1, o2 = _cross(om[0], om[1], om[2], ax, ay, az)
        t0, t1, t2 = _cross(om[0], om[1], om[2], o0, o1, o2)
        e0, e1, e2 = nud[0] + rx + s0 + t0, nud[1] + ry + s1 + t1, nud[2] + rz + s2 + t2
        for i in range(3):
            rhs[c + i] = rot[i, 0] * e0 + rot[i, 1] * e1 + rot[i, 2] * e2 - mub * wk.q[b, i]


@inner
def body_accelerations(m, wk, y, dydt, ten):
    """Joint forces into the node accelerations' numerators, and q', omega' of every rigid body."""
    for r in range(m.rb_node.shape[0]):
        b = m.rb_node[r]
        c = m.lay.n_links + JOINT * r
        rot = wk.rb_rot[r]
        fx, fy, fz = ten[c], ten[c + 1], ten[c + 2]
        wk.acc[b, 0] += fx
        wk.acc[b, 1] += fy
        wk.acc[b, 2] += fz
        # F_b = R^T F; generalized cable force -C^T F_b = -(F_b, r x F_b)
        f0 = rot[0, 0] * fx + rot[1, 0] * fy + rot[2, 0] * fz
        f1 = rot[0, 1] * fx + rot[1, 1] * fy + rot[2, 1] * fz
        f2 = rot[0, 2] * fx + rot[1, 2] * fy + rot[2, 2] * fz
        wk.rb_fb[r, 0] = -f0
        wk.rb_fb[r, 1] = -f1
        wk.rb_fb[r, 2] = -f2
        ax, ay, az = m.rb_vec[r, RB_ATTACH, 0], m.rb_vec[r, RB_ATTACH, 1], m.rb_vec[r, RB_ATTACH, 2]
        t0, t1, t2 = _cross(ax, ay, az, f0, f1, f2)
        minv = wk.rb_mi[r]
        nud = wk.rb_nudot[r]
        for i in range(6):
            nud[i] -= minv[i, 0] * f0 + minv[i, 1] * f1 + minv[i, 2] * f2
            nud[i] -= minv[i, 3] * t0 + minv[i, 4] * t1 + minv[i, 5] * t2
        kq = m.lay.q + 4 * r
        kw = m.lay.omega + 3 * r
        qn = 1.0 / math.sqrt(y[kq] ** 2 + y[kq + 1] ** 2 + y[kq + 2] ** 2 + y[kq + 3] ** 2)
        q0, q1, q2, q3 = y[kq] * qn, y[kq + 1] * qn, y[kq + 2] * qn, y[kq + 3] * qn
        w0, w1, w2 = y[kw], y[kw + 1], y[kw + 2]
        dydt[kq] = 0.5 * (-q1 * w0 - q2 * w1 - q3 * w2)
        dydt[kq + 1] = 0.5 * (q0 * w0 + q2 * w2 - q3 * w1)
        dydt[kq + 2] = 0.5 * (q0 * w1 - q1 * w2 + q3 * w0)
        dydt[kq + 3] = 0.5 * (q0 * w2 + q1 * w1 - q2 * w0)
        dydt[kw] = nud[3]
        dydt[kw + 1] = nud[4]
        dydt[kw + 2] = nud[5]


@entry
def body_forces(t, m, dr, wk, y):
    """:func:`body_forces_inner` called from Python (kernels call body_forces_inner, which has no Python entry)."""
    body_forces_inner(t, m, dr, wk, y)
