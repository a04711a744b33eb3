"""Validated case (SI numbers) -> model dataclasses, with model errors named by case-file key paths."""

from __future__ import annotations

import re

from tocabs.case.errors import CaseError, show
from tocabs.case.schema import CableCase, CaseModel
from tocabs.model import (
    Cable,
    CableType,
    Environment,
    Harmonic,
    ModelError,
    PointBody,
    Schedule,
    Section,
    Ship,
    SimulationSettings,
    System,
)

# the model names a cable's keys "cables.NAME.origin"; the case file has an array "cables[i].from"
_CABLE_PATH = re.compile(r"cables\.([^.\[]+)(\.body|\.origin|\.sections.*)?")
_CABLE_KEYS = {None: ".name", ".body": ".to", ".origin": ".from"}


def to_system(case: CaseModel, source: str = "case") -> System:
    """Build the :class:`System` a validated case describes; raises :class:`CaseError`."""
    try:
        system = System(
            cables=tuple(_cable(i, c) for i, c in enumerate(case.cables)),
            cable_types=tuple(CableType(name, **t.model_dump()) for name, t in case.cable_types.items()),
            bodies=tuple(PointBody(name, **b.model_dump(exclude={"kind"})) for name, b in case.bodies.items()),
            environment=Environment(**case.environment.model_dump()),
            ship=_ship(case),
            simulation=SimulationSettings(**case.simulation.model_dump(exclude_none=True)),
            title=case.title,
        )
    except ModelError as e:
        index = {c.name: i for i, c in enumerate(case.cables)}
        raise CaseError.single(
            case_path(e.path, index), f"got {show(e.value)}, expected {e.expected}", source
        ) from None
    _check_bodies_attached(case, source)
    return system


def case_path(model_path: str, cable_index: dict[str, int]) -> str:
    """A model error's key path as spelled in the case file (cables by index, ``to`` and ``from``)."""
    m = _CABLE_PATH.fullmatch(model_path)
    if m is None or m[1] not in cable_index:
        return model_path
    return f"cables[{cable_index[m[1]]}]{_CABLE_KEYS.get(m[2], m[2])}"


def _cable(i: int, c: CableCase) -> Cable:
    sections = tuple(
        Section(s.type, s.length, s.links, path=f"cables[{i}].sections[{k}]") for k, s in enumerate(c.sections)
    )
    return Cable(c.name, sections, origin=c.from_, body=c.to)


def _ship(case: CaseModel) -> Ship:
    s = case.ship
    return Ship(
        speed=_schedule(s.speed, "ship.speed"),
        heading=_schedule(s.heading, "ship.heading"),
        tow_point=s.tow_point,
        tow_point_motion=tuple(
            Harmonic(**h.model_dump(), path=f"ship.tow_point_motion[{i}]") for i, h in enumerate(s.tow_point_motion)
        ),
    )


def _schedule(pairs: list[tuple[float, float]], path: str) -> Schedule:
    return Schedule(tuple(t for t, _ in pairs), tuple(v for _, v in pairs), path)


def _check_bodies_attached(case: CaseModel, source: str) -> None:
    carried = {c.to for c in case.cables}
    for name in case.bodies:
        if name not in carried:
            raise CaseError.single(
                f"bodies.{name}",
                f'defined, but no cable ends at it: add to = "{name}" to a cable, or remove it',
                source,
            )
