"""examples/kamman_huston_autopilot.toml (issue 7): the paper's example (Kamman & Huston 1999, Fig. 6)
at 6 ft/s pay-out with a depth autopilot on body 1's wing. The autopilot holds body 1's depth through
the pay-out and after it several times better than the same case without the controller, with the
wing within its actuator's stops and rate limit at every output step; the gains the comments give
have the stability margins they claim on tocabs.linearize's model."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import tocabs
from tocabs.case import load_case_data, load_controllers, read_tables
from tocabs.cli.demo import BODY, FT, paid_out
from tocabs.model import RigidBody

CASE = Path(__file__).parents[2] / "examples" / "kamman_huston_autopilot.toml"
WING = f"{BODY}.wing"


def _wing(system: tocabs.System) -> tocabs.LiftingSurface:
    body = system.body(BODY)
    assert isinstance(body, RigidBody)
    return next(s for s in body.surfaces if s.name == "wing")


@pytest.fixture(scope="module")
def system() -> tocabs.System:
    return tocabs.load_case(CASE)


@pytest.fixture(scope="module")
def runs(system: tocabs.System) -> dict[str, xr.Dataset]:
    """The closed loop, and the same case with its [[controllers]] removed."""
    tables = read_tables(CASE.read_text())
    del tables["controllers"]
    results = {
        "closed": tocabs.simulate(system, controllers=load_controllers(CASE)),
        "open": tocabs.simulate(load_case_data(tables, source="without controllers")),
    }
    for result in results.values():
        assert result.ok, result.status
    return {name: r.dataset for name, r in results.items()}


def test_the_case_is_the_papers_example_at_6_ft_s_with_an_autopilot(system: tocabs.System) -> None:
    paper = tocabs.load_case(CASE.with_name("kamman_huston_fig6.toml"))
    assert system.payout.rate.times == paper.payout.rate.times == (0.0, 1.0, 25.0, 26.0)
    assert system.payout.rate.values == pytest.approx((0.0, 6 * FT, 6 * FT, 0.0))
    assert system.cables == paper.cables and system.body("sensor") == paper.body("sensor")
    wing = _wing(system)
    assert wing.controlled and wing.deflection == _wing(paper).deflection
    (pilot,) = load_controllers(CASE)
    assert pilot.law.surface == WING and pilot.law.body == BODY
    steady_depth = tocabs.steady_state(system).dataset.body_depth.sel(body=BODY).item()
    assert pilot.law.setpoint(0.0) == pytest.approx(steady_depth, abs=1e-3)  # holds the initial depth


def test_autopilot_holds_depth_several_times_better(runs: dict[str, xr.Dataset]) -> None:
    """Largest depth change of body 1 from its start over the run (during and after the pay-out):
    measured 7.96 m without the autopilot, 0.36 m with it (22x)."""
    excursion = {}
    for name, ds in runs.items():
        depth = ds.body_depth.sel(body=BODY).values
        excursion[name] = np.abs(depth - depth[0]).max()
        assert float(ds.time[-1]) == 60.0 and paid_out(ds) / FT == pytest.approx(150.0, abs=0.01)
        assert not ds.slack.values.any()
    assert excursion["open"] > 5.0  # the pay-out does take body 1 deeper
    assert excursion["open"] / excursion["closed"] >= 5.0
    closed = runs["closed"]
    after = closed.body_depth.sel(body=BODY, time=slice(50.0, None)).values
    assert np.abs(after - closed.body_depth.sel(body=BODY).values[0]).max() < 0.05  # back at the setpoint


def test_wing_stays_within_its_stops_and_rate_limit(system: tocabs.System, runs: dict[str, xr.Dataset]) -> None:
    wing = _wing(system)
    ds = runs["closed"]
    deflection = np.radians(ds.surface_deflection.sel(surface=WING).values)
    step = float(ds.time[1] - ds.time[0])
    assert np.abs(deflection).max() <= wing.max_deflection * (1 + 1e-12)
    assert np.abs(np.diff(deflection)).max() / step <= wing.max_rate * (1 + 1e-9)
    assert np.ptp(deflection) > math.radians(2.0)  # the wing did move
    assert np.isfinite(ds.control_command.sel(surface=WING).values[1:]).all()
    assert np.abs(deflection).max() < wing.stall_angle  # as the case's comments say: far from the stall


def test_gains_have_the_margins_the_comments_claim(system: tocabs.System) -> None:
    """Loop gain L = G(s) C(s) exp(-0.15 s) with G the wing-to-depth response of the linear model and
    C the PID: crossover near 1.0 rad/s, phase margin about 50 deg, gain margin about 9 (measured 1.01
    rad/s, 51.4 deg, 9.08; the crossover was 0.9 rad/s with link-centred drag, before each half-link's
    drag came from its own node's velocity)."""
    (pilot,) = load_controllers(CASE)
    pid = pilot.law.pid
    omega = np.logspace(-3, 1.5, 3000)
    plant = tocabs.linearize(system).frequency_response(WING, f"{BODY}.depth", omega).values[:, 0, 0]
    loop = plant * (pid.kp + pid.ki / (1j * omega) + pid.kd * 1j * omega) * np.exp(-1.5j * omega * pilot.period)
    cross = np.flatnonzero(np.abs(loop) < 1.0)[0]
    phase = np.unwrap(np.angle(loop))
    turn = np.flatnonzero(phase < -np.pi)[0]
    assert omega[cross] == pytest.approx(1.0, rel=0.1)
    assert 180.0 + np.degrees(phase[cross]) == pytest.approx(50.0, abs=5.0)
    assert 1.0 / abs(loop[turn]) == pytest.approx(9.0, rel=0.15)
