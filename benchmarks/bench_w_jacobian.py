"""ROS34PW2's convergence on the 500 m tow with several approximate Jacobians J_W (a diagnosis, in numpy).

Run: python benchmarks/bench_w_jacobian.py [links [seconds [steps [variants]]]]   (default 40 10 0.1,0.05,0.025 all)

The method of tocabs.core.implicit (its coefficients) at fixed steps, with a dense W = I / (h gamma) - J_W solved
by numpy and the link directions projected after each step, from bench_all's steady start of the 500 m tow
(benchmarks/bench_duel.py); the right-hand side is tocabs' (tocabs.core.rhs.evaluate). Prints the largest node
position error at the end against dopri5 (rtol 1e-11) and the observed orders. J_W variants (u: directions,
w: their rates; exact parts by central differences of the right-hand side):

- link: tocabs' former J_W (d u'/d w = I, d w_j'/d u_k = -S_jk T_k / l_j I, S the tension matrix with unit
  direction cosines), each link's rate damped by its own exact 3x3 block d w_j'/d w_j (tocabs used a scalar
  rate there);
- projected: the same with each link's stiffness projected normal to the link (T_k (I - u_k u_k^T));
- exact: the whole Jacobian;
- exact_rates: tocabs' stiffness, the exact d w'/d w;
- exact_directions: the exact d w'/d u, tocabs' damping;
- top_two: the link J_W with the exact columns d w'/d w of the two links at the tow point;
- node: tocabs' J_W (tocabs.core.implicit), dense: in node coordinates x' = v, v' = -P M^-1 (K x + C v) with
  the node drag blocks C by central differences of the half-links' and the body's drag, mapped to the links by B.
Measured 2026-12-17 (40 links, 10 s, steps 0.1, 0.05, 0.025 s): link to top_two in bench_duel.py's docstring;
node 14.4, 1.69, 0.156 mm (orders 3.09, 3.44), as tocabs' compiled W gives (14.39, 1.691, 0.156 mm through
tocabs.simulate at fixed steps with W formed at every step; 14.32, 1.686, 0.1555 mm with one W kept for up to
3 steps, tocabs.core.implicit.W_KEEP, 2026-12-17).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT / "tests"))

import bench_all as ba  # noqa: E402
from _support import moordyn_cases as mc  # noqa: E402
from tocabs.analysis.simulate import Run  # noqa: E402
from tocabs.core.implicit import GAMMA, W_A, W_ALPHA, W_C, W_M  # noqa: E402
from tocabs.core.layout import BP_CDA, ENV_RHO, LP_CL, LP_CN, LP_CT, LP_D, TP_POS  # noqa: E402
from tocabs.core.loads import _link_fluid_force  # noqa: E402
from tocabs.core.motion import current_at  # noqa: E402
from tocabs.core.rhs import evaluate  # noqa: E402

VARIANTS = ("link", "projected", "exact", "exact_rates", "exact_directions", "top_two", "node")
EPS = 1e-7  # central-difference step on the state


class Problem:
    """The tow's prepared run: y0, the right-hand side and the J_W variants (dense, lay.size square)."""

    def __init__(self, links: int, seconds: float) -> None:
        case = mc.bench_tow(links)
        state = ba.start_state(case)
        system = mc.tocabs_system(case, seconds, 0.1, current=True, motion=True)
        ref = Run(system.with_settings(method="dopri5", rtol=1e-11, atol=1e-11), initial=state)
        ref.execute()
        self.y_ref = ref.y.copy()
        self.run = Run(system, initial=state)
        pr = self.run.pr
        self.lay, self.m, self.dr, self.wk = pr.layout, pr.arrays, pr.drive, pr.work
        self.n = self.lay.n_links
        self.up = np.asarray(self.m.up)

    def f(self, t: float, y: np.ndarray) -> np.ndarray:
        d = np.zeros_like(y)
        evaluate(t, y, d, self.m, self.dr, self.wk)
        return d

    def columns(self, t: float, y: np.ndarray, cols) -> dict[int, np.ndarray]:
        out = {}
        for c in cols:
            yp, ym = y.copy(), y.copy()
            yp[c] += EPS
            ym[c] -= EPS
            out[c] = (self.f(t, yp) - self.f(t, ym)) / (2 * EPS)
        return out

    def jacobian(self, t: float, y: np.ndarray, variant: str) -> np.ndarray:
        n, U, W = self.n, self.lay.u, self.lay.w
        ny = y.shape[0]
        if variant == "exact":
            cols = self.columns(t, y, range(ny))
            return np.column_stack([cols[c] for c in range(ny)])
        self.f(t, y)  # tensions, masses and lengths at the step's start
        if variant == "node":
            return self.node_jacobian(y)
        ten, mass, length = np.array(self.wk.t[:n]), np.array(self.wk.mass), np.array(self.wk.length)
        mu = np.zeros(n + 1)
        mu[1:] = 1.0 / mass[1:]
        g0 = np.zeros((n, n + 1))
        g0[np.arange(n), np.arange(1, n + 1)] = 1.0
        g0[np.arange(n), self.up] = -1.0
        s = g0 @ np.diag(mu) @ g0.T
        u = np.array([y[U + 3 * j : U + 3 * j + 3] / np.linalg.norm(y[U + 3 * j : U + 3 * j + 3]) for j in range(n)])
        jw = np.zeros((ny, ny))
        for j in range(n):
            jw[U + 3 * j : U + 3 * j + 3, W + 3 * j : W + 3 * j + 3] = np.eye(3)
            for k in np.flatnonzero(s[j]):
                p = np.eye(3) - np.outer(u[k], u[k]) if variant == "projected" else np.eye(3)
                jw[W + 3 * j : W + 3 * j + 3, U + 3 * k : U + 3 * k + 3] = -s[j, k] * ten[k] / length[j] * p
        rates = self.columns(t, y, range(W, W + 3 * n))
        for j in range(n):  # each link's own damping block
            for i in range(3):
                c = W + 3 * j + i
                jw[W + 3 * j : W + 3 * j + 3, c] = rates[c][W + 3 * j : W + 3 * j + 3]
        if variant == "exact_rates":
            for c in range(W, W + 3 * n):
                jw[W : W + 3 * n, c] = rates[c][W : W + 3 * n]
        elif variant == "top_two":
            for c in range(W, W + 6):
                jw[W : W + 3 * n, c] = rates[c][W : W + 3 * n]
        elif variant == "exact_directions":
            dirs = self.columns(t, y, range(U, U + 3 * n))
            for c in range(U, U + 3 * n):
                jw[W : W + 3 * n, c] = dirs[c][W : W + 3 * n]
        return jw

    def node_drag(self) -> np.ndarray:
        """C (N+1, 3, 3): -d q_b / d v_b of each node's fluid loads, by central differences of each half-link's
        force (tocabs.core.loads._link_fluid_force, fluid velocity at the link's midpoint) and of the body's drag."""
        m, wk = self.m, self.wk
        rho, zoff = m.env[ENV_RHO], wk.tp[TP_POS + 2]
        c = np.zeros((self.n + 1, 3, 3))
        vf = np.zeros(3)
        for j in range(self.n):
            a, b = self.up[j], j + 1
            current_at(zoff + 0.5 * (wk.pos[a, 2] + wk.pos[b, 2]), m.current, vf)
            d, cn, ct, cl = (m.link_props[j, k] for k in (LP_D, LP_CN, LP_CT, LP_CL))
            for node in (a, b):
                for i in range(3):
                    dv = np.zeros(3)
                    dv[i] = 1e-6
                    h = 0.5 * wk.length[j]
                    f = [np.array(_link_fluid_force(rho, *(wk.vel[node] - vf + sg * dv), *wk.un[j], h, d, cn, ct, cl))
                         for sg in (1.0, -1.0)]  # fmt: skip
                    c[node, :, i] -= (f[0] - f[1]) / 2e-6
        for node in range(1, self.n + 1):
            k = m.node_body[node]
            if k >= 0:
                current_at(zoff + wk.pos[node, 2], m.current, vf)
                v = wk.vel[node] - vf
                sp = np.linalg.norm(v)
                c[node] += 0.5 * rho * m.body_props[k, BP_CDA] * (sp * np.eye(3) + np.outer(v, v) / sp)
        return c

    def node_jacobian(self, y: np.ndarray) -> np.ndarray:
        """J_W from node coordinates: x' = v, v' = -P M^-1 (K_g x + C v), P the constraints' projector, K_g the
        tensions' geometric stiffness, C the node drag blocks; in links u = B^-1 x, w = B^-1 v."""
        n, U, W = self.n, self.lay.u, self.lay.w
        ny = y.shape[0]
        ten, mass, length = np.array(self.wk.t[:n]), np.array(self.wk.mass), np.array(self.wk.length)
        u = np.array(self.wk.un)
        c = self.node_drag()
        e0 = np.zeros((n, n))  # links x nodes 1..n
        e0[np.arange(n), np.arange(n)] = 1.0
        for j in range(n):
            if self.up[j] > 0:
                e0[j, self.up[j] - 1] = -1.0
        e = np.kron(e0, np.eye(3))
        b = np.linalg.solve(e, np.kron(np.diag(length), np.eye(3)))
        g = np.zeros((n, 3 * n))
        for j in range(n):
            g[j, 3 * j : 3 * j + 3] = u[j]
            if self.up[j] > 0:
                g[j, 3 * (self.up[j] - 1) : 3 * self.up[j]] = -u[j]
        minv = np.kron(np.diag(1.0 / mass[1:]), np.eye(3))
        p = np.eye(3 * n) - minv @ g.T @ np.linalg.solve(g @ minv @ g.T, g)
        kg = np.kron(e0.T @ np.diag(ten / length) @ e0, np.eye(3))
        cm = np.zeros((3 * n, 3 * n))
        for k in range(n):
            cm[3 * k : 3 * k + 3, 3 * k : 3 * k + 3] = c[k + 1]
        binv = np.linalg.inv(b)
        jw = np.zeros((ny, ny))
        jw[U : U + 3 * n, W : W + 3 * n] = np.eye(3 * n)
        jw[W : W + 3 * n, U : U + 3 * n] = -binv @ p @ minv @ kg @ b
        jw[W : W + 3 * n, W : W + 3 * n] = -binv @ p @ minv @ cm @ b
        return jw

    def project(self, y: np.ndarray) -> np.ndarray:
        U, W = self.lay.u, self.lay.w
        for j in range(self.n):
            k, kw = U + 3 * j, W + 3 * j
            y[k : k + 3] /= np.linalg.norm(y[k : k + 3])
            y[kw : kw + 3] -= (y[k : k + 3] @ y[kw : kw + 3]) * y[k : k + 3]
        return y

    def integrate(self, h: float, seconds: float, variant: str) -> np.ndarray:
        y, t = self.run.y.copy(), 0.0
        for _ in range(round(seconds / h)):
            w = np.eye(y.shape[0]) / (h * GAMMA) - self.jacobian(t, y, variant)
            stages: list[np.ndarray] = []
            for st in range(4):
                ys = y + sum(W_A[st, q] * stages[q] for q in range(st))
                r = self.f(t + W_ALPHA[st] * h, ys) + sum(W_C[st, q] / h * stages[q] for q in range(st))
                stages.append(np.linalg.solve(w, r))
            y = self.project(y + sum(W_M[q] * stages[q] for q in range(4)))
            t += h
        return y

    def nodes(self, y: np.ndarray) -> np.ndarray:
        U = self.lay.u
        u = np.array([y[U + 3 * j : U + 3 * j + 3] for j in range(self.n)])
        return np.cumsum(np.asarray(self.wk.length)[:, None] * u, axis=0)


def main() -> None:
    links = int(sys.argv[1]) if len(sys.argv) > 1 else 40
    seconds = float(sys.argv[2]) if len(sys.argv) > 2 else 10.0
    steps = [float(h) for h in sys.argv[3].split(",")] if len(sys.argv) > 3 else [0.1, 0.05, 0.025]
    variants = sys.argv[4].split(",") if len(sys.argv) > 4 else VARIANTS
    prob = Problem(links, seconds)
    for variant in variants:
        errors = [float(np.abs(prob.nodes(prob.integrate(h, seconds, variant)) - prob.nodes(prob.y_ref)).max())
                  for h in steps]  # fmt: skip
        orders = [np.log2(errors[i] / errors[i + 1]) for i in range(len(errors) - 1)]
        print(f"{variant}: node errors {', '.join(f'{e * 1e3:.3g}' for e in errors)} mm; "
              f"orders {', '.join(f'{o:.2f}' for o in orders)}", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
