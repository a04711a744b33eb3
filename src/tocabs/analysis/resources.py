"""Resource guards, checked before the work starts: memory of the model's arrays (links, wave
components, the ship's track), of a run's samples, size of the steady solver's dense Jacobian. A
refusal raises :class:`ResourceError` (a SimulationError: exit 1) naming the key path, its value and
what the machine allows. The byte counts of each size are written here, and only here."""

from __future__ import annotations

import logging
import math
import os
from typing import NamedTuple

from tocabs.analysis.status import SimulationError
from tocabs.core.arrays import TRACK_DT
from tocabs.core.layout import TRK_SIZE, WV_SIZE
from tocabs.model import System
from tocabs.model.errors import key_path

log = logging.getLogger("tocabs")

MAX_OUTPUTS = 1e6  # output samples in one run above which a warning says what they cost (as case/checks.py)
MAX_DENSE_UNKNOWNS = 8000  # Newton's dense finite-difference Jacobian of the steady state: 512 MB, O(n^2) work
GIB = 2.0**30
LINK_BYTES = 4e3  # per link: the prepared model, the state, the stepper's stages, the tension solve, the steady
# state's sweeps (measured: the peak resident memory grows by 1.7 kB a link from 2e4 to 1e5 links; doubled)
COMPONENT_BYTES = 8.0 * (WV_SIZE + 24)  # per wave component: its packed row and the realisation's temporaries
RAO_BYTES = 8.0 * 12  # per wave component and RAO heading: the vessel's transfer functions
TRACK_BYTES = 8.0 * TRK_SIZE  # per row of that grid


class ResourceError(SimulationError):
    """The work would need more memory (or a larger matrix) than tocabs allows on this machine."""


def available_memory() -> float:
    """Bytes of memory available to a new allocation (MemAvailable of /proc/meminfo, else physical)."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024.0
    except OSError:
        pass
    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return float("inf")


def check_run_memory(
    samples: int, n_links: int, n_rigid: int, n_surfaces: int, interval: float, *, warn: bool
) -> None:
    """Refuse a run whose samples ((samples,) rows of node positions and velocities, link tensions and
    lengths, body records) exceed the memory available; with ``warn`` (settings not checked when the
    case was loaded), warn above MAX_OUTPUTS samples (tocabs.case.checks warns for the case's own)."""
    row = 8.0 * (6 * (n_links + 1) + 2 * n_links + 16 * n_rigid + 2 * n_surfaces + 8)
    need = samples * row * 2.0  # the samples and the dataset made from them
    if warn and samples > MAX_OUTPUTS:
        log.warning(
            "simulation.output_interval: %.3g output samples (output_interval %g s), about %.3g GB of results; a "
            "larger output_interval is usually enough, as the integrator's own steps do not depend on it.",
            samples, interval, need / 1e9,
        )  # fmt: skip
    have = available_memory()
    if need > have:
        raise ResourceError(
            f"the run's {samples:.3g} output samples of {n_links} links need about {need / GIB:.3g} GiB of memory, "
            f"more than the {have / GIB:.3g} GiB available: raise simulation.output_interval or shorten the run"
        )


def check_dense_jacobian(n_unknowns: int, n_links: int) -> None:
    """Refuse Newton's dense Jacobian beyond MAX_DENSE_UNKNOWNS unknowns (or beyond the memory)."""
    need = 8.0 * n_unknowns**2 * 2.0  # the Jacobian and its LU factors
    if n_unknowns > MAX_DENSE_UNKNOWNS or need > available_memory():
        raise ResourceError(
            f"the steady state of {n_links} links did not converge in the leaf-to-root sweeps, and Newton's dense "
            f"Jacobian of {n_unknowns} unknowns would need {need / GIB:.3g} GiB and O(n^2) evaluations; tocabs builds "
            f"it for at most {MAX_DENSE_UNKNOWNS} unknowns (about {MAX_DENSE_UNKNOWNS // 2} links): use fewer links, "
            'or start = "straight"'
        )


class Size(NamedTuple):
    """A size of the model: its key path, what it was given (text), how many units it makes, their name,
    and the bytes per unit."""

    key: str
    got: str
    units: float
    unit: str
    each: float

    @property
    def bytes(self) -> float:
        return self.units * self.each


def model_sizes(system: System, *, waves: bool = True) -> list[Size]:
    """The memory of the arrays the model's sizes make before any work: the links (named by their
    largest section), the wave components (``waves``: not for the steady state, which has none) and the
    ship's track grid under waves (named by the input with the latest breakpoint)."""
    sections = [s for c in system.cables for s in c.sections]
    largest = max(sections, key=lambda s: s.links)
    links = sum(s.links for s in sections)
    key = key_path((*largest.location, "links"))
    sizes = [Size(key, f"{largest.links} ({links} links in all)", links, "links in all", LINK_BYTES)]
    sea = system.waves
    if not waves or sea is None:
        return sizes
    if not sea.regular:
        motion = system.ship.motion
        heads = 0 if motion is None else len(motion.grid()[1])
        each = COMPONENT_BYTES + heads * RAO_BYTES
        sizes.append(Size("waves.components", f"{sea.components}", sea.components, "components", each))
    ship = system.ship
    ends = [(max(ship.speed.times), "ship.speed"), (max(ship.heading.times), "ship.heading")]
    ends += [(h.start + h.ramp, f"ship.tow_point_motion[{i}]") for i, h in enumerate(ship.tow_point_motion)]
    end, key = max(ends)
    rows = math.ceil(max([0.0, *ship.breakpoints()]) / TRACK_DT) + 2
    got = f"a last breakpoint at t={end:g} s (the ship's track under waves is kept every {TRACK_DT:g} s)"
    sizes.append(Size(key, got, rows * TRACK_DT, "s of track (a last breakpoint that early)", TRACK_BYTES / TRACK_DT))
    return sizes


def check_model_memory(system: System, *, waves: bool = True) -> None:
    """Refuse a model whose arrays (:func:`model_sizes`) would need more memory than is available,
    before any of them is made: ResourceError naming the largest size's key path and value and how
    much of it the machine allows."""
    sizes = model_sizes(system, waves=waves)
    need = sum(s.bytes for s in sizes)
    have = available_memory()
    if need <= have:
        return
    worst = max(sizes, key=lambda s: s.bytes)
    fits = max(0.0, have - (need - worst.bytes)) / worst.each
    raise ResourceError(
        f"{worst.key}: got {worst.got}, which needs about {worst.bytes / GIB:.3g} GiB of memory, more than the "
        f"{have / GIB:.3g} GiB available: expected at most about {fits:.3g} {worst.unit} on this machine"
    )


def model_fits(system: System) -> bool:
    """Whether :func:`check_model_memory` accepts ``system`` (for checks that realise its sea at load)."""
    return sum(s.bytes for s in model_sizes(system)) <= available_memory()


def check_linear_memory(system: System, rows: int, states: int) -> None:
    """Refuse a linearisation whose dense matrices (the (rows, states) Jacobian, A and its complex
    eigenvectors, (states, states)) exceed the memory available, before the steady state is solved:
    ResourceError naming the links' key path and how many links the machine allows (they grow as N^2)."""
    need = 8.0 * rows * states + 24.0 * states**2
    have = available_memory()
    if need <= have:
        return
    links = model_sizes(system, waves=False)[0]
    raise ResourceError(
        f"{links.key}: got {links.got}, whose linear model (dense matrices of {states} states) needs about "
        f"{need / GIB:.3g} GiB of memory, more than the {have / GIB:.3g} GiB available: expected at most about "
        f"{links.units * math.sqrt(have / need):.3g} links in all on this machine"
    )
