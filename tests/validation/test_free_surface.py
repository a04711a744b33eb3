"""A vertical cable hanging from a point in air through the free surface to a body in water.

Reference (issue 13, item 3; derived here): a cable at rest, or moving rigidly along its own vertical line, carries
at each link the loads of everything below it less the inertia of that mass. A link crossing the surface takes each
medium's loads in proportion to its length in it (docs/case-file.md, ``free_surface``), so the weight less buoyancy
of the cable is the integral over its length exactly: above the surface (m_l - rho_air A) g per length, below it
(m_l - rho A) g. With the tow point at depth z_0(t) moving at v(t) with acceleration a(t), link j (its upper node at
depth z_0 + j l) carries
    t_j = L_j / 2 + sum_{k > j} L_k + (M - rho V) g - 0.5 rho CdA v |v|
          - (m_l l / 2 + m_l l (N - 1 - j) + M + Ca rho V) a,
    L_k = (m_l - rho_k A) l g - 0.5 rho_k Ct pi d l v |v|,   rho_k = f_k rho + (1 - f_k) rho_air,
f_k the submerged fraction of link k; the force on the tow point adds the other half of link 0 and its inertia. The
body stays below the surface (point bodies switch medium at once; not tested here).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import tocabs
from tocabs import Cable, CableType, Environment, Harmonic, InitialState, PointBody, Section, Ship, System

RHO, RHO_AIR, G = 1025.0, 1.225, 9.81
SURFACE = 27.0  # m: free-surface depth; the tow point is 27 m above it at z = 0
LENGTH, N = 100.0, 20
D, MASS_PER_LENGTH, CT = 0.02, 1.0, 0.01
BODY = dict(mass=200.0, volume=0.05, drag_area=0.3, added_mass_coefficient=0.5)
AMPLITUDE, PERIOD = 10.0, 600.0  # tow point lowered from 10 m above z = 0 to 10 m below it in half a period


def hanging(motion: tuple[Harmonic, ...] = ()) -> System:
    return System(
        cables=[Cable("line", [Section("wire", LENGTH, N)], body="weight")],
        cable_types=[CableType("wire", D, MASS_PER_LENGTH, normal_drag=1.2, tangential_drag=CT)],
        bodies=[PointBody("weight", **BODY)],
        environment=Environment(fluid="water", density=RHO, free_surface=SURFACE, air_density=RHO_AIR),
        ship=Ship(speed=0.0, tow_point_motion=motion),
    )


def vertical_tensions(z0: float, v: float, a: float) -> tuple[float, np.ndarray]:
    """(force on the tow point, link tensions (N,)) of the vertical cable, from the balance above (N)."""
    link = LENGTH / N
    area = math.pi * D * D / 4
    top = z0 + link * np.arange(N)
    frac = np.clip((top + link - SURFACE) / link, 0.0, 1.0)
    rho_k = frac * RHO + (1.0 - frac) * RHO_AIR
    loads = (MASS_PER_LENGTH - rho_k * area) * link * G - 0.5 * rho_k * CT * math.pi * D * link * v * abs(v)
    m_link = MASS_PER_LENGTH * link
    body_mass = BODY["mass"] + BODY["added_mass_coefficient"] * RHO * BODY["volume"]
    body_load = (BODY["mass"] - RHO * BODY["volume"]) * G - 0.5 * RHO * BODY["drag_area"] * v * abs(v)
    below = np.concatenate([np.cumsum(loads[::-1])[::-1][1:], [0.0]])
    mass_below = m_link * (N - 1 - np.arange(N))
    tensions = loads / 2 + below + body_load - (m_link / 2 + mass_below + body_mass) * a
    tow = loads.sum() + body_load - (m_link * N + body_mass) * a
    return tow, tensions


def test_balance_itself() -> None:
    """The reference: at rest its tow-point force is the cable's weight above and below the surface plus the body's
    wet weight, the continuous integral (exact for the lumped split by submerged fraction)."""
    area = math.pi * D * D / 4
    tow, ten = vertical_tensions(0.0, 0.0, 0.0)
    exact = (
        (MASS_PER_LENGTH - RHO_AIR * area) * G * SURFACE
        + (MASS_PER_LENGTH - RHO * area) * G * (LENGTH - SURFACE)
        + (BODY["mass"] - RHO * BODY["volume"]) * G
    )
    assert tow == pytest.approx(exact, rel=1e-14)
    assert ten[0] < tow and np.all(np.diff(ten) < 0)


def test_vertical_cable_at_rest_through_the_surface() -> None:
    """At rest (steady state, and a run that holds it): the tow-point force and every link tension equal the balance
    to round-off (measured 8.5e-14 relative); tolerance 3e-13. The surface cuts link 5 at 2/5 of its length."""
    system = hanging()
    tow, ten = vertical_tensions(0.0, 0.0, 0.0)
    steady = tocabs.steady_state(system).dataset
    assert steady.tow_tension.values[0] == pytest.approx(tow, rel=3e-13)
    assert steady.link_tension.values[0] == pytest.approx(ten, rel=3e-13)
    initial = InitialState(np.tile([0.0, 0.0, 1.0], (N, 1)), np.zeros((N, 3)))
    ds = tocabs.simulate(system, initial=initial, duration=10.0, output_interval=1.0).dataset
    assert ds.tow_tension.values == pytest.approx(tow, rel=3e-13)
    assert ds.link_tension.values == pytest.approx(np.tile(ten, (11, 1)), rel=3e-13)
    assert np.abs(ds.node_position.values[:, :, :2]).max() == 0.0


def test_cable_lowered_through_the_surface_keeps_the_balance() -> None:
    """The tow point lowered by 20 m (z_0 = -10 cos(2 pi t / 600 s) m, at rest at the start): four nodes cross the
    surface, each link's share of air and water changes continuously, and at every output (0.5 s apart) the
    tow-point force and each link tension equal the balance with the tow point's v and a. Measured within 7e-14 of
    the largest tension; tolerance 3e-13. The tension is continuous as each link crosses: between outputs it changes
    by no more than the balance's own rate allows."""
    motion = (Harmonic("z", AMPLITUDE, PERIOD, phase=-math.pi / 2, ramp=0.0),)  # starts at rest: no ramp needed
    system = hanging(motion)
    initial = InitialState(np.tile([0.0, 0.0, 1.0], (N, 1)), np.zeros((N, 3)))
    result = tocabs.simulate(system, initial=initial, duration=PERIOD / 2, output_interval=0.5, rtol=1e-10, atol=1e-10)
    assert result.ok, result.status
    ds = result.dataset
    t = ds.time.values
    om = 2 * math.pi / PERIOD
    z0, v, a = -AMPLITUDE * np.cos(om * t), AMPLITUDE * om * np.sin(om * t), AMPLITUDE * om * om * np.cos(om * t)
    assert ds.node_position.values[:, 0, 2] == pytest.approx(z0, abs=1e-12)
    expected = [vertical_tensions(*row) for row in zip(z0, v, a, strict=True)]
    tow = np.array([e[0] for e in expected])
    ten = np.array([e[1] for e in expected])
    scale = tow.max()
    assert np.abs(ds.tow_tension.values - tow).max() < 3e-13 * scale
    assert np.abs(ds.link_tension.values - ten).max() < 3e-13 * scale
    crossed = (z0[0] + LENGTH / N * np.arange(N + 1) < SURFACE) & (z0[-1] + LENGTH / N * np.arange(N + 1) > SURFACE)
    assert crossed.sum() == 4
    jumps = np.abs(np.diff(ds.link_tension.values, axis=0)).max()
    assert jumps < 1.5 * np.abs(np.diff(ten, axis=0)).max()
