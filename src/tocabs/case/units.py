"""Quantities in case files: plain numbers in SI units, or strings with a unit ("12 kn", "640 ft").

Strings are read as one number followed by a unit expression and converted with pint. No arithmetic
is evaluated, so a case file cannot make the parser do unbounded work.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from functools import cache, lru_cache
from typing import Annotated, Any

import pint
from pydantic import PlainValidator, WithJsonSchema
from pydantic_core import PydanticCustomError

# SI unit of each kind of quantity -> (what it measures, an example with another unit)
DIMENSIONS = {
    "m": ("length", "640 ft"),
    "m/s": ("speed", "12 kn"),
    "s": ("time", "2 min"),
    "kg": ("mass", "450 lb"),
    "m^2": ("area", "0.5 m^2"),
    "m^3": ("volume", "50 L"),
    "kg/m": ("mass per length", "1.2 lb/ft"),
    "kg/m^3": ("density", "1025 kg/m^3"),
    "m/s^2": ("acceleration", "9.81 m/s^2"),
    "kg m^2": ("moment of inertia", "250 lb ft^2"),
    "rad": ("angle", "30 deg"),
    "rad/s": ("angular rate", "30 deg/s"),
    "N": ("force", "500 lbf"),
    "N s": ("damping (force times time)", "2000 N s"),
    "N/m": ("stiffness", "1e7 N/m"),
    "N*s/m": ("damping", "2e5 N*s/m"),
    "N/m^2": ("stiffness per length", "3e5 N/m^2"),
    "N*s/m^2": ("damping per length", "3e4 N*s/m^2"),
    "m^2*s/rad": ("spectral density", "0.8 m^2*s/rad"),
    "1": ("number", "1.5"),
}

# SI unit -> (the largest magnitude, the smallest value of a quantity that must be > 0) a case may give:
# generous bounds, orders of magnitude beyond any towed, tethered or moored system, that refuse values
# describing no physical system (a 1e300 m cable, a 1e-30 kg/m thread, a 1e30 kg body) before they reach the
# kernels, whose products of masses, lengths and speeds stay far from overflow inside them
# (docs/case-file.md, "Bounds"). Signed and >= 0 quantities may be as small as they like, 0 included.
BOUNDS = {
    "m": (1e7, 1e-6),  # 10 000 km; a micrometre
    "m/s": (1e4, 1e-9),  # several times the speed of sound in water
    "s": (1e10, 1e-9),  # about 300 years; a nanosecond
    "kg": (1e10, 1e-6),  # ten million tonnes (the largest ships displace 0.7 million); a milligram
    "m^2": (1e8, 1e-12),  # a 10 km square
    "m^3": (1e9, 1e-18),  # a cubic kilometre
    "kg/m": (1e5, 1e-7),  # 100 t per metre (the heaviest chains: about 1 t/m); a fine thread
    "kg/m^3": (1e5, 1e-9),  # four times the densest element
    "m/s^2": (1e4, 1e-9),  # 1000 g
    "kg m^2": (1e18, 1e-12),  # ten million tonnes at 10 km
    "rad": (1e6, 1e-9),  # some 160 000 turns of a heading schedule
    "rad/s": (1e4, 1e-9),
    "N": (1e13, 1e-6),  # the axial stiffness EA of a solid steel bar 8 m across
    "N s": (1e15, 1e-6),
    "N/m": (1e15, 1e-6),
    "N*s/m": (1e15, 1e-6),
    "N/m^2": (1e15, 1e-6),
    "N*s/m^2": (1e15, 1e-6),
    "m^2*s/rad": (1e6, 1e-12),
    "1": (1e15, 0.0),  # coefficients, tolerances, SI derivatives and gains: any positive value
}

_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_WORD = r"[A-Za-z_°%µ]+(?:\s*(?:\^|\*\*)\s*[+-]?\d)?"
_QUANTITY = re.compile(rf"\s*(?P<number>{_NUMBER})\s*(?P<unit>{_WORD}(?:\s*[*/]?\s*{_WORD})*)?\s*")


@cache
def _registry() -> pint.UnitRegistry:
    """pint's default units, read from its on-disk cache of the parsed definitions where it can (0.06 s
    instead of 0.7 s; ``cache_folder=":auto:"``, pint's user cache folder); a cache that cannot be read or
    written (no home, a file another process is writing) costs only the parsing."""
    try:
        return pint.UnitRegistry(cache_folder=":auto:")
    except Exception:  # pint's cache raises assorted OSError and unpickling errors
        return pint.UnitRegistry()


def to_si(value: object, unit: str) -> float:
    """``value`` (a number in ``unit``, or a string "NUMBER UNIT") as a finite float in ``unit``.

    ``unit`` is a key of :data:`DIMENSIONS`; "1" accepts plain numbers only. Raises ValueError saying
    why the value cannot be read.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise ValueError(f"a {type(value).__name__} is neither a number nor a string with a unit")
    if isinstance(value, str):
        if unit == "1":
            raise ValueError("write a plain number, without quotes")
        v = _parse(value, unit)
    else:
        v = float(value)
    if not math.isfinite(v):
        raise ValueError("the value is not finite")
    return v


def _parse(text: str, unit: str) -> float:
    m = _QUANTITY.fullmatch(text)
    if m is None:
        raise ValueError(f"cannot read {text!r} as a number followed by a unit")
    if not m["unit"]:
        raise ValueError(f"no unit: write a plain number (in {unit}) without quotes, or add a unit")
    return float(m["number"]) * _factor(m["unit"], unit)


@lru_cache(maxsize=1024)
def _factor(given: str, unit: str) -> float:
    """The factor from unit ``given`` to ``unit``: pint converts multiplicative units by this one product
    (so value * factor is bit-identical to pint's conversion), once per spelling instead of per value."""
    reg = _registry()
    try:
        return float(reg.Quantity(1.0, given).to(unit).magnitude)
    except pint.UndefinedUnitError as e:
        raise ValueError(f"unknown unit {', '.join(map(repr, e.unit_names))}") from None
    except pint.DimensionalityError:
        raise ValueError(f"{given!r} is not a unit of {DIMENSIONS[unit][0]}") from None
    except Exception:  # pint's unit parser raises assorted exception types on odd input
        raise ValueError(f"cannot read the unit {given!r}") from None


def describe(unit: str, gt: float | None = None, ge: float | None = None) -> str:
    """What a quantity field expects, in words, e.g. 'a length > 0 (a number in m or a string such as "640 ft")'."""
    what, example = DIMENSIONS[unit]
    bound = f" > {gt:g}" if gt is not None else f" >= {ge:g}" if ge is not None else ""
    if unit == "1":
        return f"a number{bound}"
    article = "an" if what[0] in "aeiou" else "a"
    return f'{article} {what}{bound} (a number in {unit} or a string with a unit, e.g. "{example}")'


def validator(unit: str, *, gt: float | None = None, ge: float | None = None) -> Callable[[object], float]:
    """A pydantic validator for a quantity of ``unit``'s dimension: returns SI, raises a pydantic error."""
    expected = describe(unit, gt, ge)

    def validate(value: object) -> float:
        try:
            v = to_si(value, unit)
        except ValueError as e:
            raise PydanticCustomError(
                "quantity", "{expected}: {reason}", {"expected": expected, "reason": str(e)}
            ) from None
        if (gt is not None and not v > gt) or (ge is not None and not v >= ge):
            raise PydanticCustomError("quantity", "{expected}", {"expected": expected})
        reason = out_of_bounds(v, unit, positive=gt is not None and gt >= 0)
        if reason:
            raise PydanticCustomError("quantity", "{expected}: {reason}", {"expected": expected, "reason": reason})
        return v

    return validate


def out_of_bounds(value: float, unit: str, *, positive: bool = False) -> str:
    """Why the SI ``value`` of ``unit`` cannot describe a physical system (:data:`BOUNDS`; ``positive``: a
    quantity that must be > 0, also refused below the smallest such value), or "" if it can."""
    largest, smallest = BOUNDS[unit]
    shown = "" if unit == "1" else f" {unit}"
    if abs(value) > largest:
        return f"{value:g}{shown} is beyond any physical system here: at most {largest:g}{shown} in magnitude"
    if positive and value < smallest:
        return f"{value:g}{shown} is too small to be physical here: at least {smallest:g}{shown}"
    return ""


def json_schema(unit: str, *, gt: float | None = None, ge: float | None = None) -> dict[str, Any]:
    """The JSON schema of a quantity of ``unit``'s dimension: a number in ``unit`` or a string with a unit."""
    largest, smallest = BOUNDS[unit]
    number: dict[str, Any] = {"type": "number", "minimum": -largest, "maximum": largest}
    if gt is not None:
        number["exclusiveMinimum"] = gt
        number["minimum"] = max(smallest, gt) if gt >= 0 else -largest
    if ge is not None:
        number["minimum"] = ge
    if unit == "1":
        return number
    number["description"] = f"in {unit}"
    text = {"type": "string", "description": f'{DIMENSIONS[unit][0]} with a unit, e.g. "{DIMENSIONS[unit][1]}"'}
    return {"anyOf": [number, text]}


class Unit(str):
    """Marks a quantity field type with its SI unit (a key of :data:`DIMENSIONS`), for tools that need
    the unit of a key path (sweeps); pydantic ignores it."""


def quantity(unit: str, *, gt: float | None = None, ge: float | None = None) -> Any:
    """A pydantic field type: a quantity of ``unit``'s dimension, validated and converted to SI."""
    return Annotated[
        float,
        PlainValidator(validator(unit, gt=gt, ge=ge)),
        WithJsonSchema(json_schema(unit, gt=gt, ge=ge)),
        Unit(unit),
    ]


Length = quantity("m")
PositiveLength = quantity("m", gt=0)
NonNegativeLength = quantity("m", ge=0)
Speed = quantity("m/s")
Time = quantity("s")
PositiveTime = quantity("s", gt=0)
NonNegativeTime = quantity("s", ge=0)
PositiveMass = quantity("kg", gt=0)
PositiveArea = quantity("m^2", gt=0)
NonNegativeArea = quantity("m^2", ge=0)
NonNegativeVolume = quantity("m^3", ge=0)
PositiveMassPerLength = quantity("kg/m", gt=0)
Density = quantity("kg/m^3", ge=0)
Acceleration = quantity("m/s^2", ge=0)
Angle = quantity("rad")
PositiveAngle = quantity("rad", gt=0)
NonNegativeAngle = quantity("rad", ge=0)
PositiveAngularRate = quantity("rad/s", gt=0)
NonNegativeForce = quantity("N", ge=0)
PositiveForce = quantity("N", gt=0)
NonNegativeDamping = quantity("N s", ge=0)
PositiveStiffness = quantity("N/m", gt=0)
NonNegativeSpringDamping = quantity("N*s/m", ge=0)
PositiveStiffnessPerLength = quantity("N/m^2", gt=0)
NonNegativeDampingPerLength = quantity("N*s/m^2", ge=0)
PositiveSpeed = quantity("m/s", gt=0)
Number = quantity("1")
NonNegativeNumber = quantity("1", ge=0)
PositiveNumber = quantity("1", gt=0)
