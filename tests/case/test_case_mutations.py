"""Property: a mutated valid case either loads or raises CaseError naming a key path, never anything else.

Mutations of the towed-body example: a value replaced by a wrong type, a wrong unit, a negative
number or zero; a key deleted; a misspelt key added to a table.
"""

from __future__ import annotations

import copy
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tocabs.case import CaseError, load_case_data, read_tables

BASE = read_tables((Path(__file__).parents[2] / "examples" / "towed_body.toml").read_text())
WRONG = ["abc", True, [], {}, [1, 2], -1.0, -7, 0, 0.0, 1e308, "5 kg", "-3 m", "12 furlongs/fortnight", "3 m/", ""]


def _paths(node: object, prefix: tuple = ()) -> list[tuple]:
    """Every key path into the nested tables and lists."""
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else []
    out = []
    for key, child in items:
        out.append((*prefix, key))
        out += _paths(child, (*prefix, key))
    return out


PATHS = _paths(BASE)


def _lookup(data: object, path: tuple) -> object:
    for key in path:
        data = data[key]
    return data


TABLES = [()] + [p for p in PATHS if isinstance(_lookup(BASE, p), dict)]


@st.composite
def mutated(draw: st.DrawFn) -> dict:
    data = copy.deepcopy(BASE)
    kind = draw(st.sampled_from(["replace", "delete", "misspell"]))
    if kind == "misspell":
        table = _lookup(data, draw(st.sampled_from(TABLES)))
        key = draw(st.sampled_from(sorted(table))) if table else "key"
        table[key + draw(st.sampled_from(["s", "_", "x"]))] = table.get(key, 1)
        return data
    path = draw(st.sampled_from(PATHS))
    parent = _lookup(data, path[:-1])
    if kind == "delete":
        del parent[path[-1]]
    else:
        parent[path[-1]] = draw(st.sampled_from(WRONG))
    return data


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_mutated_case_loads_or_names_a_key(data: dict) -> None:
    try:
        load_case_data(data)
    except CaseError as err:
        assert err.problems and all(p.path for p in err.problems)
        assert err.path in str(err) and "\n" not in str(err)


def test_every_misspelt_key_is_refused() -> None:
    named = {("cable_types",), ("bodies",)}  # tables of names: a new name is a new entry, not a typo
    for table_path in set(TABLES) - named:
        for key in sorted(_lookup(BASE, table_path)):
            data = copy.deepcopy(BASE)
            table = _lookup(data, table_path)
            table[key + "x"] = table[key]
            try:
                load_case_data(data)
            except CaseError as err:
                assert any(p.path.endswith(key + "x") and "unknown key" in p.message for p in err.problems)
            else:
                raise AssertionError(f"misspelt {key}x in {table_path} was accepted")
