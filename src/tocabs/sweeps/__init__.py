"""Sweeps: one case evaluated over a grid of key values (tow charts, sensitivity studies, Monte Carlo).

    ds = tocabs.sweeps("tow.toml", {"ship.speed": "2:8:5 kn", "cables.main.length": "250,500,750,1000 m"})

Each point is the case with its values set, loaded exactly as a single case file (so its values equal
those of ``tocabs steady`` on that case); see docs/sweeps.md.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import xarray as xr

from tocabs.results.ncfile import check_output_path
from tocabs.sweeps.dataset import make_sweep_dataset
from tocabs.sweeps.evaluate import COMPUTES, Task, evaluate_point
from tocabs.sweeps.execute import SCHEDULER_ENV, SweepInterrupted, run_points
from tocabs.sweeps.journal import Journal, journal_path
from tocabs.sweeps.plan import Plan, make_plan, read_case
from tocabs.sweeps.spec import DRAW, Sweep, SweepError, make_sweep, read_table

Progress = Callable[[int, int], None]


def sweep(
    case: str | Path | Mapping[str, Any],
    values: Mapping[str, object] | None = None,
    *,
    zip: Sequence[Sequence[str]] = (),
    draws: Mapping[str, str] | None = None,
    count: int = 0,
    seed: int = 0,
    compute: str = "steady",
    outputs: Sequence[str] = Task.outputs,
    modes: int = Task.modes,
    duration: float | None = None,
    output_interval: float | None = None,
    transient: float = 0.0,
    jobs: int | None = None,
    scheduler: str | None = None,
    output: str | Path | None = None,
    resume: bool = False,
    overwrite: bool = False,
    progress: Progress | None = None,
) -> xr.Dataset:
    """Evaluate ``case`` (a case file's path, its TOML text or its parsed tables) at every point of a grid.

    values: key path -> values ("2,5,8 kn", "500:2000:4 m", or a list of case values; default: the
    case's [sweep] table, with its zip, draws, count and seed unless given here); zip: groups of
    keys that share one dimension; draws: key path -> distribution ("normal(400,20) kg", "seeds", ...),
    drawn ``count`` times from a generator seeded with ``seed``. compute: "steady", "run" (statistics of
    ``outputs`` over a dynamic run, after ``transient`` s; ``duration`` and ``output_interval`` override
    the case's) or "modes" (the lowest ``modes``). jobs: local worker processes (default: the usable
    cores; 1 runs here); scheduler: a dask.distributed scheduler address (default: $TOCABS_SCHEDULER).
    output: a netCDF file, written at the end, with the finished points recorded beside it as they
    finish (``OUTPUT.points``); resume: keep the points recorded there and compute the rest. An
    existing output is refused unless ``overwrite`` (or ``resume``, which finishes it), and its folder
    must exist: checked before anything runs. progress(finished, total) is called as points finish.

    Returns the Dataset of tocabs.sweeps.dataset. Raises :class:`SweepError` or tocabs.case.CaseError
    for a bad sweep or case (before anything runs), :class:`SweepInterrupted` when points are left
    undone (the file then holds the finished ones, with status "not computed" for the rest).
    """
    if output is not None:
        check_output_path(Path(output), overwrite or resume)
    if values is None and not draws:
        table = read_table(read_case(case)[0])
        values, draws = table.sets, table.draws
        zip, count, seed = zip or table.zips, count or table.count, seed or table.seed
    description = make_sweep(values or {}, zips=zip, draws=draws, count=count, seed=seed)
    if compute not in COMPUTES:
        raise SweepError("compute", f"got {compute!r}, expected one of {', '.join(COMPUTES)}")
    try:
        task = Task(compute, tuple(outputs), modes, duration, output_interval, transient)
    except ValueError as e:
        raise SweepError("task", str(e)) from None
    plan = make_plan(case, description, task)
    return execute(
        plan, jobs=jobs, scheduler=scheduler, output=output, resume=resume, overwrite=overwrite, progress=progress
    )


def execute(
    plan: Plan,
    *,
    jobs: int | None = None,
    scheduler: str | None = None,
    output: str | Path | None = None,
    resume: bool = False,
    overwrite: bool = False,
    progress: Progress | None = None,
) -> xr.Dataset:
    """Run a checked plan (see :func:`sweep` for the arguments) and return its Dataset."""
    if output is not None:
        check_output_path(Path(output), overwrite or resume)
    scheduler = scheduler or os.environ.get(SCHEDULER_ENV) or None
    header = {"case": plan.base, "sweep": plan.sweep.describe(), "task": plan.task.describe()}
    journal = Journal(journal_path(Path(output)), header, resume) if output is not None else None
    done: dict[int, dict[str, Any]] = dict(journal.done) if journal is not None else {}
    kept = len(done)
    todo = [i for i in range(plan.sweep.size) if i not in done]
    total = plan.sweep.size
    stopped: str | None = None
    try:
        if progress is not None:
            progress(len(done), total)
        for index, result in run_points(plan, todo, jobs=jobs, scheduler=scheduler):
            done[index] = result
            if journal is not None:
                journal.add(index, result)
            if progress is not None:
                progress(len(done), total)
    except SweepInterrupted as e:
        stopped = str(e)
    except KeyboardInterrupt:
        stopped = "interrupted"
    ds = make_sweep_dataset(plan, done)
    ds.attrs["kept"] = kept  # points recorded by an earlier run (resume)
    if output is not None:
        _write(ds, Path(output))
    if stopped is not None:
        where = f"; they are kept in {journal.path}, and --resume computes the rest" if journal is not None else ""
        if journal is not None:
            journal.close()
        raise SweepInterrupted(f"{stopped}: {len(done)} of {total} points finished{where}")
    if journal is not None:
        journal.remove()
    return ds


def _write(ds: xr.Dataset, path: Path) -> None:
    """Write the dataset whole or not at all (a temporary file renamed over the target)."""
    partial = path.with_name(path.name + ".partial")
    ds.to_netcdf(partial, engine="h5netcdf")
    partial.replace(path)


__all__ = [
    "DRAW",
    "Plan",
    "Sweep",
    "SweepError",
    "SweepInterrupted",
    "evaluate_point",
    "execute",
    "make_plan",
    "make_sweep",
    "sweep",
]
