"""Model + topology -> the plain arrays the kernels take (:class:`tocabs.core.rhs.Arrays`)."""

from __future__ import annotations

import numpy as np

from tocabs.core.loads import ENV_SIZE
from tocabs.core.motion import HARM_SIZE
from tocabs.core.rhs import Arrays
from tocabs.core.topology import Topology
from tocabs.model import System
from tocabs.model.rigid import FORCES, MOTIONS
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
        [
            [AXES.index(h.axis), h.amplitude, 2 * np.pi / h.period, h.phase, h.start, h.ramp]
            for h in ship.tow_point_motion
        ],
        dtype=np.float64,
    ).reshape(len(ship.tow_point_motion), HARM_SIZE)
    n = topo.n_links
    rigid = rigid_arrays(system, topo)
    pay = payout_arrays(system, topo)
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
        speed_h=np.asarray(ship.speed.blend_half_widths(ship.blend), dtype=np.float64),
        head_t=head_t,
        head_v=head_v,
        head_h=np.asarray(ship.heading.blend_half_widths(ship.blend), dtype=np.float64),
        tp0=np.asarray(ship.tow_point, dtype=np.float64),
        harm=harm,
        row_ptr=topo.row_ptr,
        row_idx=topo.row_idx,
        pos_parent=topo.pos_parent,
        sib=topo.sib,
        upd_ptr=topo.upd_ptr,
        upd=topo.upd,
        rb_node=topo.rb_node,
        rb_pos=topo.rb_pos,
        **rigid,
        **pay,
    )


def payout_arrays(system: System, topo: Topology) -> dict[str, np.ndarray]:
    """Variable links (tow end first), pay-out rate schedule, (min, max, hand-over) lengths in m, feed flag."""
    po = system.payout
    if po is None:
        return {
            "pay_idx": np.zeros(0, dtype=np.int64),
            "pay_t": np.zeros(1),
            "pay_v": np.zeros(1),
            "pay_lim": np.ones(3),
        }
    links = topo.cable_links[topo.cable_names.index(po.cable)][: po.variable_links]
    pay_t, pay_v = po.rate.arrays()
    delta = po.smoothing * (po.max_length - po.min_length)
    return {
        "pay_idx": links.astype(np.int64),
        "pay_t": pay_t,
        "pay_v": pay_v,
        "pay_lim": np.array([po.min_length, po.max_length, delta, 1.0 if po.mode == "feed" else 0.0]),
    }


def joint_matrix(minv: np.ndarray, attachment: np.ndarray) -> np.ndarray:
    """W = C M^-1 C^T (3, 3) with C = [I, -[r]x]: the joint's acceleration per unit joint force."""
    rx, ry, rz = attachment
    skew = np.array([[0.0, -rz, ry], [rz, 0.0, -rx], [-ry, rx, 0.0]])
    c = np.hstack([np.eye(3), -skew])
    return c @ minv @ c.T


def rigid_arrays(system: System, topo: Topology) -> dict[str, np.ndarray]:
    """Per-rigid-body arrays: mass data, inverse mass matrices in water and in air, derivatives, surfaces."""
    env = system.environment
    air_scale = env.air_density / env.density if env.density > 0 else 1.0
    bodies = [system.bodies[i] for i in np.flatnonzero(topo.body_rigid >= 0)]
    nr = len(bodies)
    scal = np.zeros((nr, 2))
    vec = np.zeros((nr, 2, 3))
    inertia = np.zeros((nr, 3, 3))
    ma = np.zeros((nr, 6, 6))
    minv = np.zeros((nr, 2, 6, 6))
    w = np.zeros((nr, 2, 3, 3))
    hyd_ptr = np.zeros(nr + 1, dtype=np.int64)
    hyd_idx: list[tuple[int, int, int]] = []
    hyd_c: list[float] = []
    srf_ptr = np.zeros(nr + 1, dtype=np.int64)
    srf: list[list[float]] = []
    defl_ptr = [0]
    defl_t: list[float] = []
    defl_v: list[float] = []
    for r, body in enumerate(bodies):
        scal[r] = body.mass, body.volume
        vec[r, 0], vec[r, 1] = body.attachment, body.centre_of_buoyancy
        inertia[r] = body.inertia
        ma[r] = body.added_mass_matrix(env.density)
        for k, scale in enumerate((1.0, air_scale)):
            minv[r, k] = np.linalg.inv(body.rigid_mass_matrix() + scale * ma[r])
            w[r, k] = joint_matrix(minv[r, k], vec[r, 0])
        for name, value in body.hydrodynamics:
            f, a, b = name[0], name[2], name[3:]
            hyd_idx.append((FORCES.index(f), MOTIONS.index(a), MOTIONS.index(b) if b else -1))
            hyd_c.append(value)
        hyd_ptr[r + 1] = len(hyd_c)
        for sf in body.surfaces:
            srf.append(
                [sf.area, *sf.position, *sf.span_axis, *sf.chord_axis, sf.lift_slope, sf.zero_lift_drag,
                 sf.induced_drag, sf.stall_angle]
            )  # fmt: skip
            defl_t.extend(sf.deflection.times)
            defl_v.extend(sf.deflection.values)
            defl_ptr.append(len(defl_t))
        srf_ptr[r + 1] = len(srf)
    return {
        "rb_scal": scal,
        "rb_vec": vec,
        "rb_inertia": inertia,
        "rb_ma": ma,
        "rb_minv": minv,
        "rb_w": w,
        "hyd_ptr": hyd_ptr,
        "hyd_idx": np.asarray(hyd_idx, dtype=np.int64).reshape(len(hyd_idx), 3),
        "hyd_c": np.asarray(hyd_c, dtype=np.float64),
        "srf_ptr": srf_ptr,
        "srf": np.asarray(srf, dtype=np.float64).reshape(len(srf), 14),
        "defl_ptr": np.asarray(defl_ptr, dtype=np.int64),
        "defl_t": np.asarray(defl_t, dtype=np.float64),
        "defl_v": np.asarray(defl_v, dtype=np.float64),
        "srf_cmd": np.tile([0.0, 0.0, 0.0, 1.0], (len(srf), 1)),
    }
