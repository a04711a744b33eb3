"""The one error type for bad case files, and its translation from pydantic, pint and TOML errors."""

from __future__ import annotations

import difflib
import json
import typing
from typing import NamedTuple

from pydantic import BaseModel, ValidationError

MAX_SHOWN = 6  # problems listed in one message


class Problem(NamedTuple):
    """One thing wrong with a case: the key path (e.g. ``cable_types.armored.diameter``) and what is wrong."""

    path: str
    message: str


class CaseError(ValueError):
    """An invalid case file. ``str(error)`` is one paragraph naming each key path, the value received and
    what is expected; ``problems`` lists them and ``path`` is the first key path."""

    def __init__(self, problems: list[Problem], source: str = "case") -> None:
        self.problems = problems
        self.source = source
        self.path = problems[0].path
        parts = [f"{p.path}: {p.message}" if p.path else p.message for p in problems[:MAX_SHOWN]]
        if len(problems) > MAX_SHOWN:
            parts.append(f"and {len(problems) - MAX_SHOWN} more")
        head = f"{source}: " if len(problems) == 1 else f"{source}: {len(problems)} problems: "
        super().__init__((head + "; ".join(parts) + ".").replace("\n", " "))

    @classmethod
    def single(cls, path: str, message: str, source: str = "case") -> CaseError:
        return cls([Problem(path, message)], source)


def show(value: object) -> str:
    """A case value as it would be written in TOML, shortened."""
    text = json.dumps(value, default=str, ensure_ascii=False)
    return text if len(text) <= 60 else text[:57] + "..."


def key_path(loc: tuple[int | str, ...]) -> str:
    """("cables", 0, "sections", 1, "length") -> "cables[0].sections[1].length"."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif part != "[key]":  # pydantic's marker for a bad dict key: the path already ends with the key
            out += f".{part}" if out else part
    return out


_EXPECTED = {
    "int_type": "an integer",
    "int_from_float": "an integer",
    "float_type": "a number",
    "string_type": "a string",
    "bool_type": "true or false",
    "dict_type": "a table",
    "model_type": "a table",
    "list_type": "a list",
    "tuple_type": "a list",
    "string_pattern_mismatch": "a name of letters, digits, '_' and '-', starting with a letter",
    "greater_than": "a number > {gt}",
    "greater_than_equal": "at least {ge}",
    "literal_error": "one of {expected}",
    "too_short": "at least {min_length} item(s)",
    "too_long": "at most {max_length} item(s)",
}


def from_validation_error(err: ValidationError, model: type[BaseModel], source: str) -> CaseError:
    """Translate pydantic's errors into one :class:`CaseError`, suggesting spellings for unknown keys."""
    problems = []
    for e in err.errors(include_url=False):
        loc, kind = e["loc"], e["type"]
        if kind == "missing":
            message = "missing (this list is too short)" if isinstance(loc[-1], int) else "missing (a required key)"
        elif kind == "extra_forbidden":
            message = "unknown key" + _suggestion(model, loc)
        else:
            template = _EXPECTED.get(kind)
            expected = template.format(**e.get("ctx", {})) if template else e["msg"].removeprefix("Input should be ")
            if kind == "literal_error":
                expected = expected.replace("'", '"')  # TOML spelling
            message = f"got {show(e['input'])}, expected {expected}"
        problems.append(Problem(key_path(loc), message))
    return CaseError(problems, source)


def _suggestion(model: type[BaseModel], loc: tuple[int | str, ...]) -> str:
    allowed = _keys_at(model, loc[:-1])
    if not allowed:
        return ""
    close = difflib.get_close_matches(str(loc[-1]), allowed, n=1)
    hint = f' (did you mean "{close[0]}"?)' if close else ""
    return f"{hint}; the keys here are {', '.join(allowed)}"


def _keys_at(model: type[BaseModel], loc: tuple[int | str, ...]) -> list[str]:
    """The keys allowed in the table at ``loc`` (a list index or a table name between fields is skipped)."""
    current: type[BaseModel] | None = model
    skip = 0
    for part in loc:
        if skip:
            skip -= 1
            continue
        fields = {f.alias or n: f for n, f in current.model_fields.items()}
        if part not in fields:
            return []
        current, skip = _inner_model(fields[part].annotation)
        if current is None:
            return []
    return [f.alias or n for n, f in current.model_fields.items()]


def _inner_model(annotation: object, depth: int = 0) -> tuple[type[BaseModel] | None, int]:
    """The model inside a field annotation and how many list/dict levels wrap it."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation, depth
    origin = typing.get_origin(annotation)
    inner = depth + 1 if origin in (list, dict) else depth
    for arg in typing.get_args(annotation):
        found, d = _inner_model(arg, inner)
        if found is not None:
            return found, d
    return None, 0
