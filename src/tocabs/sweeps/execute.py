"""Running a sweep's points: in this process, in local worker processes, or on a Dask cluster.

Local (default): a concurrent.futures.ProcessPoolExecutor, which needs nothing beyond the standard
library; where the platform can fork, this process first loads the compiled kernels (it computes the
first steady or modal point, or runs a dynamic point's case for 0.2 s) so that the workers start with
tocabs imported and its kernels loaded (numba's on-disk cache serves them otherwise). With a scheduler
address (``--scheduler``, ``TOCABS_SCHEDULER``): an existing dask.distributed cluster (optional extra
``tocabs[sweep]``); its workers need tocabs installed. Every backend calls the same function
(tocabs.sweeps.evaluate.evaluate_point) on the same plain data, so results do not depend on where points
run.
"""

from __future__ import annotations

import multiprocessing
import os
import uuid
from collections.abc import Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from tocabs.sweeps.evaluate import Task, evaluate_point, evaluate_points
from tocabs.sweeps.plan import Plan
from tocabs.sweeps.spec import SweepError

SCHEDULER_ENV = "TOCABS_SCHEDULER"
CONNECT_TIMEOUT = 20.0  # s to reach a Dask scheduler
BATCHES_PER_WORKER = 8  # points go to workers in about this many batches each (fewer round trips)
MAX_BATCH = 16  # points in one batch at most (each batch's results are recorded as it returns)
# a dynamic sweep's warm-up before the workers fork: the first point's case run for 0.2 s (its result
# is discarded), so a sweep of a few long runs does not compute its first run alone
WARM_UP = Task(compute="run", outputs=(), duration=0.2, output_interval=0.1)


class SweepInterrupted(RuntimeError):
    """The sweep stopped before every point finished (a worker died, Ctrl-C); finished points are kept."""


Results = Iterator[tuple[int, dict[str, Any]]]


def default_jobs() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def run_points(plan: Plan, todo: Sequence[int], *, jobs: int | None = None, scheduler: str | None = None) -> Results:
    """Yield (point index, result) as the points ``todo`` finish (in any order)."""
    if not todo:
        return iter(())
    if scheduler:
        return _dask(plan, todo, scheduler)
    jobs = default_jobs() if jobs is None else jobs
    if jobs < 1:
        raise SweepError("--jobs", f"got {jobs}, expected an integer >= 1")
    if jobs == 1 or len(todo) == 1:
        return _here(plan, todo)
    return _local(plan, todo, jobs)


def _call(plan: Plan, index: int) -> tuple[Any, ...]:
    return plan.base, plan.sweep.assignment(index), plan.task, plan.source


def _batches(plan: Plan, todo: Sequence[int], workers: int) -> list[tuple[list[int], tuple[Any, ...]]]:
    """The points in batches: (indices, arguments of evaluate_points)."""
    size = max(1, min(MAX_BATCH, len(todo) // (workers * BATCHES_PER_WORKER)))
    out = []
    for k in range(0, len(todo), size):
        chunk = list(todo[k : k + size])
        out.append((chunk, (plan.base, [plan.sweep.assignment(i) for i in chunk], plan.task, plan.source)))
    return out


def _here(plan: Plan, todo: Sequence[int]) -> Results:
    for index in todo:
        yield index, evaluate_point(*_call(plan, index))


def _local(plan: Plan, todo: Sequence[int], jobs: int) -> Results:
    fork = "fork" in multiprocessing.get_all_start_methods()
    rest = list(todo)
    if fork:  # warm this process before it forks: the workers inherit the loaded kernels
        if plan.task.compute == "run":  # a short run loads the kernels; the point itself goes to a worker
            evaluate_point(plan.base, plan.sweep.assignment(rest[0]), WARM_UP, plan.source)
        else:  # a steady state or modes: the first point is as cheap as any warm-up
            first = rest.pop(0)
            yield first, evaluate_point(*_call(plan, first))
    context = multiprocessing.get_context("fork" if fork else None)
    workers = min(jobs, len(rest))
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=context)
    try:
        pending = {pool.submit(evaluate_points, *args): chunk for chunk, args in _batches(plan, rest, workers)}
        for future in as_completed(pending):
            try:
                results = future.result()
            except BrokenProcessPool:
                raise SweepInterrupted(
                    "a worker process died (killed, or out of memory) with points still running"
                ) from None
            yield from zip(pending[future], results, strict=True)
        pool.shutdown(wait=True)  # every point is done: the workers exit at once
    finally:
        pool.shutdown(wait=False, cancel_futures=True)


def _dask(plan: Plan, todo: Sequence[int], address: str) -> Results:
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise SweepError(
            "--scheduler", "running on a Dask cluster needs dask.distributed: pip install 'tocabs[sweep]'"
        ) from None
    try:
        client = Client(address, timeout=CONNECT_TIMEOUT, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as e:
        raise SweepError("--scheduler", f"cannot connect to the Dask scheduler at {address!r}: {e}") from None
    tag = uuid.uuid4().hex[:8]
    with client:
        batches = _batches(plan, todo, max(1, len(client.nthreads())))
        futures = [
            client.submit(evaluate_points, *args, key=f"tocabs-points-{chunk[0]}-{tag}", pure=False)
            for chunk, args in batches
        ]
        chunk_of = {f.key: chunk for f, (chunk, _) in zip(futures, batches, strict=True)}
        for future, results in as_completed(futures, loop=client.loop, with_results=True, raise_errors=False):
            chunk = chunk_of[future.key]
            if isinstance(results, BaseException):  # its worker died too often (evaluate_point catches the rest)
                results = [{"status": f"failed: {type(results).__name__}: {results}", "values": {}}] * len(chunk)
            yield from zip(chunk, results, strict=True)
