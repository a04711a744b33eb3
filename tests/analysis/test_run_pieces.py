"""The run loop's pieces, each on its own: samples in the result's numbering, actuators, chunk times."""

from __future__ import annotations

import numpy as np

from tocabs import Cable, CableType, LiftingSurface, RigidBody, Section, Ship, System
from tocabs import SimulationSettings as Settings
from tocabs.analysis.actuators import Actuators
from tocabs.analysis.simulate import Run
from tocabs.control import Controller
from tocabs.core.arrays import make_drive
from tocabs.core.bodies import commanded_deflection
from tocabs.core.rhs import make_outputs
from tocabs.results.samples import Samples


def test_samples_store_links_in_their_slots_and_park_unused_nodes_at_the_tow_point() -> None:
    samples = Samples.empty(np.arange(4.0), n_links=5, n_rigid=0, n_surfaces=0)
    chunk = make_outputs(2, n_links=3)
    chunk.pos[:] = np.arange(2 * 4 * 3).reshape(2, 4, 3)
    chunk.ten[:] = [[10.0, 11.0, 12.0], [20.0, 21.0, 22.0]]
    samples.store(chunk, 2, link_slot=np.array([2, 3, 4]), commands=None)
    assert samples.done == 2
    assert samples.out.ten[0].tolist()[2:] == [10.0, 11.0, 12.0]
    assert np.isnan(samples.out.ten[0, :2]).all() and np.isnan(samples.out.ten[2:]).all()
    np.testing.assert_array_equal(samples.out.pos[1, [0, 3, 4, 5]], chunk.pos[1])
    np.testing.assert_array_equal(samples.out.pos[1, [1, 2]], chunk.pos[1, [0, 0]])  # unused: at node 0
    assert samples.rows(1, 4).done == 1


def _winged(max_deflection: float, max_rate: float) -> System:
    wing = LiftingSurface("wing", area=0.5, position=(0.0, 0.0, 0.0), controlled=True,
                          max_deflection=max_deflection, max_rate=max_rate)  # fmt: skip
    return System(
        cables=[Cable("main", [Section("c", 50.0, 5)], body="fish")],
        cable_types=[CableType("c", 0.02, 1.0)],
        bodies=[RigidBody("fish", 200.0, inertia=(10.0, 20.0, 20.0), length=2.0, volume=0.1, surfaces=(wing,))],
        ship=Ship(speed=2.0),
        simulation=Settings(duration=1.0, output_interval=0.25),
    )


def test_actuator_ramps_within_its_rate_and_saturation() -> None:
    act = Actuators(_winged(max_deflection=0.3, max_rate=0.5))
    cmd = make_drive(1).srf_cmd
    act.apply(cmd, 0, 1.0, t=0.0, period=0.2)  # rate limit: 0.5 rad/s for 0.2 s
    assert commanded_deflection(cmd, 0, 0.2) == 0.1
    assert commanded_deflection(cmd, 0, 0.1) == 0.05
    for k in range(1, 10):
        act.apply(cmd, 0, 1.0, t=0.2 * k, period=0.2)
    assert commanded_deflection(cmd, 0, 2.0) == 0.3  # saturated at max_deflection
    act.apply(cmd, 0, -1.0, t=2.0, period=0.2)
    assert abs(commanded_deflection(cmd, 0, 2.2) - 0.2) < 1e-15


def test_chunks_end_at_control_times_between_outputs() -> None:
    system = _winged(0.3, 0.5)
    pilot = Controller("hold", period=0.1, law=lambda sensors: {"fish.wing": 0.0})
    run = Run(system, controllers=[pilot])
    times, rows, t_ctrl = run.next_times(chunk=100)
    assert (rows, t_ctrl) == (1, 0.0) and times.tolist() == [0.0]
    run.controls.next[:] = 0.1
    times, rows, t_ctrl = run.next_times(chunk=100)
    assert rows == 1 and times.tolist() == [0.0, 0.1]  # output at 0, then the control time
    # a control time beyond a short chunk is left for a later chunk (it used to be appended, and the
    # stepper then ran past the chunk's outputs: a loaded machine's small chunks broke the rate limit)
    run.controls.next[:] = 0.6
    times, rows, t_ctrl = run.next_times(chunk=2)
    assert rows == 2 and times.tolist() == [0.0, 0.25]
