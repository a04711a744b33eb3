"""Reference solutions computed independently of tocabs (scipy only), cited by REFERENCES V3 cases.

``towed_chain_statics``: the exact statics of the half-lumped rigid-link towed chain.
``pode_towed_cable``: the continuous towed cable (Pode, 1951), integrated from the body up.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from _support.systems import RHO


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

    2-D in the x-z plane of M (z down), fluid flowing past the cable at -U x. Starting at the body, each
    link's direction is the one that balances the force carried from below plus half of the link's own
    load (a scalar root in the link angle): each link's loads lumped half to each end node.
    cl: lift coefficient of a faired cable (on d*l); its lift 0.5 rho CL d l |v_n|^2 acts along the part of
    the link direction normal to the flow (docs/case-file.md, ``lift_coefficient``).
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


def pode_towed_cable(
    length: float, *, w: float, d: float, cn: float, ct: float, speed: float, wb: float, db: float, rho: float = RHO
) -> tuple[float, float]:
    """Depth (m) and top tension (N) of the continuous towed cable of REFERENCES V3 (Pode 1951).

    Integrates dT/ds = w sin(phi) + F_t, T dphi/ds = w cos(phi) - F_n, dz/ds = sin(phi) from the body
    (T0 = hypot(W_B, D_B), tan(phi0) = W_B / D_B) up ``length`` metres; w wet weight N/m, wb, db the
    body's wet weight and drag, N.
    """
    r = 0.5 * rho * cn * d * speed**2

    def rhs(_s: float, y: np.ndarray) -> list[float]:
        t, phi = y[0], y[1]
        ft = 0.5 * rho * ct * np.pi * d * speed**2 * np.cos(phi) ** 2
        return [w * np.sin(phi) + ft, (w * np.cos(phi) - r * np.sin(phi) ** 2) / t, np.sin(phi)]

    sol = solve_ivp(rhs, (0.0, length), [np.hypot(wb, db), np.arctan2(wb, db), 0.0], rtol=1e-11, atol=1e-9)
    return float(sol.y[2, -1]), float(sol.y[0, -1])
