"""Runs do not depend on how the run loop splits their output times into chunks (tocabs.analysis.simulate).

The loop returns to Python after a chunk of output times sized by wall time, so the chunks differ from
run to run. Self-consistency: the same run with chunks of one output time, of seven and of up to a
thousand gives bit-identical outputs and identical step, rejection and right-hand-side counts, for every
method, with the events that end steps: schedule breakpoints and paper-mode pay-out (the paper's example),
feed-mode remeshing and a controller whose period is not a multiple of the output interval.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import tocabs
import tocabs.analysis.simulate as simulate_module
from _support.systems import heave_tow
from tocabs import (
    Cable,
    CableType,
    Environment,
    Harmonic,
    InitialState,
    LiftingSurface,
    Payout,
    PointBody,
    RigidBody,
    Schedule,
    Section,
    Ship,
    SimulationSettings,
    System,
    Waves,
)
from tocabs.control import Controller

CHUNKINGS = (1, 7, 1000)  # MAX_CHUNK: the first chunk is one output time, later ones grow to this
COUNTS = ("n_steps", "n_rejected", "n_rhs", "n_remesh")
VARIABLES = ("tow_tension", "link_tension", "node_position", "body_position", "link_length")


def chunked_runs(monkeypatch: pytest.MonkeyPatch, run) -> list[tocabs.Result]:
    """``run()`` once per chunking; the wall-time target is unreachable, so chunk sizes are set by MAX_CHUNK."""
    monkeypatch.setattr(simulate_module, "CHUNK_WALL_TARGET", 1e9)
    results = []
    for size in CHUNKINGS:
        monkeypatch.setattr(simulate_module, "MAX_CHUNK", size)
        results.append(run())
    return results


def assert_identical(results: list[tocabs.Result]) -> None:
    first = results[0]
    assert first.ok, first.status
    for other in results[1:]:
        assert other.ok, other.status
        for name in COUNTS:
            assert other.stats[name] == first.stats[name], name
        for name in VARIABLES:
            if name in first.dataset:
                np.testing.assert_array_equal(other.dataset[name].values, first.dataset[name].values, err_msg=name)
        np.testing.assert_array_equal(other.final_state.directions, first.final_state.directions)


@pytest.mark.parametrize("method", ["ros34pw2", "dopri5", "bs32", "rk4"])
def test_heave_run_is_the_same_however_chunked(monkeypatch: pytest.MonkeyPatch, method: str) -> None:
    """The 20-link towed body in heave (ramped in), 6 s every 0.1 s; ros34pw2's steps cross output times."""
    system = heave_tow(20)
    start = tocabs.steady_state(system).initial_state
    settings = {"method": method, "rtol": 1e-4, "atol": 1e-4} if method != "rk4" else {"method": "rk4", "step": 0.01}
    results = chunked_runs(monkeypatch, lambda: tocabs.simulate(system, initial=start, duration=6.0, **settings))
    assert_identical(results)


@pytest.mark.parametrize("method", ["ros34pw2", "dopri5"])
def test_sea_state_with_an_impulse_is_the_same_however_chunked(monkeypatch: pytest.MonkeyPatch, method: str) -> None:
    """The heave tow in an irregular sea (wave kinematics on every link, from a time grid each evaluation fills
    on demand) with a second heave harmonic starting at full amplitude at 2.05 s, between output times: its
    velocity jump by impulse ends a step, and the outputs inside that step are sampled before the impulse
    whichever call they fall in."""
    system = heave_tow(20)
    kick = Harmonic("z", 0.5, 5.0, start=2.05, ramp=0.0)
    ship = dataclasses.replace(system.ship, tow_point_motion=(*system.ship.tow_point_motion, kick))
    system = dataclasses.replace(system, ship=ship, waves=Waves(significant_height=1.0, peak_period=7.0,
                                                                components=50, seed=3))  # fmt: skip
    start = tocabs.steady_state(system).initial_state
    results = chunked_runs(monkeypatch, lambda: tocabs.simulate(system, initial=start, duration=4.0, method=method,
                                                                rtol=1e-4, atol=1e-4))  # fmt: skip
    assert_identical(results)


@pytest.mark.parametrize("method", ["ros34pw2", "dopri5"])
def test_paper_example_is_the_same_however_chunked(monkeypatch: pytest.MonkeyPatch, method: str) -> None:
    """The paper's example: rigid winged body, paper-mode pay-out (its rate schedule's breakpoints end
    steps), a branch, faired links; 4 s."""
    system = tocabs.load_case(Path(tocabs.__file__).parent / "examples" / "kamman_huston_fig6.toml")
    results = chunked_runs(monkeypatch, lambda: tocabs.simulate(system, duration=4.0, method=method, rtol=1e-4,
                                                                atol=1e-4))  # fmt: skip
    assert_identical(results)


@pytest.mark.parametrize("method", ["ros34pw2", "dopri5"])
def test_feed_payout_is_the_same_however_chunked(monkeypatch: pytest.MonkeyPatch, method: str) -> None:
    """A cable lowered by feed-mode pay-out (REFERENCES V5's case): two link insertions, each ending a step."""
    rate = Schedule((0.0, 1.0, 11.0, 12.0), (0.0, 2.0, 2.0, 0.0))
    system = System(
        cables=[Cable("c", [Section("w", 5.0, 1), Section("w", 90.0, 9)], body="b")],
        cable_types=[CableType("w", 0.02, 2.0, normal_drag=1.2, tangential_drag=0.01)],
        bodies=[PointBody("b", 100.0, volume=0.01, drag_area=0.3)],
        environment=Environment(),
        ship=Ship(speed=1.0),
        payout=Payout("c", rate, min_length=2.0, max_length=12.0, mode="feed"),
        simulation=SimulationSettings(duration=14.0, output_interval=0.1, method=method, rtol=1e-5, atol=1e-5),
    )
    start = InitialState(np.tile([0.0, 0.0, 1.0], (10, 1)), np.zeros((10, 3)))
    results = chunked_runs(monkeypatch, lambda: tocabs.simulate(system, initial=start))
    assert results[0].stats["n_remesh"] == 2
    assert_identical(results)


def controlled_tow() -> System:
    """A 50 kg depressor on 30 m of wire at 3 m/s in 1 m, 8 s heave; its wing is controlled."""
    surfaces = (
        LiftingSurface("wing", area=0.12, span_axis=(0, -1, 0), induced_drag=0.05, controlled=True,
                       max_deflection=0.3, max_rate=0.5),
        LiftingSurface("tail", area=0.03, position=(-0.6, 0, 0), span_axis=(0, 1, 0)),
    )  # fmt: skip
    body = RigidBody(
        "fish", mass=50.0, inertia=(2.0, 8.0, 8.0), length=1.5, volume=(50.0 * 9.81 - 50.0) / (1025.0 * 9.81),
        centre_of_buoyancy=(0, 0, -0.03), attachment=(0.25, 0, -0.2), spheroid_diameter=0.25,
        hydrodynamics={"X_uu": -10.0, "Y_vv": -100.0, "Z_ww": -100.0, "M_q": -20.0, "N_r": -20.0, "K_p": -2.0},
        surfaces=surfaces,
    )  # fmt: skip
    return System(
        (Cable("tow", (Section("wire", 30.0, 10),), body="fish"),),
        (CableType("wire", diameter=0.01, mass_per_length=0.2, normal_drag=1.2, tangential_drag=0.01),),
        (body,),
        ship=Ship(speed=3.0, tow_point_motion=(Harmonic("z", 1.0, 8.0),)),
        simulation=SimulationSettings(duration=6.0, output_interval=0.1),
    )


@pytest.mark.parametrize("method", ["ros34pw2", "dopri5"])
def test_controlled_run_is_the_same_however_chunked(monkeypatch: pytest.MonkeyPatch, method: str) -> None:
    """A depth law on the wing every 0.35 s (control times between output times end steps and chunks)."""
    system = controlled_tow()
    start = tocabs.steady_state(system).initial_state

    def run() -> tocabs.Result:
        law = Controller("depth", 0.35, lambda s: {"fish.wing": 0.2 * (s.bodies["fish"].depth - 20.0)})
        return tocabs.simulate(system, initial=start, method=method, rtol=1e-4, atol=1e-4, controllers=[law])

    results = chunked_runs(monkeypatch, run)
    assert_identical(results)
    for r in results:
        np.testing.assert_array_equal(r.dataset.control_command.values, results[0].dataset.control_command.values)


def test_a_division_by_zero_in_the_kernels_keeps_the_outputs_before_it(monkeypatch: pytest.MonkeyPatch) -> None:
    """Regression: a ZeroDivisionError raised inside the compiled stepper lost its whole chunk's outputs and
    reported the chunk's start. Here the stepper (wrapped) writes the chunk's outputs up to 2.05 s and then
    divides by zero; the run keeps those rows, equal to an unbroken run's, and fails at the time the kernel
    recorded (its last sample, 2.0 s), in a chunk that began at 0.1 s."""
    system = heave_tow(20)
    start = tocabs.steady_state(system).initial_state
    monkeypatch.setattr(simulate_module, "CHUNK_WALL_TARGET", 1e9)
    whole = tocabs.simulate(system, initial=start, duration=4.0)
    real = simulate_module.select_stepper
    chunk_starts = []

    def breaking(*args):
        stepper, method = real(*args)

        def step(t, y, h, t_out, *rest):
            chunk_starts.append(float(t_out[0]) if len(t_out) else None)
            if len(t_out) and t_out[-1] > 2.05:
                stepper(t, y, h, t_out[t_out <= 2.05], *rest)
                raise ZeroDivisionError("division by zero")
            return stepper(t, y, h, t_out, *rest)

        return step, method

    monkeypatch.setattr(simulate_module, "select_stepper", breaking)
    broken = tocabs.simulate(system, initial=start, duration=4.0)
    assert chunk_starts[-1] == pytest.approx(0.1)  # the failing chunk held the outputs 0.1-4 s
    assert str(broken.status).startswith("failed at t=2 s: ") and "non-finite" in str(broken.status)
    times = broken.dataset.time.values
    np.testing.assert_allclose(times, np.arange(21) * 0.1, atol=1e-12)
    np.testing.assert_array_equal(broken.dataset.tow_tension.values, whole.dataset.tow_tension.values[:21])
