"""MoorDyn v2 input files -> tocabs case text (``tocabs import-moordyn``).

What maps (MoorDyn's global frame has z up with the surface at z = 0; tocabs' M has z down, so
(x, y, z)_tocabs = (x, -y, -z)_MoorDyn, and MoorDyn has no moving ship: speed 0, heading 0):

- LINE TYPES: Diam -> diameter, Mass/m -> mass_per_length, Cd -> normal_drag (both on d*l), CdAx ->
  tangential_drag (both on pi*d*l), Ca -> normal_added_mass, CaAx -> tangential_added_mass (both on
  rho pi d^2 / 4). The columns are found by the header row's names (v2 names, or v1's Cdn, Cdt, Can,
  Cat), in v2 order when there is none.
- POINTS: the one Fixed or Coupled (Vessel) point that holds the tree is the tow point; a Free point
  with mass is a point body (Mass, Volume, CdA -> drag_area, Ca -> added_mass_coefficient); a Free
  point without mass or volume at the end of one line is a free end; a Free point joining lines is a
  branch point (the lines below it start at "<line>@<its length>").
- LINES: UnstrLen -> one section of NumSegs links, from the end nearer the tow point.
- OPTIONS: g -> environment.gravity, rho (WtrDnsty) -> environment.density; Currents = 1 or 2 reads
  the steady profile ``current_profile.txt`` next to the input file (z, ux, uy, uz) into
  environment.current.

What does not map is listed: ignored with a note (time steps, schemes, output and initial-condition
options, EA, BA, EI and the cable's added mass, which the rigid-link model does not use yet, initial
positions of free points, since a tocabs run starts from its steady state) or refused (rods, 6-DOF
bodies, several anchors or none, a mass at a branch point, closed loops, time-varying currents).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

SECTIONS = {
    "line types": "types",
    "line dictionary": "types",
    "rod types": "rod_types",
    "rod dictionary": "rod_types",
    "bodies": "bodies",
    "body list": "bodies",
    "body properties": "bodies",
    "rods": "rods",
    "rod list": "rods",
    "rod properties": "rods",
    "points": "points",
    "point list": "points",
    "point properties": "points",
    "connection properties": "points",
    "node properties": "points",
    "lines": "lines",
    "line list": "lines",
    "line properties": "lines",
    "options": "options",
    "solver options": "options",
    "outputs": "outputs",
    "output list": "outputs",
    "output": "outputs",
    "external loads": "loads",
    "failure": "failure",
}
TYPE_COLUMNS = {  # tocabs field <- MoorDyn column names (lower case), and the v2 position
    "diameter": (("diam", "d"), 1),
    "mass_per_length": (("mass/m", "massden", "massdeninair", "mass"), 2),
    "ea": (("ea",), 3),
    "ba": (("ba/-zeta", "ba", "c"), 4),
    "ei": (("ei",), 5),
    "normal_drag": (("cd", "cdn"), 6),
    "normal_added_mass": (("ca", "can"), 7),
    "tangential_drag": (("cdax", "cdt"), 8),
    "tangential_added_mass": (("caax", "cat"), 9),
}
FIXED = {"fixed", "fix", "anchor"}
COUPLED = {"coupled", "vessel", "vec", "cpld", "cpldpin"}
FREE = {"free", "connect", "con"}
IGNORED_OPTIONS = {  # lower-case name -> (MoorDyn's spelling, why it does not matter here)
    "dtm": ("dtM", "tocabs chooses its own time steps"),
    "tscheme": ("tScheme", "tocabs has its own integrators"),
    "writelog": ("writeLog", "output"),
    "disableoutput": ("disableOutput", "output"),
    "disableouttime": ("disableOutTime", "output"),
    "dtout": ("dtOut", "output: set simulation.output_interval"),
    "tmaxic": ("TmaxIC", "tocabs solves the steady state directly"),
    "cdscaleic": ("CdScaleIC", "initial condition"),
    "threshic": ("threshIC", "initial condition"),
    "dtic": ("dtIC", "initial condition"),
}


class MoorDynError(ValueError):
    """A MoorDyn input that cannot become a tocabs case; the message lists every problem found."""


@dataclass
class _Input:
    title: str = ""
    types: list[list[str]] = field(default_factory=list)
    type_header: list[str] = field(default_factory=list)
    points: list[list[str]] = field(default_factory=list)
    lines: list[list[str]] = field(default_factory=list)
    options: list[tuple[str, str]] = field(default_factory=list)
    other: dict[str, int] = field(default_factory=dict)


def _number(token: str) -> float | None:
    try:
        value = float(token)
    except ValueError:
        return None
    return value if math.isfinite(value) else None


def _parse(text: str) -> _Input:
    out = _Input()
    section = None
    lines = text.splitlines()
    for k, raw in enumerate(lines):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        if line.startswith("---"):
            name = re.sub(r"[-\s]+", " ", line.strip("- ")).strip().lower()
            section = next((v for key, v in SECTIONS.items() if name.startswith(key)), None)
            if section is None and k == 0:
                section = "title"
            continue
        tokens = line.split()
        if section == "title":
            out.title = out.title or line
        elif section == "types":
            if _number(tokens[1] if len(tokens) > 1 else "") is None:
                if not tokens[0].startswith("(") and not out.type_header:
                    out.type_header = [t.lower() for t in tokens]
                continue
            out.types.append(tokens)
        elif section in ("points", "lines"):
            if _number(tokens[0]) is not None:
                getattr(out, section).append(tokens)
        elif section == "options":
            if len(tokens) >= 2:
                out.options.append((tokens[1], tokens[0]))
        elif section in ("rod_types", "bodies", "rods", "loads", "failure"):
            first_data = tokens[1] if section == "rod_types" and len(tokens) > 1 else tokens[0]
            if _number(first_data) is not None:
                out.other[section] = out.other.get(section, 0) + 1
    return out


def _g(value: float) -> str:
    """A number as the case file gets it (exact; 0.0 for -0.0, which a sign flip of z up to z down makes)."""
    return repr(float(value) + 0.0)


def _name(prefix: str, ident: str) -> str:
    return prefix + re.sub(r"[^A-Za-z0-9_-]", "_", ident)


def convert(text: str, *, source: str = "MoorDyn input", folder: str | Path = ".") -> tuple[str, list[str]]:
    """The tocabs case text of a MoorDyn v2 input and the notes on what it leaves out.

    ``folder``: where ``current_profile.txt`` is looked for. Raises MoorDynError listing every part
    that cannot be translated.
    """
    md = _parse(text)
    problems: list[str] = []
    notes: list[str] = []
    for section, count in md.other.items():
        problems.append(
            f"{count} {section.replace('_', ' ')} entr{'y' if count == 1 else 'ies'} (tocabs has no MoorDyn rods or "
            "6-DOF MoorDyn bodies; model a towed body as a tocabs rigid body by hand)"
        )
    types = _types(md, problems, notes)
    env, current = _options(md, Path(folder), problems, notes)
    if not md.lines:
        problems.append("no LINES section with a line")
    if problems:
        raise MoorDynError(f"{source}: cannot translate: " + "; ".join(problems) + ".")
    tree = _tree(md, types, problems, notes)
    if problems:
        raise MoorDynError(f"{source}: cannot translate: " + "; ".join(problems) + ".")
    root, cables, bodies = tree
    out = [
        f"# Translated by tocabs import-moordyn from {Path(source).name}.",
        "# MoorDyn's z is up from the surface; here z is depth (down) and y is MoorDyn's -y.",
    ]
    out += [f"# not carried over: {n}" for n in notes]
    out.append(f"title = {_toml_str(md.title or 'imported from MoorDyn')}")
    out += ["", "[simulation]", 'start = "steady"', "", "[environment]", 'fluid = "water"']
    out += [f"{k} = {_g(v)}" for k, v in env.items()]
    if current:
        rows = ", ".join("[" + ", ".join(_g(v) for v in row) + "]" for row in current)
        out.append(f"current = [{rows}]  # depth (m), velocity in R (m/s)")
    out += ["", "[ship]", "speed = 0.0", f"tow_point = [{', '.join(_g(v) for v in root)}]"]
    for name, props in types.items():
        out += ["", f"[cable_types.{name}]"]
        keys = ("diameter", "mass_per_length", "normal_drag", "tangential_drag", "normal_added_mass",
                "tangential_added_mass")  # fmt: skip
        out += [f"{k} = {_g(props[k])}" for k in keys]
    for cab in cables:
        out += [
            "",
            "[[cables]]",
            f'name = "{cab["name"]}"',
            f'from = "{cab["from"]}"',
            f'sections = [{{ type = "{cab["type"]}", length = {_g(cab["length"])}, links = {cab["links"]} }}]',
        ]
        if cab.get("to"):
            out.append(f'to = "{cab["to"]}"')
    for name, b in bodies.items():
        out += [
            "",
            f"[bodies.{name}]",
            'kind = "point"',
            f"mass = {_g(b['mass'])}",
            f"volume = {_g(b['volume'])}",
            f"drag_area = {_g(b['cda'])}",
            f"added_mass_coefficient = {_g(b['ca'])}",
        ]
    return "\n".join(out) + "\n", notes


def _toml_str(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _types(md: _Input, problems: list[str], notes: list[str]) -> dict[str, dict[str, float]]:
    header = md.type_header
    col = {}
    for key, (names, pos) in TYPE_COLUMNS.items():
        found = next((header.index(n) for n in names if n in header), None) if header else None
        col[key] = found if found is not None else pos
    out: dict[str, dict[str, float]] = {}
    for row in md.types:
        name = row[0]
        props: dict[str, float] = {}
        for key, j in col.items():
            value = _number(row[j]) if j < len(row) else None
            if value is None and key in ("diameter", "mass_per_length", "normal_drag", "tangential_drag"):
                problems.append(f"line type {name}: no number for {key.replace('_', ' ')} (column {j + 1})")
            props[key] = value if value is not None else 0.0
        ea = row[col["ea"]] if col["ea"] < len(row) else "?"
        notes.append(
            f"line type {name}: EA = {ea} N (not mapped: the links are rigid; a cable type's axial_stiffness makes "
            "them elastic)"
        )
        if props["ba"]:
            notes.append(f"line type {name}: BA/-zeta = {_g(props['ba'])} (internal damping of a rigid link)")
        if props["ei"]:
            notes.append(f"line type {name}: EI = {_g(props['ei'])} N m^2 (no bending stiffness in tocabs)")
        out[_name("", name) if re.match(r"[A-Za-z]", name) else _name("type_", name)] = props
    return out


def _options(md: _Input, folder: Path, problems: list[str], notes: list[str]):
    env: dict[str, float] = {}
    current: list[tuple[float, float, float, float]] = []
    for name, value in md.options:
        key = name.lower()
        number = _number(value)
        if key in ("g", "gravity", "rho", "wtrdnsty"):
            if number is None:
                problems.append(f"option {name}: got {value!r}, expected a number")
            else:
                env["gravity" if key in ("g", "gravity") else "density"] = number
        elif key in ("wtrdpth", "depth"):
            notes.append(f"{name} = {value} m (not mapped: no seabed; [environment] water_depth adds one)")
        elif key == "currents":
            mode = int(number or 0)
            if mode in (1, 2):
                current = _current_profile(folder / "current_profile.txt", problems)
            elif mode:
                problems.append(f"Currents = {value} (only a steady profile, Currents = 1 or 2, maps)")
        elif key in IGNORED_OPTIONS:
            spelling, why = IGNORED_OPTIONS[key]
            notes.append(f"{spelling} = {value} ({why})")
        else:
            notes.append(f"option {name} = {value}")
    return env, current


def _current_profile(path: Path, problems: list[str]) -> list[tuple[float, float, float, float]]:
    try:
        rows = [r.split() for r in path.read_text(encoding="utf-8").splitlines()]
    except OSError as e:
        problems.append(f"Currents = 1 needs {path}: {e.strerror or e}")
        return []
    data = [[_number(v) for v in r[:4]] for r in rows if len(r) >= 4]
    data = [r for r in data if None not in r]
    # MoorDyn (z up, from the surface) -> tocabs (depth down, y and z flipped)
    out = sorted((-z, ux, -uy, -uz) for z, ux, uy, uz in data)
    if not out:
        problems.append(f"{path}: no rows of z, ux, uy, uz")
    return [tuple(0.0 if v == 0 else v for v in r) for r in out]


def _tree(md: _Input, types: dict, problems: list[str], notes: list[str]):
    points: dict[str, dict] = {}
    for row in md.points:
        if len(row) < 9:
            problems.append(f"point {row[0]}: expected ID, attachment, X, Y, Z, Mass, Volume, CdA, Ca")
            continue
        kind = re.sub(r"\d+$", "", row[1].lower())
        nums = [_number(v) for v in row[2:9]]
        if None in nums:
            problems.append(f"point {row[0]}: non-numeric entries in {' '.join(row[2:9])}")
            continue
        if kind not in FIXED | COUPLED | FREE:
            problems.append(f"point {row[0]}: attachment {row[1]!r} (only Fixed, Coupled, Vessel and Free points map)")
            continue
        x, y, z, mass, volume, cda, ca = nums
        points[row[0]] = dict(kind=kind, pos=(x, -y, -z), mass=mass, volume=volume, cda=cda, ca=ca, lines=[])
    roots = [p for p, v in points.items() if v["kind"] in FIXED | COUPLED]
    if len(roots) != 1:
        problems.append(
            f"{len(roots)} fixed or coupled points ({', '.join(roots) or 'none'}): a tocabs tree hangs "
            "from one tow point"
        )
    type_names = {row[0]: key for row, key in zip(md.types, types, strict=True)}
    lines = {}
    for row in md.lines:
        if len(row) < 6:
            problems.append(f"line {row[0]}: expected ID, LineType, AttachA, AttachB, UnstrLen, NumSegs")
            continue
        ident, kind, a, b, length, segs = row[:6]
        if kind not in type_names:
            problems.append(f"line {ident}: unknown line type {kind!r}")
        for end in (a, b):
            if end not in points:
                problems.append(f"line {ident}: end {end!r} is not a point of the POINTS section")
        nl, ns = _number(length), _number(segs)
        if nl is None or nl <= 0 or ns is None or ns < 1 or ns != int(ns):
            problems.append(f"line {ident}: UnstrLen {length!r} and NumSegs {segs!r} (a length > 0 and a whole number)")
        if problems:
            continue
        lines[ident] = dict(type=type_names[kind], ends=(a, b), length=nl, links=int(ns), name=_name("line", ident))
        points[a]["lines"].append(ident)
        points[b]["lines"].append(ident)
    if problems:
        return None
    root = roots[0]
    if points[root]["kind"] in COUPLED:
        notes.append(
            f"point {root} is coupled: its motion comes from MoorDyn's driver, so the tow point is held "
            "still (add ship.speed or [[ship.tow_point_motion]])"
        )
    cables, bodies, placed = [], {}, set()
    frontier = [(root, "tow_point")]
    moved = []
    while frontier:
        at, origin = frontier.pop(0)
        for ident in points[at]["lines"]:
            if ident in placed:
                continue
            placed.add(ident)
            line = lines[ident]
            far = line["ends"][1] if line["ends"][0] == at else line["ends"][0]
            if far == root or any(c["far"] == far for c in cables):
                problems.append(f"line {ident} closes a loop at point {far} (a tocabs cable system is a tree)")
                continue
            cab = dict(
                name=line["name"],
                type=line["type"],
                length=line["length"],
                links=line["links"],
                far=far,
                **{"from": origin},
            )
            p = points[far]
            below = [j for j in p["lines"] if j != ident]
            if p["mass"] > 0 or p["volume"] > 0:
                if below:
                    problems.append(
                        f"point {far} has mass or volume and joins lines (tocabs bodies hang at cable ends)"
                    )
                elif p["mass"] <= 0:
                    problems.append(
                        f"point {far}: Volume {_g(p['volume'])} m^3 with no mass (a tocabs body needs mass > 0)"
                    )
                else:
                    cab["to"] = _name("point", far)
                    bodies[cab["to"]] = p
            elif not below and p["cda"]:
                notes.append(f"point {far}: CdA {_g(p['cda'])} m^2 of a massless free end")
            if p["kind"] in FREE:
                moved.append(far)
            cables.append(cab)
            frontier.append((far, f"{cab['name']}@{_g(cab['length'])}"))
    unplaced = sorted(set(lines) - placed)
    if unplaced:
        problems.append(f"lines {', '.join(unplaced)} are not connected to the tow point")
    if moved:
        notes.append(f"initial positions of points {', '.join(moved)} (a tocabs run starts from its steady state)")
    if problems:
        return None
    return points[root]["pos"], cables, bodies
