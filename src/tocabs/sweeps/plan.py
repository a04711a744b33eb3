"""Checking a sweep before anything runs: the base case, every key path and every value.

Each value of each key is set alone in the base case and the case is validated exactly as a case file
is (tocabs.case.load_case_data), so an unknown key, a value of the wrong unit or out of range stops the
sweep with one message naming the key path. Combinations of valid values that are invalid together
(e.g. a pay-out min_length above a swept max_length) fail their points alone, with the reason.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tocabs.case import CaseError, CaseModel, load_case_data, read_tables
from tocabs.case.errors import show
from tocabs.case.units import to_si
from tocabs.sweeps.evaluate import Task, point_case, quiet_warnings
from tocabs.sweeps.keys import KeyPathError, unit_of
from tocabs.sweeps.spec import DRAW, Sweep, SweepError


@dataclass(frozen=True)
class Plan:
    """A checked sweep: the parsed base case, the sweep, the task, and per key its SI unit (None for
    names and flags) and its values in SI (as the case converts them; names and flags as given)."""

    base: dict[str, Any]
    source: str
    text: str
    sweep: Sweep
    task: Task
    units: dict[str, str | None]
    coords: dict[str, tuple[object, ...]]
    bodies: tuple[str, ...]
    cables: tuple[str, ...]


def read_case(case: str | Path | Mapping[str, Any]) -> tuple[dict[str, Any], str, str]:
    """(parsed tables, source name, text) of a case given as a path, TOML text or parsed tables."""
    if not isinstance(case, (str, Path, Mapping)):
        raise TypeError(
            f"a sweep takes the case file (a path, its TOML text or its parsed tables), not a {type(case).__name__}: "
            "its key paths are those of the case file, and every point is loaded as one"
        )
    if isinstance(case, Mapping):
        return copy.deepcopy(dict(case)), "case", ""
    if isinstance(case, Path) or "\n" not in case:
        path = Path(case)
        try:
            text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as e:
            raise CaseError.single("", f"cannot read the case: {e}", str(path)) from None
        return read_tables(text, str(path)), str(path), text
    return read_tables(case, "case"), "case", case


def make_plan(case: str | Path | Mapping[str, Any], sweep: Sweep, task: Task) -> Plan:
    """Check the base case (raises tocabs.case.CaseError; its warnings are logged once) and every key and
    value of ``sweep`` (raises :class:`SweepError` naming the key path)."""
    base, source, text = read_case(case)
    system = load_case_data(base, source)
    units: dict[str, str | None] = {}
    coords: dict[str, tuple[object, ...]] = {}
    for dim in sweep.dimensions:
        for key, values in zip(dim.keys, dim.values, strict=True):
            checked = _extremes(values) if dim.name == DRAW else list(dict.fromkeys(map(_hashable, values)))
            for value in checked:
                _check(base, key, value, source)
            doc = point_case(base, [(key, values[0])])
            units[key] = unit_of(CaseModel.model_validate(doc), key, doc)
            coords[key] = tuple(_si(v, units[key]) for v in values)
    return Plan(
        base, source, text, sweep, task, units, coords,
        tuple(b.name for b in system.bodies), tuple(c.name for c in system.cables),
    )  # fmt: skip


def _check(base: Mapping[str, Any], key: str, value: object, source: str) -> None:
    try:
        with quiet_warnings():
            load_case_data(point_case(base, [(key, value)]), source)
    except KeyPathError as e:
        raise SweepError(key, str(e).removeprefix(f"{key}: ")) from None
    except CaseError as e:
        problems = "; ".join(f"{p.path}: {p.message}" if p.path else p.message for p in e.problems)
        raise SweepError(key, f"the value {show(value)} makes the case invalid: {problems}") from None


def _hashable(value: object) -> object:
    return value if isinstance(value, (str, int, float, bool)) else repr(value)


def _extremes(values: tuple[object, ...]) -> list[object]:
    """The smallest and largest drawn values (the others lie between them)."""
    order = sorted(values, key=lambda v: to_si(v, "1") if not isinstance(v, str) else float(v.split()[0]))
    return [order[0], order[-1]]


def _si(value: object, unit: str | None) -> object:
    if unit is None or isinstance(value, bool) or not isinstance(value, (int, float, str)):
        return value
    if isinstance(value, int) and unit == "1":
        return value
    try:
        return to_si(value, unit)
    except ValueError:
        return value
