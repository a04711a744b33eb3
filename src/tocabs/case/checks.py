"""Warnings for doubtful but legal cases, logged to the "tocabs" logger with the reason."""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping
from typing import Any

from tocabs.case.schema import CableCase, CaseModel, RigidBodyCase
from tocabs.model import BranchPoint, System

log = logging.getLogger("tocabs")

LINK_RATIO = 0.1  # neighbouring links shorter than this fraction of each other are doubtful
MAX_OUTPUTS = 1e6  # output samples in one run
RAO_OUTSIDE = 0.01  # fraction of the sea's m0 outside the RAO table's frequencies worth a warning


def warn_doubtful(case: CaseModel, data: Mapping[str, Any], schedule_end: float | None = None) -> None:
    """Log a warning for each doubtful setting of a validated case (``data``: the raw TOML tables);
    ``schedule_end`` (s; default the case's duration) is the time past which a schedule is never reached."""
    _unused_types(case)
    _link_jumps(case)
    _output_count(case)
    _after_end(case, case.simulation.duration if schedule_end is None else schedule_end)
    _plain_angles(data)
    _depth_reach(case)


DEEPEST_OCEAN = 11000.0  # m: about the Challenger Deep


def _depth_reach(case: CaseModel) -> None:
    """Warn where the cable can hang through a seabed whose contact is off, or deeper than any ocean
    with no water_depth given (the longest path from the tow point, hanging straight down)."""
    env = case.environment
    if env.fluid != "water":
        return
    start: dict[str, float] = {}
    deepest = 0.0
    for cable in case.cables:
        top = 0.0
        if isinstance(cable.from_, BranchPoint):
            top = start.get(cable.from_.cable, 0.0) + cable.from_.arc_length
        start[cable.name] = top
        deepest = max(deepest, top + sum(s.length for s in cable.sections))
    reach = case.ship.tow_point[2] + deepest
    if env.water_depth is None and reach > DEEPEST_OCEAN:
        log.warning(
            "environment.water_depth: not given, and the cable can hang to z = %.4g m, deeper than any ocean "
            "(about 11 km); give water_depth for a seabed the cable rests on.",
            reach,
        )
    bed = env.water_depth + (env.free_surface or 0.0) if env.water_depth is not None else None
    if bed is not None and env.seabed is not None and not env.seabed.contact and reach > bed:
        log.warning(
            "environment.seabed.contact: false, and the cable can hang to z = %.4g m, below the seabed at "
            "z = %.4g m: its nodes would pass through the seabed (set contact = true).",
            reach,
            bed,
        )


def _unused_types(case: CaseModel) -> None:
    used = {s.type for c in case.cables for s in c.sections}
    for name in case.cable_types:
        if name not in used:
            log.warning("cable_types.%s: defined, but no section uses it (is a section's type misspelt?).", name)


def _link_jumps(case: CaseModel) -> None:
    index = {c.name: i for i, c in enumerate(case.cables)}
    for i, cable in enumerate(case.cables):
        above: tuple[str, float] | None = None  # (where, link length) of the links just above
        if isinstance(cable.from_, BranchPoint) and cable.from_.cable in index:
            p = index[cable.from_.cable]
            k, length = _section_at(case.cables[p], cable.from_.arc_length)
            above = (f"cables[{p}].sections[{k}] at the branch point", length)
        for k, s in enumerate(cable.sections):
            length = s.length / s.links
            if above is not None and min(length, above[1]) < LINK_RATIO * max(length, above[1]):
                log.warning(
                    "%s: links of %.4g m next to links of %.4g m in %s (ratio 1:%.0f). A link far shorter than its "
                    "neighbour carries a tiny lumped mass, which makes the equations stiff and the time steps small; "
                    "grade the link lengths so that neighbours stay within 1:%.0f.",
                    f"cables[{i}].sections[{k}]",
                    length,
                    above[1],
                    above[0],
                    max(length, above[1]) / min(length, above[1]),
                    1 / LINK_RATIO,
                )
            above = (f"cables[{i}].sections[{k}]", length)


def _section_at(cable: CableCase, arc: float) -> tuple[int, float]:
    """Index and link length of the section of ``cable`` whose links end at arc length ``arc``."""
    start = 0.0
    for k, s in enumerate(cable.sections):
        if arc <= start + s.length * (1 + 1e-9):
            return k, s.length / s.links
        start += s.length
    return len(cable.sections) - 1, cable.sections[-1].length / cable.sections[-1].links


def _output_count(case: CaseModel) -> None:
    sim = case.simulation
    samples = sim.duration / sim.output_interval
    if samples > MAX_OUTPUTS:
        links = sum(s.links for c in case.cables for s in c.sections)
        gigabytes = samples * (8 * links + 3) * 8 / 1e9
        log.warning(
            "simulation.output_interval: %.3g output samples (duration %g s / output_interval %g s). Every sample "
            "stores all node positions and link tensions, about %.3g GB here; a larger output_interval is usually "
            "enough, as the integrator's own steps do not depend on it.",
            samples,
            sim.duration,
            sim.output_interval,
            gigabytes,
        )


def _after_end(case: CaseModel, end: float) -> None:
    schedules = [(f"ship.{key}", getattr(case.ship, key)) for key in ("speed", "heading")]
    if case.payout is not None:
        schedules.append(("payout.rate", case.payout.rate))
    schedules += [
        (f"bodies.{name}.surfaces[{i}].deflection", s.deflection)
        for name, b in case.bodies.items()
        if isinstance(b, RigidBodyCase)
        for i, s in enumerate(b.surfaces)
    ]
    schedules += [(f"controllers[{i}].setpoint", c.setpoint) for i, c in enumerate(case.controllers)]
    for path, pairs in schedules:
        late = next((j for j, (t, _) in enumerate(pairs) if t > end), None)
        if late is not None and len(pairs) > 1:
            log.warning(
                "%s[%d][0]: the schedule goes on after the end of the run (%g s > duration %g s); that part is "
                "never reached. Is the time unit right (plain numbers are seconds)?",
                path,
                late,
                pairs[late][0],
                end,
            )
    for j, h in enumerate(case.ship.tow_point_motion):
        if h.start >= end:
            log.warning(
                "ship.tow_point_motion[%d].start: the motion starts at %g s, at or after the end of the run (%g s), "
                "so it has no effect.",
                j,
                h.start,
                end,
            )
        if h.period < 2 * case.simulation.output_interval:
            log.warning(
                "ship.tow_point_motion[%d].period: %g s is shorter than two output intervals (%g s each). The run "
                "follows the motion, but the output samples alias it; use output_interval <= period / 10 to see it.",
                j,
                h.period,
                case.simulation.output_interval,
            )


def _plain_angles(data: Mapping[str, Any]) -> None:
    """Warn of plain-number angles (rad) and angular rates (rad/s) beyond 2 pi, in the file's order."""
    ship = data.get("ship", {})
    angles = _angle_or_schedule("ship.heading", ship.get("heading"))
    angles += [
        (f"ship.tow_point_motion[{j}].phase", h.get("phase"), "rad")
        for j, h in enumerate(ship.get("tow_point_motion", []))
    ]
    for name, body in data.get("bodies", {}).items():
        for i, surface in enumerate(body.get("surfaces", [])):
            path = f"bodies.{name}.surfaces[{i}]"
            angles += _angle_or_schedule(f"{path}.deflection", surface.get("deflection"))
            angles += [
                (f"{path}.max_deflection", surface.get("max_deflection"), "rad"),
                (f"{path}.max_rate", surface.get("max_rate"), "rad/s"),
            ]
    for i, c in enumerate(data.get("controllers", [])):
        path = f"controllers[{i}]"
        if c.get("kind") == "pitch":
            angles += _angle_or_schedule(f"{path}.setpoint", c.get("setpoint"))
        angles += [(f"{path}.{key}", c.get(key), "rad") for key in ("limit", "max_pitch")]
        angles += [(f"{path}.noise.{key}", c.get("noise", {}).get(key), "rad") for key in ("pitch", "roll", "yaw")]
    for path, value, unit in angles:
        if isinstance(value, (int, float)) and not isinstance(value, bool) and abs(value) > 2 * math.pi:
            log.warning(
                '%s: %g is read as %g %s, because plain numbers are SI; write "%g %s" if degrees were meant.',
                path,
                value,
                value,
                unit,
                value,
                unit.replace("rad", "deg"),
            )


def _angle_or_schedule(path: str, value: object) -> list[tuple[str, object, str]]:
    """(path, value, "rad") of an angle, or of each angle of a (validated) schedule [[time, angle], ...]."""
    if isinstance(value, list):
        return [(f"{path}[{j}][1]", pair[1], "rad") for j, pair in enumerate(value)]
    return [(path, value, "rad")]


def warn_sea(system: System) -> None:
    """Warn where the RAO table's frequencies leave out more than RAO_OUTSIDE of the sea's m0."""
    from tocabs.analysis.resources import model_fits

    motion = system.ship.motion
    if motion is None or system.waves is None or not model_fits(system):  # too large: simulate refuses it
        return
    comp = system.waves.realise()
    frac = motion.outside(comp.omega, comp.amplitude)
    if frac > RAO_OUTSIDE:
        freqs = sorted({row[0] for row in motion.rao})
        log.warning(
            "ship.motion.rao: its frequencies (%.4g to %.4g rad/s) leave out %.1f%% of the sea's m0; the RAOs are "
            "held at the table's end values there.",
            freqs[0], freqs[-1], 100 * frac,
        )  # fmt: skip
