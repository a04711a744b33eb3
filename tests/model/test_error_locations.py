"""A model error raised from the Python API carries its structured location: a tuple of keys and indices
(cables, bodies and surfaces by name), whose text is the error's ``path`` and starts its message. The
case layer turns the same location into the case file's key path (tests/case/test_case_load.py,
tests/case/broken)."""

from __future__ import annotations

import pytest

from tocabs import (
    BranchPoint,
    Cable,
    CableType,
    Environment,
    LiftingSurface,
    ModelError,
    PointBody,
    RigidBody,
    Schedule,
    Section,
    System,
)
from tocabs.model.errors import key_path

WIRE = CableType("wire", diameter=0.02, mass_per_length=1.0)
FISH = dict(name="fish", mass=30.0, inertia=(0.2, 3.0, 3.0), length=1.3)


def tow(body: str | None = None, name: str = "main") -> Cable:
    return Cable(name, (Section("wire", 8.0, 4),), body=body)


CASES = [
    ("cable type", lambda: CableType("armored", 0.01, -1.0), ("cable_types", "armored", "mass_per_length")),
    ("current row", lambda: Environment(current=((0.0, 1.0, 0.0, "x"),)), ("environment", "current", 0, 3)),
    (
        "section of a named cable",
        lambda: Section("wire", 1.0, 0, location=("cables", "main", "sections", 2)),
        ("cables", "main", "sections", 2, "links"),
    ),
    ("section on its own", lambda: Section("wire", -1.0, 1), ("section", "length")),
    ("schedule", lambda: Schedule((0.0, 0.0), (1.0, 2.0), ("ship", "speed")), ("ship", "speed", 1, 0)),
    ("body on no cable", lambda: System((tow(),), (WIRE,), (PointBody("fish", 1.0),)), ("bodies", "fish")),
    ("undefined body", lambda: System((tow("fish"),), (WIRE,)), ("cables", "main", "body")),
    (
        "unknown cable type",
        lambda: System((Cable("main", (Section("wire", 1.0, 1), Section("steel", 1.0, 1))),), (WIRE,)),
        ("cables", "main", "sections", 1, "type"),
    ),
    (
        "branch between nodes",
        lambda: System((tow(), Cable("side", (Section("wire", 1.0, 1),), origin=BranchPoint("main", 3.0))), (WIRE,)),
        ("cables", "side", "origin"),
    ),
    (
        "surface of a rigid body",
        lambda: RigidBody(
            **FISH, surfaces=(LiftingSurface("wing", 0.1), LiftingSurface("fin", 0.1, position=(5, 0, 0)))
        ),
        ("bodies", "fish", "surfaces", "fin", "position"),
    ),
    (
        "hydrodynamic derivative",
        lambda: RigidBody(**FISH, hydrodynamics=(("Z_ww", "big"),)),
        ("bodies", "fish", "hydrodynamics", "Z_ww"),
    ),
]


@pytest.mark.parametrize(("make", "location"), [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_model_error_has_a_structured_location(make, location: tuple) -> None:
    with pytest.raises(ModelError) as info:
        make()
    err = info.value
    assert err.location == location
    assert err.path == key_path(location)
    assert str(err).startswith(f"{err.path}: got {err.value!r}, expected ")


def test_key_path_spells_keys_and_indices() -> None:
    assert key_path(("cables", 0, "sections", 1, "length")) == "cables[0].sections[1].length"
    assert key_path(("environment", "current", 2, 0)) == "environment.current[2][0]"
    assert key_path(("bodies", "fish", "surfaces", "fin", "area")) == "bodies.fish.surfaces.fin.area"


@pytest.mark.parametrize("make", [lambda: Schedule((0.0,), (1.0,), "ship.speed"), lambda: Section("w", 1.0, 1, "x")])
def test_a_location_written_as_text_is_refused(make) -> None:
    """A location is a tuple; the dotted text of the old ``path=`` argument is refused at once, naming it."""
    with pytest.raises(TypeError, match=r"^location: got '[a-z.]+', expected a tuple of keys and indices"):
        make()
