"""Entry points: a TOML case file (path, text or parsed tables) -> validated :class:`tocabs.model.System`,
and the controllers its ``[[controllers]]`` tables describe."""

from __future__ import annotations

import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from tocabs.case.checks import warn_doubtful, warn_sea
from tocabs.case.convert import check_controllers, to_controllers, to_system
from tocabs.case.errors import CaseError, from_validation_error
from tocabs.case.schema import CaseModel
from tocabs.control import Controller
from tocabs.model import System

if sys.version_info >= (3, 11):
    import tomllib
else:
    import tomli as tomllib


def load_case(path: str | Path) -> System:
    """Read, validate and convert the case file at ``path``; raises :class:`CaseError` for a bad case.

    The case's ``[[controllers]]`` are checked too; :func:`load_controllers` builds them."""
    return load_case_text(_read(Path(path)), source=str(path))


def load_controllers(case: str | Path | Mapping[str, Any], source: str | None = None) -> list[Controller]:
    """The controllers (tocabs.control autopilots) of a case's ``[[controllers]]`` tables, for
    ``tocabs.simulate(system, controllers=...)``; an empty list for a case without any.

    ``case`` is the path of a case file, its TOML text (a str with a line break: every case has
    several lines) or its parsed tables (:func:`read_tables`). The whole case is validated as
    :func:`load_case` does (without logging its warnings again); raises :class:`CaseError` for a bad
    case. ``source`` names the case in messages.
    """
    if isinstance(case, Mapping):
        data, source = case, source or "case"
    elif isinstance(case, Path) or "\n" not in case:
        source = source or str(case)
        data = read_tables(_read(Path(case)), source)
    else:
        source = source or "case"
        data = read_tables(case, source)
    model = _validate(data, source)
    to_system(model, source)
    return to_controllers(model, source)


def _read(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8")
    except UnicodeDecodeError as e:
        raise CaseError.single("", f"not UTF-8 text ({e.reason} at byte {e.start})", str(path)) from None


def load_case_text(text: str, source: str = "case") -> System:
    """Validate and convert a case given as TOML text; ``source`` names it in error messages."""
    return load_case_data(read_tables(text, source), source)


def read_tables(text: str, source: str = "case") -> dict[str, Any]:
    """Parse TOML text into nested tables; a syntax error becomes a :class:`CaseError` with its line."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise CaseError.single("", f"not valid TOML: {e}", source) from None


def load_case_data(
    data: Mapping[str, Any], source: str = "case", settings: Mapping[str, float] | None = None
) -> System:
    """Validate and convert a case given as parsed TOML tables (nested dicts and lists). ``settings``
    (e.g. ``{"duration": 60.0}``, numbers in SI units) replace the case's [simulation] values before
    every check (a pay-out's reeling over the duration: :func:`with_simulation`) and warning about doubtful
    values (the output count), except that a schedule is said never reached only past the longer of the
    case's duration and the one given (one that goes on past a shorter run given on the command line is
    what its user asked for; one within a longer run is reached)."""
    case = _validate(data, source)
    run = _validate(with_simulation(data, settings), source) if settings else case
    system = to_system(run, source)
    check_controllers(run, source)
    warn_doubtful(run, data, max(case.simulation.duration, run.simulation.duration))
    warn_sea(system)
    return system


def with_simulation(data: Mapping[str, Any], settings: Mapping[str, float] | None) -> Mapping[str, Any]:
    """The tables ``data`` with ``settings`` in place of their [simulation] values (``data`` itself if none,
    or if its [simulation] is not a table: the case's own error then)."""
    simulation = data.get("simulation", {})
    if not settings or not isinstance(simulation, Mapping):
        return data
    return {**data, "simulation": {**simulation, **settings}}


def _validate(data: Mapping[str, Any], source: str) -> CaseModel:
    try:
        return CaseModel.model_validate(data)
    except ValidationError as e:
        raise from_validation_error(e, CaseModel, source) from None
