"""ros34pw2's stage solve (tocabs.core.implicit.w_matrix, w_solve) against a dense solve of the matrix it stands for.

A Rosenbrock-W method keeps its order for any approximate Jacobian J_W, so a wrong elimination would pass
every convergence and agreement test and show only as lost stability or accuracy per step. Here the
compiled O(N) leaf-to-root elimination is compared with numpy's dense solve of (g I - J_W) x = r, J_W built
independently in link coordinates from the node form of tocabs.core.implicit's docstring:

    u' = w,    w' = -B^-1 P M^-1 (K B u + C B w),    P = I - M^-1 G^T (G M^-1 G^T)^-1 G,

with x = B u the node positions relative to the (held) tow point, K = G0^T diag(T / l) G0 at the floored
tensions w_matrix keeps, C the node drag blocks of node_drag and G the rows of the constrained links (a free
link has none). The case is a branched tree (a branch off a branch, a free end, two point bodies) in a
sheared current, so that every node's drag block is a full 3x3 and the elimination meets branch nodes.
Measured: relative difference 3.8e-16 to 1.15e-15 at g = 1 / (h gamma) for h = 1, 0.1, 1e-3 s with every
link constrained, 4.0e-16 to 1.13e-15 with links 3 and 12 free; the bound 1e-12 allows the round-off of the
dense solve (condition numbers up to 30).
"""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from tocabs import (
    BranchPoint,
    Cable,
    CableType,
    Environment,
    InitialState,
    PointBody,
    Section,
    Ship,
    SimulationSettings,
    System,
)
from tocabs.analysis.simulate import Run
from tocabs.core.implicit import GAMMA, node_drag, w_matrix, w_solve
from tocabs.core.layout import BP_CDA, ENV_RHO, ENV_RHO_AIR, LP_CN, LP_CT, LP_D, TP_POS
from tocabs.core.loads import _link_fluid_force, submerged_fraction
from tocabs.core.motion import current_at
from tocabs.core.rhs import evaluate
from tocabs.core.stepper import DRAG_BLOCK


@njit(cache=False)
def _compiled_solve(m, wk, mass, length, ten, g, free, r):
    """x = W^-1 r by w_matrix and w_solve, with the drag blocks and floored tensions they used."""
    nl = m.lay.n_links
    damp = np.zeros(DRAG_BLOCK * (nl + 1) + nl)
    vf = np.empty(3)
    node_drag(m, wk, damp, vf)
    dten, lk, un = np.empty(nl), np.empty((nl, 2)), wk.un  # the directions of the evaluation of y in wk
    pmat, pvec = np.empty((nl + 1, 3, 3)), np.empty((nl + 1, 3))
    emat, evec = np.empty((nl + 1, 3, 3)), np.empty((nl + 1, 3))
    held, fnode, xnode, cvec = np.empty(nl + 1), np.empty((nl + 1, 3)), np.empty((nl + 1, 3)), np.empty(nl)
    w_matrix(m, mass, length, ten, damp, un, g, free, dten, lk, pmat, pvec, emat, evec, held)
    x = np.zeros_like(r)
    w_solve(m, g, mass, length, dten, lk, un, pmat, pvec, emat, evec, held, r, x, fnode, xnode, cvec)
    return x, damp[: DRAG_BLOCK * (nl + 1)], dten


def _dense_w(lay, up: np.ndarray, y: np.ndarray, mass: np.ndarray, length: np.ndarray, ten: np.ndarray,
             damp: np.ndarray, free: np.ndarray, g: float) -> np.ndarray:  # fmt: skip
    """g I - J_W (lay.size square) from the node form (module docstring), nodes 1..N (node 0 held)."""
    n, cu, cw = lay.n_links, lay.u, lay.w
    u = np.array([y[cu + 3 * j : cu + 3 * j + 3] / np.linalg.norm(y[cu + 3 * j : cu + 3 * j + 3]) for j in range(n)])
    e0 = np.eye(n)  # link-node incidence, nodes 1..N
    for j in range(n):
        if up[j] > 0:
            e0[j, up[j] - 1] = -1.0
    b = np.linalg.solve(np.kron(e0, np.eye(3)), np.kron(np.diag(length), np.eye(3)))
    rows = [j for j in range(n) if free[j] == 0.0]
    gm = np.zeros((len(rows), 3 * n))
    for i, j in enumerate(rows):
        gm[i, 3 * j : 3 * j + 3] = u[j]
        if up[j] > 0:
            gm[i, 3 * (up[j] - 1) : 3 * up[j]] = -u[j]
    minv = np.kron(np.diag(1.0 / mass[1:]), np.eye(3))
    p = np.eye(3 * n) - minv @ gm.T @ np.linalg.solve(gm @ minv @ gm.T, gm)
    kg = np.kron(e0.T @ np.diag(ten / length) @ e0, np.eye(3))
    cm = np.zeros((3 * n, 3 * n))
    for k in range(n):
        d = damp[DRAG_BLOCK * (k + 1) : DRAG_BLOCK * (k + 2)]
        cm[3 * k : 3 * k + 3, 3 * k : 3 * k + 3] = [[d[0], d[3], d[4]], [d[3], d[1], d[5]], [d[4], d[5], d[2]]]
    binv = np.linalg.inv(b)
    jw = np.zeros((lay.size, lay.size))
    jw[cu : cu + 3 * n, cw : cw + 3 * n] = np.eye(3 * n)
    jw[cw : cw + 3 * n, cu : cu + 3 * n] = -binv @ p @ minv @ kg @ b
    jw[cw : cw + 3 * n, cw : cw + 3 * n] = -binv @ p @ minv @ cm @ b
    return g * np.eye(lay.size) - jw


def _tree() -> System:
    wire = CableType("w", 0.02, 1.5, normal_drag=1.2, tangential_drag=0.01)
    cables = (
        Cable("main", (Section("w", 100.0, 10),), body="b1"),
        Cable("s1", (Section("w", 30.0, 4),), origin=BranchPoint("main", 40.0), body="b2"),
        Cable("s2", (Section("w", 20.0, 3),), origin=BranchPoint("main", 70.0)),
        Cable("s3", (Section("w", 10.0, 3),), origin=BranchPoint("s1", 15.0)),
    )
    bodies = (PointBody("b1", 300.0, volume=0.05, drag_area=0.5), PointBody("b2", 80.0, drag_area=0.2))
    current = ((0.0, 0.3, 0.1, 0.0), (200.0, -0.2, 0.3, 0.0))
    return System(cables, (wire,), bodies, ship=Ship(speed=2.0), environment=Environment(current=current),
                  simulation=SimulationSettings(start="straight"))  # fmt: skip


@pytest.mark.parametrize("free_links", [(), (3, 12)])
def test_stage_solve_is_the_dense_solve_on_a_branched_tree(free_links: tuple[int, ...]) -> None:
    run = Run(_tree())
    pr = run.pr
    m, wk, lay = pr.arrays, pr.work, pr.layout
    n = lay.n_links
    y = run.y.copy()
    evaluate(0.0, y, np.zeros_like(y), m, pr.drive, wk)
    mass, length, ten = np.array(wk.mass), np.array(wk.length), np.array(wk.t[:n])
    free = np.zeros(n)
    free[list(free_links)] = 1.0
    rng = np.random.default_rng(1)
    for h in (1.0, 0.1, 1e-3):
        g = 1.0 / (h * GAMMA)
        r = rng.standard_normal(lay.size)
        x, damp, dten = _compiled_solve(m, wk, mass, length, ten, g, free, r)
        assert np.all(np.abs(damp[DRAG_BLOCK : DRAG_BLOCK + 3]) > 0.0)  # the drag blocks are exercised
        dense = np.linalg.solve(_dense_w(lay, np.asarray(m.up), y, mass, length, dten, damp, free, g), r)
        assert np.linalg.norm(x - dense) < 1e-12 * np.linalg.norm(dense), h


@njit(cache=False)
def _drag_blocks(m, wk):
    damp = np.zeros(DRAG_BLOCK * (m.lay.n_links + 1))
    node_drag(m, wk, damp, np.empty(3))
    return damp


def _finite_difference_blocks(m, wk, surface: float | None) -> np.ndarray:
    """-d q_b / d v_b (N+1, 3, 3) by central differences (dv = 1e-6 m/s) of each half-link's drag
    (tocabs.core.loads._link_fluid_force, the fluid velocity at the link's midpoint, as the loads take it; below a
    free surface at z = surface the water's density for the link's submerged fraction, the air's for the rest)
    and of the point bodies' 0.5 rho CdA |v| v."""
    n = m.lay.n_links
    up = np.asarray(m.up)
    rho, rho_air, zoff = m.env[ENV_RHO], m.env[ENV_RHO_AIR], wk.tp[TP_POS + 2]
    vel, pos, un = np.array(wk.vel), np.array(wk.pos), np.array(wk.un)
    ref = np.zeros((n + 1, 3, 3))
    vf = np.zeros(3)
    eps = 1e-6
    for j in range(n):
        a, b = up[j], j + 1
        za, zb = zoff + pos[a, 2], zoff + pos[b, 2]
        current_at(0.5 * (za + zb), m.current, vf)
        frac = 1.0 if surface is None else submerged_fraction(za, zb, surface)
        dens = frac * rho + (1.0 - frac) * rho_air
        d, cn, ct = (m.link_props[j, k] for k in (LP_D, LP_CN, LP_CT))
        for node in (a, b):
            for i in range(3):
                dv = np.zeros(3)
                dv[i] = eps
                fp = _link_fluid_force(dens, *(vel[node] - vf + dv), *un[j], 0.5 * wk.length[j], d, cn, ct, 0.0)
                fm = _link_fluid_force(dens, *(vel[node] - vf - dv), *un[j], 0.5 * wk.length[j], d, cn, ct, 0.0)
                ref[node, :, i] -= (np.array(fp) - np.array(fm)) / (2 * eps)
    for node in range(1, n + 1):
        k = m.node_body[node]
        if k >= 0:
            current_at(zoff + pos[node, 2], m.current, vf)
            v = vel[node] - vf
            sp = np.linalg.norm(v)
            ref[node] += 0.5 * rho * m.body_props[k, BP_CDA] * (sp * np.eye(3) + np.outer(v, v) / sp)
    return ref


def _blocks_error(system: System, surface: float | None, initial: InitialState | None = None) -> float:
    """Largest difference of node_drag's blocks from the differences', over the largest entry, at the start."""
    run = Run(system, initial=initial)
    pr = run.pr
    m, wk = pr.arrays, pr.work
    y = run.y.copy()
    evaluate(0.0, y, np.zeros_like(y), m, pr.drive, wk)
    damp = _drag_blocks(m, wk)
    ref = _finite_difference_blocks(m, wk, surface)
    blocks = np.array([[[d[0], d[3], d[4]], [d[3], d[1], d[5]], [d[4], d[5], d[2]]]
                       for d in damp.reshape(m.lay.n_links + 1, DRAG_BLOCK)])  # fmt: skip
    return float(np.abs(blocks[1:] - ref[1:]).max() / np.abs(ref).max())


def test_node_drag_blocks_are_the_drag_derivatives() -> None:
    """node_drag's C_b = -d q_b / d v_b against central differences of the loads' drag (_finite_difference_blocks)
    on the tree in its sheared current at a state whose nodes move (a straight start: the links are not yet in
    their flow; off-diagonal entries up to 26 N s/m of 877). Measured: 2.5e-12 of the largest entry; the bound
    1e-7 allows the differences' truncation (dv^2 / |v|, relative)."""
    assert _blocks_error(_tree(), None) < 1e-7


def test_node_drag_takes_the_air_above_a_free_surface() -> None:
    """A tow point 25 m above a free surface (z = 0), 60 m of cable in 30 links to a 300 kg body at 2 m/s, no
    current, the links straight at 45 degrees down and aft (18 of 31 nodes in air, one link across the surface):
    the blocks follow the loads' densities, the water's for each link's submerged fraction and the air's for the
    rest. Measured 5.6e-12 of the largest entry; with the water's density for every link (tocabs before this
    test) the air links' blocks were 837 times too large, an error of 0.043 of the largest entry. Bound as above."""
    wire = CableType("w", 0.02, 1.5, normal_drag=1.2, tangential_drag=0.01)
    system = System(
        cables=(Cable("c", (Section("w", 60.0, 30),), body="b"),),
        cable_types=(wire,),
        bodies=(PointBody("b", 300.0, volume=0.05, drag_area=0.4),),
        environment=Environment(fluid="water", free_surface=0.0),
        ship=Ship(speed=2.0, tow_point=(0.0, 0.0, -25.0)),
        simulation=SimulationSettings(start="straight"),
    )
    direction = np.array([-1.0, 0.0, 1.0]) / np.sqrt(2.0)
    initial = InitialState(np.tile(direction, (30, 1)), np.zeros((30, 3)))
    assert _blocks_error(system, 0.0, initial) < 1e-7
