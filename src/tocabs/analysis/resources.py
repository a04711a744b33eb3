"""Resource guards, checked before the work starts: memory of a run's samples, size of the steady
solver's dense Jacobian. A refusal raises :class:`ResourceError` (a SimulationError: exit 1)."""

from __future__ import annotations

import logging
import os

from tocabs.analysis.status import SimulationError

log = logging.getLogger("tocabs")

MAX_OUTPUTS = 1e6  # output samples in one run above which a warning says what they cost (as case/checks.py)
MAX_DENSE_UNKNOWNS = 8000  # Newton's dense finite-difference Jacobian of the steady state: 512 MB, O(n^2) work
GIB = 2.0**30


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
