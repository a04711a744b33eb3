"""The one error type for bad case files, and its translation from pydantic, pint and TOML errors."""

from __future__ import annotations

import difflib
import json
import typing
from typing import NamedTuple

from pydantic import BaseModel, ValidationError

from tocabs.model.errors import key_path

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


def pydantic_key_path(loc: tuple[int | str, ...]) -> str:
    """pydantic's error location as a key path, without its "[key]" marker of a bad table key (the path
    already ends with the key): ("cables", 0, "sections", 1, "length") -> "cables[0].sections[1].length"."""
    return key_path(tuple(part for part in loc if part != "[key]"))


_EXPECTED = {
    "int_type": "an integer",
    "int_from_float": "an integer",
    "float_type": "a number",
    "string_type": "a string",
    "bool_type": "true or false",
    "dict_type": "a table",
    "model_type": "a table",
    "model_attributes_type": "a table",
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
        loc, kind = _walk(model, e["loc"])[0], e["type"]
        if kind == "missing":
            message = "missing (this list is too short)" if isinstance(loc[-1], int) else "missing (a required key)"
        elif kind == "extra_forbidden":
            message = "unknown key" + _suggestion(model, e["loc"])
        elif kind in ("union_tag_invalid", "union_tag_not_found"):  # the `kind` of a table picks no model
            ctx = e["ctx"]
            loc = (*loc, ctx["discriminator"].strip("'"))
            tags = ctx.get("expected_tags", "").replace("'", '"')
            message = f"got {show(ctx['tag'])}, expected one of {tags}" if "tag" in ctx else "missing (a required key)"
        else:
            template = _EXPECTED.get(kind)
            expected = template.format(**e.get("ctx", {})) if template else e["msg"].removeprefix("Input should be ")
            if kind == "literal_error":
                expected = expected.replace("'", '"')  # TOML spelling
            message = f"got {show(e['input'])}, expected {expected}"
        problems.append(Problem(pydantic_key_path(loc), message))
    return CaseError(problems, source)


def _suggestion(model: type[BaseModel], loc: tuple[int | str, ...]) -> str:
    """Nearest spelling and the keys allowed, for the unknown key at pydantic's ``loc``."""
    table = _walk(model, loc[:-1])[1]
    allowed = [f.alias or n for n, f in table.model_fields.items()] if table is not None else []
    if not allowed:
        return ""
    close = difflib.get_close_matches(str(loc[-1]), allowed, n=1)
    hint = f' (did you mean "{close[0]}"?)' if close else ""
    return f"{hint}; the keys here are {', '.join(allowed)}"


def _walk(model: type[BaseModel], loc: tuple[int | str, ...]) -> tuple[tuple[int | str, ...], type[BaseModel] | None]:
    """Follow pydantic's error location through the models: (the key path, the model of the table it ends in).

    List indices and table names between fields are kept; the tag pydantic inserts after a tagged
    union (``("bodies", "fish", "rigid", "mass")``) picks the member model and is dropped.
    """
    path: list[int | str] = []
    current: type[BaseModel] | None = model
    i = 0
    while i < len(loc):
        part = loc[i]
        path.append(part)
        i += 1
        fields = {f.alias or n: f for n, f in current.model_fields.items()} if current is not None else {}
        if part not in fields:
            current = None
            continue
        members, depth = _inner_models(fields[part].annotation)
        path += loc[i : i + depth]
        i += depth
        current = members[0] if len(members) == 1 else None
        if len(members) > 1 and i < len(loc):
            current = next((m for m in members if loc[i] in _tags(m)), None)
            i += current is not None
    return tuple(path), current


def _tags(model: type[BaseModel]) -> set[object]:
    """The values of the single-valued Literal fields of a model (a tagged-union member's tag)."""
    return {
        typing.get_args(f.annotation)[0]
        for f in model.model_fields.values()
        if typing.get_origin(f.annotation) is typing.Literal and len(typing.get_args(f.annotation)) == 1
    }


def _inner_models(annotation: object, depth: int = 0) -> tuple[list[type[BaseModel]], int]:
    """The models inside a field annotation (several for a union) and how many list/dict levels wrap them."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation], depth
    origin = typing.get_origin(annotation)
    inner = depth + 1 if origin in (list, dict) else depth
    found: list[type[BaseModel]] = []
    level = 0
    for arg in typing.get_args(annotation):
        models, d = _inner_models(arg, inner)
        if models:
            found += models
            level = d
    return found, level
