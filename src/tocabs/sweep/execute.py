"""Running a sweep's points: in this process, in local worker processes, or on a Dask cluster.

Local (default): a concurrent.futures.ProcessPoolExecutor, which needs nothing beyond the standard
library; where the platform can fork, the first point is computed here first, so that the workers
start with tocabs imported and its compiled kernels loaded (numba's on-disk cache serves them
otherwise). With a scheduler address (``--scheduler``, ``TOCABS_SCHEDULER``): an existing
dask.distributed cluster (optional extra ``tocabs[sweep]``); its workers need tocabs installed. Every
backend calls the same function (tocabs.sweep.evaluate.evaluate_point) on the same plain data, so
results do not depend on where points run.
"""

from __future__ import annotations

import multiprocessing
import os
import uuid
from collections.abc import Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from tocabs.sweep.evaluate import evaluate_point
from tocabs.sweep.plan import Plan
from tocabs.sweep.spec import SweepError

SCHEDULER_ENV = "TOCABS_SCHEDULER"
CONNECT_TIMEOUT = 20.0  # s to reach a Dask scheduler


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


def _here(plan: Plan, todo: Sequence[int]) -> Results:
    for index in todo:
        yield index, evaluate_point(*_call(plan, index))


def _local(plan: Plan, todo: Sequence[int], jobs: int) -> Results:
    fork = "fork" in multiprocessing.get_all_start_methods()
    rest = list(todo)
    if fork:  # warm this process before it forks: the workers inherit the loaded kernels
        first = rest.pop(0)
        yield first, evaluate_point(*_call(plan, first))
    context = multiprocessing.get_context("fork" if fork else None)
    pool = ProcessPoolExecutor(max_workers=min(jobs, len(rest)), mp_context=context)
    try:
        pending = {pool.submit(evaluate_point, *_call(plan, i)): i for i in rest}
        while pending:
            finished, _ = wait(pending, return_when=FIRST_COMPLETED)
            for future in finished:
                index = pending.pop(future)
                try:
                    result = future.result()
                except BrokenProcessPool:
                    raise SweepInterrupted(
                        "a worker process died (killed, or out of memory) with points still running"
                    ) from None
                yield index, result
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
        calls = [_call(plan, i) for i in todo]
        futures = client.map(
            evaluate_point,
            *zip(*calls, strict=True),
            key=[f"tocabs-point-{i}-{tag}" for i in todo],
            pure=False,
        )
        index_of = {f.key: i for f, i in zip(futures, todo, strict=True)}
        for future, result in as_completed(futures, loop=client.loop, with_results=True, raise_errors=False):
            if isinstance(result, BaseException):  # the task's worker died too often (evaluate_point catches the rest)
                result = {"status": f"failed: {type(result).__name__}: {result}", "values": {}}
            yield index_of[future.key], result
