"""Faired-cable lift (``lift_coefficient``) against Pode's towed-cable equations with lift (REFERENCES V3).

In 2-D, with uniform flow U relative to the cable, the documented lift 0.5 rho CL d (U sin phi)^2 per length acts
along the part of the cable direction normal to the flow: vertical, downward for CL > 0 (docs/case-file.md). It adds
R_L sin^2(phi) (R_L = 0.5 rho CL d U^2) to the wet weight w in both of Pode's equations (V3, s from the body up):
    dT/ds = (w + R_L sin^2 phi) sin phi + F_t,   T dphi/ds = (w + R_L sin^2 phi) cos phi - F_n,
    dx/ds = cos phi (layback),   dz/ds = sin phi (depth),
F_n = R sin^2 phi, F_t = 0.5 rho Ct pi d U^2 cos^2 phi, from T0 = hypot(W_B, D_B), tan phi0 = W_B / D_B at the body.
The test integrates them with scipy (rtol 1e-10) and holds tocabs' steady state and a settled run to them within the
lumping error, and to the exact statics of the same lumped chain (tests/validation/discrete_statics.py, which adds the
lift link by link) to round-off and to the settling error.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import tocabs
from _support.references import towed_chain_statics
from tocabs import Cable, CableType, PointBody, Section, Ship, SimulationSettings, System

RHO, G = 1025.0, 9.81
FAIRED = dict(length=300.0, d=0.02, cn=1.5, ct=0.01, wet_weight=10.0, speed=1.5, body_weight=2000.0, body_drag=500.0)
CL = 0.4  # R_L = 9.2 N/m against w = 10 N/m and R = 34.6 N/m


def pode_with_lift(cl: float, *, length, d, cn, ct, wet_weight, speed, body_weight, body_drag) -> tuple[float, ...]:
    """(depth, layback, top tension) of the continuous faired cable, Pode's equations with the lift term."""
    r = 0.5 * RHO * cn * d * speed**2
    r_lift = 0.5 * RHO * cl * d * speed**2
    f_t = 0.5 * RHO * ct * math.pi * d * speed**2

    def rhs(_s, y):
        tension, phi = y[0], y[1]
        w = wet_weight + r_lift * math.sin(phi) ** 2
        return [
            w * math.sin(phi) + f_t * math.cos(phi) ** 2,
            (w * math.cos(phi) - r * math.sin(phi) ** 2) / tension,
            math.cos(phi),
            math.sin(phi),
        ]

    y0 = [math.hypot(body_weight, body_drag), math.atan2(body_weight, body_drag), 0.0, 0.0]
    sol = solve_ivp(rhs, (0.0, length), y0, method="DOP853", rtol=1e-10, atol=1e-10)
    tension, _, layback, depth = sol.y[:, -1]
    return depth, layback, tension


def faired_tow(n: int, cl: float, duration: float = 100.0) -> System:
    p = FAIRED
    mass_per_length = (p["wet_weight"] + RHO * G * math.pi * p["d"] ** 2 / 4) / G
    cable_type = CableType(
        "faired", p["d"], mass_per_length, normal_drag=p["cn"], tangential_drag=p["ct"], lift_coefficient=cl
    )
    body = PointBody("fish", mass=p["body_weight"] / G, drag_area=2 * p["body_drag"] / (RHO * p["speed"] ** 2))
    return System(
        cables=[Cable("main", [Section("faired", p["length"], n)], body="fish")],
        cable_types=[cable_type],
        bodies=[body],
        ship=Ship(speed=p["speed"]),
        simulation=SimulationSettings(duration=duration, output_interval=duration / 10),
    )


def summary(ds) -> tuple[float, float, float]:
    """(depth, layback, tow-point tension) at the last instant of a dataset."""
    return float(ds.body_depth.values[-1, 0]), float(-ds.body_position.values[-1, 0, 0]), float(ds.tow_tension[-1])


def test_lift_changes_pode_solution() -> None:
    """The reference itself: CL = 0 is V3 (Pode), lift deepens the tow for CL > 0 and lifts it for CL < 0."""
    plain = pode_with_lift(0.0, **FAIRED)
    down, up = pode_with_lift(CL, **FAIRED), pode_with_lift(-CL, **FAIRED)
    assert down[0] > 1.08 * plain[0] and up[0] < 0.92 * plain[0]  # 206.7, 188.3, 171.5 m
    # weightless, dragless-tangential check of the integrator against V3 T2's closed form
    t2 = dict(length=300.0, d=0.02, cn=1.5, ct=0.0, wet_weight=0.0, speed=1.5, body_weight=2000.0, body_drag=500.0)
    assert pode_with_lift(0.0, **t2) == pytest.approx((126.29139, 259.06031, 2061.5528), rel=1e-7)


@pytest.mark.parametrize("cl", [CL, -CL])
@pytest.mark.parametrize("n", [20, 50])
def test_lift_steady_state_matches_pode(n: int, cl: float) -> None:
    """tocabs.steady_state of the faired tow: the exact lumped statics with lift to 1e-10 (measured 6e-13), Pode with
    lift within the lumping error (depth, layback and tow tension within 0.5/N^2 relative; measured 0.05-0.19/N^2)."""
    depth, layback, tension = summary(tocabs.steady_state(faired_tow(n, cl)).dataset)
    lumped = towed_chain_statics(n=n, rho=RHO, cl=cl, **FAIRED)
    assert (depth, layback, tension) == pytest.approx((lumped.depth, lumped.layback, lumped.tow_force), rel=1e-10)
    continuous = pode_with_lift(cl, **FAIRED)
    error = np.abs(np.array([depth, layback, tension]) / np.array(continuous) - 1)
    assert np.all(error < 0.5 / n**2), f"relative errors {error} against Pode with lift at N = {n}"


@pytest.mark.parametrize("cl", [CL, -CL])
def test_lift_settled_run_matches_pode(cl: float) -> None:
    """Switching the lift on: from the steady tow without lift, a run of the faired tow (N = 20) settles (decay time
    about 130 s) on the lumped statics with lift, and so on Pode with lift within the lumping error as above.

    After 2400 s at rtol 1e-8 the depth and layback are within 9e-10 of the lumped statics and the tow tension within
    7e-8 (measured); tolerances 3e-9 and 2e-7. (At rtol 1e-6 the explicit steps hover at their stability limit and
    the fast link modes' residual motion biases the tension by 8e-6.)
    """
    n = 20
    start = tocabs.steady_state(faired_tow(n, 0.0)).initial_state
    result = tocabs.simulate(
        faired_tow(n, cl, duration=2400.0), initial=start, output_interval=10.0, rtol=1e-8, atol=1e-8
    )
    assert result.ok, result.status
    depth, layback, tension = summary(result.dataset)
    lumped = towed_chain_statics(n=n, rho=RHO, cl=cl, **FAIRED)
    assert (depth, layback) == pytest.approx((lumped.depth, lumped.layback), rel=3e-9)
    assert tension == pytest.approx(lumped.tow_force, rel=2e-7)
    first = float(result.dataset.body_depth.values[0, 0])
    assert abs(first / lumped.depth - 1) > 0.08  # it started far from the lifted balance
    error = np.abs(np.array([depth, layback, tension]) / np.array(pode_with_lift(cl, **FAIRED)) - 1)
    assert np.all(error < 0.5 / n**2), f"relative errors {error} against Pode with lift"
