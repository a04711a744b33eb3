"""Units in case files: conversions to SI (pint), refusals, and how they reach the model."""

from __future__ import annotations

import math
import time

import pytest

from tocabs.case import load_case_text, to_si

CASE = """
[simulation]
duration = "{duration}"
[ship]
speed = "12 kn"
heading = [["0 s", "0 deg"], ["1 min", "90 deg"]]
tow_point = ["0 m", "0 m", "3 ft"]
[cable_types.armored]
diameter = "0.68 in"
mass_per_length = "1.2 lb/ft"
[[cables]]
name = "main"
sections = [{{ type = "armored", length = "640 ft", links = 32 }}]
"""


@pytest.mark.parametrize(
    ("text", "unit", "si"),
    [
        ("12 kn", "m/s", 6.173333),
        ("12 knot", "m/s", 6.173333),
        ("640 ft", "m", 195.072),
        ("0.68 in", "m", 0.017272),
        ("1.2 lb/ft", "kg/m", 1.785797),
        ("90 deg", "rad", math.pi / 2),
        ("1025 kg/m^3", "kg/m^3", 1025.0),
        ("0.05 m**3", "m^3", 0.05),
        ("50 L", "m^3", 0.05),
        ("2 min", "s", 120.0),
        ("9.81 m/s^2", "m/s^2", 9.81),
        ("-1.5e3 mm", "m", -1.5),
        (12, "m/s", 12.0),  # plain numbers are SI
        (0.5, "rad", 0.5),
    ],
)
def test_conversion_to_si(text: str | float, unit: str, si: float) -> None:
    assert to_si(text, unit) == pytest.approx(si, rel=1e-6)


@pytest.mark.parametrize(
    ("value", "unit", "reason"),
    [
        ("0.68 kg", "m", "'kg' is not a unit of length"),
        ("12 knotz", "m/s", "unknown unit 'knotz'"),
        ("12", "m", "no unit"),
        ("twelve m", "m", "cannot read"),
        ("4 m/", "m", "cannot read"),
        ("2 m + 3 ft", "m", "cannot read"),  # no arithmetic
        ("10**10**10 m", "m", "cannot read"),
        ("1e400 m", "m", "not finite"),
        (math.nan, "m", "not finite"),
        (True, "m", "bool"),
        ([1, "m"], "m", "list"),
        ("1.5", "1", "plain number"),
    ],
)
def test_refusals_say_why(value: object, unit: str, reason: str) -> None:
    start = time.perf_counter()
    with pytest.raises(ValueError, match=reason):
        to_si(value, unit)
    assert time.perf_counter() - start < 1.0


def test_units_reach_the_model_in_si() -> None:
    system = load_case_text(CASE.format(duration="2 min"))
    cable_type = system.cable_type("armored")
    assert cable_type.diameter == pytest.approx(0.017272)
    assert cable_type.mass_per_length == pytest.approx(1.78580, rel=1e-5)
    assert system.cable("main").length == pytest.approx(195.072)
    assert system.ship.speed.values == pytest.approx((6.17333,), rel=1e-5)
    assert system.ship.heading.times == (0.0, 60.0)
    assert system.ship.heading.values == pytest.approx((0.0, math.pi / 2))
    assert system.ship.tow_point == pytest.approx((0.0, 0.0, 0.9144))
    assert system.simulation.duration == 120.0


def test_cached_factors_equal_pints_conversion_bit_for_bit() -> None:
    """to_si multiplies by a factor cached per unit spelling; pint converts multiplicative units by the
    same product, so every value comes out identical (checked on 400 values of each unit)."""
    import numpy as np

    from tocabs.case.units import _registry

    reg = _registry()
    values = np.random.default_rng(1).uniform(-1e4, 1e4, 400).tolist() + list(range(-50, 50))
    pairs = [("kn", "m/s"), ("ft", "m"), ("in", "m"), ("lb/ft", "kg/m"), ("lb", "kg"), ("deg", "rad")]
    pairs += [("deg/s", "rad/s"), ("lbf", "N"), ("L", "m^3"), ("lb ft^2", "kg m^2"), ("min", "s")]
    for given, unit in pairs:
        for v in values:
            assert to_si(f"{v!r} {given}", unit) == float(reg.Quantity(float(v), given).to(unit).magnitude)
