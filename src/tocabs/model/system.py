"""The whole towed or tethered system: what a case file describes."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from tocabs.model.body import PointBody
from tocabs.model.cable import BranchPoint, Cable, CableType
from tocabs.model.environment import Environment
from tocabs.model.errors import Location, ModelError
from tocabs.model.payout import Payout
from tocabs.model.rigid import RigidBody
from tocabs.model.seabed import Anchor
from tocabs.model.settings import SimulationSettings
from tocabs.model.ship import Ship
from tocabs.model.waves import Waves

ANCHOR_TOLERANCE = 1e-3  # m: an anchor is on the seabed when this close to it
NODE_TOLERANCE = 1e-6  # m: a branch point's arc length must be this close to a node of its cable


@dataclass(frozen=True)
class System:
    """A cable tree rooted at the tow point, with its environment, ship, bodies and run settings.

    cables are listed so that every branch comes after the cable it starts on (they are reordered
    if not). Each body may hang at the end of one cable. A cable may instead end at an anchor:
    its ``body`` names one of ``anchors`` (fixed points in R; the ship must then hold still).
    waves: the sea state (:class:`tocabs.model.waves.Waves`), or None for still water.
    """

    cables: tuple[Cable, ...]
    cable_types: tuple[CableType, ...]
    bodies: tuple[PointBody | RigidBody, ...] = ()
    environment: Environment = field(default_factory=Environment)
    ship: Ship = field(default_factory=Ship)
    simulation: SimulationSettings = field(default_factory=SimulationSettings)
    payout: Payout | None = None
    title: str = ""
    anchors: tuple[Anchor, ...] = ()
    waves: Waves | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "cables", tuple(self.cables))
        object.__setattr__(self, "cable_types", tuple(self.cable_types))
        object.__setattr__(self, "bodies", tuple(self.bodies))
        if not self.cables:
            raise ModelError(("cables",), [], "at least one cable")
        _unique(("cable_types",), [t.name for t in self.cable_types])
        _unique(("cables",), [c.name for c in self.cables])
        _unique(("bodies",), [b.name for b in self.bodies])
        types = {t.name for t in self.cable_types}
        object.__setattr__(self, "anchors", tuple(self.anchors))
        _unique(("anchors",), [a.name for a in self.anchors])
        anchors = {a.name for a in self.anchors}
        for name in sorted(anchors & {b.name for b in self.bodies}):
            raise ModelError(("anchors", name), name, "a name not also used by a body")
        bodies = {b.name for b in self.bodies}
        used: dict[str, str] = {}
        for c in self.cables:
            for i, s in enumerate(c.sections):
                if s.type not in types:
                    raise ModelError(
                        ("cables", c.name, "sections", i, "type"),
                        s.type,
                        "one of the cable types: " + ", ".join(sorted(types)),
                    )
            if c.body is not None:
                if c.body not in bodies | anchors:
                    raise ModelError(
                        ("cables", c.name, "body"),
                        c.body,
                        "a defined body or anchor: " + (", ".join(sorted(bodies | anchors)) or "(none defined)"),
                    )
                if c.body in used:
                    raise ModelError(
                        ("cables", c.name, "body"), c.body, f"a body not already on cable {used[c.body]!r}"
                    )
                used[c.body] = c.name
        object.__setattr__(self, "cables", _tree_order(self.cables))
        for a in sorted(anchors - set(used)):
            raise ModelError(("anchors", a), a, "an anchor at the end of a cable (no cable ends at it)")
        _check_boundaries(self, anchors & set(used))
        _check_speed(self)
        if self.waves is not None and self.environment.fluid != "water":
            raise ModelError(("waves",), "a table", f'fluid = "water" (got fluid = "{self.environment.fluid}")')
        if self.ship.motion is not None and self.waves is None:
            raise ModelError(("ship", "motion"), "a table", "a [waves] table (the RAOs move the ship in its sea)")
        for b in sorted(bodies - set(used)):
            raise ModelError(("bodies", b), b, "a body at the end of a cable (no cable ends at it)")
        for b in self.bodies:
            if isinstance(b, RigidBody):
                _check_body_mass(b, self.environment.density)
        if self.payout is not None:
            _check_payout(self)
        rigid = {b.name for b in self.bodies if isinstance(b, RigidBody)}
        carriers = {c.name: c for c in self.cables if c.body in rigid}
        for c in self.cables:
            if isinstance(c.origin, BranchPoint) and c.origin.cable in carriers:
                parent = carriers[c.origin.cable]
                if abs(c.origin.arc_length - parent.length) <= NODE_TOLERANCE:
                    raise ModelError(
                        ("cables", c.name, "origin"),
                        str(c.origin),
                        f"a node above the rigid body {parent.body!r} at the end of cable {parent.name!r}",
                    )

    def cable(self, name: str) -> Cable:
        return next(c for c in self.cables if c.name == name)

    def cable_type(self, name: str) -> CableType:
        return next(t for t in self.cable_types if t.name == name)

    def body(self, name: str) -> PointBody | RigidBody:
        return next(b for b in self.bodies if b.name == name)

    def with_settings(self, **changes: object) -> System:
        """A copy with some simulation settings changed (e.g. ``duration=10.0``)."""
        return replace(self, simulation=replace(self.simulation, **changes))


def _check_payout(system: System) -> None:
    """Pay-out links: on a tow-point cable, away from branch points and bodies, within capacity."""
    po = system.payout
    assert po is not None
    names = {c.name: c for c in system.cables}
    if po.cable not in names:
        raise ModelError(("payout", "cable"), po.cable, "one of the cables: " + ", ".join(names))
    cable = names[po.cable]
    if cable.origin != "tow_point":
        raise ModelError(("payout", "cable"), po.cable, "a cable that starts at the tow point")
    k = po.variable_links
    limit = cable.n_links - (1 if cable.body is not None else 0)
    if k > limit:
        raise ModelError(
            ("payout", "variable_links"),
            k,
            f"at most {limit} (links of cable {cable.name!r}; the link at a body keeps its length)",
        )
    lengths = [s.length / s.links for s in cable.sections for _ in range(s.links)][:k]
    for i, length in enumerate(lengths):
        if not po.min_length <= length <= po.max_length:
            raise ModelError(
                ("cables", cable.name, "sections"),
                f"link {i} of {length:g} m",
                f"variable links between payout.min_length ({po.min_length:g} m) and max_length ({po.max_length:g} m)",
            )
    arc_end = sum(lengths)
    feed = po.mode == "feed"
    for c in system.cables:
        if not (isinstance(c.origin, BranchPoint) and c.origin.cable == cable.name):
            continue
        if feed or c.origin.arc_length <= arc_end + NODE_TOLERANCE:
            where = (
                "no branch on a cable paid out in feed mode"
                if feed
                else f"a branch point below the variable links (beyond {arc_end:g} m)"
            )
            raise ModelError(("cables", c.name, "origin"), str(c.origin), where)
    low, high = po.extremes(system.simulation.duration)
    if feed:
        shortest = po.min_length + (cable.sections[-1].length / cable.sections[-1].links if cable.body else 0.0)
        room_out, room_in = np.inf, cable.length - shortest
    else:
        room_out, room_in = k * po.max_length - arc_end, arc_end - k * po.min_length
    if high > room_out + 1e-9:
        raise ModelError(
            ("payout", "rate"),
            f"{high:g} m paid out",
            f"at most {room_out:g} m ({k} variable links up to max_length {po.max_length:g} m)",
        )
    if -low > room_in + 1e-9:
        raise ModelError(
            ("payout", "rate"), f"{-low:g} m reeled in", f"at most {room_in:g} m (the cable's length above its minimum)"
        )


SOUND_SPEED = {"water": 1480.0, "air": 343.0}  # m/s, at 10-20 deg C: the drag model's incompressible-flow limit


def _check_speed(system: System) -> None:
    """Ship speeds below the speed of sound of every fluid the cable may meet (air too, above a free
    surface): tocabs' drag, lift and added mass are those of incompressible flow, and a faster tow
    (such as 1e6 kn) would only make the integrator crawl through meaningless forces."""
    env = system.environment
    media = [env.fluid] + (["air"] if env.free_surface is not None else [])
    limits = [(SOUND_SPEED[f], f) for f in media if f in SOUND_SPEED]
    if not limits:
        return
    limit, fluid = min(limits)
    speeds = np.abs(np.asarray(system.ship.speed.values, dtype=float))
    if speeds.max(initial=0.0) >= limit:
        raise ModelError(
            ("ship", "speed"), list(system.ship.speed.values),
            f"speeds below the speed of sound in {fluid} ({limit:g} m/s): the loads are those of incompressible flow",
        )  # fmt: skip


def _check_boundaries(system: System, anchored: set[str]) -> None:
    """The tow point above the seabed, anchors in the water and on the seabed, a still ship when anchored;
    a sloped or gridded seabed below the surface (and a grid covering) wherever the cable can reach."""
    env = system.environment
    bed = env.seabed_depth
    psi = float(system.ship.heading(0.0))
    tow = system.ship.tow_point
    tow_x, tow_y = math.cos(psi) * tow[0] - math.sin(psi) * tow[1], math.sin(psi) * tow[0] + math.cos(psi) * tow[1]
    z_tow = tow[2]
    if bed is not None:
        bed = float(env.seabed_z(tow_x, tow_y))
    if bed is not None and z_tow > bed:
        raise ModelError(("ship", "tow_point"), list(system.ship.tow_point), f"a point above the seabed z = {bed:g} m")
    if bed is not None and env.seabed.shaped:
        _check_seabed_reach(system)
    top = env.free_surface if env.free_surface is not None else -np.inf
    for a in system.anchors:
        z = a.position[2]
        if z < top:
            where = ("anchors", a.name, "position")
            raise ModelError(where, list(a.position), f"a point in the water (z >= {top:g} m)")
        if bed is not None:
            local = float(env.seabed_z(a.position[0], a.position[1]))
            if abs(z - local) > ANCHOR_TOLERANCE:
                where = ("anchors", a.name, "position")
                raise ModelError(where, list(a.position), f"a point on the seabed (z = {local:.6g} m there)")
    if anchored:
        speed = system.ship.speed
        if np.any(np.asarray(speed.values) != 0.0):
            raise ModelError(
                ("ship", "speed"), list(speed.values), f"0 m/s: cables end at anchors {', '.join(sorted(anchored))}"
            )


def _check_seabed_reach(system: System) -> None:
    """A sloped seabed stays below the surface, and a bathymetry grid covers the horizontal reach of the
    cable (its longest path from the tow point) around the tow point along the ship's track over the run."""
    env, ship = system.environment, system.ship
    start: dict[str, float] = {}
    reach = 0.0
    for c in system.cables:
        top = start[c.origin.cable] + c.origin.arc_length if isinstance(c.origin, BranchPoint) else 0.0
        start[c.name] = top
        reach = max(reach, top + c.length)
    t = np.linspace(0.0, system.simulation.duration, int(system.simulation.duration) + 2)
    speed, psi = np.asarray(ship.speed(t), dtype=float), np.asarray(ship.heading(t), dtype=float)
    dt = np.diff(t)
    ox = np.concatenate([[0.0], np.cumsum(0.5 * dt * (speed[1:] * np.cos(psi[1:]) + speed[:-1] * np.cos(psi[:-1])))])
    oy = np.concatenate([[0.0], np.cumsum(0.5 * dt * (speed[1:] * np.sin(psi[1:]) + speed[:-1] * np.sin(psi[:-1])))])
    p = ship.tow_point
    x = ox + np.cos(psi) * p[0] - np.sin(psi) * p[1]
    y = oy + np.sin(psi) * p[0] + np.cos(psi) * p[1]
    law = env.seabed
    if law.bathymetry is not None:
        xs, ys, _ = law.grid()
        box = [x.min() - reach, x.max() + reach, y.min() - reach, y.max() + reach]
        if box[0] < xs[0] or box[1] > xs[-1] or box[2] < ys[0] or box[3] > ys[-1]:
            raise ModelError(
                ("environment", "seabed", "bathymetry"),
                f"a grid over x {xs[0]:g} to {xs[-1]:g} m, y {ys[0]:g} to {ys[-1]:g} m",
                f"a grid covering the cable's reach, x {box[0]:.6g} to {box[1]:.6g} m and y {box[2]:.6g} to "
                f"{box[3]:.6g} m in R (the tow point's path over the run, plus {reach:g} m of cable)",
            )
        return
    shallowest = float(np.min(law.depth_at(x, y, env.water_depth))) - math.tan(law.slope) * reach
    if shallowest <= 0.0:
        raise ModelError(
            ("environment", "seabed", "slope"), f"{math.degrees(law.slope):g} deg",
            f"a slope that keeps the seabed below the surface within the cable's reach ({reach:g} m from the tow "
            f"point's path, where its depth comes to {shallowest:.4g} m)",
        )  # fmt: skip


def _check_body_mass(body: RigidBody, rho: float) -> None:
    total = body.rigid_mass_matrix() + body.added_mass_matrix(rho)
    if not np.allclose(total, total.T, atol=1e-9 * np.abs(total).max()) or np.linalg.eigvalsh(total).min() <= 0:
        raise ModelError(
            ("bodies", body.name, "added_mass"),
            np.round(body.added_mass_matrix(rho), 6).tolist(),
            "added mass that keeps the 6x6 mass matrix (body + added) symmetric positive definite",
        )


def _unique(location: Location, names: list[str]) -> None:
    seen: set[str] = set()
    for n in names:
        if n in seen:
            raise ModelError((*location, n), n, "a name used only once")
        seen.add(n)


def _tree_order(cables: tuple[Cable, ...]) -> tuple[Cable, ...]:
    """Order cables so each branch follows its parent; check branch points lie on nodes."""
    by_name = {c.name: c for c in cables}
    for c in cables:
        if isinstance(c.origin, BranchPoint):
            bp = c.origin
            if bp.cable not in by_name or bp.cable == c.name:
                raise ModelError(("cables", c.name, "origin"), str(bp), "a point on another defined cable")
            _check_on_node(c.name, bp, by_name[bp.cable])
    ordered: list[Cable] = []
    placed: set[str] = set()
    pending = list(cables)
    while pending:
        ready = [c for c in pending if not isinstance(c.origin, BranchPoint) or c.origin.cable in placed]
        if not ready:
            raise ModelError(
                ("cables", pending[0].name, "origin"), str(pending[0].origin), "a tree: branches form a loop"
            )
        for c in ready:
            ordered.append(c)
            placed.add(c.name)
            pending.remove(c)
    return tuple(ordered)


def _check_on_node(name: str, bp: BranchPoint, parent: Cable) -> None:
    arcs = [0.0]
    for s in parent.sections:
        base = arcs[-1]
        arcs.extend(base + s.length * (k + 1) / s.links for k in range(s.links))
    nearest = min(arcs[1:], key=lambda a: abs(a - bp.arc_length))
    if abs(nearest - bp.arc_length) > NODE_TOLERANCE:
        raise ModelError(
            ("cables", name, "origin"),
            str(bp),
            f"an arc length at a node of cable {parent.name!r} below its start (nearest node at {nearest:g} m)",
        )
