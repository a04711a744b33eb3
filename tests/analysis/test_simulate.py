"""simulate(): statuses, kept partial results, slack flags, statistics, netCDF, initial-state checks."""

from __future__ import annotations

import dataclasses
import logging

import numpy as np
import pytest
import xarray as xr

import tocabs
from _support.systems import G, one_cable_tow, pendulum
from tocabs import CableType, Harmonic, InitialState, ModelError, PointBody, Schedule, Ship, System
from tocabs import SimulationSettings as Settings
from tocabs.analysis.simulate import step_stops
from tocabs.analysis.status import Failure, Outcome


def _towed(**settings: object) -> System:
    cable_type, fish = CableType("c", 0.02, 1.0), PointBody("fish", 200.0, drag_area=0.2)
    simulation = Settings(**{"duration": 10.0, "output_interval": 0.5, **settings})
    return one_cable_tow(cable_type, fish, 100.0, 10, ship=Ship(speed=3.0), simulation=simulation)


def _heaved_pendulum(amplitude: float, period: float) -> System:
    """One link in vacuum hanging from a tow point that oscillates vertically, at full amplitude from t = 0 (ramp 0:
    the velocity jump at t = 0 is along the link, so its impulse moves the mass with the support)."""
    ship = Ship(tow_point_motion=(Harmonic("z", amplitude, period, ramp=0.0),))
    return pendulum(
        2.0, 10.0, ship=ship, simulation=Settings(duration=3.0, output_interval=0.01, rtol=1e-10, atol=1e-10)
    )


HANGING = InitialState(np.array([[0.0, 0.0, 1.0]]), np.zeros((1, 3)))


def test_heaved_support_tension_and_slack_flags(caplog: pytest.LogCaptureFixture) -> None:
    """A vertical link under a heaving support carries T = m (g - a_z) exactly (a_z of the support,
    positive down); when a_z > g it goes negative, is flagged in ``slack`` and logged once per episode."""
    amplitude, period = 0.5, 1.0  # peak acceleration 19.7 m/s^2 > g
    with caplog.at_level(logging.WARNING, logger="tocabs"):
        result = tocabs.simulate(_heaved_pendulum(amplitude, period), initial=HANGING)
    assert result.ok
    ds = result.dataset
    t = ds.time.values
    omega = 2 * np.pi / period
    a_z = -amplitude * omega**2 * np.sin(omega * t)
    expected = 10.0 * (G - a_z)
    np.testing.assert_allclose(ds.link_tension.values[:, 0], expected, rtol=1e-8, atol=1e-6)
    np.testing.assert_array_equal(ds.slack.values[:, 0], expected < 0.0)
    episodes = np.count_nonzero(np.diff(np.concatenate([[0], (expected < 0).astype(int)])) == 1)
    warnings = [r for r in caplog.records if "slack" in r.getMessage()]
    assert episodes == 3 and len(warnings) == episodes
    assert "link 0" in warnings[0].getMessage()


def test_failed_run_keeps_results_and_says_why() -> None:
    """RK4 with a 5 s step on a towed cable blows up; the status names the time and the reason and
    the outputs computed before the failure are kept, finite."""
    result = tocabs.simulate(_towed(method="rk4", step=2.0, output_interval=0.5))
    assert not result.ok
    status = result.status
    assert status.outcome is Outcome.FAILED and status.failure in (Failure.CONSTRAINT_BLOWUP, Failure.NONFINITE)
    assert str(status) == f"failed at t={status.time:.6g} s: {status.failure.value}"
    assert "reduce the step" in str(status) or "non-finite" in str(status)
    ds = result.dataset
    assert ds.attrs["status"] == str(status)
    assert 1 <= ds.sizes["time"] < 21
    assert np.all(np.isfinite(ds.link_tension.values))


def test_statistics_and_netcdf_round_trip(tmp_path) -> None:
    result = tocabs.simulate(_towed())
    assert result.ok and result.dataset.attrs["status"] == "completed"
    for key in ("n_steps", "n_rejected", "n_rhs", "wall_time", "max_constraint_drift"):
        assert key in result.dataset.attrs
    assert result.stats["n_rhs"] >= 6 * result.stats["n_steps"]
    assert result.stats["max_constraint_drift"] < 1e-6
    path = result.to_netcdf(tmp_path / "run.nc")
    back = xr.open_dataset(path)
    try:
        xr.testing.assert_allclose(back.link_tension, result.dataset.link_tension)
        assert back.link_tension.attrs["units"] == "N"
        assert back.attrs["tocabs_version"] == tocabs.__version__
        assert back.body_depth.sel(body="fish").shape == (21,)
    finally:
        back.close()


def test_keyword_overrides_and_chained_runs() -> None:
    """Overrides replace case settings; a run continued from final_state equals the uninterrupted run."""
    system = _towed(duration=10.0, output_interval=1.0, method="rk4", step=0.01)
    whole = tocabs.simulate(system)
    first = tocabs.simulate(system, duration=5.0)
    assert first.dataset.sizes["time"] == 6
    # a continuation restarts the clock at 0 while the ship motion here is steady, so it matches
    second = tocabs.simulate(system, duration=5.0, initial=first.final_state)
    np.testing.assert_allclose(second.dataset.link_tension.values[-1], whole.dataset.link_tension.values[-1], rtol=1e-9)


@pytest.mark.parametrize(
    ("directions", "message"),
    [
        (np.zeros((10, 2)), "initial.directions"),
        (np.zeros((10, 3)), "initial.directions"),
        (np.full((10, 3), np.nan), "initial.directions"),
    ],
)
def test_bad_initial_state_is_rejected(directions: np.ndarray, message: str) -> None:
    with pytest.raises(ModelError, match=message):
        tocabs.simulate(_towed(), initial=InitialState(directions, np.zeros((10, 3))))


def test_output_interval_must_divide_duration() -> None:
    with pytest.raises(ModelError, match=r"simulation\.output_interval"):
        tocabs.simulate(_towed(duration=10.0, output_interval=3.0))


def test_results_written_while_running(tmp_path) -> None:
    """With output=path the file is appended chunk by chunk and finished with the final status; it
    holds exactly the in-memory results."""
    path = tmp_path / "run.nc"
    result = tocabs.simulate(_towed(duration=20.0, output_interval=0.1), output=path)
    back = xr.open_dataset(path)
    try:
        assert back.attrs["status"] == "completed" and back.sizes["time"] == 201
        xr.testing.assert_equal(back.link_tension, result.dataset.link_tension)
        xr.testing.assert_equal(back.slack, result.dataset.slack)
        assert back.attrs["n_steps"] == result.stats["n_steps"]
    finally:
        back.close()


def test_kinks_a_rounding_away_from_an_output_are_taken_at_it() -> None:
    """Blend windows' ends computed as 0.8999999999999999 beside the output at 9 x 0.1 = 0.9, and 0.3 beside
    3 x 0.1 = 0.30000000000000004 (0.5 at 0.5), are dropped, as is a kink a rounding after another; the others
    stay."""
    times = np.arange(11) * 0.1
    kinks = {0.15, 0.44999999999999996, 0.5, 0.8999999999999999, 0.3, 0.25, 0.25000000000000006, 1.0, 0.0}
    assert step_stops(kinks, times).tolist() == [0.15, 0.25, 0.44999999999999996]


@pytest.mark.parametrize(
    ("times", "settings"),
    [
        ((0.3, 0.7), {"method": "dopri5"}),
        ((0.3, 0.7), {"method": "bs32"}),
        ((0.3, 0.7), {"method": "rk4", "step": 0.01}),
        ((0.6, 0.8), {"method": "ros34pw2", "max_step": 0.001}),
    ],
)
def test_a_kink_a_rounding_before_an_output_does_not_stop_the_run(times: tuple[float, float], settings: dict) -> None:
    """A speed change whose blend window ends one rounding before an output time: the step between them
    (1e-16 s) was below the smallest step, and every method failed there ("adaptive step fell below 1e-10 s")."""
    speed = Schedule((0.0, *times), (3.0, 3.0, 3.3))
    system = _towed(duration=1.0, output_interval=0.1, **settings)
    system = dataclasses.replace(system, ship=dataclasses.replace(system.ship, speed=speed))
    near = [b for b in system.ship.breakpoints() for t in np.arange(11) * 0.1 if 0 < abs(b - t) < 1e-15]
    assert near, system.ship.breakpoints()  # the case has the near miss it is about
    result = tocabs.simulate(system)
    assert result.ok, result.status
