"""The seabed contact kernel (tocabs.core.contact.contact_loads) against the law of its module docstring,
written here again in NumPy with unit vectors (no shared code): a 10-link chain lying partly in, partly
above a flat, a sloped and a curved (bilinear with twist) seabed, moving with link rates that put some
nodes' sliding below the regularisation speed and some above it. Checked: every row of wk.bed (normal
force, friction, penetration along the normal) and the force added to the node loads wk.q (the same
chain evaluated with the seabed's contact off gives the loads without it). A self-consistency check of
the kernel's arithmetic (one division per friction part, patches per grid cell, borrowed arrays) against
the equations, not a physical reference (the validation tests hold those).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit

from tocabs import Cable, CableType, Environment, Seabed, Section, Ship, System
from tocabs.analysis.initial import InitialState
from tocabs.core.compiling import borrowed
from tocabs.core.layout import TP_POS
from tocabs.core.prepared import prepare
from tocabs.core.rhs import evaluate

DEPTH, K, C, MU_A, MU_L, V_REG = 150.0, 3.0e4, 2.0e2, 0.5, 1.0, 0.01  # m, N/m per m, N s/m per m, -, -, m/s
N, L = 10, 5.0  # links, m each
PEN_TOL = 1e-13  # m: penetrations (test_contact_loads_follow_the_law)
GRID = np.linspace(-100.0, 100.0, 9)  # the bathymetry grid's axes, m (the chain lies well inside)


def _depth(shape: str, x: float, y: float) -> tuple[float, float, float]:
    """The seabed's z in R and its gradient (d/dx, d/dy) at (x, y): flat; a 5 deg plane descending towards
    30 deg; z = D + 0.02 x + 0.01 y + 4e-4 x y, which bilinear interpolation on any grid reproduces."""
    if shape == "flat":
        return DEPTH, 0.0, 0.0
    if shape == "slope":
        t = math.tan(math.radians(5.0))
        gx, gy = t * math.cos(math.radians(30.0)), t * math.sin(math.radians(30.0))
        return DEPTH + gx * x + gy * y, gx, gy
    return DEPTH + 0.02 * x + 0.01 * y + 4e-4 * x * y, 0.02 + 4e-4 * y, 0.01 + 4e-4 * x


def _system(shape: str, contact: bool = True) -> System:
    law = dict(stiffness=K, damping=C, friction_axial=MU_A, friction_lateral=MU_L, regularisation_speed=V_REG)
    if shape == "slope":
        law.update(slope=math.radians(5.0), slope_direction=math.radians(30.0))
    deepest = DEPTH
    if shape == "grid":
        law.update(bathymetry=tuple((x, y, _depth("grid", x, y)[0]) for x in GRID for y in GRID))
        deepest = max(r[2] for r in law["bathymetry"])
    return System(
        cables=[Cable("line", [Section("chain", N * L, N)])],
        cable_types=[CableType("chain", 0.1, 28.43, normal_drag=1.2, tangential_drag=0.01)],
        environment=Environment(water_depth=deepest, seabed=Seabed(contact=contact, **law)),
        ship=Ship(speed=0.0, tow_point=(0.0, 0.0, DEPTH)),
    )


def _state(shape: str, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Link directions (N, 3) placing each node at a random penetration of -5 to +20 mm below the seabed
    (vertically), and random link rates (N, 3) of 1e-5 to 4e-3 1/s."""
    p = np.array([0.0, 0.0, DEPTH])
    d = np.zeros((N, 3))
    for k in range(N):
        b, pen = rng.uniform(-0.3, 0.3), rng.uniform(-0.005, 0.02)
        h = np.array([-math.cos(b), math.sin(b)])
        s = L
        for _ in range(20):  # the horizontal step s of a link of length L to that penetration
            dz = _depth(shape, *(p[:2] + s * h))[0] + pen - p[2]
            s = math.sqrt(L * L - dz * dz)
        d[k] = [s * h[0] / L, s * h[1] / L, dz / L]
        p = p + L * d[k]
    rates = rng.standard_normal((N, 3)) * np.exp(rng.uniform(math.log(1e-5), math.log(4e-3), N))[:, None]
    return d, rates


def _expected(shape: str, pos: np.ndarray, vel: np.ndarray, u: np.ndarray, ztow: float) -> np.ndarray:
    """wk.bed (N+1, 5) by the module docstring's law: per node the normal force, friction x, y (R), the
    penetration along the normal, friction z."""
    bed = np.zeros((N + 1, 5))
    for node in range(N + 1):
        zb, gx, gy = _depth(shape, pos[node, 0], pos[node, 1])
        s = math.sqrt(1.0 + gx * gx + gy * gy)
        n = np.array([gx, gy, -1.0]) / s  # out of the seabed (up: z is down)
        pen = (ztow + pos[node, 2] - zb) / s
        bed[node, 3] = pen
        if node == 0 or pen <= 0.0:  # the tow point is prescribed: its penetration only
            continue
        links = [node - 1] + ([node] if node < N else [])  # the link ending at the node, the one leaving it
        kn, cn = sum(K * L / 2 for _ in links), sum(C * L / 2 for _ in links)
        v = vel[node]
        fn = kn * pen + cn * -(v @ n)
        if fn <= 0.0:
            continue
        t = sum(u[j] for j in links)
        t = t - (t @ n) * n
        ea = t / np.linalg.norm(t)  # axial, then lateral (axial x normal)
        el = np.cross(ea, n)
        w = v - (v @ n) * n
        f = np.zeros(3)
        for e, mu in ((ea, MU_A), (el, MU_L)):
            ve = w @ e
            f -= mu * fn * ve / max(abs(ve), V_REG) * e
        bed[node] = fn, f[0], f[1], pen, f[2]
    return bed


@pytest.mark.parametrize("shape", ["flat", "slope", "grid"])
def test_contact_loads_follow_the_law(shape: str) -> None:
    rng = np.random.default_rng(15)
    d, rates = _state(shape, rng)
    pr, off = prepare(_system(shape)), prepare(_system(shape, contact=False))
    wk, wk_off = pr.work, off.work
    for p, w in ((pr, wk), (off, wk_off)):
        y = InitialState(d, rates).state_vector(p.layout, 0.0, 0.0)
        evaluate(0.0, y, np.zeros_like(y), p.arrays, p.drive, w)
    np.testing.assert_array_equal(wk.pos, wk_off.pos)  # the same chain, in the same motion
    want = _expected(shape, wk.pos, wk.vel, wk.un, wk.tp[TP_POS + 2])
    touching = np.count_nonzero(want[:, 0])
    assert 3 <= touching <= N - 2  # some nodes in contact, some above
    speeds = [np.linalg.norm(wk.vel[k]) for k in range(1, N + 1) if want[k, 0] > 0.0]
    assert min(speeds) < V_REG < max(speeds)  # friction below and above the regularisation speed
    # the penetration: a few ulps of z ~ 157 m (measured 2.8e-14 m on the grid, 0 flat); the forces: the
    # node's stiffness K L times that, plus their own round-off (measured 3e-16 of the largest on the slope)
    np.testing.assert_allclose(wk.bed[:, 3], want[:, 3], rtol=0.0, atol=PEN_TOL)
    atol = K * L * PEN_TOL + 1e-15 * np.abs(want[:, [0, 1, 2, 4]]).max()
    np.testing.assert_allclose(wk.bed[:, [0, 1, 2, 4]], want[:, [0, 1, 2, 4]], rtol=0.0, atol=atol)
    force = np.zeros((N + 1, 3))
    for k in range(N + 1):
        _, gx, gy = _depth(shape, wk.pos[k, 0], wk.pos[k, 1])
        n = np.array([gx, gy, -1.0]) / math.sqrt(1.0 + gx * gx + gy * gy)
        force[k] = want[k, 0] * n + want[k, [1, 2, 4]]
    np.testing.assert_allclose(wk.q - wk_off.q, force, rtol=0.0, atol=2 * atol)  # and the node loads' round-off


@njit(cache=True)
def _write_through(a):
    b = borrowed(a)
    for i in range(b.shape[0]):
        for j in range(b.shape[1]):
            b[i, j] = 10.0 * i + j
    return b.shape[0] * b.shape[1], b.strides[0]


def test_borrowed_is_a_view_of_the_same_data() -> None:
    a = np.zeros((4, 6))[:, ::2]  # strided: the view keeps shape and strides
    size, stride = _write_through(a)
    assert (size, stride) == (12, a.strides[0])
    np.testing.assert_array_equal(a, 10.0 * np.arange(4)[:, None] + np.arange(3)[None, :])
