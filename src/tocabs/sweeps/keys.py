"""Key paths of a case file (``ship.speed``, ``cables[0].sections[0].length``, ``cables.main.length``):
parsing, setting a value in the parsed TOML tables, and the SI unit of the key.

Paths are spelt as the case errors spell them. A cable may also be named, ``cables.main`` for the
element of ``[[cables]]`` whose ``name`` is ``main``. One derived key: ``cables.NAME.length`` (or
``cables[i].length``), the scope, sets the cable's total length by scaling its sections at a fixed link
length (see :func:`set_scope`).
"""

from __future__ import annotations

import re
import types
import typing
from collections.abc import Mapping
from typing import Any

from pydantic import BaseModel

from tocabs.case.schema import CaseModel
from tocabs.case.units import Unit, to_si

_TOKEN = re.compile(r"\.?([A-Za-z_][A-Za-z0-9_-]*)|\[(\d+)\]")
SCOPE = "length"  # the derived key of a cable: its total length


class KeyPathError(ValueError):
    """A key path that does not name a single value of the case; ``path`` is the key as given."""

    def __init__(self, path: str, message: str) -> None:
        self.path = path
        super().__init__(f"{path}: {message}")


def parse_path(path: str) -> tuple[str | int, ...]:
    """ "cables[0].sections[1].length" -> ("cables", 0, "sections", 1, "length")."""
    tokens: list[str | int] = []
    pos = 0
    while pos < len(path):
        m = _TOKEN.match(path, pos)
        if m is None or (pos == 0 and path.startswith(".")):
            raise KeyPathError(
                path, "not a key path (names joined by '.', list items as [i], e.g. cables[0].sections[0].length)"
            )
        tokens.append(m[1] if m[1] is not None else int(m[2]))
        pos = m.end()
    if not tokens or not isinstance(tokens[0], str):
        raise KeyPathError(path, "not a key path (it must start with a table name, e.g. ship.speed)")
    return tuple(tokens)


def resolve(doc: Mapping[str, Any], path: str) -> tuple[tuple[str | int, ...], bool]:
    """The tokens of ``path`` with named cables replaced by their index, and whether it is the scope
    key ``cables[i].length``; raises :class:`KeyPathError` for a cable name the case lacks."""
    tokens = list(parse_path(path))
    if tokens[0] == "cables" and len(tokens) > 1 and isinstance(tokens[1], str):
        names = [c.get("name") for c in doc.get("cables", []) if isinstance(c, dict)]
        if tokens[1] not in names:
            raise KeyPathError(
                path, f"no cable named {tokens[1]!r} (the cables are {', '.join(map(str, names)) or 'none'})"
            )
        tokens[1] = names.index(tokens[1])
    scope = len(tokens) == 3 and tokens[0] == "cables" and tokens[2] == SCOPE
    return tuple(tokens), scope


def set_value(doc: dict[str, Any], path: str, value: object) -> None:
    """Set the value at ``path`` in the parsed tables ``doc`` (in place); missing tables are created.

    Raises :class:`KeyPathError` where the path runs through a value that is not a table or list, past the
    end of a list, or ends at a table."""
    tokens, scope = resolve(doc, path)
    if scope:
        set_scope(_container(doc, path, tokens[:2]), path, value)
        return
    parent = _container(doc, path, tokens[:-1])
    last = tokens[-1]
    if isinstance(parent, list):
        if not isinstance(last, int) or last >= len(parent):
            raise KeyPathError(path, f"the list has {len(parent)} item(s)")
    elif isinstance(last, int):
        raise KeyPathError(path, "not a list")
    elif isinstance(parent.get(last), dict):
        raise KeyPathError(path, "a table, not a single value: name one of its keys")
    parent[last] = value


def _container(doc: dict[str, Any], path: str, tokens: tuple[str | int, ...]) -> Any:
    here: Any = doc
    for k, t in enumerate(tokens):
        where = _spell(tokens[: k + 1])
        if isinstance(t, int):
            if not isinstance(here, list):
                raise KeyPathError(path, f"{where}: not a list")
            if t >= len(here):
                raise KeyPathError(path, f"{_spell(tokens[:k])} has {len(here)} item(s)")
            here = here[t]
        else:
            if not isinstance(here, dict):
                raise KeyPathError(path, f"{_spell(tokens[:k])} is a single value, not a table")
            here = here.setdefault(t, {})
    if not isinstance(here, (dict, list)):
        raise KeyPathError(path, f"{_spell(tokens)} is a single value, not a table")
    return here


def _spell(tokens: tuple[str | int, ...]) -> str:
    return "".join(f"[{t}]" if isinstance(t, int) else (f".{t}" if i else t) for i, t in enumerate(tokens))


def set_scope(cable: dict[str, Any], path: str, value: object) -> None:
    """Give ``cable`` (a ``[[cables]]`` table) the total length ``value`` (m, or a string with a unit).

    Every section is scaled by (new total / old total), so their proportions stay; each section's
    link count becomes the nearest integer (at least 1) to its new length over its old link length,
    so links keep (close to) their length and their count scales with the scope. A single section
    gets exactly the length asked for. Lengths are written as plain numbers in m.
    """
    try:
        total = to_si(value, "m")
    except ValueError as e:
        raise KeyPathError(
            path, f'got {value!r}, expected a length (a number in m or a string such as "500 m"): {e}'
        ) from None
    if not total > 0:
        raise KeyPathError(path, f"got {value!r}, expected a length > 0")
    sections = cable.get("sections")
    if not isinstance(sections, list) or not sections:
        raise KeyPathError(path, "the cable has no sections to scale")
    try:
        old = [to_si(s["length"], "m") for s in sections]
        links = [s["links"] for s in sections]
    except (KeyError, TypeError, ValueError) as e:
        raise KeyPathError(
            path, f"the cable's sections must have valid lengths and link counts to be scaled ({e})"
        ) from None
    whole = sum(old)
    for s, length, count in zip(sections, old, links, strict=True):
        new = total if len(sections) == 1 else length * total / whole
        s["length"] = new
        s["links"] = max(1, round(new / (length / count)))


def unit_of(case: CaseModel, path: str, doc: Mapping[str, Any]) -> str | None:
    """The SI unit (a key of tocabs.case.units.DIMENSIONS, "1" for plain numbers) of the value at
    ``path`` in the validated ``case``; None for keys that are not quantities (names, flags)."""
    tokens, scope = resolve(doc, path)
    if scope:
        return "m"
    here: Any = case
    annotation: Any = None
    meta: list[Any] = []
    for t in tokens:
        if isinstance(here, BaseModel):
            named = {(f.alias or n): (n, f) for n, f in type(here).model_fields.items()}
            if not isinstance(t, str) or t not in named:
                return None
            name, info = named[t]
            annotation, meta = info.annotation, list(info.metadata)
            here = getattr(here, name)
        else:
            annotation, meta = _item(annotation, t), []
            try:
                here = here[t]
            except (KeyError, IndexError, TypeError):
                here = None
    if isinstance(tokens[-1], str) and isinstance(here, list) and here and isinstance(here[0], tuple):
        annotation, meta = _item(_item(annotation, 0), 1), []  # a schedule set to one value: its value's unit
    return _unit(annotation, meta)


def _strip(annotation: Any) -> tuple[Any, list[Any]]:
    """(inner type, metadata) of an Annotated type, with Optional unwrapped."""
    meta: list[Any] = []
    while True:
        if typing.get_origin(annotation) is typing.Annotated:
            meta += list(annotation.__metadata__)
            annotation = typing.get_args(annotation)[0]
            continue
        args = [a for a in typing.get_args(annotation) if a is not type(None)]
        if typing.get_origin(annotation) in (typing.Union, types.UnionType) and len(args) == 1:
            annotation = args[0]
            continue
        return annotation, meta


def _item(annotation: Any, index: object) -> Any:
    """The type of item ``index`` of a list, tuple or dict type (None if it is none of them)."""
    inner, _ = _strip(annotation)
    args = typing.get_args(inner)
    origin = typing.get_origin(inner)
    if origin is tuple and args:
        if len(args) == 2 and args[1] is Ellipsis:
            return args[0]
        return args[index] if isinstance(index, int) and index < len(args) else None
    if origin in (list, dict) and args:
        return args[-1]
    return None


def _unit(annotation: Any, meta: list[Any]) -> str | None:
    inner, more = _strip(annotation)
    unit = next((m for m in meta + more if isinstance(m, Unit)), None)
    if unit is not None:
        return str(unit)
    return "1" if inner in (int, float) else None
