"""Seabed friction (docs/seabed.md): a chain lying on the seabed, dragged along it by the tow point
at a constant speed, from the steady solver.

The regularised Coulomb law f = -mu f_n v / max(|v|, v_reg) makes the drag force mu w L_contact
once sliding (V >= v_reg) and mu w L_contact V / v_reg below: equivalently, under a load F below
the Coulomb force the grounded cable creeps at v_reg F / (mu w L_contact). L_contact = L - l / 2:
the tow point carries the first half-link.
"""

from __future__ import annotations

import math

import pytest

import tocabs
from _support.systems import RHO, G
from tocabs import Cable, CableType, Environment, InitialState, Seabed, Section, Ship, System

W, D, L, DEPTH, MU, V_REG = 200.0, 0.1, 100.0, 150.0, 0.5, 0.01  # N/m, m, m, m, -, m/s


def dragged(n: int, speed: float) -> System:
    """A chain of wet weight W and length L trailing on the seabed from a tow point on the seabed."""
    mass = (W + RHO * G * math.pi * D**2 / 4) / G
    chain = CableType("chain", D, mass, normal_drag=0.0, tangential_drag=0.0)
    bed = Seabed(friction_axial=MU, friction_lateral=2 * MU, regularisation_speed=V_REG)
    return System(
        cables=(Cable("line", (Section("chain", L, n),)),),
        cable_types=(chain,),
        environment=Environment(water_depth=DEPTH, seabed=bed),
        ship=Ship(speed=speed, tow_point=(0.0, 0.0, DEPTH)),
    )


@pytest.mark.parametrize("speed", [0.5, 0.02, 0.005])
def test_drag_force_is_coulomb_when_sliding_and_creep_below(speed: float) -> None:
    """Tow force against mu w L_contact min(V / v_reg, 1): measured 3.3e-5 relative at every speed.
    The first link slopes down from the tow point (on the seabed surface) to the sunk nodes by
    w / (kBot d) over 5 m, and its tension's vertical part unloads node 1 by T x 1.3e-4: held to
    1e-4. The tension falls linearly along the cable (the friction of the nodes below): link
    N/2 to 2e-4 of mu w (L - N/2 l - l/2)."""
    n = 20
    link = L / n
    ss = tocabs.steady_state(dragged(n, speed), guess=InitialState.straight(n))
    factor = min(speed / V_REG, 1.0)
    coulomb = MU * W * (L - 0.5 * link)
    assert -ss.dataset["tow_force"].values[0, 0] == pytest.approx(coulomb * factor, rel=1e-4)
    below = MU * W * (L - (n // 2) * link - 0.5 * link) * factor
    assert ss.dataset["link_tension"].values[0, n // 2] == pytest.approx(below, rel=2e-4)
