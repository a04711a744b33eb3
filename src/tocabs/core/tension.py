"""Link tensions from the constraint equations in O(N) (compiled).

For link j from upper node a to lower node b (unit vector u_j from a to b, length l_j), Newton's law
for the lumped masses (paper Eqs. 10-16) put into the acceleration constraint (Eq. 21)
    u_j . (a_b - a_a) = l_j'' - l_j |u_j'|^2
gives one linear equation per link (paper Eqs. 24-26, here with tension positive in a taut link):
    (mu_a + mu_b) t_j - mu_b sum_c (u_j.u_c) t_c - mu_a (u_j.u_p) t_p + mu_a sum_s (u_j.u_s) t_s
        = mu_b u_j.Q_b - mu_a u_j.Q_a + l_j |u_j'|^2 - l_j''
with mu = 1/m, c the links below b, p the link above a, s the other links leaving a. At the tow point
(a = 0) the term mu_a (...) is replaced by u_j . a_tow, since that acceleration is prescribed.
The matrix K = G M^-1 G^T is symmetric positive definite; it is factored as L D L^T eliminating
links from the highest index (the leaves) to the root on the pattern of :mod:`tocabs.core.topology`.
A chain gives the tridiagonal (Thomas) elimination.
"""

from __future__ import annotations

from numba import njit


@njit(cache=True)
def assemble(up, length, lrate2, u, w, q, mass, acc_tow, pos_parent, sib, diag, val, rhs):
    """Fill K (diag (N,), val (nnz,) lower pattern) and the right-hand side rhs (N,).

    lrate2: (N,) second derivative of each link length, m/s^2; u, w: link unit vectors and their
    rates (N, 3); q: node forces (N+1, 3); mass: inertial node masses (N+1,); acc_tow: (3,).
    """
    n = up.shape[0]
    val[:] = 0.0
    for j in range(n):
        a = up[j]
        b = j + 1
        mub = 1.0 / mass[b]
        uj0, uj1, uj2 = u[j, 0], u[j, 1], u[j, 2]
        r = length[j] * (w[j, 0] ** 2 + w[j, 1] ** 2 + w[j, 2] ** 2) - lrate2[j]
        r += mub * (uj0 * q[b, 0] + uj1 * q[b, 1] + uj2 * q[b, 2])
        if a > 0:
            mua = 1.0 / mass[a]
            diag[j] = mua + mub
            r -= mua * (uj0 * q[a, 0] + uj1 * q[a, 1] + uj2 * q[a, 2])
            p = a - 1
            val[pos_parent[j]] = -mua * (uj0 * u[p, 0] + uj1 * u[p, 1] + uj2 * u[p, 2])
        else:
            diag[j] = mub
            r -= uj0 * acc_tow[0] + uj1 * acc_tow[1] + uj2 * acc_tow[2]
        rhs[j] = r
    for k in range(sib.shape[0]):
        j, s, pos = sib[k, 0], sib[k, 1], sib[k, 2]
        mua = 1.0 / mass[up[j]]
        val[pos] = mua * (u[j, 0] * u[s, 0] + u[j, 1] * u[s, 1] + u[j, 2] * u[s, 2])


@njit(cache=True)
def factor_solve(row_ptr, row_idx, upd_ptr, upd, diag, val, rhs, t):
    """Solve K t = rhs in place by leaf-to-root L D L^T elimination (diag, val, rhs are overwritten)."""
    n = diag.shape[0]
    for j in range(n - 1, -1, -1):
        dj = diag[j]
        for k in range(upd_ptr[j], upd_ptr[j + 1]):
            pa, pb, pq = upd[k, 0], upd[k, 1], upd[k, 2]
            val[pq] -= val[pa] * val[pb] / dj
        bj = rhs[j]
        for k in range(row_ptr[j], row_ptr[j + 1]):
            p = row_idx[k]
            v = val[k]
            diag[p] -= v * v / dj
            lv = v / dj
            rhs[p] -= lv * bj
            val[k] = lv
    for j in range(n):
        s = rhs[j] / diag[j]
        for k in range(row_ptr[j], row_ptr[j + 1]):
            s -= val[k] * t[row_idx[k]]
        t[j] = s
