"""Compiled helpers of the steady-state and linear analyses: minimal coordinates, finite differences,
and the leaf-to-root equilibrium sweep.

Minimal coordinates. About a reference state y0 at rest (link directions u0, body quaternions q0,
all rates zero), link j moves by two angles a_j = (a_j1, a_j2) along an orthonormal tangent basis
(e_j1, e_j2) of u0_j (``basis`` (N, 2, 3), R axes),
    u_j = cos|a_j| u0_j + sin|a_j|/|a_j| (a_j1 e_j1 + a_j2 e_j2),
and rigid body r by a rotation vector theta_r (body axes), q_r = q0_r * exp(theta_r / 2). The
vector z (2 nq,), nq = 2N + 3R, holds (a, theta) then their rates (a', omega): the link rates are
w_j = a_j1' e_j1 + a_j2' e_j2 and the body rates are the angular velocities omega_r (theta' = omega
to first order). The accelerations in these coordinates are a_jk'' = e_jk . u_j'' and omega_r',
taken from :func:`tocabs.core.rhs.evaluate`; the constraint directions (along u_j, the quaternion
norm) never appear.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

from tocabs.core.bodies import body_forces_inner
from tocabs.core.compiling import entry, inlined, inner
from tocabs.core.layout import (
    BODY_COORDS,
    ENV_G,
    LINK_COORDS,
    LP_MASS,
    RB_ATTACH,
    TP_POS,
    TP_VEL,
    response_layout,
)
from tocabs.core.loads import node_loads
from tocabs.core.motion import frame_motion
from tocabs.core.rhs import contact_loads, evaluate, kinematics, make_outputs, sample_inner

Probe = namedtuple("Probe", "y dydt out")
Probe.__doc__ = (
    "Scratch of one probe of the model: a full state y, its derivative dydt (lay.size,) and one row of "
    "sampled outputs (tocabs.core.rhs.Outputs)."
)


def make_probe(m) -> Probe:
    """Scratch for :func:`respond` on the model m (tocabs.core.arrays.Arrays)."""
    lay = m.lay
    return Probe(np.zeros(lay.size), np.zeros(lay.size), make_outputs(1, lay.n_links, lay.n_rigid, m.srf.shape[0]))


@njit(cache=True)
def _quat_rotate(q, theta, out):
    """out = q * exp(theta / 2): the quaternion q (4,) turned by the rotation vector theta (3,), body axes."""
    th = math.sqrt(theta[0] ** 2 + theta[1] ** 2 + theta[2] ** 2)
    c = math.cos(0.5 * th)
    s = math.sin(0.5 * th) / th if th > 1e-8 else 0.5 - th * th / 48.0
    b0, b1, b2, b3 = c, s * theta[0], s * theta[1], s * theta[2]
    a0, a1, a2, a3 = q[0], q[1], q[2], q[3]
    out[0] = a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3
    out[1] = a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2
    out[2] = a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1
    out[3] = a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0


@njit(cache=True)
def embed(y0, basis, z, lay, y):
    """The full state y of minimal coordinates z (2 nq,) about the reference y0 at rest (module docstring).

    lay: the state layout. Entries of y beyond the links and bodies (variable link lengths) are copied
    from y0.
    """
    n, nr, nq = lay.n_links, lay.n_rigid, lay.nq
    for i in range(y.shape[0]):  # element by element (tocabs.core.compiling: copies)
        y[i] = y0[i]
    for j in range(n):
        a1, a2 = z[2 * j], z[2 * j + 1]
        r1, r2 = z[nq + 2 * j], z[nq + 2 * j + 1]
        th = math.sqrt(a1 * a1 + a2 * a2)
        c = math.cos(th)
        s = math.sin(th) / th if th > 1e-8 else 1.0 - th * th / 6.0
        for i in range(3):
            e1, e2 = basis[j, 0, i], basis[j, 1, i]
            y[lay.u + 3 * j + i] = c * y0[lay.u + 3 * j + i] + s * (a1 * e1 + a2 * e2)
            y[lay.w + 3 * j + i] = r1 * e1 + r2 * e2
    base_q = lay.q
    base_w = lay.omega
    for r in range(nr):
        k = LINK_COORDS * n + BODY_COORDS * r
        _quat_rotate(y0[base_q + 4 * r : base_q + 4 * r + 4], z[k : k + 3], y[base_q + 4 * r : base_q + 4 * r + 4])
        for i in range(3):
            y[base_w + 3 * r + i] = z[nq + k + i]


@njit(cache=True)
def minimal_accelerations(dydt, basis, lay, out):
    """out[:nq] = a'' (2N, tangential parts of the link accelerations) then omega' (3R) from dydt."""
    n = lay.n_links
    for j in range(n):
        for k in range(2):
            acc = 0.0
            for i in range(3):
                acc += basis[j, k, i] * dydt[lay.w + 3 * j + i]
            out[2 * j + k] = acc
    for r in range(lay.n_rigid):
        for i in range(3):
            out[LINK_COORDS * n + BODY_COORDS * r + i] = dydt[lay.omega + 3 * r + i]


@entry(shared=True)
def respond(t, y0, basis, z, m, dr, wk, pb, f):
    """Response f of the model at minimal coordinates z about y0.

    f[:nq]: minimal accelerations; if f is longer, f[nq:] is the packed output record
    (tocabs.core.layout.response_layout) sampled by :func:`tocabs.core.rhs.sample`.
    """
    lay = m.lay
    n, nq = lay.n_links, lay.nq
    embed(y0, basis, z, lay, pb.y)
    if f.shape[0] > nq:
        sample_inner(t, pb.y, pb.dydt, m, dr, wk, pb.out, np.int64(0))  # not the literal 0: the steppers' int64 compile
        rl = response_layout(n, lay.n_rigid)
        o = pb.out
        tow = o.tow[0]
        for i in range(3):  # element by element (tocabs.core.compiling: copies)
            f[nq + rl.tow_force + i] = tow[i]
        f[nq + rl.tow_tension] = math.sqrt(tow[0] ** 2 + tow[1] ** 2 + tow[2] ** 2)
        for j in range(n):
            f[nq + rl.tension + j] = o.ten[0, j]
        for k in range(n + 1):
            for i in range(3):
                f[nq + rl.position + 3 * k + i] = o.pos[0, k, i]
        cols = o.body.shape[2]
        for r in range(o.body.shape[1]):
            for i in range(cols):
                f[nq + rl.body + cols * r + i] = o.body[0, r, i]
    else:
        evaluate(t, pb.y, pb.dydt, m, dr, wk)
    minimal_accelerations(pb.dydt, basis, lay, f)


@entry
def jacobian(t, y0, basis, m, dr, wk, pb, steps, central, wrap, f0, jac):
    """Finite-difference Jacobian jac (nf, K) of :func:`respond` in the first K = len(steps) entries of z.

    steps (K,): difference steps; central: central differences, else forward from f0 (nf,), the
    response at z = 0. wrap (nf,) bool marks angle outputs, whose differences are wrapped to (-pi, pi].
    """
    nf = f0.shape[0]
    z = np.zeros(2 * m.lay.nq)
    fp = np.empty(nf)
    fm = np.empty(nf)
    for k in range(steps.shape[0]):
        h = steps[k]
        z[k] = h
        respond(t, y0, basis, z, m, dr, wk, pb, fp)
        if central:
            z[k] = -h
            respond(t, y0, basis, z, m, dr, wk, pb, fm)
            d = 2.0 * h
        else:
            for i in range(nf):
                fm[i] = f0[i]
            d = h
        z[k] = 0.0
        for i in range(nf):
            df = fp[i] - fm[i]
            if wrap[i]:
                df = (df + math.pi) % (2.0 * math.pi) - math.pi
            jac[i, k] = df / d


# ------------------------------------------------------------------------------------ the sweep


@njit(cache=True)
def _perpendicular(u, e1, e2):
    """An orthonormal pair (e1, e2) normal to the unit vector u, with e1 x e2 = u."""
    k = 0
    if abs(u[1]) < abs(u[k]):
        k = 1
    if abs(u[2]) < abs(u[k]):
        k = 2
    d = u[k]
    for i in range(3):
        e1[i] = (1.0 if i == k else 0.0) - d * u[i]
    nn = math.sqrt(e1[0] ** 2 + e1[1] ** 2 + e1[2] ** 2)
    for i in range(3):
        e1[i] /= nn
    e2[0] = u[1] * e1[2] - u[2] * e1[1]
    e2[1] = u[2] * e1[0] - u[0] * e1[2]
    e2[2] = u[0] * e1[1] - u[1] * e1[0]


@inner
def _half_load(m, wk, j, u, za, vel_tow, lb, out):
    """Half of link j's load (what it puts on each end node) with direction u (3,), upper end at depth za.

    The link is evaluated by :func:`tocabs.core.loads.node_loads` on its own (lb: one-link scratch),
    moving with the tow point as every node does in the steady state.
    """
    up1, nb1, pos2, vel2, u1, q2, mass2, mg2, scratch = lb
    lj = wk.length[j]
    for i in range(3):
        u1[0, i] = u[i]
        pos2[0, i] = 0.0
        pos2[1, i] = lj * u[i]
        vel2[0, i] = vel_tow[i]
        vel2[1, i] = vel_tow[i]
    node_loads(up1, wk.length[j : j + 1], wk.stretch[j : j + 1], m.link_props[j : j + 1], nb1, m.body_props, m.env,
               m.current, za, pos2, vel2, u1, q2, mass2, mg2, scratch, wk.sea_now[:0])  # fmt: skip
    out[0], out[1], out[2] = q2[1, 0], q2[1, 1], q2[1, 2]


@njit(cache=True)
def _turn(u, e1, e2, b1, b2, out):
    """out = cos|b| u + sin|b|/|b| (b1 e1 + b2 e2), a unit vector near u."""
    th = math.sqrt(b1 * b1 + b2 * b2)
    c = math.cos(th)
    s = math.sin(th) / th if th > 1e-8 else 1.0 - th * th / 6.0
    for i in range(3):
        out[i] = c * u[i] + s * (b1 * e1[i] + b2 * e2[i])


@inner
def _link_residual(m, wk, j, other, u, e1, e2, za, vel_tow, lb, h, r):
    """Tangential misalignment r (2,) of u with the force other + half-load(u) its lower node needs."""
    _half_load(m, wk, j, u, za, vel_tow, lb, h)
    g0, g1, g2 = other[0] + h[0], other[1] + h[1], other[2] + h[2]
    gn = math.sqrt(g0 * g0 + g1 * g1 + g2 * g2)
    r[0] = (g0 * e1[0] + g1 * e1[1] + g2 * e1[2]) / gn - (u[0] * e1[0] + u[1] * e1[1] + u[2] * e1[2])
    r[1] = (g0 * e2[0] + g1 * e2[1] + g2 * e2[2]) / gn - (u[0] * e2[0] + u[1] * e2[1] + u[2] * e2[2])


@inner
def _solve_link(m, wk, j, other, u, za, vel_tow, lb):
    """Turn u (3,) in place to the direction of the force its lower node carries: other + half-load(u).

    A 2-D Newton iteration on the tangential misalignment (finite-difference Jacobian, steps of at
    most 0.3 rad); u is kept where that force vanishes (nothing defines the direction).
    """
    h = np.empty(3)
    g = np.empty(3)
    e1 = np.empty(3)
    e2 = np.empty(3)
    ut = np.empty(3)
    r0 = np.empty(2)
    r1 = np.empty(2)
    jac = np.empty((2, 2))
    _half_load(m, wk, j, u, za, vel_tow, lb, h)
    for i in range(3):
        g[i] = other[i] + h[i]
    gn = math.sqrt(g[0] ** 2 + g[1] ** 2 + g[2] ** 2)
    tiny = 1e-12 * m.link_props[j, LP_MASS] * wk.length[j] * max(m.env[ENV_G], 1.0)
    if gn <= tiny:
        return
    for i in range(3):
        u[i] = g[i] / gn
    step = 1e-7
    for _ in range(60):
        _perpendicular(u, e1, e2)
        _link_residual(m, wk, j, other, u, e1, e2, za, vel_tow, lb, h, r0)
        for k in range(2):
            _turn(u, e1, e2, step if k == 0 else 0.0, step if k == 1 else 0.0, ut)
            _link_residual(m, wk, j, other, ut, e1, e2, za, vel_tow, lb, h, r1)
            for i in range(2):
                jac[i, k] = (r1[i] - r0[i]) / step
        det = jac[0, 0] * jac[1, 1] - jac[0, 1] * jac[1, 0]
        if abs(det) > 1e-12:
            b1 = -(jac[1, 1] * r0[0] - jac[0, 1] * r0[1]) / det
            b2 = -(-jac[1, 0] * r0[0] + jac[0, 0] * r0[1]) / det
        else:  # the link's own load turns with it: fall back on a fixed-point step
            b1, b2 = r0[0], r0[1]
        bn = math.sqrt(b1 * b1 + b2 * b2)
        if bn > 0.3:
            b1, b2 = 0.3 * b1 / bn, 0.3 * b2 / bn
        _turn(u, e1, e2, b1, b2, ut)
        u[0], u[1], u[2] = ut[0], ut[1], ut[2]
        if bn < 1e-14:
            break


@njit(cache=True)
def lstsq3(a, b, rcond, x):
    """x = the minimum-norm least-squares solution (3,) of a x = b, a (3, 3), as ``np.linalg.lstsq(a, b, rcond)``.

    One-sided Jacobi SVD (Hestenes: rotate pairs of a's columns until they are orthogonal, a V = U S);
    singular values at most rcond times the largest are treated as zero. Written out because numba's
    lstsq (LAPACK gelsd through its helpers) adds some ten seconds to the first run's compiling. A matrix
    whose largest entry lies beyond 2^+-100 is first scaled, with b, by a power of 2 (exact; x is unchanged):
    the column norms' squares and their products would overflow (entries over ~1e77) or underflow. Unlike
    numpy's, a non-finite a gives x = 0 (no error): the trim then leaves the body as it is.
    """
    u = a.copy()
    b0, b1, b2 = b[0], b[1], b[2]
    big = 0.0
    for i in range(3):
        for j in range(3):
            big = max(big, abs(a[i, j]))
    if big > 2.0**100 or 0.0 < big < 2.0**-100:
        f = math.ldexp(1.0, -math.frexp(big)[1])
        u *= f
        b0, b1, b2 = b0 * f, b1 * f, b2 * f
    v = np.eye(3)
    for _ in range(30):
        rotated = False
        for p in range(2):
            for q in range(p + 1, 3):
                alpha = u[0, p] ** 2 + u[1, p] ** 2 + u[2, p] ** 2
                beta = u[0, q] ** 2 + u[1, q] ** 2 + u[2, q] ** 2
                gamma = u[0, p] * u[0, q] + u[1, p] * u[1, q] + u[2, p] * u[2, q]
                if abs(gamma) <= 1e-15 * math.sqrt(alpha * beta):
                    continue
                rotated = True
                zeta = (beta - alpha) / (2.0 * gamma)
                t = math.copysign(1.0, zeta) / (abs(zeta) + math.sqrt(1.0 + zeta * zeta))
                c = 1.0 / math.sqrt(1.0 + t * t)
                s = c * t
                for i in range(3):
                    up, uq = u[i, p], u[i, q]
                    u[i, p] = c * up - s * uq
                    u[i, q] = s * up + c * uq
                    vp, vq = v[i, p], v[i, q]
                    v[i, p] = c * vp - s * vq
                    v[i, q] = s * vp + c * vq
        if not rotated:
            break
    sig2 = np.empty(3)
    for k in range(3):
        sig2[k] = u[0, k] ** 2 + u[1, k] ** 2 + u[2, k] ** 2
    cut = rcond * rcond * max(sig2[0], sig2[1], sig2[2])
    x[:] = 0.0
    for k in range(3):
        if sig2[k] > cut and sig2[k] > 0.0:
            c = (u[0, k] * b0 + u[1, k] * b1 + u[2, k] * b2) / sig2[k]  # column k of U S is s_k U_k
            for i in range(3):
                x[i] += c * v[i, k]


@inlined
def _body_moment(t, m, dr, wk, y, r, out):
    """Moment (3,) about the attachment point of all loads on rigid body r at rest (body axes)."""
    body_forces_inner(t, m, dr, wk, y)
    f = wk.rb_f0[r]
    ax, ay, az = m.rb_vec[r, RB_ATTACH, 0], m.rb_vec[r, RB_ATTACH, 1], m.rb_vec[r, RB_ATTACH, 2]
    out[0] = f[3] - (ay * f[2] - az * f[1])
    out[1] = f[4] - (az * f[0] - ax * f[2])
    out[2] = f[5] - (ax * f[1] - ay * f[0])


@inner
def _trim(t, m, dr, wk, y, r):
    """Turn rigid body r (its quaternion in y) to where the moment about its attachment vanishes.

    Newton iteration with a finite-difference Jacobian, least-squares steps (an attitude the loads
    leave free, e.g. yaw in still water, is left where it is) of at most 0.5 rad. Returns the
    total rotation applied, rad. Needs wk.pos, wk.vel of the nodes and wk.tp.
    """
    kq = m.lay.q + 4 * r
    q0 = y[kq : kq + 4].copy()
    m0 = np.empty(3)
    m1 = np.empty(3)
    jac = np.empty((3, 3))
    th = np.zeros(3)
    d = np.empty(3)
    moved = 0.0
    step = 1e-7
    for _ in range(60):
        for i in range(4):
            q0[i] = y[kq + i]
        _body_moment(t, m, dr, wk, y, r, m0)
        for k in range(3):
            th[:] = 0.0
            th[k] = step
            _quat_rotate(q0, th, y[kq : kq + 4])
            _body_moment(t, m, dr, wk, y, r, m1)
            for i in range(3):
                jac[i, k] = (m1[i] - m0[i]) / step
        for i in range(3):
            m1[i] = -m0[i]
        lstsq3(jac, m1, 1e-10, d)
        dn = math.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)
        if dn > 0.5:
            d *= 0.5 / dn
            dn = 0.5
        _quat_rotate(q0, d, y[kq : kq + 4])
        moved += dn
        if dn < 1e-14:
            break
    return moved


@entry
def sweep(t, y, m, dr, wk, max_sweeps, tol):
    """Equilibrium of the tree at rest in the steady frame by leaf-to-root sweeps; y updated in place.

    In steady uniform motion every node moves with the tow point, so each link must point along the
    force its lower node carries: the pulls of the links below, the body there, and the half-loads
    of the links meeting there (including its own, which depends on its direction: solved per link).
    Each rigid body is first trimmed (:func:`_trim`); the force it puts on its node is then known.
    Depths (current, free surface) come from the previous sweep, so sweeps repeat until no link
    turns by more than ``tol`` rad. y: full state (its rates are set to zero). Returns the
    number of sweeps and the largest turn in the last one.
    """
    lay = m.lay
    n, nr = lay.n_links, lay.n_rigid
    u = wk.un
    w = wk.wn
    w[:, :] = 0.0
    y[lay.w : lay.q] = 0.0
    y[lay.omega : lay.length] = 0.0
    for j in range(n):
        k = lay.u + 3 * j
        nn = math.sqrt(y[k] ** 2 + y[k + 1] ** 2 + y[k + 2] ** 2)
        for i in range(3):
            u[j, i] = y[k + i] / nn
    frame_motion(t, m, dr, wk.tp)
    vel_tow = wk.tp[TP_VEL : TP_VEL + 3]
    zoff = wk.tp[TP_POS + 2]
    lb = (m.up[:1], m.lone_body, np.zeros((2, 3)), np.zeros((2, 3)),  # up[0] = 0: the lone link's upper node
          np.zeros((1, 3)), np.zeros((2, 3)), np.zeros(2), np.zeros(2), np.zeros(9))  # fmt: skip
    carried = np.zeros((n + 1, 3))
    h_old = np.empty(3)
    h_new = np.empty(3)
    other = np.empty(3)
    unew = np.empty(3)
    change = 0.0
    sweeps = 0
    for _ in range(max_sweeps):
        sweeps += 1
        change = 0.0
        kinematics(m.up, wk.length, wk.lrate, u, w, vel_tow, wk.pos, wk.vel)
        node_loads(m.up, wk.length, wk.stretch, m.link_props, m.node_body, m.body_props, m.env, m.current, zoff,
                   wk.pos, wk.vel, u, wk.q, wk.mass, wk.mass_g, wk.scratch, wk.sea_now)  # fmt: skip
        contact_loads(t, m, wk, u)  # seabed and anchors at the previous sweep's positions
        for b in range(n + 1):
            for i in range(3):
                carried[b, i] = wk.q[b, i]
        for r in range(nr):
            change = max(change, _trim(t, m, dr, wk, y, r))
        if nr > 0:
            body_forces_inner(t, m, dr, wk, y)
        for r in range(nr):  # the body pushes its node with the force f0 it cannot hold itself (R axes)
            b = m.rb_node[r]
            rot = wk.rb_rot[r]
            f = wk.rb_f0[r]
            for i in range(3):
                carried[b, i] += rot[i, 0] * f[0] + rot[i, 1] * f[1] + rot[i, 2] * f[2]
        for j in range(n - 1, -1, -1):
            a = m.up[j]
            b = j + 1
            za = zoff + wk.pos[a, 2]
            _half_load(m, wk, j, u[j], za, vel_tow, lb, h_old)
            for i in range(3):
                other[i] = carried[b, i] - h_old[i]
                unew[i] = u[j, i]
            _solve_link(m, wk, j, other, unew, za, vel_tow, lb)
            _half_load(m, wk, j, unew, za, vel_tow, lb, h_new)
            tj = 0.0
            for i in range(3):
                tj += (other[i] + h_new[i]) * unew[i]
            d = 0.0
            for i in range(3):
                d = max(d, abs(unew[i] - u[j, i]))
                carried[a, i] += tj * unew[i] + h_new[i] - h_old[i]
                u[j, i] = unew[i]
            change = max(change, d)
        if change < tol:
            break
    for j in range(n):
        for i in range(3):
            y[lay.u + 3 * j + i] = u[j, i]
    return sweeps, change
