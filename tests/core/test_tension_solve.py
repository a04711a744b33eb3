"""The compiled O(N) tension solve (tocabs.core.tension) against a dense solve of the same system.

Trees are built as real models (chains, several branches at one node and at the tow point, branches
of branches) and numbered by tocabs.core.topology.build_topology. The matrix K and right-hand side are
rebuilt densely here, independently of the compiled assembly, from the formula of the tension.py
module docstring; the tensions are also checked against the physics the formula stands for: with
them, Newton's law gives node accelerations that satisfy every link's acceleration constraint.
"""

from __future__ import annotations

import numpy as np
import pytest

from tocabs import BranchPoint, Cable, CableType, PointBody, Section, System
from tocabs.core.tension import assemble, factor_solve
from tocabs.core.topology import build_topology

WIRE = CableType("wire", diameter=0.01, mass_per_length=1.0)


def cable(name: str, links: int, a: float, parent: tuple[str, float] | None = None, body: str | None = None) -> Cable:
    origin = "tow_point" if parent is None else BranchPoint(*parent)
    return Cable(name, (Section("wire", links * a, links),), origin=origin, body=body)


def chain(rng: np.random.Generator) -> System:
    n = int(rng.integers(1, 15))
    return System((cable("main", n, 2.0, body="b"),), (WIRE,), (PointBody("b", 10.0),))


def star(rng: np.random.Generator) -> System:
    """Four branches leaving one interior node, two more cables leaving the tow point, a body on a branch."""
    cables = [cable("main", 5, 1.5), cable("second", 3, 1.0), cable("third", 1, 0.5)]
    cables += [cable(f"arm{i}", int(rng.integers(1, 4)), 1.0, parent=("main", 3.0)) for i in range(4)]
    cables[-1] = cable("arm3", 2, 1.0, parent=("main", 3.0), body="b")
    return System(tuple(cables), (WIRE,), (PointBody("b", 5.0),))


def branches_of_branches(rng: np.random.Generator) -> System:
    """Each new cable starts at a random node of a random earlier cable (several may share a node)."""
    specs: list[tuple[str, int, float]] = []
    cables = []
    for i in range(int(rng.integers(4, 9))):
        links = int(rng.integers(1, 5))
        a = float(rng.choice([0.5, 1.0, 2.0]))
        if i == 0:
            cables.append(cable("c0", links, a))
        else:
            pname, plinks, pa = specs[int(rng.integers(0, len(specs)))]
            cables.append(cable(f"c{i}", links, a, parent=(pname, pa * int(rng.integers(1, plinks + 1)))))
        specs.append((f"c{i}", links, a))
    return System(tuple(cables), (WIRE,), ())


def children_of(up: np.ndarray) -> list[list[int]]:
    kids: list[list[int]] = [[] for _ in range(len(up) + 1)]
    for j, a in enumerate(up):
        kids[int(a)].append(j)
    return kids


def dense_system(up, length, lrate2, u, w, q, mass, acc_tow):
    """K (N, N) and rhs (N,) from the tension.py docstring, written out term by term."""
    n = len(up)
    kids = children_of(up)
    mu = 1.0 / mass
    k = np.zeros((n, n))
    rhs = np.zeros(n)
    for j in range(n):
        a, b = int(up[j]), j + 1
        k[j, j] += mu[b]
        for c in kids[b]:
            k[j, c] -= mu[b] * (u[j] @ u[c])
        rhs[j] = mu[b] * (u[j] @ q[b]) + length[j] * (w[j] @ w[j]) - lrate2[j]
        if a > 0:
            p = a - 1  # the link whose lower node is a
            k[j, j] += mu[a]
            k[j, p] -= mu[a] * (u[j] @ u[p])
            for s in kids[a]:
                if s != j:
                    k[j, s] += mu[a] * (u[j] @ u[s])
            rhs[j] -= mu[a] * (u[j] @ q[a])
        else:
            rhs[j] -= u[j] @ acc_tow
    return k, rhs


def random_inputs(rng: np.random.Generator, n: int):
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    return dict(
        lrate2=rng.normal(size=n),
        u=u,
        w=rng.normal(size=(n, 3)),
        q=rng.normal(scale=10.0, size=(n + 1, 3)),
        mass=rng.uniform(0.5, 2.0, size=n + 1),
        acc_tow=rng.normal(size=3),
    )


BUILDERS = {"chain": chain, "star": star, "branches_of_branches": branches_of_branches}


@pytest.mark.parametrize("seed", range(8))
@pytest.mark.parametrize("kind", sorted(BUILDERS))
def test_tree_elimination_equals_dense_solve(kind: str, seed: int) -> None:
    rng = np.random.default_rng(1000 * seed + len(kind))
    topo = build_topology(BUILDERS[kind](rng))
    n = topo.n_links
    x = random_inputs(rng, n)
    length = topo.length
    diag, val, rhs, t = np.zeros(n), np.zeros(max(len(topo.row_idx), 1)), np.zeros(n), np.zeros(n)
    assemble(
        topo.up,
        length,
        x["lrate2"],
        x["u"],
        x["w"],
        x["q"],
        x["mass"],
        x["acc_tow"],
        topo.pos_parent,
        topo.sib,
        diag,
        val,
        rhs,
    )
    k_dense, rhs_dense = dense_system(topo.up, length, x["lrate2"], x["u"], x["w"], x["q"], x["mass"], x["acc_tow"])

    # the assembled numbers, read back through the pattern, are the dense lower triangle (fill slots still 0)
    k_stored = np.diag(diag)
    for j in range(n):
        for pos in range(topo.row_ptr[j], topo.row_ptr[j + 1]):
            k_stored[j, topo.row_idx[pos]] = val[pos]
    np.testing.assert_allclose(k_stored, np.tril(k_dense), rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(rhs, rhs_dense, rtol=1e-13, atol=1e-12)
    # the formula describes a symmetric positive definite matrix (K = G M^-1 G^T)
    np.testing.assert_allclose(k_dense, k_dense.T, rtol=0, atol=1e-14)
    assert np.linalg.eigvalsh(k_dense).min() > 0

    factor_solve(topo.row_ptr, topo.row_idx, topo.upd_ptr, topo.upd, diag, val, rhs, t)
    expected = np.linalg.solve(k_dense, rhs_dense)
    # K has entries O(1) and a condition number < 1e3 for these trees: agreement to ~1e-13 is round-off;
    # 1e-10 of the largest tension leaves margin without admitting a wrong elimination (errors O(1))
    np.testing.assert_allclose(t, expected, rtol=0, atol=1e-10 * np.max(np.abs(expected)))

    # physics: Newton's law with these tensions satisfies u_j . (a_b - a_a) = l_j'' - l_j |u_j'|^2
    u, q, mass = x["u"], x["q"], x["mass"]
    force = q.copy()
    for j in range(n):
        force[j + 1] -= t[j] * u[j]
        force[topo.up[j]] += t[j] * u[j]
    acc = force / mass[:, None]
    acc[0] = x["acc_tow"]
    lhs = np.einsum("ji,ji->j", u, acc[1:] - acc[topo.up])
    target = x["lrate2"] - length * np.sum(x["w"] ** 2, axis=1)
    np.testing.assert_allclose(lhs, target, rtol=0, atol=1e-10 * (1 + np.max(np.abs(target))))


def comb(n_main: int) -> System:
    """A main cable of n_main links with a 2-link branch at every third node and three branches at every 30th."""
    cables = [cable("main", n_main, 1.0)]
    for node in range(3, n_main + 1, 3):
        cables.append(cable(f"b{node}", 2, 1.0, parent=("main", float(node))))
        if node % 30 == 0:
            cables += [cable(f"b{node}_{i}", 1, 1.0, parent=("main", float(node))) for i in range(2)]
    return System(tuple(cables), (WIRE,), ())


@pytest.mark.parametrize(
    "build", [lambda n: System((cable("main", n, 1.0),), (WIRE,), ()), comb], ids=["chain", "comb"]
)
def test_pattern_grows_linearly(build) -> None:
    """Stored entries of the factor pattern and elimination updates grow O(N): no fill beyond the cliques."""
    sizes = (60, 600, 3000)
    per_link = []
    for size in sizes:
        topo = build_topology(build(size))
        per_link.append((len(topo.row_idx) / topo.n_links, len(topo.upd) / topo.n_links))
        # every stored entry is a parent link or a link sharing the upper node: <= (max children) per row
        assert np.diff(topo.row_ptr).max() <= 4
    per_link = np.asarray(per_link)
    # entries per link settle to a constant (a chain: (N - 1)/N); 5% allows the end effects at N = 60
    np.testing.assert_allclose(per_link[1:], np.broadcast_to(per_link[-1], per_link[1:].shape), rtol=0.05)
    assert per_link[-1, 0] <= 2.0


def test_chain_pattern_is_tridiagonal() -> None:
    """A plain chain stores exactly one sub-diagonal entry per link below the first, and no updates."""
    topo = build_topology(System((cable("main", 50, 1.0),), (WIRE,), ()))
    assert len(topo.row_idx) == 49
    np.testing.assert_array_equal(topo.row_idx, np.arange(49))
    assert len(topo.upd) == 0
