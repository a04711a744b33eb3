"""The steady solver's start for floating bodies (docs/floating.md).

Leaf-to-root sweeps turn each link along the load its lower node carries; a shaped point body at a
free surface changes that load by rho g A_wp per metre of heave, so the sweeps swing it between
submerged (buoyant: the tether up) and emerged (heavy: the tether down) and never settle. Systems
with such a body start Newton from a guess instead: each cable from the tow point to a floating body
laid from the tow point to the body floating on the mean free surface at the draft where its
buoyancy carries its weight (Archimedes), leaning downstream with the relative flow there (aft in M
in still water): the catenary of its wet weight rising from a grounded part at the tow point's level
(REFERENCES V12's shape, its horizontal tension the flow's drag on the body and on the cable's rise)
where one fits, else a straight line. Where Newton does not converge from there (a light tether's shape in a
current is far from straight), the system relaxes dynamically in the steady frame (a run of
RELAX_TIME from the start, the fluid's drag damping it) and Newton starts again from where the run
ended, up to RELAX_TRIES times.
"""

from __future__ import annotations

import logging
import math
from dataclasses import replace

import numpy as np

from tocabs.analysis.initial import InitialState
from tocabs.core.floating import submerged_fraction_of_body
from tocabs.core.layout import LP_AREA, LP_CN, LP_D, LP_MASS
from tocabs.core.topology import Topology
from tocabs.model import PointBody, System

RELAX_TIME = 30.0  # s: each dynamic relaxation before Newton tries again
RELAX_TRIES = 8


def floating_bodies(system: System) -> list[str]:
    """Names of the point bodies with a shape, where there is a free surface (else none)."""
    if system.environment.free_surface is None:
        return []
    return [b.name for b in system.bodies if isinstance(b, PointBody) and b.shape is not None]


def floating_guess(system: System, topo: Topology, start: InitialState) -> InitialState:
    """``start`` with every cable from the tow point to a floating body that can reach the surface
    (cable length at least the tow point's depth below it) laid straight from the tow point to the
    body floating at its own weight's draft (the module docstring); other links keep their start directions (M axes)."""
    floating = set(floating_bodies(system))
    env = system.environment
    zs = float(env.free_surface or 0.0)
    tow = system.ship.tow_point
    directions = start.directions.copy()
    for ci, cable in enumerate(system.cables):
        if cable.origin != "tow_point" or cable.body not in floating:
            continue
        rise, length = tow[2] - _floating_depth(system, topo, cable.body, zs), float(cable.length)
        if rise <= 0.0 or length < rise:
            continue
        flow = _relative_flow(system, zs)
        speed = float(np.linalg.norm(flow))
        along = flow / speed if speed > 1e-9 else np.array([-1.0, 0.0])
        links = topo.cable_links[ci]
        props = topo.link_props[links]
        wet = float(np.mean(props[:, LP_MASS] - env.density * props[:, LP_AREA]) * env.gravity)
        body = system.bodies[topo.body_names.index(cable.body)]
        # horizontal tension: the flow's drag on the floating body and on the rising cable
        cable_drag = float(np.mean(props[:, LP_CN] * props[:, LP_D])) * rise
        drag = 0.5 * env.density * speed**2 * (0.5 * body.drag_area + cable_drag)
        a = max(drag / wet, 0.05 * rise) if wet > 0 else math.inf
        suspended = math.sqrt(rise * (rise + 2 * a)) if wet > 0 else math.inf
        if suspended < length:  # a catenary rising from a grounded part at the tow point's level
            from_top = length - (topo.link_arc[links] - 0.5 * topo.length[links])
            slope = np.arctan(np.maximum(suspended - from_top, 0.0) / a)
            directions[links] = np.stack([along[0] * np.cos(slope), along[1] * np.cos(slope), -np.sin(slope)], axis=1)
        else:
            run = math.sqrt(length**2 - rise**2)
            directions[links] = [run * along[0] / length, run * along[1] / length, -rise / length]
    return replace(start, directions=directions)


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


def _floating_depth(system: System, topo: Topology, body: str, zs: float) -> float:
    """Depth z of the body's centre, m, where its buoyancy equals its weight (the surface z = zs; the
    shallowest fully submerged depth for a body heavier than its displacement)."""
    b = system.bodies[topo.body_names.index(body)]
    props = topo.body_props[topo.node_body[topo.body_node[topo.body_names.index(body)]]]
    need = b.mass / (system.environment.density * b.volume)  # submerged fraction that floats it
    top, bottom = zs - b.extent, zs + b.extent
    if need >= 1.0:
        return bottom
    import scipy.optimize  # (0.4 s of imports: only for floating bodies)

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
