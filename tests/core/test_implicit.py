"""The linearly implicit stepper ros34pw2 (tocabs.core.implicit): order, constraints, energy, pay-out,
and agreement with the explicit methods.

Independent references: the exact 90-degree pendulum (Jacobi elliptic functions), energy conservation
in vacuum, the exact top tension of a cable lowered in vacuum by feed-mode pay-out (REFERENCES V5).
Tests marked *self-consistency* compare with tocabs' own explicit dopri5 at a tight tolerance.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.special import ellipj, ellipk

import tocabs
from _support import moordyn_cases as mc
from _support.systems import RHO, G, half_lumped_chain, one_cable_tow
from _support.systems import heave_tow as heave_system
from _support.systems import pendulum as shared_pendulum
from tocabs import (
    Cable,
    CableType,
    Environment,
    Harmonic,
    InitialState,
    Payout,
    PointBody,
    RigidBody,
    Schedule,
    Section,
    Ship,
    SimulationSettings,
    System,
)
from tocabs.analysis.simulate import Run
from tocabs.core.implicit import GAMMA, W_A, W_ALPHA, W_C, W_E, W_M
from tocabs.core.rhs import make_outputs, sample
from tocabs.model.seabed import Seabed

HORIZONTAL = InitialState(np.array([[1.0, 0.0, 0.0]]), np.zeros((1, 3)))


def fixed_steps(h: float) -> dict[str, float]:
    """Settings under which every step has length h: tolerances no error reaches, h as first and max step."""
    return {"method": "ros34pw2", "rtol": 1e3, "atol": 1e3, "step": h, "max_step": h}


def orders(errors: list[float]) -> np.ndarray:
    e = np.asarray(errors)
    return np.log2(e[:-1] / e[1:])


def test_transformed_coefficients_reproduce_the_published_method() -> None:
    """The stepper's a, c, m (W-free form, Hairer & Wanner IV.7) against ROS34PW2's alpha, gamma, b:
    alpha = a Gamma, b = m Gamma with Gamma = (diag(1/gamma) - c)^-1; stage times sum alpha's rows."""
    gam = np.linalg.inv(np.diag(np.full(4, 1.0 / GAMMA)) - W_C)
    np.testing.assert_allclose(np.diag(gam), GAMMA, rtol=1e-14)
    alpha = W_A @ gam
    np.testing.assert_allclose(alpha[3], [0.0, 0.0, 1.0, 0.0], atol=1e-14)  # stiffly accurate: stage 4 = y1 - u4
    np.testing.assert_allclose(W_M @ gam, [0.24212380706095346, -1.2232505839045147, 1.5452602553351020, GAMMA])
    np.testing.assert_allclose((W_M - W_E) @ gam, [0.37810903145819369, -0.096042292212423178, 0.5, 0.2179332607542295])
    np.testing.assert_allclose(W_ALPHA, alpha.sum(axis=1), atol=1e-15)


def pendulum_exact(t: float) -> np.ndarray:
    k = math.sin(math.pi / 4)
    sn, _, _, _ = ellipj(ellipk(k * k) - math.sqrt(G) * t, k * k)
    theta = 2 * math.asin(k * sn)
    return np.array([math.sin(theta), 0.0, math.cos(theta)])


def test_order_three_on_the_pendulum() -> None:
    """Fixed steps h, h/2, h/4 on the 1 m, 90-degree pendulum in vacuum over 2 s: observed order 3 +- 0.3
    (a W-method keeps its order whatever the approximate Jacobian, here one W kept for up to W_KEEP steps).
    Observed errors 3.65e-7, 5.23e-8, 6.95e-9 m at h = 1/256, 1/512, 1/1024 s: orders 2.80, 2.91 (from 1/128 s:
    2.07e-6 m, order 2.51, not yet asymptotic; with W formed at every step, 6f04cc4: 2.61e-6, 3.99e-7, 5.44e-8,
    7.09e-9 m from 1/128 s, orders 2.71, 2.87, 2.94: the kept W is the more accurate at every step)."""
    errors = []
    for h in (1 / 256, 1 / 512, 1 / 1024):
        r = tocabs.simulate(shared_pendulum(1.0, 1.0), duration=2.0, output_interval=2.0, initial=HORIZONTAL,
                            **fixed_steps(h))  # fmt: skip
        assert r.ok, r.status
        assert r.stats["n_steps"] == round(2.0 / h)
        errors.append(float(np.linalg.norm(r.dataset.node_position.values[-1, 1] - pendulum_exact(2.0))))
    np.testing.assert_allclose(orders(errors), 3.0, atol=0.3)


def test_order_three_on_a_towed_cable() -> None:
    """Fixed steps on a damped 10-link cable towed at 2 m/s from a straight start 0.5 rad below horizontal
    (the stiff tension and drag terms inside W); positions at 4 s against dopri5 at 1e-13: order 3 +- 0.3.
    Observed errors 5.7e-6, 7.7e-7, 1.0e-7 m at h = 1/64, 1/128, 1/256 s: orders 2.88, 2.93 (2.6 and
    2.8 at 1/16 to 1/64 s, not yet asymptotic)."""
    wire = CableType("wire", diameter=0.02, mass_per_length=1.0, normal_drag=1.2, tangential_drag=0.01)
    system = one_cable_tow(wire, PointBody("fish", 50.0, volume=0.01, drag_area=0.2), 50.0, 10, ship=Ship(speed=2.0))
    start = InitialState(np.tile([-math.cos(0.5), 0.0, math.sin(0.5)], (10, 1)), np.zeros((10, 3)))
    ref = tocabs.simulate(system, duration=4.0, output_interval=4.0, rtol=1e-13, atol=1e-13, initial=start)
    errors = []
    for h in (1 / 64, 1 / 128, 1 / 256):
        r = tocabs.simulate(system, duration=4.0, output_interval=4.0, initial=start, **fixed_steps(h))
        assert r.ok, r.status
        errors.append(float(np.max(np.abs(r.dataset.node_position.values[-1] - ref.dataset.node_position.values[-1]))))
    np.testing.assert_allclose(orders(errors), 3.0, atol=0.3)


def test_order_three_on_the_towed_benchmark_at_its_own_steps() -> None:
    """The 500 m tow of benchmarks/bench_duel.py at 20 links (heaving 1.5 m at 8 s, in a current), 10 s from
    its steady state at fixed steps 0.1, 0.05, 0.025 s, the steps its duel takes: node positions at 10 s
    against dopri5 at 1e-11 converge at order >= 2.7, the coarsest within 30 mm. Observed 14.35, 1.688, 0.1555 mm
    (orders 3.09, 3.44; the same at 40 links) with one W kept for up to W_KEEP steps, 14.41, 1.693, 0.1559 mm
    with W formed at every step. The W that damped each link's rate by its own drag alone
    (before W had the node-drag coupling and the tensions' response) gave 36.6, 8.7, 1.87 mm (orders 2.07,
    2.22) here: the bound 2.7 lies between, below the asymptotic 3 by what the pre-asymptotic first ratio
    may lose."""
    case = mc.bench_tow(20)
    start = tocabs.steady_state(mc.tocabs_system(case, motion=False)).initial_state
    system = mc.tocabs_system(case, 10.0, 0.1)
    ref = tocabs.simulate(system, initial=start, rtol=1e-11, atol=1e-11).dataset.node_position.values[-1]
    errors = []
    for h in (0.1, 0.05, 0.025):
        r = tocabs.simulate(system, initial=start, **fixed_steps(h))
        assert r.ok, r.status
        assert r.stats["n_steps"] == round(10.0 / h)
        errors.append(float(np.max(np.abs(r.dataset.node_position.values[-1] - ref))))
    assert errors[0] < 0.03, errors
    assert np.all(orders(errors) >= 2.7), (errors, orders(errors))


def test_link_lengths_kept_to_round_off() -> None:
    """Every sampled node pair of the 20-link heave case, at outputs from the interpolant inside steps
    and at step ends, is one link length apart to 1e-12 (projection after each step and of each
    interpolated state); before the projection the directions' unit length had drifted at most
    2e-5 (measured 5.2e-6 at rtol 1e-4)."""
    system = heave_system(20)
    r = tocabs.simulate(system, duration=10.0, method="ros34pw2", rtol=1e-4, atol=1e-4)
    assert r.ok, r.status
    pos = r.dataset.node_position.values
    gaps = np.linalg.norm(np.diff(pos, axis=1), axis=2)
    np.testing.assert_allclose(gaps, 10.0, rtol=1e-12)
    assert r.stats["max_constraint_drift"] < 2e-5


def chain_energy(ds, masses: np.ndarray) -> np.ndarray:
    v = ds.node_velocity.values
    z = ds.node_position.sel(axis="z").values
    return 0.5 * np.sum(masses * np.sum(v * v, axis=2), axis=1) - G * np.sum(masses * z, axis=1)


def test_energy_of_a_chain_in_vacuum() -> None:
    """A 5-link, 5 m, 1 kg/m chain with a 2 kg end mass released horizontal in vacuum (it whips: links go
    slack), 10 s: kinetic plus potential energy stays within 3e-5 of m g L at rtol 1e-6 (measured
    1.5e-5; dopri5 1.5e-6) and within 4e-7 at rtol 1e-8 (measured 1.5e-7): the method is not
    symplectic, its error control bounds the loss, which falls with the tolerance."""
    system = half_lumped_chain(5, 5.0, 1.0, end_mass=2.0)
    start = InitialState(np.tile([1.0, 0.0, 0.0], (5, 1)), np.zeros((5, 3)))
    masses = np.array([0.5, 1.0, 1.0, 1.0, 1.0, 2.5])
    scale = G * float(masses.sum()) * 5.0
    for tol, bound in ((1e-6, 3e-5), (1e-8, 4e-7)):
        r = tocabs.simulate(system, duration=10.0, output_interval=0.05, initial=start, method="ros34pw2",
                            rtol=tol, atol=tol)  # fmt: skip
        assert r.ok, r.status
        e = chain_energy(r.dataset, masses)
        assert np.max(np.abs(e - e[0])) / scale < bound


def test_feed_payout_lowering_tension_exact() -> None:
    """REFERENCES V5 with ros34pw2: a 95 m cable lowered in vacuum at 2 m/s by feed-mode pay-out, two
    link insertions; top tension T = (M + m_l L)(g - dP/dt) + m_l l_0 dP/dt / 2 at every output away
    from the schedule's kinks, to 1e-9 (the explicit stepper's test holds 1e-10 at rtol 1e-10)."""
    rate = Schedule((0.0, 1.0, 11.0, 12.0), (0.0, 2.0, 2.0, 0.0))
    system = System(
        cables=[Cable("c", [Section("w", 5.0, 1), Section("w", 90.0, 9)], body="b")],
        cable_types=[CableType("w", 0.02, 2.0, normal_drag=0.0, tangential_drag=0.0)],
        bodies=[PointBody("b", 100.0)],
        environment=Environment(fluid="vacuum"),
        payout=Payout("c", rate, min_length=2.0, max_length=12.0, mode="feed"),
        simulation=SimulationSettings(duration=20.0, output_interval=0.05, method="ros34pw2", rtol=1e-8, atol=1e-8),
    )
    r = tocabs.simulate(system, initial=InitialState(np.tile([0.0, 0.0, 1.0], (10, 1)), np.zeros((10, 3))))
    assert r.ok, r.status
    assert r.stats["n_remesh"] == 2
    ds = r.dataset
    t = ds.time.values
    length = ds.cable_length.values[:, 0]
    top = np.array([row[~np.isnan(row)][0] for row in ds.link_length.values])
    pdot = np.array([rate(x + 1e-3) - rate(x - 1e-3) for x in t]) / 2e-3
    expected = (100.0 + 2.0 * length) * (G - pdot) + 2.0 * top / 2 * pdot
    away = ~np.isin(t, rate.times)
    np.testing.assert_allclose(ds.tow_tension.values[away], expected[away], rtol=1e-9)


def test_heave_case_agrees_with_dopri5() -> None:
    """Self-consistency: the 200 m towed body in 1 m / 6 s heave, 40 links, 30 s from its steady state:
    ros34pw2 at rtol = atol = 1e-4 against dopri5 at 1e-9. Tow tension within 0.08 % of the peak at
    every output (measured 0.026 %), peak within 0.006 % (measured 0.002 %), body depth within 12 mm of its
    85 m (measured 4.0 mm), in fewer steps than dopri5 at rtol 1e-6 (measured 302 against 601 with the
    cable's default added mass Can = 1, which slows the fastest link modes and so helps dopri5 most):
    at most 0.6 of them. Before W had the node-drag coupling (tocabs.core.implicit) the errors were
    0.74 %, 0.30 % and 9.5 cm in 314 steps, within the bounds 1.5 %, 0.6 % and 0.2 m this test then had."""
    system = heave_system(40)
    start = tocabs.steady_state(system).initial_state
    ref = tocabs.simulate(system, initial=start, rtol=1e-9, atol=1e-9).dataset
    run = tocabs.simulate(system, initial=start, method="ros34pw2", rtol=1e-4, atol=1e-4)
    explicit = tocabs.simulate(system, initial=start)
    assert run.ok, run.status
    ds = run.dataset
    peak = float(ref.tow_tension.max())
    assert np.max(np.abs(ds.tow_tension.values - ref.tow_tension.values)) < 8e-4 * peak
    assert abs(float(ds.tow_tension.max()) - peak) < 6e-5 * peak
    assert np.max(np.abs(ds.body_depth.values - ref.body_depth.values)) < 0.012
    assert run.stats["n_steps"] < 0.6 * explicit.stats["n_steps"]


def test_paper_example_agrees_with_dopri5() -> None:
    """Self-consistency: the paper's example (rigid winged body with quaternion attitude, pay-out in the
    paper's mode, a branch, faired links with lift), 20 s, ros34pw2 at rtol 1e-4 against dopri5 at 1e-8:
    tow tension within 4e-3 of its mean (measured 1.9e-3, at t = 1 s where the pay-out's ramp ends; 3.0e-4
    at rtol 3e-5), body depth within 2.5 cm (2.0 mm), body Euler angles within 0.15 deg (0.011 deg); 205
    steps against dopri5's 387 at rtol 1e-6. With W's node-drag coupling (tocabs.core.implicit) the tension's
    peak error at 1 s rose from 1.2e-3 and the body's depth and attitude errors fell from 7.4 mm, 0.045 deg:
    the same steps, the error constants of another W."""
    system = tocabs.load_case(Path(tocabs.__file__).parent / "examples" / "kamman_huston_fig6.toml")
    ref = tocabs.simulate(system, duration=20.0, rtol=1e-8, atol=1e-8).dataset
    r = tocabs.simulate(system, duration=20.0, method="ros34pw2", rtol=1e-4, atol=1e-4)
    assert r.ok, r.status
    ds = r.dataset
    ten = np.max(np.abs(ds.tow_tension.values - ref.tow_tension.values)) / float(ref.tow_tension.mean())
    depth = np.max(np.abs(ds.body_depth.values - ref.body_depth.values))
    euler = np.max(np.abs(ds.body_euler.values - ref.body_euler.values))
    assert ten < 4e-3, ten
    assert depth < 0.025, depth
    assert euler < 0.15, euler


def test_heave_harmonic_is_smooth() -> None:
    """The interpolated outputs carry no step-to-step jitter: the tow tension of the 40-link heave case
    at rtol 1e-4 has second differences within 1.5x those of the dopri5 reference (measured 7.96 N
    against 7.92 N; 9.5 N before W had the node-drag coupling, 70 N when steps were not capped at the
    output interval)."""
    system = heave_system(40)
    start = tocabs.steady_state(system).initial_state
    ref = tocabs.simulate(system, initial=start, rtol=1e-9, atol=1e-9).dataset.tow_tension.values
    ten = tocabs.simulate(system, initial=start, method="ros34pw2", rtol=1e-4, atol=1e-4).dataset.tow_tension.values
    assert np.max(np.abs(np.diff(ten, 2))) < 1.5 * np.max(np.abs(np.diff(ref, 2)))


def slack_drop() -> tuple[System, InitialState]:
    """A 2 t rigid cylinder (4 m, 0.5 m diameter, level) held 0.5 m above a 50 m deep seabed on a folded
    rope: 5 free tension-only links of 2 m (neutrally buoyant, EA 1 MN), their chords 1 m, zig-zagging at
    +-53 deg from the vertical below a fixed tow point, at rest. The body falls 0.5 m with every link slack
    and lands on the seabed's default spring-damper (docs/seabed.md)."""
    length, dia, mass, links, drop, depth = 4.0, 0.5, 2000.0, 5, 0.5, 50.0
    a = dia / 2
    inertia = (mass * a * a / 2, mass * (3 * a * a + length**2) / 12, mass * (3 * a * a + length**2) / 12)
    body = RigidBody("sled", mass, inertia, length, volume=math.pi * a * a * length, attachment=(length / 2, 0.0, 0.0),
                     diameter=dia)  # fmt: skip
    rope = CableType("rope", 0.02, RHO * math.pi * 0.01**2, tangential_drag=0.0, axial_stiffness=1e6)
    chord = 1.0
    system = System(
        cables=(Cable("line", (Section("rope", 2.0 * links, links),), body="sled"),),
        cable_types=(rope,),
        bodies=(body,),
        environment=Environment(water_depth=depth, seabed=Seabed()),
        ship=Ship(speed=0.0, tow_point=(0.0, 0.0, depth - a - drop - 0.6 * chord * links)),
    )
    d = np.array([[(-1) ** k * 0.8, 0.0, 0.6] for k in range(links)])
    slack = np.zeros((links, 4))
    slack[:, 0] = 1.0  # free
    slack[:, 1] = chord - 2.0
    return system, InitialState(d, np.zeros_like(d), np.array([[1.0, 0.0, 0.0, 0.0]]), np.zeros((1, 3)), slack=slack)


def test_drop_on_a_slack_rope_agrees_with_dopri5() -> None:
    """Self-consistency, every link slack for 0.4 s: the body's depth with ros34pw2 (its default rtol 1e-6,
    and with steps of at most 2e-4 s) against dopri5 at rtol 1e-9, within 2.5e-6 m at every output
    (measured 4.1e-7 and 4.9e-7 m; 7.8e-7 and 4.4e-7 before W had the node-drag coupling), its penetration
    into the seabed (7.55 mm, the contact damper's m v / C) within 0.1 % (measured 5.4e-5 and 6.5e-5).
    Before W's tension floor was tied to the links' inertia (1e-300 N when every link is slack) the stage
    solves lost the link rates' update: 10.4 and 10.8 mm."""
    system, initial = slack_drop()
    opts = dict(duration=0.7, output_interval=0.005, initial=initial)
    ref = tocabs.simulate(system, rtol=1e-9, atol=1e-9, **opts).dataset.body_depth.values[:, 0]
    floor = 50.0 - 0.25
    for extra in ({}, {"max_step": 2e-4}):
        run = tocabs.simulate(system, method="ros34pw2", **opts, **extra)
        assert run.ok, run.status
        depth = run.dataset.body_depth.values[:, 0]
        assert np.max(np.abs(depth - ref)) < 2.5e-6
        assert depth.max() - floor == pytest.approx(ref.max() - floor, rel=1e-3)


def test_steps_at_the_cap_end_at_outputs_recorded_from_their_own_evaluation() -> None:
    """Steps at the step cap (here every step: fixed steps of the output interval, 0.1 s) end at the output
    times, after at most one shorter step following each breakpoint of the heave's ramp (which is not on
    the output grid here: it starts at 0.05 s), and each output is recorded from the evaluation that starts
    the next step: four evaluations per step and two at the start (the sample at t = 0 and the first step's
    derivative), none for the other outputs. The last output
    equals a fresh sample of the final state (tocabs.core.rhs.sample), bit for bit."""
    system = heave_system(20, duration=3.0)
    start = tocabs.steady_state(system).initial_state
    ramp = Harmonic("z", 1.0, 6.0, start=0.05)
    system = dataclasses.replace(system, ship=dataclasses.replace(system.ship, tow_point_motion=(ramp,)))
    run = Run(system.with_settings(**fixed_steps(0.1)), initial=start)
    result = run.execute()
    assert result.ok, result.status
    stops = len(run.stops)
    assert stops >= 1 and np.all(np.abs(run.stops / 0.1 - np.round(run.stops / 0.1)) > 1e-6)
    assert result.stats["n_steps"] <= 30 + 2 * stops  # each off-grid breakpoint: one shorter step each side
    assert result.stats["n_rhs"] == 4 * result.stats["n_steps"] + 2
    lay = run.pr.layout
    out = make_outputs(1, lay.n_links, lay.n_rigid, run.pr.n_surfaces)
    sample(run.t, run.y.copy(), np.empty_like(run.y), run.pr.arrays, run.pr.drive, run.pr.work, out, 0)
    ds = result.dataset
    assert run.t == ds.time.values[-1]
    np.testing.assert_array_equal(out.ten[0], ds.link_tension.values[-1])
    np.testing.assert_array_equal(np.linalg.norm(out.tow[0]), ds.tow_tension.values[-1])
