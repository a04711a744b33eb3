"""simulate's reuse of kernel arrays between runs (tocabs.analysis.simulate.prepare_run): an equal System gets the
same arrays and the same results; a changed System, settings or initial state is never served a stale answer.
Self-consistency checks: each run is compared with the same run from an empty store of arrays."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import xarray as xr

import tocabs
from _support.systems import one_cable_tow
from tocabs import CableType, InitialState, PointBody, Ship, System
from tocabs import SimulationSettings as Settings
from tocabs.analysis import simulate as sim


def _towed(speed: float = 3.0, tow_point: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> System:
    cable_type, fish = CableType("c", 0.02, 1.0), PointBody("fish", 200.0, drag_area=0.2)
    return one_cable_tow(cable_type, fish, 100.0, 10, ship=Ship(speed=speed, tow_point=tow_point),
                         simulation=Settings(duration=4.0, output_interval=0.5))  # fmt: skip


START = InitialState(np.tile([-0.6, 0.0, 0.8], (10, 1)), np.zeros((10, 3)))


def _run(system: System, initial: InitialState = START, *, fresh: bool = False) -> xr.Dataset:
    """The dataset of a run (wall time removed); fresh: from an empty store of arrays."""
    if fresh:
        sim._ARRAYS.clear()
    result = tocabs.simulate(system, initial=initial, method="bs32")
    assert result.ok, result.status
    ds = result.dataset
    del ds.attrs["wall_time"]
    return ds


@pytest.fixture(autouse=True)
def _empty_store() -> None:
    sim._ARRAYS.clear()


def test_equal_system_reuses_the_arrays_and_gives_the_same_result() -> None:
    """Two equal Systems built apart share their arrays, and the second run's dataset is the one a run from an
    empty store gives."""
    first, again = _towed(), _towed()
    assert first is not again and first == again
    assert sim.prepare_run(first).arrays is sim.prepare_run(again).arrays
    reference = _run(again, fresh=True)
    _run(first)
    xr.testing.assert_identical(_run(again), reference)


def test_changed_system_settings_or_start_are_seen() -> None:
    """After a run of one System, a System with another ship speed, other settings and another initial state
    each get their own answer: the one a run from an empty store gives, and not the first run's."""
    base = _towed()
    faster = _towed(speed=3.5)
    longer = base.with_settings(duration=5.0)
    tilted = InitialState(np.tile([-0.8, 0.0, 0.6], (10, 1)), np.zeros((10, 3)))
    expected = {
        "base": _run(base, fresh=True),
        "faster": _run(faster, fresh=True),
        "longer": _run(longer, fresh=True),
        "tilted": _run(base, tilted, fresh=True),
    }
    sim._ARRAYS.clear()
    arrays = sim.prepare_run(base).arrays
    assert sim.prepare_run(faster).arrays is not arrays
    assert sim.prepare_run(longer).arrays is not arrays
    got = {"base": _run(base), "faster": _run(faster), "longer": _run(longer), "tilted": _run(base, tilted)}
    for name, ds in got.items():
        xr.testing.assert_identical(ds, expected[name])
    for name in ("faster", "longer", "tilted"):
        assert not got[name].tow_tension.equals(got["base"].tow_tension), name


def test_signed_zero_is_another_system() -> None:
    """A tow point at y = -0.0 compares equal to one at y = 0.0 (==, and so the Systems), but its arrays hold
    -0.0: the repr in the key keeps them apart."""
    plus, minus = _towed(tow_point=(0.0, 0.0, 0.0)), _towed(tow_point=(0.0, -0.0, 0.0))
    assert plus == minus
    a, b = sim.prepare_run(plus).arrays, sim.prepare_run(minus).arrays
    assert a is not b
    assert np.signbit(b.tp0).any() and not np.signbit(a.tp0).any()
    assert sim.prepare_run(minus).arrays is b and sim.prepare_run(plus).arrays is not b


def test_store_keeps_the_last_runs_only() -> None:
    """At most ARRAYS_KEPT models' arrays are kept, the most recent ones."""
    systems = [_towed(speed=2.0 + 0.1 * k) for k in range(sim.ARRAYS_KEPT + 2)]
    for s in systems:
        sim.prepare_run(s)
    assert [entry[0] for entry in sim._ARRAYS.values()] == systems[-sim.ARRAYS_KEPT :]


def test_a_warm_run_does_not_write_out_the_system(monkeypatch: pytest.MonkeyPatch) -> None:
    """Equal Systems are told apart by their numbers without their reprs (a 300 x 300 bathymetry's repr took
    some 150 ms per warm run, seven times building its arrays): a System whose repr fails still reuses."""
    first = _towed()
    again = first.with_settings(duration=first.simulation.duration)  # equal, built apart, parts shared
    rebuilt = _towed()  # equal, nothing shared
    arrays = sim.prepare_run(first).arrays

    def no_repr(self: System) -> str:
        raise AssertionError("repr written out")

    monkeypatch.setattr(System, "__repr__", no_repr)
    assert sim.prepare_run(again).arrays is arrays
    assert sim.prepare_run(rebuilt).arrays is arrays


def test_signed_zero_deep_in_a_table_is_another_system() -> None:
    """-0.0 in a current profile's row (a tuple of tuples in the Environment) keeps its own arrays, as at the top."""
    plus = _towed().environment.__class__(current=((0.0, 0.3, 0.0, 0.0),))
    minus = _towed().environment.__class__(current=((0.0, 0.3, -0.0, 0.0),))
    a_sys = dataclasses.replace(_towed(), environment=plus)
    b_sys = dataclasses.replace(_towed(), environment=minus)
    assert a_sys == b_sys
    a, b = sim.prepare_run(a_sys).arrays, sim.prepare_run(b_sys).arrays
    assert a is not b
    assert np.signbit(b.current).any() and not np.signbit(a.current).any()
    assert sim.prepare_run(b_sys).arrays is b and sim.prepare_run(a_sys).arrays is not b
