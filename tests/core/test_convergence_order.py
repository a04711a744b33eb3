"""Observed convergence of the integrators: fixed-step RK4 order, adaptive error versus tolerance.

Two smooth cases: the 90-degree pendulum in vacuum (exact solution by Jacobi elliptic functions) and a
damped 10-link cable towed through water at 2 m/s (reference: dopri5 at rtol = atol = 1e-13, which
agrees with rtol 1e-12 to 2e-12 m, far below the RK4 errors measured here).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.special import ellipj, ellipk

import tocabs
from _support.systems import G, heave_tow, one_cable_tow
from _support.systems import pendulum as shared_pendulum
from tocabs import CableType, InitialState, PointBody, Ship, System

LENGTH = 1.0
DURATION = 2.0
# binary-fraction steps: every step lands exactly on the output time, with no stretched last step
STEPS = (1 / 32, 1 / 64, 1 / 128)


def pendulum() -> System:
    return shared_pendulum(LENGTH, 1.0)


HORIZONTAL = InitialState(np.array([[1.0, 0.0, 0.0]]), np.zeros((1, 3)))


def pendulum_exact(t: float) -> np.ndarray:
    """Bob position in M at t after release from rest at 90 deg: sin(theta/2) = k sn(K - w0 t | k^2)."""
    k = math.sin(math.pi / 4)
    sn, _, _, _ = ellipj(ellipk(k * k) - math.sqrt(G / LENGTH) * t, k * k)
    theta = 2 * math.asin(k * sn)
    return np.array([LENGTH * math.sin(theta), 0.0, LENGTH * math.cos(theta)])


def pendulum_error(**options: object) -> float:
    result = tocabs.simulate(pendulum(), duration=DURATION, output_interval=DURATION, initial=HORIZONTAL, **options)
    assert result.ok, result.status
    return float(np.linalg.norm(result.dataset.node_position.values[-1, 1] - pendulum_exact(DURATION)))


def observed_orders(errors: list[float], ratio: float = 2.0) -> np.ndarray:
    e = np.asarray(errors)
    return np.log(e[:-1] / e[1:]) / math.log(ratio)


def test_rk4_order_pendulum() -> None:
    """RK4 at h, h/2, h/4 against the exact 90-degree pendulum: observed order 4 +- 0.3.

    Observed errors 7.0e-6, 4.6e-7, 2.9e-8 m; orders 3.95, 3.99. The projection onto |u| = 1 after each
    step must not spoil the order.
    """
    errors = [pendulum_error(method="rk4", step=h) for h in STEPS]
    assert errors[-1] > 1e-13  # still far above round-off, so the ratios measure truncation error
    np.testing.assert_allclose(observed_orders(errors), 4.0, atol=0.3)


def towed_cable() -> System:
    wire = CableType("wire", diameter=0.02, mass_per_length=1.0, normal_drag=1.2, tangential_drag=0.01)
    return one_cable_tow(wire, PointBody("fish", 50.0, volume=0.01, drag_area=0.2), 50.0, 10, ship=Ship(speed=2.0))


def test_rk4_order_towed_cable() -> None:
    """RK4 on a damped towed cable (drag, weight, buoyancy, a body) from a straight start at 0.5 rad below
    horizontal; node positions and link tensions at 4 s against a tight dopri5 reference: order 4 +- 0.3.

    The relative flow is never zero along this motion, so the |v| v drag terms are smooth. Observed
    orders with each half-link's drag at its node (tocabs.core.loads): positions 4.37, 4.19, tensions
    4.37, 4.19 (4.25, 4.12 and 4.05, 4.02 with link-centred drag: with the short waves' stronger damping
    the 1/32 s error is still short of its asymptotic ratio, falling towards 4; hence +-0.45).
    """
    system = towed_cable()
    start = InitialState(np.tile([-math.cos(0.5), 0.0, math.sin(0.5)], (10, 1)), np.zeros((10, 3)))
    duration = 4.0
    ref = tocabs.simulate(system, duration=duration, output_interval=duration, rtol=1e-13, atol=1e-13, initial=start)
    assert ref.ok, ref.status
    pos_ref = ref.dataset.node_position.values[-1]
    ten_ref = ref.dataset.link_tension.values[-1]
    pos_err, ten_err = [], []
    for h in STEPS:
        r = tocabs.simulate(system, duration=duration, output_interval=duration, method="rk4", step=h, initial=start)
        assert r.ok, r.status
        pos_err.append(float(np.max(np.abs(r.dataset.node_position.values[-1] - pos_ref))))
        ten_err.append(float(np.max(np.abs(r.dataset.link_tension.values[-1] - ten_ref))))
    assert pos_err[-1] > 1e-10  # reference error ~2e-12 m: 50x below the smallest error measured
    np.testing.assert_allclose(observed_orders(pos_err), 4.0, atol=0.45)
    np.testing.assert_allclose(observed_orders(ten_err), 4.0, atol=0.45)


@pytest.mark.parametrize(
    ("duration", "output_interval", "step"),
    [(2.0, 2.0, 0.005), (60.0, 0.1, 0.01), (60.0, 1.0, 0.01), (10.0, 0.5, 0.001)],
)
def test_rk4_decimal_steps_land_on_outputs(duration: float, output_interval: float, step: float) -> None:
    """Regression: decimal fixed steps accumulate round-off in t; the run must not end in a sliver step.

    Before the fix these cases failed with "the adaptive step fell below 1e-10 s" at an output time
    (e.g. t=32.1 s for 60 s / 0.1 s / 0.01 s), because the last step before an output left a remainder
    of ~1e-14 s. Now each output interval takes exactly output_interval / step steps.
    """
    result = tocabs.simulate(
        pendulum(), duration=duration, output_interval=output_interval, method="rk4", step=step, initial=HORIZONTAL
    )
    assert result.ok, result.status
    assert result.dataset.sizes["time"] == round(duration / output_interval) + 1
    assert result.stats["n_steps"] == round(duration / step)


@pytest.mark.parametrize("method", ["dopri5", "bs32"])
def test_adaptive_error_follows_tolerance(method: str) -> None:
    """Adaptive methods: global error falls as the tolerance tightens, and stays near the tolerance.

    Pendulum from 90 deg over 2 s at rtol = atol = 1e-4, 1e-6, 1e-8. Observed errors (m, l = 1 m):
    dopri5 2.8e-4, 3.1e-7, 1.4e-10; bs32 1.9e-4, 7.7e-7, 5.2e-9. Each 100x tighter tolerance must cut the
    error at least 10x (global error ~ tol^1 to tol^1.7 here), and the error must stay below 10 tol.
    """
    tolerances = (1e-4, 1e-6, 1e-8)
    errors, steps = [], []
    for tol in tolerances:
        r = tocabs.simulate(
            pendulum(),
            duration=DURATION,
            output_interval=DURATION,
            method=method,
            rtol=tol,
            atol=tol,
            initial=HORIZONTAL,
        )
        assert r.ok, r.status
        errors.append(float(np.linalg.norm(r.dataset.node_position.values[-1, 1] - pendulum_exact(DURATION))))
        steps.append(r.stats["n_steps"])
    e = np.asarray(errors)
    assert np.all(e[1:] < e[:-1] / 10), errors
    assert np.all(e < 10 * np.asarray(tolerances)), errors
    assert steps[0] < steps[1] < steps[2], steps


def test_pi_controller_rejects_few_steps_where_stability_limits_them() -> None:
    """bs32 at rtol = atol 1e-4 on issue 17's 40-link towed body in heave (20 s): the explicit step is held by
    the stability of the chain's fastest modes, not by accuracy. The step-size factor of the previous accepted
    step's error as well as this one's (tocabs.core.stepper.pi_factor) keeps the step just below that limit;
    with the error's factor alone it grew until a step failed, shrank and grew again. Observed on this run:
    19 rejected beside 416 accepted steps, 1706 right-hand sides (130 beside 365, 1886 with the factor
    err^(-1/3) alone; at 80 links 3 beside 573 against 182 beside 555). Bound: a tenth of the accepted steps,
    twice the rate observed and a third of the old one."""
    r = tocabs.simulate(heave_tow(40, duration=20.0), method="bs32", rtol=1e-4, atol=1e-4)
    assert r.ok, r.status
    assert r.stats["n_rejected"] < 0.1 * r.stats["n_steps"], r.stats
