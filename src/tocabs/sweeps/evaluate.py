"""One point of a sweep: the case with the point's values set, loaded exactly as a case file is, and
its steady state, dynamic run or modes reduced to scalar summaries.

:func:`evaluate_point` is what every backend runs (local processes or Dask workers): a plain function
of plain data, returning plain data (JSON-ready), so results do not depend on where it runs.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from tocabs.case import CaseError, CaseModel, load_case_data
from tocabs.case.convert import to_controllers
from tocabs.model import ModelError, System
from tocabs.results.statistics import series_statistics
from tocabs.sweeps.keys import KeyPathError, set_value
from tocabs.sweeps.summary import DYNAMIC, QUANTITIES, body_positions, dataset_quantities, quantities, topology_ends

COMPUTES = ("steady", "run", "modes")
STATISTICS = ("mean", "std", "min", "max", "mpm")
COMPLETED = "completed"
NOT_COMPUTED = "not computed"


@dataclass(frozen=True)
class Task:
    """What each point computes.

    compute: "steady" (the steady tow), "run" (a dynamic run: statistics of ``outputs`` over the run
    after ``transient`` s) or "modes" (the lowest ``modes`` natural frequencies and damping ratios).
    duration, output_interval: override the case's [simulation] for "run" (s).
    """

    compute: str = "steady"
    outputs: tuple[str, ...] = ("tow_tension", "body_depth", "body_layback")
    modes: int = 4
    duration: float | None = None
    output_interval: float | None = None
    transient: float = 0.0

    def __post_init__(self) -> None:
        if self.compute not in COMPUTES:
            raise ValueError(f"compute: got {self.compute!r}, expected one of {', '.join(COMPUTES)}")
        bad = [o for o in self.outputs if o not in DYNAMIC]
        if bad:
            raise ValueError(f"outputs: got {', '.join(map(repr, bad))}, expected some of {', '.join(DYNAMIC)}")
        if self.modes < 1:
            raise ValueError(f"modes: got {self.modes}, expected an integer >= 1")
        if not (self.transient >= 0 and math.isfinite(self.transient)):
            raise ValueError(f"transient: got {self.transient}, expected a time >= 0 s")

    def describe(self) -> dict[str, Any]:
        return {k: list(v) if isinstance(v, tuple) else v for k, v in asdict(self).items()}

    def variables(self) -> dict[str, tuple[tuple[str, ...], str, str]]:
        """name -> (dimensions beyond the sweep's, unit, long name) of what each point returns."""
        if self.compute == "steady":
            return dict(QUANTITIES)
        if self.compute == "modes":
            return {
                "natural_frequency": (("mode",), "rad/s", "natural frequency (|lambda| of the linearised system)"),
                "damping_ratio": (("mode",), "1", "damping ratio (-Re(lambda)/|lambda|)"),
            }
        out = {}
        for name in self.outputs:
            dims, unit, long = QUANTITIES[name]
            for stat in STATISTICS:
                what = "most probable maximum (narrow-band Gaussian)" if stat == "mpm" else stat
                out[f"{name}_{stat}"] = (dims, unit, f"{what} of the {long} over the run")
        return out


def point_case(base: Mapping[str, Any], assignment: Sequence[tuple[str, object]]) -> dict[str, Any]:
    """A copy of the parsed case ``base`` with the point's (key path, case value) pairs set in order."""
    doc = _copy(base)
    for key, value in assignment:
        set_value(doc, key, value)
    return doc


def _copy(tables: Any) -> Any:
    """A copy of parsed TOML (tables, arrays, values), faster than copy.deepcopy on it."""
    if isinstance(tables, Mapping):
        return {k: _copy(v) for k, v in tables.items()}
    if isinstance(tables, list):
        return [_copy(v) for v in tables]
    return tables


@contextmanager
def quiet_warnings() -> Iterator[None]:
    """The case's warnings were shown once for the base case; a point repeats them."""
    log = logging.getLogger("tocabs")
    level = log.level
    log.setLevel(logging.ERROR)
    try:
        yield
    finally:
        log.setLevel(level)


def evaluate_point(
    base: Mapping[str, Any], assignment: Sequence[tuple[str, object]], task: Task, source: str = "case"
) -> dict[str, Any]:
    """Evaluate one point: {"status": "completed" or "failed: reason", "values": name -> nested lists}.

    Every failure of the point (an invalid combination of values, no steady state, a run that stops)
    is caught and returned as its status; the values are then absent."""
    try:
        with quiet_warnings():
            doc = point_case(base, assignment)
            system = load_case_data(doc, source)
            values = _compute(system, doc, task, source)
    except (CaseError, KeyPathError, ModelError) as e:
        return {"status": f"failed: invalid case: {e}", "values": {}}
    except Exception as e:  # a point's failure must not stop the others; its reason is kept
        return {"status": f"failed: {type(e).__name__}: {e}", "values": {}}
    if isinstance(values, str):
        return {"status": f"failed: {values}", "values": {}}
    return {"status": COMPLETED, "values": {k: np.asarray(v).tolist() for k, v in values.items()}}


def evaluate_points(
    base: Mapping[str, Any], assignments: Sequence[Sequence[tuple[str, object]]], task: Task, source: str = "case"
) -> list[dict[str, Any]]:
    """:func:`evaluate_point` of each assignment in turn (a batch sent to a worker at once)."""
    return [evaluate_point(base, a, task, source) for a in assignments]


def _compute(system: System, doc: Mapping[str, Any], task: Task, source: str) -> dict[str, np.ndarray] | str:
    if task.compute == "steady":
        from tocabs.analysis.steady import solve_equilibrium

        eq = solve_equilibrium(system)
        out, topo = eq.outputs, eq.topology
        top, end = topology_ends(topo)
        q = quantities(out.pos, out.ten, out.tow, body_positions(out.pos, out.body, topo), top, end)
        return {k: v[0] for k, v in q.items()}
    if task.compute == "modes":
        from tocabs.analysis.linearize import linearize

        m = linearize(system).modes(count=task.modes)
        out = {}
        for name in ("natural_frequency", "damping_ratio"):
            v = np.full(task.modes, np.nan)
            v[: m.sizes["mode"]] = m[name].values
            out[name] = v
        return out
    from tocabs.analysis.simulate import simulate
    from tocabs.analysis.status import Outcome

    controllers = to_controllers(CaseModel.model_validate(doc), source)
    result = simulate(system, duration=task.duration, output_interval=task.output_interval, controllers=controllers)
    if result.status.outcome is Outcome.INTERRUPTED:  # Ctrl-C stops the sweep, not just this point
        raise KeyboardInterrupt
    if not result.ok:
        return f"the run {result.status}"
    ds = result.dataset
    keep = ds["time"].values >= task.transient
    if keep.sum() < 2:
        return f"fewer than 2 output samples after the transient ({task.transient:g} s)"
    q = dataset_quantities(ds)
    dt = float(ds["time"].values[1] - ds["time"].values[0])
    return {f"{name}_{stat}": v for name in task.outputs for stat, v in statistics(q[name][keep], dt).items()}


def statistics(x: np.ndarray, dt: float) -> dict[str, np.ndarray]:
    """Mean, standard deviation, minimum, maximum and most probable maximum of samples x (K, ...) along K,
    sampled every dt s (tocabs.results.statistics.series_statistics of each series: the MPM is
    mean + std sqrt(2 ln(D / Tz)), Rayleigh peaks of a narrow-band Gaussian response)."""
    flat = x.reshape(x.shape[0], -1)
    rows = [series_statistics(flat[:, j], dt) for j in range(flat.shape[1])]
    return {s: np.array([r[s] for r in rows]).reshape(x.shape[1:]) for s in ("mean", "std", "min", "max", "mpm")}
