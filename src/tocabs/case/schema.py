"""The case file as pydantic models: spelling, types, units and ranges of every key (DESIGN §3).

Quantities are converted to SI here; cross-references (cable types, bodies, branch points) and
physical consistency are checked by the model dataclasses the case is converted to. Unknown keys
are errors, so a misspelt key never silently falls back to a default.
"""

import dataclasses
import math
import re
from typing import Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, PlainValidator, StringConstraints, WithJsonSchema
from pydantic_core import PydanticCustomError

from tocabs.case.units import (
    Acceleration,
    Angle,
    Density,
    Length,
    NonNegativeArea,
    NonNegativeNumber,
    NonNegativeTime,
    NonNegativeVolume,
    Number,
    PositiveLength,
    PositiveMass,
    PositiveMassPerLength,
    PositiveNumber,
    PositiveTime,
    Speed,
    Time,
    quantity,
    to_si,
    validator,
)
from tocabs.model import BranchPoint, CableType, Environment, PointBody, SimulationSettings
from tocabs.model.environment import FLUID_DENSITY
from tocabs.model.settings import METHODS, STARTS
from tocabs.model.ship import AXES

NAME_PATTERN = r"^[A-Za-z][A-Za-z0-9_-]*$"
BODY_KINDS = ("point",)
Name = Annotated[str, StringConstraints(pattern=NAME_PATTERN)]


def _default(cls: type, name: str) -> Any:
    return next(f.default for f in dataclasses.fields(cls) if f.name == name)


def _planned(allowed: tuple[str, ...], features: dict[str, str]) -> BeforeValidator:
    """Reject values that are planned but not in ``allowed`` yet, saying so (a feature once allowed passes)."""
    pending = {value: why for value, why in features.items() if value not in allowed}
    expected = " or ".join(f'"{a}"' for a in allowed)

    def check(value: object) -> object:
        if isinstance(value, str) and value in pending:
            raise PydanticCustomError(
                "not_supported", "{expected} ({feature})", {"expected": expected, "feature": pending[value]}
            )
        return value

    return BeforeValidator(check)


def _schedule(unit: str, what: str) -> Any:
    """A constant (one quantity of ``unit``) or a piecewise-linear schedule [[time, value], ...]."""
    value_type = quantity(unit)
    read = validator(unit)

    def as_pairs(value: object) -> object:
        return [(0.0, read(value))] if isinstance(value, (int, float, str, bool)) else value

    pairs = list[tuple[Time, value_type]]
    return Annotated[
        pairs,
        Field(min_length=1),
        BeforeValidator(as_pairs, json_schema_input_type=value_type | pairs),
        Field(description=f"{what}: one value, or a schedule [[time, value], ...] with increasing times"),
    ]


def _arc_length(text: str) -> float:
    try:
        return float(text)  # a plain number: m
    except ValueError:
        return to_si(text, "m")


def _origin(value: object) -> str | BranchPoint:
    if value == "tow_point":
        return "tow_point"
    if isinstance(value, str) and "@" in value:
        cable, _, arc = (part.strip() for part in value.partition("@"))
        try:
            length = _arc_length(arc)
        except ValueError:
            length = math.nan
        if re.fullmatch(NAME_PATTERN, cable) and math.isfinite(length) and length >= 0:
            return BranchPoint(cable, length)
    raise PydanticCustomError("origin", '"tow_point" or "<cable>@<arc length>", e.g. "main@100 m" (arc length >= 0)')


Origin = Annotated[
    str | BranchPoint,
    PlainValidator(_origin),
    WithJsonSchema({"type": "string", "description": '"tow_point" or "<cable>@<arc length>", e.g. "main@100 m"'}),
]


class _Table(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class SimulationCase(_Table):
    """[simulation]: how the dynamic run is integrated and sampled."""

    duration: PositiveTime = Field(_default(SimulationSettings, "duration"), description="simulated time")
    output_interval: PositiveTime = Field(
        _default(SimulationSettings, "output_interval"), description="time between output samples"
    )
    start: Annotated[Literal[STARTS], _planned(STARTS, {"steady": "the steady-state start is not supported yet"})] = (
        Field(
            _default(SimulationSettings, "start"),
            description='initial condition: "straight" (links along -x of M, at rest)',
        )
    )
    method: Literal[METHODS] = Field(
        _default(SimulationSettings, "method"), description="integrator: dopri5, bs32 (adaptive) or rk4 (fixed step)"
    )
    rtol: PositiveNumber = Field(_default(SimulationSettings, "rtol"), description="relative error tolerance")
    atol: PositiveNumber = Field(_default(SimulationSettings, "atol"), description="absolute error tolerance")
    step: PositiveTime = Field(
        _default(SimulationSettings, "step"), description="fixed step of rk4; first trial step of adaptive methods"
    )
    max_step: PositiveTime | None = Field(None, description="largest adaptive step (default: no limit)")


class EnvironmentCase(_Table):
    """[environment]: the fluid, gravity and current."""

    fluid: Literal[tuple(FLUID_DENSITY)] = Field(_default(Environment, "fluid"), description="water, air or vacuum")
    density: Density | None = Field(None, description="fluid density (default from the fluid: 1025, 1.225 or 0)")
    gravity: Acceleration = Field(_default(Environment, "gravity"), description="acceleration of gravity")
    current: list[tuple[Length, Speed, Speed, Speed]] = Field(
        [], description="current profile: rows [depth, vx, vy, vz] in R, depths increasing, linear in between"
    )
    free_surface: Length | None = Field(None, description="depth z of a free surface (water below, air above)")
    air_density: Density = Field(_default(Environment, "air_density"), description="air density above the free surface")


class HarmonicCase(_Table):
    """[[ship.tow_point_motion]]: amplitude * sin(2 pi (t - start) / period + phase) along one axis of M."""

    axis: Literal[AXES] = Field(description="axis of M: x, y or z")
    amplitude: Length = Field(description="displacement amplitude")
    period: PositiveTime = Field(description="period")
    phase: Angle = Field(0.0, description="phase angle")
    start: NonNegativeTime = Field(0.0, description="time the motion starts (no motion before)")


class ShipCase(_Table):
    """[ship]: motion of the mean ship frame M and the tow point in it."""

    speed: _schedule("m/s", "ship speed U_M") = [(0.0, 0.0)]
    heading: _schedule("rad", "heading psi_M (0 along X of R, positive to starboard)") = [(0.0, 0.0)]
    tow_point: tuple[Length, Length, Length] = Field((0.0, 0.0, 0.0), description="tow point [x, y, z] in M")
    tow_point_motion: list[HarmonicCase] = Field([], description="harmonics of tow-point displacement")


class CableTypeCase(_Table):
    """[cable_types.NAME]: properties of one kind of cable."""

    diameter: PositiveLength = Field(description="hydrodynamic diameter d")
    mass_per_length: PositiveMassPerLength = Field(description="mass per length in air")
    normal_drag: NonNegativeNumber = Field(
        _default(CableType, "normal_drag"), description="normal drag coefficient Cn, on d*l"
    )
    tangential_drag: NonNegativeNumber = Field(
        _default(CableType, "tangential_drag"), description="tangential drag coefficient Ct, on pi*d*l"
    )
    lift_coefficient: Number = Field(
        _default(CableType, "lift_coefficient"), description="lift coefficient CL of faired cable, on d*l"
    )


class SectionCase(_Table):
    """One run of cable of a single type, divided into equal links."""

    type: Name = Field(description="name of a [cable_types] table")
    length: PositiveLength = Field(description="length of the section")
    links: Annotated[int, Field(strict=True, ge=1)] = Field(description="number of equal rigid links")


class CableCase(_Table):
    """[[cables]]: one branch of the cable tree."""

    name: Name = Field(description="name of the cable")
    from_: Origin = Field("tow_point", alias="from", description='"tow_point" or "<cable>@<arc length>"')
    sections: list[SectionCase] = Field(min_length=1, description="sections from the origin down")
    to: Name | None = Field(None, description="name of the body at the lower end (omit for a free end)")


class BodyCase(_Table):
    """[bodies.NAME]: a body at a cable end."""

    kind: Annotated[
        Literal[BODY_KINDS], _planned(BODY_KINDS, {"rigid": "rigid 6-DOF bodies are not supported yet"})
    ] = Field(description='"point" (3 DOF point mass)')
    mass: PositiveMass = Field(description="mass in air")
    volume: NonNegativeVolume = Field(_default(PointBody, "volume"), description="displaced volume (buoyancy)")
    drag_area: NonNegativeArea = Field(_default(PointBody, "drag_area"), description="drag area Cd*A")
    added_mass_coefficient: NonNegativeNumber = Field(
        _default(PointBody, "added_mass_coefficient"), description="added mass = coefficient * density * volume"
    )


def _no_payout(value: object) -> None:
    raise PydanticCustomError("not_supported", "no [payout] table: pay-out and reel-in are not supported yet")


class CaseModel(_Table):
    """A tocabs case file."""

    title: str = Field("", description="title of the case, copied into the results")
    simulation: SimulationCase = Field(SimulationCase(), description="run settings")
    environment: EnvironmentCase = Field(EnvironmentCase(), description="fluid and current")
    ship: ShipCase = Field(ShipCase(), description="ship motion and tow point")
    cable_types: dict[Name, CableTypeCase] = Field(min_length=1, description="cable types by name")
    cables: list[CableCase] = Field(min_length=1, description="the cables of the tree")
    bodies: dict[Name, BodyCase] = Field({}, description="bodies by name")
    payout: Annotated[dict[str, Any] | None, BeforeValidator(_no_payout)] = Field(
        None, description="reserved for pay-out and reel-in (not supported yet)"
    )
