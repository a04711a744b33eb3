"""Bad model inputs raise ModelError naming the key path (as in a case file) and the value received.

Every case checks the exception's ``path`` and ``value`` attributes and that the message starts with
``"<path>: got <repr(value)>, expected "`` followed by a non-empty description.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest

import tocabs
from tocabs import (
    BranchPoint,
    Cable,
    CableType,
    Environment,
    Harmonic,
    InitialState,
    ModelError,
    PointBody,
    Schedule,
    Section,
    Ship,
    SimulationSettings,
    System,
)

WIRE = CableType("wire", diameter=0.02, mass_per_length=1.0)


def main(body: str | None = None, *, links: int = 4, length: float = 8.0, name: str = "main") -> Cable:
    return Cable(name, (Section("wire", length, links),), body=body)


def system(*cables: Cable, bodies: tuple[PointBody, ...] = ()) -> System:
    return System(cables, (WIRE,), bodies)


CASES: list[tuple[str, Callable[[], object], str, object]] = [
    (
        "negative diameter",
        lambda: CableType("armored", diameter=-0.01, mass_per_length=1.0),
        "cable_types.armored.diameter",
        -0.01,
    ),
    (
        "zero mass per length",
        lambda: CableType("armored", diameter=0.01, mass_per_length=0.0),
        "cable_types.armored.mass_per_length",
        0.0,
    ),
    (
        "NaN normal drag",
        lambda: CableType("armored", 0.01, 1.0, normal_drag=math.nan),
        "cable_types.armored.normal_drag",
        math.nan,
    ),
    (
        "text tangential drag",
        lambda: CableType("armored", 0.01, 1.0, tangential_drag="low"),
        "cable_types.armored.tangential_drag",
        "low",
    ),
    (
        "zero links",
        lambda: Section("wire", 10.0, 0, location=("cables", "main", "sections", 1)),
        "cables.main.sections[1].links",
        0,
    ),
    (
        "fractional links",
        lambda: Section("wire", 10.0, 2.5, location=("cables", "main", "sections", 0)),
        "cables.main.sections[0].links",
        2.5,
    ),
    (
        "negative section length",
        lambda: Section("wire", -5.0, 2, location=("cables", "tail", "sections", 0)),
        "cables.tail.sections[0].length",
        -5.0,
    ),
    ("zero body mass", lambda: PointBody("fish", mass=0.0), "bodies.fish.mass", 0.0),
    ("boolean body mass", lambda: PointBody("fish", mass=True), "bodies.fish.mass", True),
    ("negative drag area", lambda: PointBody("fish", 10.0, drag_area=-0.5), "bodies.fish.drag_area", -0.5),
    ("unknown fluid", lambda: Environment(fluid="oil"), "environment.fluid", "oil"),
    ("vacuum with density", lambda: Environment(fluid="vacuum", density=1025.0), "environment.density", 1025.0),
    ("negative gravity", lambda: Environment(gravity=-9.81), "environment.gravity", -9.81),
    (
        "current depths not increasing",
        lambda: Environment(current=((0.0, 0.5, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0))),
        "environment.current[1][0]",
        0.0,
    ),
    (
        "current row too short",
        lambda: Environment(current=((0.0, 0.5, 0.0),)),
        "environment.current[0]",
        (0.0, 0.5, 0.0),
    ),
    ("free surface in air", lambda: Environment(fluid="air", free_surface=0.0), "environment.free_surface", 0.0),
    ("unknown method", lambda: SimulationSettings(method="euler"), "simulation.method", "euler"),
    ("negative rtol", lambda: SimulationSettings(rtol=-1e-6), "simulation.rtol", -1e-6),
    (
        "output interval beyond duration",
        lambda: SimulationSettings(duration=10.0, output_interval=20.0),
        "simulation.output_interval",
        20.0,
    ),
    ("zero max step", lambda: SimulationSettings(max_step=0.0), "simulation.max_step", 0.0),
    (
        "schedule times not increasing",
        lambda: Schedule((0.0, 10.0, 5.0), (1.0, 2.0, 3.0), ("ship", "speed")),
        "ship.speed[2][0]",
        5.0,
    ),
    (
        "infinite schedule value",
        lambda: Schedule((0.0, 10.0), (1.0, math.inf), ("ship", "heading")),
        "ship.heading[1][1]",
        math.inf,
    ),
    ("harmonic on a bad axis", lambda: Harmonic("w", 1.0, 6.0), "ship.tow_point_motion[0].axis", "w"),
    (
        "harmonic of zero period",
        lambda: Harmonic("z", 1.0, 0.0, location=("ship", "tow_point_motion", 2)),
        "ship.tow_point_motion[2].period",
        0.0,
    ),
    ("tow point with two coordinates", lambda: Ship(tow_point=(0.0, 1.0)), "ship.tow_point", (0.0, 1.0)),
    (
        "cable origin misspelt",
        lambda: Cable("main", (Section("wire", 1.0, 1),), origin="ship"),
        "cables.main.origin",
        "ship",
    ),
    (
        "unknown cable type",
        lambda: System((Cable("main", (Section("steel", 1.0, 1),)),), (WIRE,)),
        "cables.main.sections[0].type",
        "steel",
    ),
    ("undefined body", lambda: system(main(body="fish")), "cables.main.body", "fish"),
    (
        "body on two cables",
        lambda: system(main(body="fish"), main(body="fish", name="second"), bodies=(PointBody("fish", 1.0),)),
        "cables.second.body",
        "fish",
    ),
    ("duplicate cable name", lambda: system(main(), main()), "cables.main", "main"),
    (
        "branch point between nodes",
        lambda: system(main(), Cable("branch", (Section("wire", 1.0, 1),), origin=BranchPoint("main", 3.0))),
        "cables.branch.origin",
        "main@3 m",
    ),
    (
        "branch on an undefined cable",
        lambda: system(main(), Cable("branch", (Section("wire", 1.0, 1),), origin=BranchPoint("mian", 2.0))),
        "cables.branch.origin",
        "mian@2 m",
    ),
    (
        "branches forming a loop",
        lambda: system(
            Cable("a", (Section("wire", 2.0, 2),), origin=BranchPoint("b", 1.0)),
            Cable("b", (Section("wire", 2.0, 2),), origin=BranchPoint("a", 1.0)),
        ),
        "cables.a.origin",
        "b@1 m",
    ),
    (
        "output interval not dividing the duration",
        lambda: tocabs.simulate(system(main()), duration=10.0, output_interval=3.0),
        "simulation.output_interval",
        3.0,
    ),
    (
        "initial directions of the wrong shape",
        lambda: tocabs.simulate(
            system(main()), duration=1.0, output_interval=1.0, initial=InitialState(np.ones((3, 3)), np.zeros((3, 3)))
        ),
        "initial.directions",
        "array of shape (3, 3)",
    ),
]


@pytest.mark.parametrize(("make", "path", "value"), [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_input_names_path_and_value(make: Callable[[], object], path: str, value: object) -> None:
    with pytest.raises(ModelError) as info:
        make()
    err = info.value
    assert isinstance(err, ValueError)
    assert err.path == path
    assert repr(err.value) == repr(value)  # repr: NaN compares unequal to itself
    prefix = f"{path}: got {value!r}, expected "
    assert str(err).startswith(prefix), str(err)
    assert len(str(err)) > len(prefix) + 3  # says what is expected


def test_expected_text_states_the_unit() -> None:
    """The expected part of an error message tells the user the unit of the quantity."""
    with pytest.raises(
        ModelError, match=r"cable_types\.armored\.diameter: got -0\.01, expected a positive number in m$"
    ):
        CableType("armored", diameter=-0.01, mass_per_length=1.0)
    with pytest.raises(ModelError, match=r"expected a number >= 0 in kg/m\^3"):
        Environment(density=-1.0)


def test_non_numeric_max_step_raises_model_error() -> None:
    with pytest.raises(ModelError) as info:
        SimulationSettings(max_step="fast")
    assert info.value.path == "simulation.max_step"


def test_negative_branch_arc_length_names_the_field() -> None:
    with pytest.raises(ModelError) as info:
        BranchPoint("main", -1.0)
    assert "arc_length" in info.value.path
    assert str(info.value).startswith(f"{info.value.path}: got -1.0, expected ")
