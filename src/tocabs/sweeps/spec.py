"""A sweep description: which keys of a case take which values, as dimensions of a grid of points.

Values of a key (on the command line, ``--set KEY=VALUES``, or in a mapping):
- a list, ``2,5,8kn`` or ``2 kn, 5 kn, 8 kn`` (items without a unit take the last item's unit), or a
  list of case values (numbers, strings with units) from Python or a ``[sweep]`` table;
- a range ``START:STOP:COUNT[UNIT]``, ``500:2000:4 m``: COUNT values evenly spaced from START to STOP,
  both included (integers where START and STOP are integers and every value is a whole number); a
  COUNT of 1 needs START = STOP (one value cannot span a range: refused);
- names or flags (``dopri5,rk4``, ``true,false``) for keys that are not quantities.
Keys zipped together share one dimension (their lists must be equally long), named by the first key.
Monte Carlo draws: ``KEY=uniform(LOW,HIGH)UNIT``, ``normal(MEAN,SD)UNIT``, ``integers(LOW,HIGH)`` (both
included) or ``seeds`` (integers in [0, 2^31)), each drawn ``draws`` times from numpy's default
generator seeded with ``seed``, along one dimension ``draw``.
Each value is handed to the case exactly as a case file would hold it (a number, or "NUMBER UNIT" with
the number written by Python's repr, so it converts to the same float as in a single case file).
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

DRAW = "draw"  # the dimension of Monte Carlo draws
_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_ITEM = re.compile(rf"\s*(?P<number>{_NUMBER})\s*(?P<unit>[^\d\s:,+-][^:,]*?)?\s*")
_RANGE = re.compile(
    rf"\s*(?P<start>{_NUMBER})\s*:\s*(?P<stop>{_NUMBER})\s*:\s*(?P<count>\d+)\s*(?P<unit>[^\d\s].*?)?\s*"
)
_DRAW = re.compile(
    rf"\s*(?P<kind>uniform|normal|integers)\s*\(\s*(?P<a>{_NUMBER})\s*,\s*(?P<b>{_NUMBER})\s*\)\s*(?P<unit>\S.*?)?\s*"
)


class SweepError(ValueError):
    """A bad sweep description; ``path`` is the key path concerned (or the option name)."""

    def __init__(self, path: str, message: str) -> None:
        self.path = path
        super().__init__(f"{path}: {message}")


@dataclass(frozen=True)
class Dimension:
    """One dimension of a sweep: its name, the keys it sets and, per key, the case values along it."""

    name: str
    keys: tuple[str, ...]
    values: tuple[tuple[object, ...], ...]

    @property
    def size(self) -> int:
        return len(self.values[0])


@dataclass(frozen=True)
class Sweep:
    """A grid of points: the product of its dimensions (C order: the last dimension varies fastest)."""

    dimensions: tuple[Dimension, ...]
    draws: int = 0
    seed: int = 0

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(d.size for d in self.dimensions)

    @property
    def size(self) -> int:
        return int(np.prod(self.shape, dtype=np.int64))

    def assignment(self, index: int) -> list[tuple[str, object]]:
        """The (key, case value) pairs of point ``index`` (flat, C order), in the order given."""
        where = np.unravel_index(index, self.shape) if self.dimensions else ()
        return [
            (k, d.values[j][int(i)]) for d, i in zip(self.dimensions, where, strict=True) for j, k in enumerate(d.keys)
        ]

    def describe(self) -> dict[str, object]:
        """The description as plain data (JSON): dimensions with their keys and values."""
        return {
            "dimensions": [
                {"name": d.name, "keys": list(d.keys), "values": [list(v) for v in d.values]} for d in self.dimensions
            ],
            "draws": self.draws,
            "seed": self.seed,
        }


def make_sweep(
    sets: Mapping[str, object],
    *,
    zips: Sequence[Sequence[str]] = (),
    draws: Mapping[str, str] | None = None,
    count: int = 0,
    seed: int = 0,
) -> Sweep:
    """Build a :class:`Sweep`. ``sets``: key path -> values (a string as in the module docstring, or a
    list of case values); ``zips``: groups of keys of ``sets`` that share a dimension; ``draws``: key
    path -> distribution, drawn ``count`` times with generator seed ``seed``. Raises :class:`SweepError`."""
    values = {key: _values(key, v) for key, v in sets.items()}
    grouped: dict[str, tuple[str, ...]] = {}
    for group in zips:
        group = tuple(group)
        for key in group:
            if key not in values:
                raise SweepError(
                    key, f"zipped, but not swept (zip keys that have values: {', '.join(values) or 'none'})"
                )
            if key in grouped:
                raise SweepError(key, "in two zipped groups")
            grouped[key] = group
        sizes = {key: len(values[key]) for key in group}
        if len(set(sizes.values())) > 1:
            listed = ", ".join(f"{k} has {n}" for k, n in sizes.items())
            raise SweepError(group[0], f"zipped keys need as many values each ({listed})")
    dims: list[Dimension] = []
    for key in values:
        group = grouped.get(key, (key,))
        if group[0] == key:
            dims.append(Dimension(key, group, tuple(tuple(values[k]) for k in group)))
    draws = dict(draws or {})
    if draws:
        if count < 1:
            raise SweepError("draws", f"got {count}, expected the number of Monte Carlo draws (an integer >= 1)")
        rng = np.random.default_rng(seed)
        drawn = []
        for key, text in draws.items():
            if key in values:
                raise SweepError(key, "both swept and drawn")
            drawn.append(_draw(key, text, count, rng))
        dims.append(Dimension(DRAW, tuple(draws), tuple(drawn)))
    return Sweep(tuple(dims), count if draws else 0, seed)


@dataclass(frozen=True)
class Table:
    """The ``[sweep]`` table of a case: what :func:`make_sweep` takes (key paths flattened)."""

    sets: dict[str, object]
    zips: list[list[str]]
    draws: dict[str, str]
    count: int
    seed: int


def read_table(case: Mapping[str, object]) -> Table:
    """The ``[sweep]`` table of parsed case tables (validated by the case schema); empty if there is none.
    Nested tables stand for dotted key paths: ``[sweep.set.ship] speed = ...`` is ``"ship.speed"``."""
    table = case.get("sweep") or {}
    if not isinstance(table, Mapping):
        return Table({}, [], {}, 0, 0)
    return Table(
        _flatten(table.get("set", {})),
        [list(g) for g in table.get("zip", [])],
        {k: str(v) for k, v in _flatten(table.get("draw", {})).items()},
        int(table.get("draws", 0)),
        int(table.get("seed", 0)),
    )


def _flatten(tables: object, prefix: str = "") -> dict[str, object]:
    out: dict[str, object] = {}
    for key, value in tables.items() if isinstance(tables, Mapping) else []:
        path = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(value, Mapping):
            out.update(_flatten(value, path))
        else:
            out[path] = value
    return out


def _values(key: str, given: object) -> tuple[object, ...]:
    if isinstance(given, str):
        out = parse_values(key, given)
    elif isinstance(given, (list, tuple, np.ndarray)):
        out = tuple(v.item() if isinstance(v, np.generic) else v for v in given)
    else:
        out = (given,)
    if not out:
        raise SweepError(key, "no values")
    return out


def parse_values(key: str, text: str) -> tuple[object, ...]:
    """The case values a VALUES string stands for (a list or a range, module docstring)."""
    m = _RANGE.fullmatch(text)
    if m is not None:
        count = int(m["count"])
        if count < 1:
            raise SweepError(key, f"got {text!r}: a range START:STOP:COUNT needs COUNT >= 1")
        start, stop = m["start"], m["stop"]
        if count == 1 and float(start) != float(stop):
            raise SweepError(key, f"got {text!r}: one value cannot span {start} to {stop}; give COUNT >= 2, "
                             f"or the single value {start}{' ' + m['unit'] if m['unit'] else ''}")  # fmt: skip
        grid = np.linspace(float(start), float(stop), count) if count > 1 else np.array([float(start)])
        integers = _is_int(start) and _is_int(stop) and bool(np.all(grid == np.round(grid)))
        numbers = [int(v) if integers else float(v) for v in grid]
        return tuple(_with_unit(v, m["unit"]) for v in numbers)
    if ":" in text:
        raise SweepError(key, f'got {text!r}, expected a range START:STOP:COUNT[UNIT], e.g. "500:2000:4 m"')
    items = [s.strip() for s in text.split(",")]
    if any(not s for s in items):
        raise SweepError(key, f"got {text!r}: an empty item in the list (values are separated by single commas)")
    parsed = [_ITEM.fullmatch(s) for s in items]
    if all(p is not None for p in parsed):
        last_unit = parsed[-1]["unit"]
        return tuple(_with_unit(_number(p["number"]), p["unit"] or last_unit) for p in parsed)
    if any(p is not None for p in parsed):
        raise SweepError(key, f"got {text!r}: mixes numbers and words (give numbers with units, or names)")
    return tuple({"true": True, "false": False}.get(s, s) for s in items)


def _draw(key: str, text: str, count: int, rng: np.random.Generator) -> tuple[object, ...]:
    if text.strip() == "seeds":
        return tuple(int(v) for v in rng.integers(0, 2**31, count))
    m = _DRAW.fullmatch(text)
    if m is None:
        raise SweepError(
            key,
            f'got {text!r}, expected a distribution: "uniform(LOW,HIGH)UNIT", "normal(MEAN,SD)UNIT", '
            '"integers(LOW,HIGH)" or "seeds"',
        )
    a, b = float(m["a"]), float(m["b"])
    if m["kind"] == "integers":
        if not (_is_int(m["a"]) and _is_int(m["b"])) or b < a or m["unit"]:
            raise SweepError(key, f"got {text!r}: integers(LOW,HIGH) needs whole numbers LOW <= HIGH and no unit")
        return tuple(int(v) for v in rng.integers(int(a), int(b) + 1, count))
    if m["kind"] == "uniform":
        if not b > a:
            raise SweepError(key, f"got {text!r}: uniform(LOW,HIGH) needs LOW < HIGH")
        drawn = rng.uniform(a, b, count)
    else:
        if not b > 0:
            raise SweepError(key, f"got {text!r}: normal(MEAN,SD) needs SD > 0")
        drawn = rng.normal(a, b, count)
    return tuple(_with_unit(float(v), m["unit"]) for v in drawn)


def _is_int(text: str) -> bool:
    return re.fullmatch(r"[+-]?\d+", text) is not None


def _number(text: str) -> int | float:
    return int(text) if _is_int(text) else float(text)


def _with_unit(value: int | float, unit: str | None) -> object:
    """A case value: the number itself, or "NUMBER UNIT" (repr: the string converts back to the same float)."""
    return value if not unit else f"{value!r} {unit.strip()}"
