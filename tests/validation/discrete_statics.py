"""Exact statics of the half-lumped rigid-link towed chain, computed independently of tocabs.

2-D in the x-z plane of M (z down), fluid flowing past the cable at -U x. Starting at the body, each
link's direction is the one that balances the force carried from below plus half of the link's own
load (a scalar root in the link angle), exactly as the lumped model of DESIGN §2 distributes loads.
A faired cable's lift 0.5 rho CL d l |v_n|^2 acts along the part of the link direction normal to the
flow (docs/case-file.md, ``lift_coefficient``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq


@dataclass(frozen=True)
class TowStatics:
    depth: float  # depth of the body below the tow point, m
    layback: float  # horizontal distance of the body behind the tow point, m
    tow_force: float  # magnitude of the force on the tow point, N
    top_link_tension: float  # tension of the link at the tow point, N
    bottom_angle: float  # angle of the link at the body below the horizontal, rad


def towed_chain_statics(
    *,
    n: int,
    length: float,
    d: float,
    cn: float,
    ct: float,
    wet_weight: float,
    speed: float,
    rho: float,
    body_weight: float,
    body_drag: float,
    cl: float = 0.0,
) -> TowStatics:
    """Equilibrium of ``n`` equal links towed at ``speed`` (all lengths m, forces N, wet weight N/m).

    cl: lift coefficient of a faired cable (on d*l).
    """
    link = length / n

    def link_load(phi: float) -> np.ndarray:
        u = np.array([-np.cos(phi), np.sin(phi)])
        v = np.array([speed, 0.0])
        vt = v @ u
        vn = v - vt * u
        drag = (
            -0.5 * rho * cn * d * link * np.linalg.norm(vn) * vn - 0.5 * rho * ct * np.pi * d * link * abs(vt) * vt * u
        )
        normal = u - (u @ v) * v / (v @ v)  # the link direction's part normal to the flow
        lift = 0.5 * rho * cl * d * link * (vn @ vn) * normal / np.linalg.norm(normal)
        return drag + lift + np.array([0.0, wet_weight * link])

    force = np.array([-body_drag, body_weight])  # what the body applies to the bottom node
    depth = layback = 0.0
    bottom = None
    tension = 0.0
    for _ in range(n):

        def mismatch(phi: float, f: np.ndarray = force) -> float:
            g = f + 0.5 * link_load(phi)
            return np.arctan2(g[1], -g[0]) - phi

        phi = brentq(mismatch, 1e-9, np.pi - 1e-9, xtol=1e-15)
        carried = force + 0.5 * link_load(phi)
        tension = float(np.linalg.norm(carried))
        bottom = phi if bottom is None else bottom
        depth += link * np.sin(phi)
        layback += link * np.cos(phi)
        force = carried + 0.5 * link_load(phi)
    return TowStatics(depth, layback, float(np.linalg.norm(force)), tension, float(bottom))
