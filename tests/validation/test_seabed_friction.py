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


@pytest.mark.parametrize("speed", [0.5, 0.005])
def test_contact_outputs_of_the_dragged_chain(speed: float) -> None:
    """Per-node outputs against the hand figures: an interior node carries its lumped wet weight
    w l on the seabed and the friction -mu w l min(V / v_reg, 1) along x of M (measured 1.6e-6 and
    4.0e-7 relative away from the tow point's link and the free end: held to 1e-5); the friction
    forces add up to the tow force (the chain's only horizontal load: no drag, to 1e-9); the whole
    chain lies on the seabed from the tow point on it (contact_length = L; it never lifts off, so
    the touchdown is its end)."""
    n = 20
    link = L / n
    ds = tocabs.steady_state(dragged(n, speed), guess=InitialState.straight(n)).dataset
    factor = min(speed / V_REG, 1.0)
    normal = ds["seabed_contact_force"].values[0]
    friction = ds["seabed_friction_force"].values[0]
    assert normal[0] == 0.0  # the tow point is prescribed
    assert normal[2:-1] == pytest.approx(W * link, rel=1e-5)
    assert normal[-1] == pytest.approx(0.5 * W * link, rel=1e-5)
    assert friction[2:-1, 0] == pytest.approx(-MU * W * link * factor, rel=1e-5)
    assert abs(friction[:, 1:]).max() <= 1e-9 * MU * W * link
    assert friction[:, 0].sum() == pytest.approx(ds["tow_force"].values[0, 0], rel=1e-9)
    assert ds["contact_length"].values[0, 0] == pytest.approx(L, rel=1e-12)
    assert ds["touchdown_arc"].values[0, 0] == pytest.approx(L, rel=1e-12)  # it never lifts off: the end
    end = ds["node_position"].values[0, -1]
    assert ds["touchdown_position"].values[0, 0].tolist() == pytest.approx(end.tolist(), abs=1e-12)
