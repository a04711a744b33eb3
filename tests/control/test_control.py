"""Closed-loop control of lifting surfaces: limits, autopilots, controller contract (issue 7)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg

import tocabs
from tocabs import (
    Cable,
    CableType,
    Harmonic,
    LiftingSurface,
    RigidBody,
    Schedule,
    Section,
    Ship,
    SimulationSettings,
    System,
)
from tocabs.analysis.status import Failure
from tocabs.control import PID, Controller, DepthAutopilot

MAX_DEFLECTION, MAX_RATE = 0.35, 1.0  # rad, rad/s
TRIM = 0.05  # rad
GAINS = {"kp": 2.0, "ki": 0.4, "kd": 0.1}  # rad/m, rad/(m s), rad s/m


def _system(heave: float, duration: float, output_interval: float = 0.1) -> System:
    """A 50 kg depressor body on a 30 m wire towed at 3 m/s; its wing (span -y) is controlled."""
    surfaces = (
        LiftingSurface("wing", area=0.12, span_axis=(0, -1, 0), deflection=TRIM, induced_drag=0.05, controlled=True,
                       max_deflection=MAX_DEFLECTION, max_rate=MAX_RATE),
        LiftingSurface("tail", area=0.03, position=(-0.6, 0, 0), span_axis=(0, 1, 0)),
        LiftingSurface("fin", area=0.03, position=(-0.6, 0, -0.1), span_axis=(0, 0, -1)),
    )  # fmt: skip
    body = RigidBody(
        "fish", mass=50.0, inertia=(2.0, 8.0, 8.0), length=1.5, volume=(50.0 * 9.81 - 50.0) / (1025.0 * 9.81),
        centre_of_buoyancy=(0, 0, -0.03), attachment=(0.25, 0, -0.2), spheroid_diameter=0.25,
        hydrodynamics={"X_uu": -10.0, "Y_vv": -100.0, "Z_ww": -100.0, "Z_uw": -30.0, "Y_uv": -30.0, "M_uw": 5.0,
                       "N_uv": -5.0, "M_q": -20.0, "N_r": -20.0, "K_p": -2.0},
        surfaces=surfaces,
    )  # fmt: skip
    motion = (Harmonic("z", heave, 8.0),) if heave else ()
    return System(
        (Cable("tow", (Section("wire", 30.0, 10),), body="fish"),),
        (CableType("wire", diameter=0.01, mass_per_length=0.2, normal_drag=1.2, tangential_drag=0.01),),
        (body,),
        ship=Ship(speed=3.0, tow_point_motion=motion),
        simulation=SimulationSettings(duration=duration, output_interval=output_interval),
    )


@pytest.fixture(scope="module")
def settled() -> tocabs.Result:
    result = tocabs.simulate(_system(0.0, 200.0))
    assert result.ok
    return result


def test_depth_autopilot_narrows_the_depth_band(settled: tocabs.Result) -> None:
    """Issue 7: under the same 1 m, 8 s tow-point heave, a depth autopilot on the wing keeps the body's
    depth standard deviation at least 5 times below the open-loop one (measured 9.5x), with commands
    well inside the actuator limits (measured at most 1.7 deg with the heave ramped in over its period; 6 deg
    when it started at full amplitude), i.e. as a linear design, not bang-bang."""
    depth0 = float(settled.dataset.body_depth.values[-1, 0])
    open_loop = tocabs.simulate(_system(1.0, 120.0), initial=settled.final_state)
    pilot = DepthAutopilot("depth", "fish", "fish.wing", depth0, period=0.05, limit=0.3, **GAINS)
    closed = tocabs.simulate(_system(1.0, 120.0), initial=settled.final_state, controllers=[pilot])
    assert open_loop.ok and closed.ok
    window = slice(30.0, None)
    spread_open = open_loop.dataset.body_depth.sel(time=window).std().item()
    spread_closed = closed.dataset.body_depth.sel(time=window).std().item()
    assert spread_open / spread_closed >= 5.0
    assert abs(closed.dataset.body_depth.sel(time=window).mean().item() - depth0) < 0.02
    commands = closed.dataset.control_command.sel(surface="fish.wing").values
    assert np.isfinite(commands[1:]).all() and np.isnan(open_loop.dataset.control_command.values).all()
    assert np.abs(commands[1:]).max() < 0.5 * np.degrees(MAX_DEFLECTION - TRIM)


def _step_metrics(t: np.ndarray, y: np.ndarray, step: float, t0: float) -> tuple[float, float]:
    """Overshoot (fraction of the step) and settling time into a 5% band after a step at t0."""
    after = t >= t0
    outside = np.flatnonzero((np.abs(y - step) > 0.05 * step) & after)
    return (y[after].max() - step) / step, (t[outside[-1]] - t0 if len(outside) else 0.0)


def test_setpoint_step_follows_the_linear_model_prediction() -> None:
    """Issue 7: a 2 cm depth-setpoint step at t = 1 s: the overshoot and 5% settling time of the
    nonlinear closed loop are those the same gains give on tocabs.linearize's model (within 20%; here
    the loop stays linear: commands of 0.04 rad within the 0.05 rad a period the actuator can move).
    The linear loop is the exact discretisation over each 0.05 s period of x' = A x + B delta with the
    actuator's ramp delta(t) from the last command to the new one, and the same PID object."""
    system = _system(0.0, 30.0, 0.05)
    lin = tocabs.linearize(system)
    depth0 = float(lin.steady.dataset.body_depth.values[0, 0])
    col = list(lin.input_names).index("fish.wing")
    row = list(lin.output_names).index("fish.depth")
    a, b, c, period, step = lin.A, lin.B[:, col], lin.C[row], 0.05, 0.02
    n = a.shape[0]
    aug = np.zeros((n + 2, n + 2))
    aug[:n, :n], aug[:n, n], aug[n, n + 1] = a * period, b * period, 1.0
    e = scipy.linalg.expm(aug)  # x+ = Phi x + G0 u_prev + G1 (u - u_prev) for a ramp over the period
    phi, g0, g1 = e[:n, :n], e[:n, n], e[:n, n + 1]
    pid, x, u_prev, ys = PID(GAINS["kp"], GAINS["ki"], GAINS["kd"], -0.3, 0.3), np.zeros(n), 0.0, []
    times = np.arange(round(30.0 / period) + 1) * period
    for t in times:
        ys.append(c @ x)
        u = pid.update(step if t >= 1.0 else 0.0, ys[-1], period)
        x = phi @ x + g0 * u_prev + g1 * (u - u_prev)
        u_prev = u
    over_lin, settle_lin = _step_metrics(times, np.array(ys), step, 1.0)
    setpoint = Schedule((0.0, 1.0 - 1e-9, 1.0), (depth0, depth0, depth0 + step))
    pilot = DepthAutopilot("depth", "fish", "fish.wing", setpoint, period=period, limit=0.3, **GAINS)
    result = tocabs.simulate(system, controllers=[pilot])
    assert result.ok
    y = result.dataset.body_depth.values[:, 0] - depth0
    over, settle = _step_metrics(result.dataset.time.values, y, step, 1.0)
    assert over_lin > 0.02 and settle_lin > 0.5  # a real overshoot and settling to compare
    assert over == pytest.approx(over_lin, rel=0.2)
    assert settle == pytest.approx(settle_lin, rel=0.2)


def test_saturation_and_rate_limits_hold_at_every_output(settled: tocabs.Result) -> None:
    """A bang-bang law asking +-1 rad every 0.5 s: the surface stays within +-max_deflection and moves
    at most max_rate (checked between outputs 0.01 s apart)."""
    flips = Controller("bang", 0.5, lambda s: {"fish.wing": 1.0 if int(s.time / 0.5) % 2 == 0 else -1.0})
    result = tocabs.simulate(_system(0.0, 6.0, 0.01), initial=settled.final_state, controllers=[flips])
    assert result.ok
    deflection = np.radians(result.dataset.surface_deflection.sel(surface="fish.wing").values)
    assert np.abs(deflection).max() <= MAX_DEFLECTION + 1e-12
    assert np.abs(deflection).max() == pytest.approx(MAX_DEFLECTION)  # it does reach the stop
    rate = np.abs(np.diff(deflection)) / 0.01
    assert rate.max() <= MAX_RATE * (1 + 1e-9)
    assert rate.max() == pytest.approx(MAX_RATE)
    assert np.degrees(1.0) == pytest.approx(result.dataset.control_command.sel(surface="fish.wing").values[10])


def test_controller_exception_stops_the_run_and_keeps_results(settled: tocabs.Result) -> None:
    def law(sensors):
        if sensors.time >= 1.0:
            raise ZeroDivisionError("gain schedule hit zero")
        return {"fish.wing": 0.0}

    result = tocabs.simulate(
        _system(0.0, 5.0), initial=settled.final_state, controllers=[Controller("mine", 0.25, law)]
    )
    status = result.status
    assert not result.ok and status.failure is Failure.CONTROLLER and status.time == pytest.approx(1.0)
    assert "controller 'mine'" in status.reason and "t=1" in status.reason
    assert "ZeroDivisionError: gain schedule hit zero" in status.reason
    assert result.dataset.time.values[-1] == pytest.approx(1.0)
    assert result.dataset.attrs["status"] == str(status) == f"failed at t=1 s: {status.reason}"


@pytest.mark.parametrize(
    ("surface", "reason"), [("fish.rudder", "unknown surface"), ("fish.tail", "not declared controlled")]
)
def test_commands_for_wrong_surfaces_are_refused(settled: tocabs.Result, surface: str, reason: str) -> None:
    law = Controller("bad", 0.1, lambda s: {surface: 0.1})
    result = tocabs.simulate(_system(0.0, 1.0), initial=settled.final_state, controllers=[law])
    assert not result.ok and result.status.failure is Failure.CONTROLLER
    assert reason in result.status.reason and "controller 'bad'" in result.status.reason


@pytest.mark.parametrize(
    "value",
    [math.nan, -math.inf, "0.1 rad", None, "0.1", True],
    ids=["nan", "-inf", "text", "None", "a number's text", "True"],  # the last two: taken as 0.1 and 1 rad before
)
def test_a_command_that_is_not_a_finite_deflection_stops_the_run(settled: tocabs.Result, value: object) -> None:
    """Before, a NaN reached the dynamics and the run failed as a non-finite state, with the advice of a smaller
    step or tolerance; an infinity was clamped to the saturation without a word; a text or None escaped simulate
    as a ValueError or TypeError (an internal error of tocabs run)."""
    law = Controller("odd", 0.1, lambda s: {"fish.wing": value if s.time > 0.45 else 0.0})
    result = tocabs.simulate(_system(0.0, 1.0), initial=settled.final_state, controllers=[law])
    status = result.status
    assert not result.ok and status.failure is Failure.CONTROLLER and status.time == pytest.approx(0.5), status
    assert f"controller 'odd' raised at t=0.5 s: ValueError: surface 'fish.wing': got {value!r}, expected a finite " \
           "deflection in rad" in status.reason, status.reason  # fmt: skip
    assert result.dataset.time.values[-1] == pytest.approx(0.5)  # the outputs up to the command are kept


@pytest.mark.parametrize(
    "returned", [None, 0.1, "fish.wing", ""], ids=["None", "a number", "a text", "an empty text"]
)  # (an empty text was taken as no commands)
def test_a_law_that_returns_no_commands_stops_the_run_saying_what_was_expected(
    settled: tocabs.Result, returned: object
) -> None:
    """Before: "TypeError: 'NoneType' object is not iterable" (or 'float' ...), as if the law had raised it."""
    law = Controller("odd", 0.1, lambda s: returned)
    result = tocabs.simulate(_system(0.0, 1.0), initial=settled.final_state, controllers=[law])
    assert not result.ok and result.status.failure is Failure.CONTROLLER
    assert f"controller 'odd' raised at t=0 s: TypeError: returned {returned!r}, expected a dict of surface name -> " \
           "deflection (rad)" in result.status.reason, result.status.reason  # fmt: skip


def test_an_unknown_surface_is_answered_with_the_controlled_ones(settled: tocabs.Result) -> None:
    """The list offered held every surface, some of which cannot be commanded (fish.tail: not controlled)."""
    law = Controller("bad", 0.1, lambda s: {"fish.wong": 0.1})
    result = tocabs.simulate(_system(0.0, 1.0), initial=settled.final_state, controllers=[law])
    assert "unknown surface 'fish.wong'; the controlled surfaces: fish.wing\"" in result.status.reason, result.status


def test_sensor_delay_and_snapshot_contents(settled: tocabs.Result) -> None:
    """With delay = 2 the law sees the snapshot of two periods earlier; the snapshot carries depth,
    attitude (rad), rates and tensions of each body."""
    seen: list[tuple[float, float]] = []

    def law(sensors):
        seen.append((sensors.time, sensors.bodies["fish"].depth))
        assert math.isfinite(sensors.bodies["fish"].pitch) and sensors.tow_tension > 0
        assert sensors.bodies["fish"].tension > 0 and "fish.wing" in sensors.deflections
        return {}

    tocabs.simulate(_system(0.0, 1.0), initial=settled.final_state, controllers=[Controller("log", 0.2, law, delay=2)])
    times = [t for t, _ in seen]
    np.testing.assert_allclose(times, [0.0, 0.2, 0.4, 0.6], atol=1e-9)  # calls at 0.4..1.0 see 0.0..0.6
    depth0 = float(settled.dataset.body_depth.values[-1, 0])
    assert seen[0][1] == pytest.approx(depth0, abs=1e-6)


def test_pid_anti_windup_and_derivative_on_measurement() -> None:
    pid = PID(kp=1.0, ki=1.0, kd=0.0, lo=-1.0, hi=1.0)
    for _ in range(100):  # a large error saturates the output: the integral must not grow
        assert pid.update(10.0, 0.0, 0.1) == 1.0
    assert pid.integral == 0.0
    assert pid.update(0.0, 0.5, 0.1) == pytest.approx(-0.5 - 0.05)  # leaves saturation at once
    d = PID(kp=0.0, kd=2.0)
    d.update(0.0, 1.0, 0.5)
    assert d.update(5.0, 2.0, 0.5) == pytest.approx(-4.0)  # setpoint step gives no derivative kick


def test_limits_hold_when_chunks_are_short(settled: tocabs.Result, monkeypatch: pytest.MonkeyPatch) -> None:
    """The same bang-bang law with the run loop returning to Python at every output (as on a loaded
    machine): the rate limit holds (before the fix the deflection jumped 28 deg between outputs)."""
    monkeypatch.setattr(tocabs.analysis.simulate, "CHUNK_WALL_TARGET", 1e-9)
    flips = Controller("bang", 0.5, lambda s: {"fish.wing": 1.0 if int(s.time / 0.5) % 2 == 0 else -1.0})
    result = tocabs.simulate(_system(0.0, 2.0, 0.01), initial=settled.final_state, controllers=[flips])
    deflection = np.radians(result.dataset.surface_deflection.sel(surface="fish.wing").values)
    assert result.ok and np.abs(np.diff(deflection)).max() / 0.01 <= MAX_RATE * (1 + 1e-9)
