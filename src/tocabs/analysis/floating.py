"""The steady solver's start for floating bodies (docs/floating.md).

Leaf-to-root sweeps turn each link along the load its lower node carries; a shaped point body or a
rigid body's hull at a free surface changes that load by rho g A_wp per metre of heave, so the sweeps
swing it between submerged (buoyant: the tether up) and emerged (heavy: the tether down) and never
settle. Systems with such a body start Newton from a guess instead: a floating rigid body turned the
least way that puts its centre of buoyancy straight above its mass centre (upright; its attitude
kept where the two coincide), and each cable from the tow point to a floating body laid from the tow
point to the body (its attachment point) floating on the mean free surface at the draft where its
buoyancy carries its weight (Archimedes; a rigid body's with the air's on its emerged part), leaning
downstream with the relative flow there (aft in M in still water): the catenary of its wet weight
rising from a grounded part at the tow point's level (REFERENCES V12's shape, its horizontal tension
the flow's drag on the body and on the cable's rise) where one fits, else a straight line. Where
Newton does not converge from there (a light tether's shape in a current is far from straight), the
system relaxes dynamically in the steady frame (a run of RELAX_TIME from the start, the fluid's drag
damping it) and Newton starts again from where the run ended, up to RELAX_TRIES times.
"""

from __future__ import annotations

import logging
import math
from dataclasses import replace

import numpy as np

from tocabs.analysis.initial import InitialState, quaternion_matrix, quaternion_multiply
from tocabs.core.floating import hull_submergence, submerged_fraction_of_body
from tocabs.core.layout import LP_AREA, LP_CN, LP_D, LP_MASS
from tocabs.core.topology import Topology
from tocabs.model import PointBody, RigidBody, System
from tocabs.model.seabed import rigid_contact_law

RELAX_TIME = 30.0  # s: each dynamic relaxation before Newton tries again
RELAX_TRIES = 8


def floating_bodies(system: System) -> list[str]:
    """Names of the point bodies with a shape and of the floating rigid bodies (:func:`floats`), where
    there is a free surface (else none)."""
    if system.environment.free_surface is None:
        return []
    return [b.name for b in system.bodies if (isinstance(b, PointBody) and b.shape is not None) or floats(system, b)]


def floats(system: System, body: object) -> bool:
    """Whether ``body`` is a rigid body with a hull (RigidBody.hull_diameter) that floats where there is a
    free surface: lighter than the water it displaces, heavier than the air, and on a cable from the
    tow point long enough to reach the surface with some part of it (its attachment's distance from
    the hull's far end added)."""
    env = system.environment
    if not isinstance(body, RigidBody) or env.free_surface is None or body.hull_diameter <= 0.0:
        return False
    if not env.air_density * body.volume < body.mass < env.density * body.volume:
        return False
    far = float(np.linalg.norm(np.subtract(body.centre_of_buoyancy, body.attachment)))
    reach = 0.5 * body.length + 0.5 * body.hull_diameter + far
    depth = system.ship.tow_point[2] - env.free_surface
    return any(c.origin == "tow_point" and c.body == body.name and c.length + reach >= depth for c in system.cables)


def floating_guess(system: System, topo: Topology, start: InitialState) -> InitialState:
    """``start`` with every floating rigid body upright (the module docstring) and every cable from the
    tow point to a floating body that can reach the surface (cable length at least the tow point's
    depth below the body's end of it) laid from the tow point to the body floating at its own weight's
    draft (the module docstring); other links and bodies keep their start directions and attitudes (M axes)."""
    floating = set(floating_bodies(system))
    env = system.environment
    zs = float(env.free_surface or 0.0)
    tow = system.ship.tow_point
    directions = start.directions.copy()
    attitudes = _upright(system, topo, start.body_attitudes, floating)
    for ci, cable in enumerate(system.cables):
        if cable.origin != "tow_point" or cable.body not in floating:
            continue
        end = _floating_depth(system, topo, cable.body, zs, attitudes)
        rise, length = tow[2] - end, float(cable.length)
        if length < abs(rise):
            continue
        flow = _relative_flow(system, zs)
        speed = float(np.linalg.norm(flow))
        along = flow / speed if speed > 1e-9 else np.array([-1.0, 0.0])
        links = topo.cable_links[ci]
        props = topo.link_props[links]
        wet = float(np.mean(props[:, LP_MASS] - env.density * props[:, LP_AREA]) * env.gravity)
        body = system.bodies[topo.body_names.index(cable.body)]
        # horizontal tension: the flow's drag on the floating body (a point body's; a rigid body's
        # hydrodynamic derivatives left out) and on the rising cable
        cable_drag = float(np.mean(props[:, LP_CN] * props[:, LP_D])) * rise
        body_drag = 0.5 * body.drag_area if isinstance(body, PointBody) else 0.0
        drag = 0.5 * env.density * speed**2 * (body_drag + cable_drag)
        a = max(drag / wet, 0.05 * rise) if wet > 0 and rise > 0 else math.inf
        suspended = math.sqrt(rise * (rise + 2 * a)) if a < math.inf else math.inf
        if suspended < length:  # a catenary rising from a grounded part at the tow point's level
            from_top = length - (topo.link_arc[links] - 0.5 * topo.length[links])
            slope = np.arctan(np.maximum(suspended - from_top, 0.0) / a)
            directions[links] = np.stack([along[0] * np.cos(slope), along[1] * np.cos(slope), -np.sin(slope)], axis=1)
        else:
            run = math.sqrt(length**2 - rise**2)
            directions[links] = [run * along[0] / length, run * along[1] / length, -rise / length]
    return replace(start, directions=directions, body_attitudes=attitudes)


def _upright(system: System, topo: Topology, attitudes: np.ndarray, floating: set[str]) -> np.ndarray:
    """Attitudes (R, 4) relative to M: each floating rigid body's turned by the least rotation that puts
    its centre of buoyancy straight above its mass centre (kept where the two coincide), the others'
    as given (identity where none are)."""
    att = np.asarray(attitudes, dtype=np.float64)
    out = att.copy() if att.shape == (topo.n_rigid, 4) else np.tile([1.0, 0.0, 0.0, 0.0], (topo.n_rigid, 1))
    for b, body in enumerate(system.bodies):
        r = int(topo.body_rigid[b])
        cb = np.asarray(getattr(body, "centre_of_buoyancy", (0.0, 0.0, 0.0)), dtype=np.float64)
        if r < 0 or body.name not in floating or np.linalg.norm(cb) == 0.0:
            continue
        q = out[r] / np.linalg.norm(out[r])
        now = quaternion_matrix(q) @ cb / np.linalg.norm(cb)  # M axes, z down
        up = np.array([0.0, 0.0, -1.0])
        axis = np.cross(now, up)
        sin, cos = float(np.linalg.norm(axis)), float(now @ up)
        if sin < 1e-12:  # upright already, or upside down: half a turn about y of M
            axis, sin = np.array([0.0, 1.0, 0.0]), 0.0
        else:
            axis /= sin
        angle = math.atan2(sin, cos)
        turn = np.array([math.cos(angle / 2), *(math.sin(angle / 2) * axis)])
        out[r] = quaternion_multiply(turn, q)
    return out


def _relative_flow(system: System, z: float) -> np.ndarray:
    """Horizontal velocity (2,) of the fluid relative to M at depth z at t = 0, components on M's axes."""
    env, ship = system.environment, system.ship
    psi = float(ship.heading(0.0))
    current = np.zeros(2)
    if env.current:
        rows = np.asarray(env.current)
        current = np.array([np.interp(z, rows[:, 0], rows[:, 1]), np.interp(z, rows[:, 0], rows[:, 2])])
    c, s = math.cos(psi), math.sin(psi)
    return np.array([c * current[0] + s * current[1] - float(ship.speed(0.0)), -s * current[0] + c * current[1]])


def _floating_depth(system: System, topo: Topology, body: str, zs: float, attitudes: np.ndarray) -> float:
    """Depth z, m, of a point body's centre or of a rigid body's attachment point (at its attitude in
    ``attitudes``, relative to M) where its buoyancy equals its weight (the surface z = zs; a point body
    heavier than its displacement at the shallowest fully submerged depth). A rigid body's buoyancy
    counts the air's on its emerged part (docs/floating.md)."""
    import scipy.optimize  # (0.4 s of imports: only for floating bodies)

    i = topo.body_names.index(body)
    b = system.bodies[i]
    env = system.environment
    r = int(topo.body_rigid[i])
    if r >= 0:
        need = (b.mass - env.air_density * b.volume) / ((env.density - env.air_density) * b.volume)
        hull = np.array(rigid_contact_law(None, b))
        rot = quaternion_matrix(attitudes[r] / np.linalg.norm(attitudes[r]))  # its z row is R's too
        cw, ca = np.empty(3), np.empty(3)
        reach = 0.5 * b.length + 0.5 * b.hull_diameter + float(np.linalg.norm(b.centre_of_buoyancy))
        z = scipy.optimize.brentq(lambda z: hull_submergence(hull, rot, z, zs, cw, ca) - need, zs - reach, zs + reach,
                                  xtol=1e-12)  # fmt: skip
        return z + float(rot[2] @ np.asarray(b.attachment, dtype=np.float64))
    props = topo.body_props[topo.node_body[topo.body_node[i]]]
    need = b.mass / (env.density * b.volume)  # submerged fraction that floats it
    top, bottom = zs - b.extent, zs + b.extent
    if need >= 1.0:
        return bottom
    return scipy.optimize.brentq(lambda z: submerged_fraction_of_body(props, z, zs) - need, top, bottom, xtol=1e-9)


def relax(system: System, start: InitialState, duration: float = RELAX_TIME) -> InitialState:
    """The state a run of ``duration`` s in the steady frame (speed and heading at t = 0, no tow-point
    motion, no pay-out, no waves: the steady state is the calm-sea one) reaches from ``start`` (the
    fluid's drag damps it towards the equilibrium)."""
    from tocabs.analysis.simulate import simulate  # (simulate starts from the steady state by default)

    ship = system.ship
    steady_ship = replace(
        ship, speed=float(ship.speed(0.0)), heading=float(ship.heading(0.0)), tow_point_motion=(), motion=None
    )
    frame = replace(system, ship=steady_ship, payout=None, waves=None)
    log = logging.getLogger("tocabs")
    level = log.level
    log.setLevel(logging.ERROR)  # this run is the solver's, not the user's: no slack warnings from it
    try:
        return simulate(frame, duration=duration, output_interval=duration, initial=start).final_state
    finally:
        log.setLevel(level)
