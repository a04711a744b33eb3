"""Drag of each half-link from its own end node's velocity (tocabs.core.loads, issue 17).

References: (1) where both end nodes of every link move alike (a steady tow, a uniform current), the
loads equal the link-centred drag of the link's mean velocity, computed here in numpy from the
formulas of DESIGN section 2, to round-off: steady states, the exact lumped-statics solutions of the
validation tests and V3's discretisation figures are therefore unchanged. (2) A node-to-node
(zig-zag) velocity perturbation dv normal to a straight cable in a normal stream V is damped as the
continuum's linearised drag damps it: each interior node feels -rho Cn d V l dv (the derivative of
0.5 rho Cn d v^2 per unit length, times the node's length l), where the link-centred form felt
nothing (the mean of +dv and -dv). What changes: the dynamics of short waves, hence transients,
the linearisation's fast modes and the cross-checks' small differences (the zig-zag mode of the
500 m, 20-link tow at 3 m/s went from damping ratio 0.019 to >= 0.79; see
tests/analysis/test_linearize.py).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from tocabs import Cable, CableType, Environment, PointBody, Section, Ship, System
from tocabs.core.layout import ENV_G
from tocabs.core.loads import node_loads
from tocabs.core.prepared import prepare

RHO = 1025.0
D, CN, CT = 0.02, 1.4, 0.012
N, L = 8, 40.0


@njit
def _node_loads(up, length, stretch, link_props, node_body, body_props, env, current, zoff, pos, vel, u, q, mass,
                mass_g, scratch, sea):  # fmt: skip
    """node_loads, which only compiled kernels call (a shared kernel with no Python entry), called from one."""
    node_loads(up, length, stretch, link_props, node_body, body_props, env, current, zoff, pos, vel, u, q, mass,
               mass_g, scratch, sea)  # fmt: skip


def prepared(current: tuple = ()):
    system = System(
        cables=[Cable("main", [Section("c", L, N)], body="b")],
        cable_types=[CableType("c", D, 1.2, normal_drag=CN, tangential_drag=CT)],
        bodies=[PointBody("b", 50.0, volume=0.01, drag_area=0.2)],
        environment=Environment(fluid="water", density=RHO, current=current),
        ship=Ship(speed=2.0, tow_point=(0.0, 0.0, 5.0)),
    )
    return prepare(system)


def loads(pr, u: np.ndarray, vel: np.ndarray) -> np.ndarray:
    m, wk = pr.arrays, pr.work
    length = np.full(N, L / N)
    pos = np.zeros((N + 1, 3))
    pos[1:] = np.cumsum(length[:, None] * u, axis=0)
    _node_loads(m.up, length, np.zeros(N), m.link_props, m.node_body, m.body_props, m.env, m.current, 5.0, pos,
               vel, u, wk.q, wk.mass, wk.mass_g, wk.scratch, wk.sea_now)  # fmt: skip
    return wk.q.copy(), pos


def link_centred(u: np.ndarray, v: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Drag (N, 3) of each link from its mean velocity v (N, 3) relative to the fluid velocity c (N, 3)."""
    vr = v - c
    vt = np.sum(vr * u, axis=1, keepdims=True)
    vn = vr - vt * u
    ln = L / N
    fn = -0.5 * RHO * CN * D * ln * np.linalg.norm(vn, axis=1, keepdims=True) * vn
    ft = -0.5 * RHO * CT * np.pi * D * ln * np.abs(vt) * vt * u
    return fn + ft


def directions(rng: np.random.Generator) -> np.ndarray:
    u = rng.normal(size=(N, 3)) + np.array([-2.0, 0.0, 1.0])
    return u / np.linalg.norm(u, axis=1, keepdims=True)


def test_uniform_node_velocity_gives_the_link_centred_drag_to_round_off() -> None:
    """A steady tow in a sheared current: every node at the ship's velocity (reference 1)."""
    rng = np.random.default_rng(3)
    current = ((0.0, 0.4, -0.2, 0.0), (30.0, -0.1, 0.3, 0.05))
    pr = prepared(current)
    u = directions(rng)
    vel = np.tile([2.0, 0.0, 0.0], (N + 1, 1))
    q, pos = loads(pr, u, vel)
    table = np.asarray(current)

    def current_at(depth: np.ndarray) -> np.ndarray:
        return np.stack([np.interp(depth, table[:, 0], table[:, k]) for k in (1, 2, 3)], axis=-1)

    f = link_centred(u, vel[1:], current_at(5.0 + 0.5 * (pos[:-1, 2] + pos[1:, 2])))
    g = float(pr.arrays.env[ENV_G])
    wet = (1.2 - RHO * np.pi * D**2 / 4) * (L / N) * g  # weight less buoyancy of a link, N
    expected = np.zeros((N + 1, 3))
    expected[:-1] += 0.5 * f
    expected[1:] += 0.5 * f
    expected[:-1, 2] += 0.5 * wet
    expected[1:, 2] += 0.5 * wet
    vb = vel[N] - current_at(5.0 + pos[N, 2])
    expected[N] += -0.5 * RHO * 0.2 * np.linalg.norm(vb) * vb
    expected[N, 2] += (50.0 - RHO * 0.01) * g
    np.testing.assert_allclose(q, expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())


def test_zigzag_velocity_is_damped_as_the_continuum() -> None:
    """Reference 2: a straight cable along x in a stream -V z (the cable moving +V z through still water),
    interior nodes perturbed by +-dv along z alternately."""
    pr = prepared()
    u = np.tile([1.0, 0.0, 0.0], (N, 1))
    big_v, dv = 1.5, 1e-6
    base = np.tile([0.0, 0.0, big_v], (N + 1, 1))
    zig = base.copy()
    sign = (-1.0) ** np.arange(N + 1)
    zig[:, 2] += dv * sign
    q0, _ = loads(pr, u, base)
    q1, _ = loads(pr, u, zig)
    dq = (q1 - q0)[1:N, 2]  # interior nodes
    expected = -RHO * CN * D * big_v * (L / N) * dv * sign[1:N]
    np.testing.assert_allclose(dq, expected, rtol=2e-6)  # O(dv / V) from the linearisation
