"""steady_state(): towed, tethered, in air, branched, rigid bodies (trim), and no equilibrium."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import tocabs
from _support.references import towed_chain_statics
from _support.systems import (
    RHO,
    RHO_AIR,
    T2,
    T2_DEPTH,
    T2_LAYBACK,
    T2_TENSION,
    G,
    chain_statics_data,
    helicopter_statics_data,
    helicopter_tow,
    one_cable_tow,
    t1_case,
    towed_by_weights,
    winged_fish,
)
from tocabs import (
    BranchPoint,
    Cable,
    CableType,
    Environment,
    LiftingSurface,
    PointBody,
    RigidBody,
    Section,
    Ship,
    SimulationSettings,
    SteadyStateError,
    System,
)

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.toml"))


@pytest.mark.parametrize("n", [20, 50, 100])
def test_v3_t2_weightless_cable(n: int) -> None:
    """REFERENCES V3 T2: depth 126.29139 m, layback 259.06031 m, tension 2061.5528 N all along.

    The steady state equals the exact statics of the same lumped chain (``towed_chain_statics``,
    computed independently) to round-off, hence Pode's continuous solution within the lumped chain's
    discretisation error (V3; measured -0.26/N^2 in depth, +0.099/N^2 in layback, held to 0.5/N^2 and
    0.2/N^2, about 2x); the tow-point force of a weightless cable is exact for any N (the links' own
    tensions differ from it by the lumped half-link drag: they are checked against the lumped statics).
    """
    ds = tocabs.steady_state(towed_by_weights(n, **T2)).dataset
    exact = towed_chain_statics(n=n, rho=RHO, **T2)
    depth, layback = ds.body_depth.values[0, 0], -ds.body_position.values[0, 0, 0]
    assert depth == pytest.approx(exact.depth, rel=1e-11)
    assert layback == pytest.approx(exact.layback, rel=1e-11)
    assert ds.tow_tension.values[0] == pytest.approx(T2_TENSION, rel=3e-8)  # reference rounded to 8 digits
    assert ds.link_tension.values[0, 0] == pytest.approx(exact.top_link_tension, rel=1e-11)
    assert abs(depth / T2_DEPTH - 1) <= 0.5 / n**2
    assert abs(layback / T2_LAYBACK - 1) <= 0.2 / n**2


def test_v3_t2_depth_converges_at_second_order() -> None:
    """REFERENCES V3 discretisation: steady depth errors at N = 20, 50, 100 fall as 1/N^2 (order 2 +- 0.05)."""
    ns = [20, 50, 100]
    depths = [tocabs.steady_state(towed_by_weights(n, **T2)).dataset.body_depth.values[0, 0] for n in ns]
    errors = np.array(depths) - T2_DEPTH
    orders = -np.diff(np.log(np.abs(errors))) / np.diff(np.log(ns))
    assert np.all(np.abs(orders - 2.0) < 0.05), orders


@pytest.mark.parametrize("n", [20, 50, 100])
def test_v3_t1_straight_critical_cable(n: int) -> None:
    """REFERENCES V3 T1: straight cable at the critical angle 35.19506 deg; depth 288.18091 m, T_top 7479.3168 N.

    The lumped chain reproduces the straight solution for any N, so depth, tow-point force and every
    link angle match to the reference's rounding; each link's own tension is lower than the tow-point
    force by the cable's tangential load below its midpoint.
    """
    case, phi_c = t1_case()
    assert math.degrees(phi_c) == pytest.approx(35.19506, abs=1e-5)
    ds = tocabs.steady_state(towed_by_weights(n, **case)).dataset
    assert ds.body_depth.values[0, 0] == pytest.approx(288.18091, rel=2e-8)
    assert ds.tow_tension.values[0] == pytest.approx(7479.3168, rel=2e-8)
    np.testing.assert_allclose(ds.link_theta1.values[0], 35.19506, atol=1e-5)
    r = 0.5 * RHO * case["cn"] * case["d"] * case["speed"] ** 2
    along = case["wet_weight"] * math.sin(phi_c) + 0.02 * r  # N/m, tangential load
    link = case["length"] / n
    expected = ds.tow_tension.values[0] - along * link * (np.arange(n) + 0.5)
    np.testing.assert_allclose(ds.link_tension.values[0], expected, rtol=1e-10)


def sheared_tow() -> System:
    """A towed point body in a depth-dependent current with a cross-flow component (a 3-D shape)."""
    return one_cable_tow(
        CableType("c", 0.0173, 1.0, normal_drag=1.5, tangential_drag=0.01),
        PointBody("fish", 500.0, volume=0.1, drag_area=0.5, added_mass_coefficient=0.5),
        300.0,
        30,
        environment=Environment(current=((0.0, 0.6, 0.4, 0.0), (150.0, -0.2, 0.0, 0.0))),
        ship=Ship(speed=2.5, heading=math.radians(30.0)),
        simulation=SimulationSettings(duration=60.0, output_interval=1.0),
    )


def rigid_tow(body: RigidBody | None = None) -> System:
    return one_cable_tow(
        CableType("c", 0.0173, 1.0, normal_drag=1.5, tangential_drag=0.01),
        body or winged_fish(),
        150.0,
        25,
        environment=Environment(current=((0.0, 0.3, 0.0, 0.0), (100.0, 0.0, 0.1, 0.0))),
        ship=Ship(speed=3.0),
        simulation=SimulationSettings(duration=60.0, output_interval=1.0),
    )


def branched_tow() -> System:
    return System(
        cables=[
            Cable("main", [Section("c", 200.0, 20)], body="depressor"),
            Cable("side", [Section("c", 60.0, 10)], origin=BranchPoint("main", 80.0), body="sensor"),
        ],
        cable_types=[CableType("c", 0.02, 1.2, normal_drag=1.4, tangential_drag=0.01)],
        bodies=[PointBody("depressor", 400.0, volume=0.05, drag_area=0.4), PointBody("sensor", 30.0, volume=0.02,
                                                                                  drag_area=0.1)],
        ship=Ship(speed=2.0),
        simulation=SimulationSettings(duration=60.0, output_interval=1.0),
    )  # fmt: skip


@pytest.mark.parametrize("build", [sheared_tow, rigid_tow, branched_tow])
def test_steady_state_is_held_by_simulate(build) -> None:
    """Started from the steady state, a 60 s run stays put.

    Integration tolerances 1e-10, so that what is measured is the equilibrium, not the integrator's
    error (at the default 1e-6 the tension wanders by ~1e-6 with the accelerations it depends on).
    Measured over the three systems: depth 5.1e-14, tow tension 1.5e-10, link tensions 1.6e-10
    relative (6.0e-10 for the branched tow with the cable's added mass, which changes the steps and
    the arithmetic, not the equilibrium); held to 1.5e-13, 4e-10 and 1.5e-9."""
    system = build()
    steady = tocabs.steady_state(system)
    assert steady.residual < 1e-9
    result = tocabs.simulate(system, initial=steady.initial_state, rtol=1e-10, atol=1e-10)
    assert result.ok, result.status
    ds = result.dataset
    depth, tension = ds.body_depth.values, ds.tow_tension.values
    assert np.max(np.abs(depth / depth[0] - 1)) < 1.5e-13
    assert np.max(np.abs(tension / tension[0] - 1)) < 4e-10
    np.testing.assert_allclose(depth[0], steady.dataset.body_depth.values[0], rtol=1e-12)
    np.testing.assert_allclose(ds.link_tension.values[-1], steady.dataset.link_tension.values[0], rtol=1.5e-9)


def test_dataset_matches_a_one_instant_simulation() -> None:
    """Same variables, dimensions and coordinates as a run's dataset, with one time; initial state in M."""
    system = rigid_tow()
    steady = tocabs.steady_state(system)
    run = tocabs.simulate(system, duration=1.0, output_interval=1.0, initial=steady.initial_state).dataset
    ds = steady.dataset
    assert set(ds.data_vars) == set(run.data_vars)
    assert ds.sizes["time"] == 1 and ds.time.values[0] == 0.0
    for name in ds.data_vars:
        assert ds[name].dims == run[name].dims
    assert ds.attrs["analysis"] == "steady_state" and ds.attrs["status"] == "completed"
    state = steady.initial_state
    assert np.all(state.rates == 0.0) and np.all(state.body_rates == 0.0)
    np.testing.assert_allclose(np.linalg.norm(state.directions, axis=1), 1.0, rtol=1e-14)


def test_rigid_body_trim_balances_drag_and_weight() -> None:
    """Trim against a closed form: a body with axial drag X_uu u|u| and net weight W' at its mass centre,
    hanging from a point a distance h above it, pitches until the net force points along its z axis:
    X_uu U^2 cos^2(theta) = W' sin(theta). A vertical fin without drag holds the yaw."""
    net_weight, x_uu, speed = 500.0, -30.0, 2.0
    body = RigidBody(
        "fish",
        mass=100.0,
        inertia=(5.0, 20.0, 20.0),
        length=2.0,
        volume=(100.0 - net_weight / G) / RHO,
        attachment=(0.0, 0.0, -0.3),
        hydrodynamics=(("X_uu", x_uu),),
        surfaces=(LiftingSurface("fin", area=0.1, position=(-0.8, 0.0, 0.0), span_axis=(0.0, 0.0, 1.0),
                                 zero_lift_drag=0.0),),
    )  # fmt: skip
    system = System(
        cables=[Cable("main", [Section("c", 50.0, 10)], body="fish")],
        cable_types=[CableType("c", 0.01, 0.2)],
        bodies=[body],
        ship=Ship(speed=speed),
    )
    c = x_uu * speed**2
    pitch = math.asin((-net_weight + math.sqrt(net_weight**2 + 4 * c * c)) / (2 * c))
    euler = tocabs.steady_state(system).dataset.body_euler.values[0, 0]
    np.testing.assert_allclose(euler, [0.0, math.degrees(pitch), 0.0], atol=1e-9)


def test_tethered_buoy_in_current() -> None:
    """Speed zero, a buoyant body on a tether anchored 100 m deep, uniform current: mirrored in x and z,
    this is a towed chain with the current as the speed and the net buoyancy as the weight, so the
    exact lumped statics (``towed_chain_statics``) give the buoy's height and offset."""
    n, length, d, current = 20, 80.0, 0.015, 0.8
    cable = CableType("tether", d, 0.3, normal_drag=1.2, tangential_drag=0.02)
    buoy = PointBody("buoy", 50.0, volume=0.3, drag_area=0.3)
    water = Environment(current=((0.0, current, 0.0, 0.0),))
    ship = Ship(speed=0.0, tow_point=(0.0, 0.0, 100.0))
    system = one_cable_tow(cable, buoy, length, n, cable="tether", ship=ship, environment=water)
    ds = tocabs.steady_state(system).dataset
    exact = towed_chain_statics(**chain_statics_data(cable, buoy, length, n, current, RHO, mirrored=True))
    assert 100.0 - ds.body_depth.values[0, 0] == pytest.approx(exact.depth, rel=1e-11)
    assert ds.body_position.values[0, 0, 0] == pytest.approx(exact.layback, rel=1e-11)
    assert ds.tow_tension.values[0] == pytest.approx(exact.tow_force, rel=1e-11)


def test_aerostat_in_wind() -> None:
    """A tethered balloon in air (lighter than air) held by the wind: mirrored like the tethered buoy."""
    n, length, d, wind = 15, 60.0, 0.006, 6.0
    tether = CableType("t", d, 0.05, normal_drag=1.2, tangential_drag=0.01)
    balloon = PointBody("balloon", 20.0, volume=40.0, drag_area=2.0)
    air = Environment(fluid="air", current=((0.0, wind, 0.0, 0.0),))
    system = one_cable_tow(tether, balloon, length, n, cable="tether", environment=air)
    ds = tocabs.steady_state(system).dataset
    exact = towed_chain_statics(**chain_statics_data(tether, balloon, length, n, wind, RHO_AIR, mirrored=True))
    assert -ds.body_depth.values[0, 0] == pytest.approx(exact.depth, rel=1e-11)
    assert ds.body_position.values[0, 0, 0] == pytest.approx(exact.layback, rel=1e-11)


def test_helicopter_tow_in_air() -> None:
    """A body towed in air below a helicopter at 30 m/s matches the exact lumped statics (as test_air_tow)."""
    ds = tocabs.steady_state(helicopter_tow()).dataset
    exact = towed_chain_statics(**helicopter_statics_data())
    assert ds.body_depth.values[0, 0] == pytest.approx(-50.0 + exact.depth, rel=1e-11)
    assert ds.tow_tension.values[0] == pytest.approx(exact.tow_force, rel=1e-11)


def test_hanging_tree_in_still_water() -> None:
    """Speed zero, no current: a branched tree hangs straight down with free-body tensions (as test_branched_tree)."""
    cable = CableType("c", diameter=0.02, mass_per_length=1.0, normal_drag=1.5, tangential_drag=0.01)
    system = System(
        cables=[
            Cable("main", [Section("c", 100.0, 10)], body="a"),
            Cable("side", [Section("c", 30.0, 5)], origin=BranchPoint("main", 40.0), body="b"),
        ],
        cable_types=[cable],
        bodies=[PointBody("a", 100.0, volume=0.02, drag_area=0.2), PointBody("b", 50.0, volume=0.01, drag_area=0.1)],
    )
    ds = tocabs.steady_state(system).dataset
    wet = (1.0 - RHO * np.pi * 0.02**2 / 4) * G
    wet_a, wet_b = (100.0 - RHO * 0.02) * G, (50.0 - RHO * 0.01) * G
    expected = [wet * (95.0 - 10.0 * j) + wet_a + (wet * 30.0 + wet_b if j < 4 else 0.0) for j in range(10)]
    expected += [wet * (27.0 - 6.0 * j) + wet_b for j in range(5)]
    np.testing.assert_allclose(ds.link_tension.values[0], expected, rtol=1e-12)
    np.testing.assert_allclose(ds.node_position.sel(axis=["x", "y"]).values, 0.0, atol=1e-9)


def test_buoyant_body_at_a_free_surface_has_no_equilibrium() -> None:
    """A body buoyant in water but heavy in air, hung from a tow point above the surface, can settle
    nowhere: it rises while submerged and falls once out. (The only balance of rigid links is the
    cable standing on the submerged body in compression.) The error says so, naming the body.
    This is a body without a shape, which changes medium at once; with a shape its buoyancy follows
    its draft and it floats (tests/validation/test_floating.py)."""
    system = System(
        cables=[Cable("line", [Section("c", 30.0, 10)], body="float")],
        cable_types=[CableType("c", 0.01, 0.1)],
        bodies=[PointBody("float", 20.0, volume=0.1, drag_area=0.1)],
        environment=Environment(free_surface=0.0),
        ship=Ship(speed=0.0, tow_point=(0.0, 0.0, -10.0)),
    )
    with pytest.raises(SteadyStateError, match="no steady state") as info:
        tocabs.steady_state(system)
    assert "'float'" in str(info.value) and "free surface" in str(info.value)


def test_sweeps_choose_the_tensioned_equilibrium() -> None:
    """A chain standing upright (every link in compression) is also an equilibrium of rigid links; from
    that guess the leaf-to-root sweeps still turn each link along the force it carries: hanging."""
    system = System(
        cables=[Cable("c", [Section("c", 10.0, 2)], body="w")],
        cable_types=[CableType("c", 0.01, 1.0)],
        bodies=[PointBody("w", 10.0)],
        environment=Environment(fluid="vacuum"),
    )
    up = tocabs.InitialState(np.tile([0.0, 0.0, -1.0], (2, 1)), np.zeros((2, 3)))
    ds = tocabs.steady_state(system, guess=up).dataset
    np.testing.assert_allclose(ds.node_position.values[0, :, 2], [0.0, 5.0, 10.0], atol=1e-12)
    np.testing.assert_allclose(ds.link_tension.values[0], [G * (10.0 + 7.5), G * (10.0 + 2.5)], rtol=1e-12)


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_every_example_case_has_a_taut_steady_state(path: Path) -> None:
    """Each case in examples/ (towed, branched with rigid bodies and pay-out, tethered, in air, turning)
    has a steady state from the default guess, converged to round-off, with every link taut. Seabed
    contact and anchor pins (mooring_catenary, bottom_sled) are stiff: a Newton step of 1e-10 rad
    leaves accelerations of ~1e-8 1/s^2 there (measured 5.6e-9), held to 1e-7."""
    system = tocabs.load_case(path)
    steady = tocabs.steady_state(system)
    assert steady.residual < (1e-7 if system.environment.water_depth is not None else 1e-9)
    assert np.all(steady.dataset.link_tension.values > 0.0)
