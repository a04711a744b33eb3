"""The one error type of the model layer: a bad value, named by its key path."""

from __future__ import annotations


class ModelError(ValueError):
    """Invalid model input.

    The message names the key path (as in a case file), the value received and what is expected,
    e.g. ``cable_types.armored.diameter: got -0.01, expected a positive length in m``.
    """

    def __init__(self, path: str, value: object, expected: str) -> None:
        self.path = path
        self.value = value
        self.expected = expected
        super().__init__(f"{path}: got {value!r}, expected {expected}")


def check_positive(path: str, value: float, unit: str) -> float:
    """Return ``value`` as float if it is finite and > 0, else raise :class:`ModelError`."""
    v = check_finite(path, value, f"a positive number in {unit}")
    if v <= 0.0:
        raise ModelError(path, value, f"a positive number in {unit}")
    return v


def check_nonnegative(path: str, value: float, unit: str) -> float:
    """Return ``value`` as float if it is finite and >= 0, else raise :class:`ModelError`."""
    v = check_finite(path, value, f"a number >= 0 in {unit}")
    if v < 0.0:
        raise ModelError(path, value, f"a number >= 0 in {unit}")
    return v


def check_finite(path: str, value: object, expected: str) -> float:
    """Return ``value`` as a finite float, else raise :class:`ModelError` with ``expected``."""
    if isinstance(value, bool):
        raise ModelError(path, value, expected)
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ModelError(path, value, expected) from None
    if v != v or v in (float("inf"), float("-inf")):
        raise ModelError(path, value, expected)
    return v
