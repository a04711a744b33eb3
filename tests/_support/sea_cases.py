"""The case the sea-state tests share: one cable from the tow point to a point body, towed in a sea state
(or in still water), as case-file text. Each test gives the numbers it needs; the lines come out in the
usual order and spelling (``speed = "5 kn"``, ``links = 10``), so tests may still edit the text."""

from __future__ import annotations

import json

Table = dict[str, object]


def towed_case(
    *,
    title: str,
    duration: str,
    output_interval: str,
    speed: str,
    cable: Table,
    length: str,
    links: int,
    body: Table,
    heading: str | list | None = None,
    tow_point: list[str] | None = None,
    water_depth: str | None = None,
    waves: Table | None = None,
    cable_type: str = "armored",
) -> str:
    """The TOML text of a towed point body ``fish`` on one cable ``main`` of ``links`` links of type
    ``cable_type`` (its keys: ``cable``), ``length`` long, in a sea state of the ``waves`` keys (none: still
    water). Values are written as TOML (strings quoted: give quantities with their units)."""
    ship = {"speed": speed, "heading": heading, "tow_point": tow_point}
    tables = [
        ("simulation", {"duration": duration, "output_interval": output_interval}),
        ("environment", {"water_depth": water_depth}),
        ("ship", ship),
        ("waves", waves or {}),
        (f"cable_types.{cable_type}", cable),
    ]
    lines = [f"title = {_toml(title)}"]
    for name, keys in tables:
        keys = {k: v for k, v in keys.items() if v is not None}
        if keys:
            lines += [f"[{name}]", *(f"{k} = {_toml(v)}" for k, v in keys.items())]
    lines += [
        "[[cables]]",
        'name = "main"',
        f"sections = [{{ type = {_toml(cable_type)}, length = {_toml(length)}, links = {links} }}]",
        'to = "fish"',
        "[bodies.fish]",
        'kind = "point"',
        *(f"{k} = {_toml(v)}" for k, v in body.items()),
    ]
    return "\n".join(lines) + "\n"


def _toml(value: object) -> str:
    """A string, number or list of them as TOML (JSON's spelling of these is TOML's)."""
    return json.dumps(value, ensure_ascii=False)
