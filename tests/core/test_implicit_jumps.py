"""ros34pw2 (tocabs.core.implicit) applies the impulse of a ramp-0 harmonic that starts at an output time.

The run's stops (tocabs.analysis.simulate.step_stops) leave out a kink within STOP_MERGE of an output time,
where the explicit steppers end a step anyway; ros34pw2's steps cross output times, and one at the step cap
ended there as a plain step: the impulse was never applied and the cable took the tow point's velocity step as
a rigid shift (every node +0.5 m/s below; found by the hostile tester of the kept W, present before it too).
Independent reference: the two-link chain's impulse-momentum solution by hand (as in
tests/validation/test_smooth_inputs.py::test_impulse_two_link_chain_by_hand).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import tocabs
import tocabs.analysis.simulate as simulate_module
from tocabs import Cable, CableType, Environment, Harmonic, InitialState, PointBody, Section, Ship, System

U0 = np.array([math.sin(0.3), 0.0, math.cos(0.3)])
U1 = np.array([math.sin(0.3 + math.radians(50)), 0.0, math.cos(0.3 + math.radians(50))])
DV0 = np.array([0.0, 0.0, 0.5])  # the tow point's velocity step at 1 s: a omega = 0.5 m/s along z


def kicked_chain() -> System:
    """Two 10 m links of 2 kg/m and a 30 kg body at rest in vacuum without gravity; the tow point heaves
    0.5 * 4 / (2 pi) m at 4 s from t = 1 s at full amplitude (ramp 0)."""
    return System(
        cables=[Cable("c", [Section("w", 20.0, 2)], body="b")],
        cable_types=[CableType("w", 0.01, 2.0, normal_drag=0.0, tangential_drag=0.0)],
        bodies=[PointBody("b", mass=30.0)],
        environment=Environment(fluid="vacuum", gravity=0.0),
        ship=Ship(tow_point_motion=(Harmonic("z", 0.5 * 4.0 / (2 * math.pi), 4.0, start=1.0, ramp=0.0),)),
    )


def chain_velocities() -> np.ndarray:
    """(3, 3) the node velocities just after the step (at rest before), by hand: with g = u_0 . dv_0,
    c = u_0 . u_1, s^2 = 1 - c^2, J_0 = -g m_1 (m_1 + m_2) / (m_1 + m_2 s^2), J_1 = J_0 c m_2 / (m_1 + m_2),
    dv_2 = -J_1 u_1 / m_2, dv_1 = (-J_0 u_0 + J_1 u_1) / m_1."""
    m1, m2 = 2.0 * 10.0, 2.0 * 10.0 / 2 + 30.0
    g, c = U0 @ DV0, U0 @ U1
    j0 = -g * m1 * (m1 + m2) / (m1 + m2 * (1 - c * c))
    j1 = j0 * c * m2 / (m1 + m2)
    return np.array([DV0, (-j0 * U0 + j1 * U1) / m1, -j1 * U1 / m2])


@pytest.mark.parametrize("method, rtol", [("ros34pw2", 1e-4), ("ros34pw2", 1e-8), ("dopri5", 1e-8)])
@pytest.mark.parametrize("interval", [0.5, 0.1])
def test_impulse_at_an_output_time(method: str, rtol: float, interval: float) -> None:
    """The heave starts at 1 s, an output time (every 0.5 s: ros34pw2's steps at the cap end there; every 0.1 s:
    10 * 0.1 is 1.0 exactly): the sample at 1 s is the state just after the impulse, each node's velocity the
    hand solution (measured to 1.1e-16 m/s for each method and tolerance here; tolerance 1e-12). Before the fix
    ros34pw2 gave 0.5 m/s along z at every node (dv_2 is 0.13 m/s in x)."""
    initial = InitialState(np.array([U0, U1]), np.zeros((2, 3)))
    r = tocabs.simulate(kicked_chain(), duration=2.0, output_interval=interval, initial=initial, method=method,
                        rtol=rtol, atol=rtol)  # fmt: skip
    assert r.ok, r.status
    i = round(1.0 / interval)
    assert r.dataset.time.values[i] == 1.0
    np.testing.assert_allclose(r.dataset.node_velocity.values[i], chain_velocities(), rtol=0, atol=1e-12)


def test_impulse_at_an_output_time_is_the_same_however_chunked(monkeypatch: pytest.MonkeyPatch) -> None:
    """Self-consistency (tests/core/test_chunking.py's pattern): chunks of one output time and of up to a
    thousand give bit-identical outputs and step counts, the impulse at a chunk's first or inner output."""
    monkeypatch.setattr(simulate_module, "CHUNK_WALL_TARGET", 1e9)
    initial = InitialState(np.array([U0, U1]), np.zeros((2, 3)))
    results = []
    for size in (1, 1000):
        monkeypatch.setattr(simulate_module, "MAX_CHUNK", size)
        results.append(tocabs.simulate(kicked_chain(), duration=2.0, output_interval=0.1, initial=initial,
                                       method="ros34pw2", rtol=1e-5, atol=1e-5))  # fmt: skip
    a, b = results
    assert a.ok and b.ok, (a.status, b.status)
    assert a.stats["n_steps"] == b.stats["n_steps"] and a.stats["n_rhs"] == b.stats["n_rhs"]
    np.testing.assert_array_equal(a.dataset.node_velocity.values, b.dataset.node_velocity.values)
    np.testing.assert_array_equal(a.dataset.node_position.values, b.dataset.node_position.values)
