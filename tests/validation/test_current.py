"""Currents in transient runs (issue 13, item 4). Self-consistency checks (tocabs against tocabs), not an
independent reference:
- Galilean invariance: every load depends on velocities relative to the water, so a uniform, constant current c
  along the ship's heading gives results identical (to round-off) to the ship's speed reduced by c in still water,
  in M: node positions, tensions, forces, body attitudes, velocities relative to the water. The rigid body's
  Kirchhoff equations test the current terms (the current is fixed in R, so it turns in body axes).
- A steady tow whose current profile changes (here by a restart from the final state with the new profile) ends at
  tocabs.steady_state of the new profile.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import tocabs
from tocabs import (
    Cable,
    CableType,
    Environment,
    Harmonic,
    LiftingSurface,
    RigidBody,
    Schedule,
    Section,
    Ship,
    SimulationSettings,
    System,
)

HEADING = math.radians(30.0)
CURRENT = 0.8  # m/s, along the heading
VARIABLES = ("node_position", "link_tension", "tow_force", "body_euler", "body_velocity", "body_angular_velocity",
             "joint_force", "surface_deflection")  # fmt: skip


def winged_tow(speed: Schedule, current: tuple = (), heave: float = 0.0, cable_added_mass: float = 1.0) -> System:
    """A 50 kg winged body (spheroid hull, derivatives, wing, tail and fin) on 30 m of wire in 10 links
    (normal added mass ``cable_added_mass``)."""
    at = ("bodies", "fish", "surfaces")
    surfaces = (
        LiftingSurface("wing", area=0.12, span_axis=(0, -1, 0), deflection=0.05, induced_drag=0.05, location=at),
        LiftingSurface("tail", area=0.03, position=(-0.6, 0, 0), span_axis=(0, 1, 0), location=at),
        LiftingSurface("fin", area=0.03, position=(-0.6, 0, -0.1), span_axis=(0, 0, -1), location=at),
    )
    body = RigidBody(
        "fish", mass=50.0, inertia=(2.0, 8.0, 8.0), length=1.5, volume=(50.0 * 9.81 - 50.0) / (1025.0 * 9.81),
        centre_of_buoyancy=(0, 0, -0.03), attachment=(0.25, 0, -0.2), spheroid_diameter=0.25,
        hydrodynamics={"X_uu": -10.0, "Y_vv": -100.0, "Z_ww": -100.0, "Z_uw": -30.0, "Y_uv": -30.0, "M_uw": 5.0,
                       "N_uv": -5.0, "M_q": -20.0, "N_r": -20.0, "K_p": -2.0},
        surfaces=surfaces,
    )  # fmt: skip
    motion = (Harmonic("z", heave, 6.0), Harmonic("y", 0.5 * heave, 9.0)) if heave else ()
    return System(
        (Cable("tow", (Section("wire", 30.0, 10),), body="fish"),),
        (CableType("wire", diameter=0.01, mass_per_length=0.2, normal_drag=1.2, tangential_drag=0.01,
                   normal_added_mass=cable_added_mass),),
        (body,),
        environment=Environment(current=current),
        ship=Ship(speed=speed, heading=Schedule.constant(HEADING, ("ship", "heading")), tow_point_motion=motion),
        simulation=SimulationSettings(duration=40.0, output_interval=0.1, method="rk4", step=0.005),
    )


def test_uniform_current_is_a_reduced_ship_speed() -> None:
    """Ship at 3 m/s slowing to 2 m/s, heaving and swaying, in a 0.8 m/s current along its heading, against the
    ship at 2.2 -> 1.2 m/s in still water, from the same initial state, fixed-step rk4: identical to round-off
    (measured within 2.5e-13 of each variable's largest value, body_angular_velocity the largest, on an Intel Xeon
    2026-12-17; 4.4e-14 when written and 1.1e-13 before the steady trim's least squares changed to
    tocabs.core.equilibrium.lstsq3, whose round-off moves the shared start by ~1e-11 and with it how round-off
    grows along the run; tolerance 6e-13)."""
    times = (0.0, 15.0, 25.0)
    c = (0.0, CURRENT * math.cos(HEADING), CURRENT * math.sin(HEADING), 0.0)
    moving = winged_tow(Schedule(times, (3.0, 3.0, 2.0)), current=(c,), heave=0.5)
    still = winged_tow(Schedule(times, (3.0 - CURRENT, 3.0 - CURRENT, 2.0 - CURRENT)), heave=0.5)
    start = tocabs.steady_state(still).initial_state
    a = tocabs.simulate(moving, initial=start)
    b = tocabs.simulate(still, initial=start)
    assert a.ok and b.ok, (a.status, b.status)
    for name in VARIABLES:
        x, y = a.dataset[name].values, b.dataset[name].values
        scale = np.abs(y).max()
        assert np.abs(x - y).max() <= 6e-13 * scale, f"{name}: {np.abs(x - y).max() / scale:.3g} of its range"
    # the steady states too, each from its own Newton iteration (to 1e-10 rad; they agree to 1.2e-13 m)
    sa, sb = tocabs.steady_state(moving).dataset, tocabs.steady_state(still).dataset
    assert sa.node_position.values == pytest.approx(sb.node_position.values, abs=1e-10)


def test_current_profile_change_ends_at_the_new_steady_state() -> None:
    """A steady tow in a uniform 0.3 m/s current; the profile then changes to a sheared one turning with depth
    (0.6, 0.4 m/s at the surface, 0.2, 0.2 at 10 m, -0.3, 0 with 0.05 m/s upwelling at 30 m): the restart from the
    final state with the new profile starts 2.3 m from the new balance and after 200 s sits on
    tocabs.steady_state of the new profile. Measured: node positions within 8.3e-10 m, link tensions 4.3e-9
    relative, body angles 4.8e-10 deg (dopri5 at rtol 1e-8, still decaying); tolerances 3e-9 m, 1.5e-8, 1.5e-9 deg.
    The cable has no added mass here: with Can = 1 the transient decays more slowly (1.1e-7 m left after
    200 s), and this test is about the end state, not the decay rate.
    """
    old = ((0.0, 0.3, 0.0, 0.0),)
    new = ((0.0, 0.6, 0.4, 0.0), (10.0, 0.2, 0.2, 0.0), (30.0, -0.3, 0.0, 0.05))
    before = tocabs.simulate(winged_tow(Schedule.constant(3.0), current=old, cable_added_mass=0.0), duration=20.0,
                             method="dopri5")  # fmt: skip
    assert before.ok, before.status
    system = winged_tow(Schedule.constant(3.0), current=new, cable_added_mass=0.0)
    after = tocabs.simulate(
        system, initial=before.final_state, duration=200.0, output_interval=1.0, method="dopri5", rtol=1e-8, atol=1e-8
    )
    assert after.ok, after.status
    steady = tocabs.steady_state(system).dataset
    ds = after.dataset
    assert np.abs(ds.node_position.values[0] - steady.node_position.values[0]).max() > 2.0
    assert np.abs(ds.node_position.values[-1] - steady.node_position.values[0]).max() < 3e-9
    assert ds.link_tension.values[-1] == pytest.approx(steady.link_tension.values[0], rel=1.5e-8)
    assert np.abs(ds.body_euler.values[-1] - steady.body_euler.values[0]).max() < 1.5e-9
