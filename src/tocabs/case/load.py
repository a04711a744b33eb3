"""Entry points: a TOML case file (path, text or parsed tables) -> validated :class:`tocabs.model.System`."""

from __future__ import annotations

import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from tocabs.case.checks import warn_doubtful
from tocabs.case.convert import to_system
from tocabs.case.errors import CaseError, from_validation_error
from tocabs.case.schema import CaseModel
from tocabs.model import System

if sys.version_info >= (3, 11):
    import tomllib
else:
    import tomli as tomllib


def load_case(path: str | Path) -> System:
    """Read, validate and convert the case file at ``path``; raises :class:`CaseError` for a bad case."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as e:
        raise CaseError.single("", f"not UTF-8 text ({e.reason} at byte {e.start})", str(path)) from None
    return load_case_text(text, source=str(path))


def load_case_text(text: str, source: str = "case") -> System:
    """Validate and convert a case given as TOML text; ``source`` names it in error messages."""
    return load_case_data(read_tables(text, source), source)


def read_tables(text: str, source: str = "case") -> dict[str, Any]:
    """Parse TOML text into nested tables; a syntax error becomes a :class:`CaseError` with its line."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise CaseError.single("", f"not valid TOML: {e}", source) from None


def load_case_data(data: Mapping[str, Any], source: str = "case") -> System:
    """Validate and convert a case given as parsed TOML tables (nested dicts and lists)."""
    try:
        case = CaseModel.model_validate(data)
    except ValidationError as e:
        raise from_validation_error(e, CaseModel, source) from None
    system = to_system(case, source)
    warn_doubtful(case, data)
    return system
