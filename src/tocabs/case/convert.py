"""Validated case (SI numbers) -> model dataclasses, with model errors named by case-file key paths."""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from tocabs.case.errors import CaseError, Problem, show
from tocabs.case.schema import (
    CableCase,
    CaseModel,
    ControllerCase,
    DepthControllerCase,
    DepthPitchControllerCase,
    NoiseCase,
    PayoutCase,
    PointBodyCase,
    RigidBodyCase,
    ShipMotionCase,
    SurfaceCase,
)
from tocabs.control import Controller, DepthAutopilot, DepthPitchAutopilot, PitchAutopilot
from tocabs.model import (
    Anchor,
    BranchPoint,
    Cable,
    CableType,
    Environment,
    Harmonic,
    LiftingSurface,
    ModelError,
    Payout,
    PointBody,
    RigidBody,
    Schedule,
    Seabed,
    Section,
    Ship,
    ShipMotion,
    SimulationSettings,
    System,
    Waves,
)
from tocabs.model.errors import Location, key_path

# the model names a cable by its name where the case file has an array [[cables]], and two of its keys differ
CABLE_KEYS = {"origin": "from", "body": "to"}


def _cross_references(case: CaseModel, source: str) -> None:
    """Every name that refers to nothing (cable types, bodies and anchors, branch cables) and every body
    or anchor no cable ends at, reported together; a single one is left to the model's own check (the
    same message)."""
    types, cables = sorted(case.cable_types), [c.name for c in case.cables]
    ends = sorted({*case.bodies, *case.anchors})
    problems = []
    used = set()
    for i, c in enumerate(case.cables):
        for k, sec in enumerate(c.sections):
            if sec.type not in case.cable_types:
                expected = "one of the cable types: " + ", ".join(types)
                at = f"cables[{i}].sections[{k}].type"
                problems.append(Problem(at, f"got {show(sec.type)}, expected {expected}"))
        if c.to is not None:
            used.add(c.to)
            if c.to not in ends:
                expected = "a defined body or anchor: " + (", ".join(ends) or "(none defined)")
                problems.append(Problem(f"cables[{i}].to", f"got {show(c.to)}, expected {expected}"))
        if isinstance(c.from_, BranchPoint) and c.from_.cable not in cables:
            expected = "a point on one of the cables: " + ", ".join(cables)
            problems.append(Problem(f"cables[{i}].from", f"got {show(str(c.from_))}, expected {expected}"))
    for kind, names in (("bodies", sorted(case.bodies)), ("anchors", sorted(case.anchors))):
        for b in names:
            if b not in used:
                what = "a body" if kind == "bodies" else "an anchor"
                problems.append(Problem(f"{kind}.{b}", f"got {show(b)}, expected {what} at the end of a cable"))
    if len(problems) > 1:
        raise CaseError(problems, source)


def to_system(case: CaseModel, source: str = "case") -> System:
    """Build the :class:`System` a validated case describes; raises :class:`CaseError`."""
    _cross_references(case, source)
    try:
        system = System(
            cables=tuple(_cable(i, c) for i, c in enumerate(case.cables)),
            cable_types=tuple(CableType(name, **t.model_dump()) for name, t in case.cable_types.items()),
            bodies=tuple(_body(name, b) for name, b in case.bodies.items()),
            environment=_environment(case, source),
            anchors=tuple(Anchor(name, **a.model_dump()) for name, a in case.anchors.items()),
            ship=_ship(case, source),
            simulation=SimulationSettings(**case.simulation.model_dump(exclude_none=True)),
            payout=_payout(case.payout) if case.payout is not None else None,
            title=case.title,
            waves=_waves(case),
        )
    except ModelError as e:
        cables = {c.name: i for i, c in enumerate(case.cables)}
        surfaces = {
            (name, s.name): i
            for name, b in case.bodies.items()
            if isinstance(b, RigidBodyCase)
            for i, s in reversed(list(enumerate(b.surfaces)))  # a name used twice: the first
        }
        where = key_path(case_location(e.location, cables, surfaces))
        raise CaseError.single(where, f"got {show(e.value)}, expected {e.expected}", source) from None
    _check_stops(case, source)
    return system


def case_location(
    location: Location, cable_index: Mapping[str, int], surface_index: Mapping[tuple[str, str], int] | None = None
) -> Location:
    """A model error's location as spelled in the case file: cables and surfaces by their index in the
    arrays ``[[cables]]`` and ``[[bodies.BODY.surfaces]]``, a cable's ``origin`` and ``body`` as ``from``
    and ``to``, a cable's own entry as its ``name``. ``surface_index`` maps (body, surface name) to the index.
    """
    head, rest = location[:1], location[1:]
    if head == ("cables",) and rest and isinstance(rest[0], str) and rest[0] in cable_index:
        key, *more = rest[1:] or ("name",)
        return ("cables", cable_index[rest[0]], CABLE_KEYS.get(key, key), *more)
    if head == ("bodies",) and len(rest) >= 3 and rest[1] == "surfaces" and (rest[0], rest[2]) in (surface_index or {}):
        return ("bodies", rest[0], "surfaces", surface_index[rest[0], rest[2]], *rest[3:])  # type: ignore[index]
    return location


def _environment(case: CaseModel, source: str) -> Environment:
    env = case.environment
    seabed = None
    if env.seabed is not None:
        where = ("environment", "seabed", "bathymetry")
        rows = env.seabed.bathymetry
        table = read_table(rows, source, where) if isinstance(rows, str) else None  # the RAO table's format
        with at_file_lines(table, where):
            seabed = Seabed(**env.seabed.model_dump(exclude={"bathymetry"}), bathymetry=table.rows if table else rows)
    return Environment(**env.model_dump(exclude={"seabed"}), seabed=seabed)


def _waves(case: CaseModel) -> Waves | None:
    w = case.waves
    if w is None:
        return None
    return Waves(**w.model_dump())


def _cable(i: int, c: CableCase) -> Cable:
    sections = tuple(
        Section(s.type, s.length, s.links, location=("cables", i, "sections", k)) for k, s in enumerate(c.sections)
    )
    return Cable(c.name, sections, origin=c.from_, body=c.to)


def _body(name: str, b: PointBodyCase | RigidBodyCase) -> PointBody | RigidBody:
    if isinstance(b, PointBodyCase):
        return PointBody(name, **b.model_dump(exclude={"kind"}))
    return RigidBody(
        name,
        **b.model_dump(exclude={"kind", "added_mass_coefficients", "hydrodynamics", "surfaces"}),
        added_mass_coefficients=tuple(b.added_mass_coefficients.items()),
        hydrodynamics=tuple(b.hydrodynamics.items()),
        surfaces=tuple(_surface(("bodies", name, "surfaces"), i, s) for i, s in enumerate(b.surfaces)),
    )


def _surface(location: Location, i: int, s: SurfaceCase) -> LiftingSurface:
    return LiftingSurface(
        **s.model_dump(exclude={"deflection"}),
        deflection=_schedule(s.deflection, (*location, i, "deflection")),
        location=location,
    )


def _payout(p: PayoutCase) -> Payout:
    return Payout(**p.model_dump(exclude={"rate"}), rate=_schedule(p.rate, ("payout", "rate")))


def _ship(case: CaseModel, source: str) -> Ship:
    s = case.ship
    return Ship(
        motion=_motion(s.motion, source) if s.motion is not None else None,
        speed=_schedule(s.speed, ("ship", "speed")),
        heading=_schedule(s.heading, ("ship", "heading")),
        tow_point=s.tow_point,
        blend=s.blend,
        tow_point_motion=tuple(
            Harmonic(**h.model_dump(), location=("ship", "tow_point_motion", i))
            for i, h in enumerate(s.tow_point_motion)
        ),
    )


def _motion(m: ShipMotionCase, source: str) -> ShipMotion:
    """The RAO table (rows, or a CSV file beside the case) in SI: headings, phases and rotations from degrees."""
    where = ("ship", "motion", "rao")
    table = read_table(m.rao, source, where) if isinstance(m.rao, str) else None
    rows = [list(r) for r in (table.rows if table else m.rao)]
    for row in rows:
        for j in range(1, len(row)):
            if j % 2 == 1 or j in DEGREE_AMPLITUDES:  # the heading and the phases, rotation amplitudes
                row[j] = math.radians(row[j])
    with at_file_lines(table, where):
        return ShipMotion(tuple(tuple(r) for r in rows), m.reference_point)


DEGREE_AMPLITUDES = (8, 10, 12)  # columns of the roll, pitch and yaw amplitudes (deg/m)


@dataclass(frozen=True)
class CsvTable:
    """A table of numbers read from a CSV file: its rows and the file line of each (from 1)."""

    name: str
    rows: list[list[float]]
    lines: list[int]


def read_table(name: str, source: str, location: Location) -> CsvTable:
    """The CSV file ``name`` (relative to the case file ``source``) of the table at ``location`` (docs/sea.md:
    '#' comments, an optional header line, comma-separated numbers)."""
    path = Path(source).parent / name if source != "case" else Path(name)
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except OSError as e:
        raise ModelError(location, path.name, f"a readable CSV file ({e.strerror}: {path})") from None
    except UnicodeDecodeError:
        raise ModelError(location, path.name, f"a CSV text file in UTF-8 ({path} is not)") from None
    rows, numbers = [], []
    for n, line in enumerate(lines, 1):
        text = line.split("#", 1)[0].strip()
        if not text:
            continue
        cells = [c.strip() for c in text.split(",")]
        try:
            rows.append([float(c) for c in cells])
            numbers.append(n)
        except ValueError:
            if rows:
                raise ModelError(location, f"{path.name} line {n}: {text}", "comma-separated numbers") from None
    return CsvTable(path.name, rows, numbers)


@contextmanager
def at_file_lines(table: CsvTable | None, location: Location) -> Iterator[None]:
    """Report a model error in row i of the table at ``location`` read from ``table`` (None: rows written in
    the case, left as they are) at the file's line: "FILE line N: row"."""
    try:
        yield
    except ModelError as e:
        k = len(location)
        if table is None or e.location[:k] != location or len(e.location) == k or not isinstance(e.location[k], int):
            raise
        line = table.lines[e.location[k]]
        raise ModelError(location, f"{table.name} line {line}: {show(e.value)}", e.expected) from None


def _schedule(pairs: list[tuple[float, float]], location: Location) -> Schedule:
    return Schedule(tuple(t for t, _ in pairs), tuple(v for _, v in pairs), location)


def _check_stops(case: CaseModel, source: str) -> None:
    """A controlled surface's scheduled deflection (its trim) must lie within its max_deflection."""
    for name, b in case.bodies.items():
        if not isinstance(b, RigidBodyCase):
            continue
        for i, sf in enumerate(b.surfaces):
            trim = max(abs(v) for _, v in sf.deflection)
            if sf.controlled and trim > sf.max_deflection:
                raise CaseError.single(
                    f"bodies.{name}.surfaces[{i}].max_deflection",
                    f"got {math.degrees(sf.max_deflection):.4g} deg, expected at least the largest scheduled "
                    f"deflection ({math.degrees(trim):.4g} deg): the actuator's stops bound trim plus command",
                    source,
                )


def check_controllers(case: CaseModel, source: str = "case") -> None:
    """The references of ``[[controllers]]``: unique names, rigid bodies, controlled surfaces (one
    controller each) and setpoint schedules; raises one :class:`CaseError` listing every problem."""
    problems: list[Problem] = []
    names: dict[str, int] = {}
    channels: dict[tuple[str, str], int] = {}
    rigid = {name: b for name, b in case.bodies.items() if isinstance(b, RigidBodyCase)}
    pilotable = [name for name, b in rigid.items() if any(sf.controlled for sf in b.surfaces)]

    def refuse(key: str, value: object, expected: str) -> None:
        problems.append(Problem(key, f"got {show(value)}, expected {expected}"))

    for i, c in enumerate(case.controllers):
        at = f"controllers[{i}]"
        if c.name in names:
            refuse(f"{at}.name", c.name, f"a name no other controller has (controllers[{names[c.name]}] has it)")
        names.setdefault(c.name, i)
        try:
            _schedule(c.setpoint, ("controllers", i, "setpoint"))
        except ModelError as e:
            refuse(e.path, e.value, e.expected)
        if c.body not in rigid:
            listed = ", ".join(pilotable) or "none is (set controlled = true on a surface of a rigid body)"
            refuse(f"{at}.body", c.body, f"a rigid body with a controlled surface: {listed}")
            continue
        controlled = [sf.name for sf in rigid[c.body].surfaces if sf.controlled]
        if c.surface not in controlled:
            listed = ", ".join(controlled) or f"none is (set controlled = true in [[bodies.{c.body}.surfaces]])"
            refuse(f"{at}.surface", c.surface, f"a controlled surface of body {show(c.body)}: {listed}")
        elif (c.body, c.surface) in channels:
            other = channels[c.body, c.surface]
            refuse(f"{at}.surface", c.surface, f"a surface no other controller commands (controllers[{other}] does)")
        channels.setdefault((c.body, c.surface), i)
    if problems:
        raise CaseError(problems, source)


def to_controllers(case: CaseModel, source: str = "case") -> list[Controller]:
    """The controllers ``[[controllers]]`` of a validated case describes; raises :class:`CaseError`."""
    check_controllers(case, source)
    return [_controller(i, c, case) for i, c in enumerate(case.controllers)]


def _controller(i: int, c: ControllerCase, case: CaseModel) -> Controller:
    surface = next(sf for sf in case.bodies[c.body].surfaces if sf.name == c.surface)
    options = {
        "period": c.period,
        "limit": c.limit if c.limit is not None else surface.max_deflection,
        "delay": c.delay,
        "noise": _noise(c.noise),
    }
    channel = f"{c.body}.{c.surface}"
    setpoint = _schedule(c.setpoint, ("controllers", i, "setpoint"))
    if isinstance(c, DepthPitchControllerCase):
        return DepthPitchAutopilot(
            c.name, c.body, channel, setpoint, c.depth_gains, c.pitch_gains, max_pitch=c.max_pitch, **options
        )
    factory = DepthAutopilot if isinstance(c, DepthControllerCase) else PitchAutopilot
    return factory(c.name, c.body, channel, setpoint, c.kp, c.ki, c.kd, **options)


def _noise(noise: NoiseCase) -> dict[str, float]:
    """The standard deviations that are not zero, by the sensed quantity's name."""
    return {quantity: sd for quantity, sd in noise.model_dump().items() if sd > 0}
