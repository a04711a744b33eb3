"""The one error type of the model layer: a bad value, named by its structured location."""

from __future__ import annotations

Location = tuple[str | int, ...]  # keys and list indices from the top of a system, e.g. ("cables", "main", "origin")


def key_path(location: Location) -> str:
    """A location as text: ("cables", 0, "sections", 1, "length") -> "cables[0].sections[1].length"."""
    out = ""
    for part in location:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


class ModelError(ValueError):
    """Invalid model input.

    ``location`` is where the value sits, as a tuple of keys and indices (cables and surfaces by name,
    e.g. ``("cables", "main", "sections", 0, "length")``); ``path`` is that location as text. The
    message names the path, the value received and what is expected, e.g.
    ``cable_types.armored.diameter: got -0.01, expected a positive number in m``. tocabs.load_case
    reports it as the key path of the case file (``cables[0].sections[0].length``).
    """

    def __init__(self, location: Location, value: object, expected: str) -> None:
        check_location(location)
        self.location = location
        self.value = value
        self.expected = expected
        super().__init__(f"{self.path}: got {value!r}, expected {expected}")

    @property
    def path(self) -> str:
        return key_path(self.location)


def check_location(location: object) -> None:
    """Raise TypeError unless ``location`` is a tuple of keys (str) and indices (int)."""
    if not isinstance(location, tuple) or not all(isinstance(p, (str, int)) for p in location):
        raise TypeError(f"location: got {location!r}, expected a tuple of keys and indices, e.g. ('ship', 'speed')")


def check_positive(location: Location, value: float, unit: str) -> float:
    """Return ``value`` as float if it is finite and > 0, else raise :class:`ModelError`."""
    v = check_finite(location, value, f"a positive number in {unit}")
    if v <= 0.0:
        raise ModelError(location, value, f"a positive number in {unit}")
    return v


def check_nonnegative(location: Location, value: float, unit: str) -> float:
    """Return ``value`` as float if it is finite and >= 0, else raise :class:`ModelError`."""
    v = check_finite(location, value, f"a number >= 0 in {unit}")
    if v < 0.0:
        raise ModelError(location, value, f"a number >= 0 in {unit}")
    return v


COEFFICIENT_MAX = 100.0  # drag, added-mass, lift and friction coefficients: the largest real ones are a few


def check_coefficient(location: Location, value: float, unit: str = "(dimensionless)") -> float:
    """Return the drag, added-mass, lift or friction coefficient ``value`` as float if it is finite and from
    0 to :data:`COEFFICIENT_MAX` (two orders of magnitude beyond any real one), else raise :class:`ModelError`."""
    expected = f"a number from 0 to {COEFFICIENT_MAX:g} {unit}"
    v = check_finite(location, value, expected)
    if not 0.0 <= v <= COEFFICIENT_MAX:
        raise ModelError(location, value, expected)
    return v


def check_finite(location: Location, value: object, expected: str) -> float:
    """Return ``value`` as a finite float, else raise :class:`ModelError` with ``expected``."""
    if isinstance(value, bool):
        raise ModelError(location, value, expected)
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ModelError(location, value, expected) from None
    if v != v or v in (float("inf"), float("-inf")):
        raise ModelError(location, value, expected)
    return v
