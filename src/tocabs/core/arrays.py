"""Model + topology -> the plain arrays the kernels take (:class:`tocabs.core.rhs.Arrays`)."""

from __future__ import annotations

import numpy as np

from tocabs.core.loads import ENV_SIZE
from tocabs.core.rhs import Arrays
from tocabs.core.topology import Topology
from tocabs.model import System
from tocabs.model.ship import AXES


def build_arrays(system: System, topo: Topology) -> Arrays:
    """Flatten environment, ship motion and tree into kernel arrays (SI units, radians)."""
    env = system.environment
    e = np.zeros(ENV_SIZE)
    e[0] = env.density
    e[1] = env.air_density
    e[2] = env.gravity
    if env.free_surface is not None:
        e[3] = 1.0
        e[4] = env.free_surface
    current = np.asarray(env.current, dtype=np.float64).reshape(len(env.current), 4)
    ship = system.ship
    speed_t, speed_v = ship.speed.arrays()
    head_t, head_v = ship.heading.arrays()
    harm = np.array(
        [[AXES.index(h.axis), h.amplitude, 2 * np.pi / h.period, h.phase, h.start] for h in ship.tow_point_motion],
        dtype=np.float64,
    ).reshape(len(ship.tow_point_motion), 5)
    n = topo.n_links
    return Arrays(
        up=topo.up,
        length=topo.length.copy(),
        lrate=np.zeros(n),
        lacc=np.zeros(n),
        link_props=topo.link_props,
        child_ptr=topo.child_ptr,
        child_idx=topo.child_idx,
        node_body=topo.node_body,
        body_props=topo.body_props,
        env=e,
        current=current,
        speed_t=speed_t,
        speed_v=speed_v,
        head_t=head_t,
        head_v=head_v,
        tp0=np.asarray(ship.tow_point, dtype=np.float64),
        harm=harm,
        row_ptr=topo.row_ptr,
        row_idx=topo.row_idx,
        pos_parent=topo.pos_parent,
        sib=topo.sib,
        upd_ptr=topo.upd_ptr,
        upd=topo.upd,
    )
