"""The run status vocabulary (tocabs.analysis.status): outcomes, failures by stepper code, the texts
written in the results' ``status`` attribute, and SimulationError for failures that are raised."""

from __future__ import annotations

import math

import pytest

import tocabs
from tocabs import Cable, CableType, Environment, PointBody, Section, Ship, System
from tocabs.analysis.status import FAILURE_BY_CODE, Failure, Outcome, SimulationError, Status
from tocabs.core import stepper


def test_outcomes_are_the_words_of_the_status_text() -> None:
    assert [o.value for o in Outcome] == ["completed", "failed", "interrupted", "incomplete"]


def test_texts_are_those_of_the_results_files() -> None:
    """str(status) is exactly the ``status`` attribute tocabs has always written (README, DESIGN §3)."""
    assert str(Status.completed()) == "completed"
    stopped = "interrupted at t=12.25 s: stopped by a signal (Ctrl-C: SIGINT, or SIGTERM)"
    assert str(Status.interrupted(12.25)) == stopped
    assert str(Status.from_code(stepper.NONFINITE, 3.0)) == (
        "failed at t=3 s: the state became non-finite (NaN or infinite); try a smaller step or tolerance"
    )
    assert str(Status.incomplete(7.5)) == (
        "incomplete: the run stopped without finishing (killed or crashed) after the output at t=7.5 s"
    )
    detail = "controller 'hold' raised at t=1 s: ZeroDivisionError: x"
    assert str(Status.failed(1.0, Failure.CONTROLLER, detail)) == f"failed at t=1 s: {detail}"


def test_every_failure_code_of_the_stepper_has_a_message_that_says_what_to_try() -> None:
    codes = {stepper.NONFINITE, stepper.STEP_TOO_SMALL, stepper.CONSTRAINT_BLOWUP}
    assert set(FAILURE_BY_CODE) == codes and stepper.OK not in FAILURE_BY_CODE and stepper.REMESH not in codes
    advice = {
        Failure.NONFINITE: "smaller step",
        Failure.STEP_TOO_SMALL: "look for",
        Failure.CONSTRAINT_BLOWUP: "reduce",
    }
    for code in codes:
        status = Status.from_code(code, 2.0)
        assert status.outcome is Outcome.FAILED and status.failure is FAILURE_BY_CODE[code] and not status.ok
        assert status.reason == status.failure.value and advice[status.failure] in status.reason
    assert f"{stepper.DRIFT_LIMIT:.0%}" in Failure.CONSTRAINT_BLOWUP.value


def test_only_a_completed_run_is_ok_and_only_a_failed_one_has_a_failure() -> None:
    assert Status.completed().ok and Status.completed().time is None and Status.completed().failure is None
    assert not Status.interrupted(1.0).ok and Status.interrupted(1.0).failure is None
    assert not Status.incomplete(1.0).ok
    with pytest.raises(ValueError, match=r"^time: got None, expected a finite time in s"):
        Status(Outcome.FAILED, None, "x", Failure.NONFINITE)
    with pytest.raises(ValueError, match=r"^time: got nan"):
        Status.interrupted(math.nan)
    with pytest.raises(ValueError, match=r"^failure: got None, expected a Failure exactly when the run failed"):
        Status(Outcome.FAILED, 1.0, "x")
    with pytest.raises(TypeError, match=r"^outcome: got 'completed'"):
        Status("completed")  # type: ignore[arg-type]


def test_a_run_reports_a_status_object() -> None:
    system = System(
        (Cable("c", (Section("w", 10.0, 2),), body="b"),), (CableType("w", 0.01, 0.5),), (PointBody("b", 5.0),)
    )
    result = tocabs.simulate(system, duration=0.5, output_interval=0.5, start="straight")
    assert result.status == Status.completed() and result.ok
    assert result.dataset.attrs["status"] == str(result.status) == "completed"


def test_a_start_from_a_missing_steady_state_raises_a_simulation_error() -> None:
    """No steady state to start from: there are no results to keep, so the failure is raised (as
    SteadyStateError, a SimulationError) rather than returned. A body buoyant in water and heavy in
    air hung above the free surface settles nowhere (tests/analysis/test_steady.py)."""
    system = System(
        cables=[Cable("line", [Section("c", 30.0, 10)], body="float")],
        cable_types=[CableType("c", 0.01, 0.1)],
        bodies=[PointBody("float", 20.0, volume=0.1, drag_area=0.1)],
        environment=Environment(free_surface=0.0),
        ship=Ship(speed=0.0, tow_point=(0.0, 0.0, -10.0)),
    )
    with pytest.raises(SimulationError, match="no steady state") as info:
        tocabs.simulate(system, duration=1.0, output_interval=0.5)
    assert isinstance(info.value, tocabs.SteadyStateError) and info.value.time is None
