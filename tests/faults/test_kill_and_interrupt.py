"""Kill and interrupt hunts: runs forked from this (pre-imported, pre-compiled) process are killed
(SIGKILL) or interrupted (SIGINT, SIGTERM) at random instants, many of them inside an append (the
parent polls the file size and strikes as soon as it grows, before the commit). Every file left
behind opens with plain xarray, says honestly what it holds, and holds a prefix of the
uninterrupted run, bit for bit.

The runs commit every COMMIT_EVERY s of computing instead of every second, so that a try lasts a
fraction of a second and still crosses many commits.
"""

from __future__ import annotations

import os
import random
import signal
import time
import traceback
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import tocabs
import tocabs.analysis.simulate as simulate_module

EXAMPLES = Path(__file__).parents[2] / "examples"
CASES = {"towed_body": 2e4, "tethered_buoy": 2e4}  # duration, s: runs far longer than any try
COMMIT_EVERY = 0.02  # s of wall time between commits in the forked runs
FAST, SLOW = 10, 50  # tries per case and signal: default run, and the slow run


@pytest.fixture(scope="module")
def systems() -> dict[str, tocabs.System]:
    """Each case, its kernels compiled here (so that the forked runs start at once)."""
    found = {}
    for name, duration in CASES.items():
        system = tocabs.load_case(EXAMPLES / f"{name}.toml")
        tocabs.simulate(system.with_settings(duration=1.0))
        found[name] = system.with_settings(duration=duration)
    return found


def _fork_run(system: tocabs.System, path: Path) -> int:
    """Start a run writing ``path`` in a forked child; its exit code: 0 completed, 3 interrupted, 4 other."""
    pid = os.fork()
    if pid == 0:  # the child: never return into pytest
        code = 4
        try:
            simulate_module.CHUNK_WALL_TARGET_WRITING = COMMIT_EVERY
            signal.signal(signal.SIGTERM, signal.default_int_handler)  # as the command line does
            result = tocabs.simulate(system, output=path)
            code = 0 if result.ok else 3 if result.status.outcome is tocabs.Outcome.INTERRUPTED else 4
        except BaseException:
            path.with_suffix(".err").write_text(traceback.format_exc())
        finally:
            os._exit(code)
    return pid


def _strike(pid: int, path: Path, sig: int, rng: random.Random) -> tuple[int, float]:
    """Send ``sig`` either at a random instant or as soon as the file grows (inside an append);
    returns (the child's wait status, seconds from the signal to its end)."""
    inside = rng.random() < 0.5
    growths = rng.randint(1, 8)  # strike inside this append
    deadline = time.monotonic() + (3.0 if inside else rng.uniform(0.0, 1.0))
    size = -1
    while time.monotonic() < deadline:
        if inside:
            now = path.stat().st_size if path.exists() else -1
            if size >= 0 and now > size:
                growths -= 1
                if growths == 0:
                    break
            size = now
        time.sleep(0.0002 if inside else 0.005)
    os.kill(pid, sig)
    sent = time.monotonic()
    _, status = os.waitpid(pid, 0)
    return status, time.monotonic() - sent


def _assert_prefixes(system: tocabs.System, files: list[xr.Dataset]) -> None:
    """Each file holds the first rows of the uninterrupted run, bit for bit (the run is computed up to
    the latest time any file holds; a shorter duration does not change the steps before it)."""
    longest = max((float(ds.time[-1]) for ds in files if ds.sizes["time"]), default=0.0)
    reference = tocabs.simulate(system.with_settings(duration=longest + system.simulation.output_interval)).dataset
    for ds in files:
        n = ds.sizes["time"]
        for name, var in ds.data_vars.items():
            assert np.array_equal(var.values, reference[name].values[:n], equal_nan=True), name


def _open(path: Path) -> xr.Dataset:
    with xr.open_dataset(path) as ds:  # plain xarray, no recover step
        return ds.load()


def _hunt(systems, tmp_path: Path, sig: int, tries: int) -> None:
    rng = random.Random(12 + sig)
    outcomes = []
    for name, system in systems.items():
        files = []
        for k in range(tries):
            path = tmp_path / f"{name}_{sig}_{k}.nc"
            pid = _fork_run(system, path)
            status, latency = _strike(pid, path, sig, rng)
            if sig == signal.SIGKILL:
                assert os.WIFSIGNALED(status) and os.WTERMSIG(status) == signal.SIGKILL
                if not path.exists():  # killed before the file was created: allowed, nothing claimed
                    outcomes.append("none")
                    continue
                ds = _open(path)
                text = ds.attrs["status"]
                assert text.startswith("incomplete: "), text
                if ds.sizes["time"]:
                    assert text.endswith(f"after the output at t={float(ds.time[-1]):g} s"), text
            else:
                assert os.WIFEXITED(status), status
                code = os.WEXITSTATUS(status)
                # the signal can come before the time loop (KeyboardInterrupt: exit 4, no file)
                assert code in (3, 4), code
                # stopped within one step, not at the next output or commit (a generous bound: CI machines)
                assert latency < 5.0, latency
                if code == 4:
                    err = path.with_suffix(".err")
                    assert "KeyboardInterrupt" in (err.read_text() if err.exists() else ""), code
                    assert not path.exists(), err.read_text()
                    outcomes.append("before")
                    continue
                ds = _open(path)
                assert ds.attrs["status"].startswith("interrupted at t="), ds.attrs["status"]
            files.append(ds)
            outcomes.append("rows" if ds.sizes["time"] else "empty")  # empty: stopped before t = 0 was sampled
        _assert_prefixes(system, files)
    assert outcomes.count("rows") >= len(outcomes) // 3, outcomes  # many strikes land after some output


def test_kill_hunt(systems, tmp_path: Path) -> None:
    _hunt(systems, tmp_path, signal.SIGKILL, FAST)


def test_interrupt_hunt(systems, tmp_path: Path) -> None:
    _hunt(systems, tmp_path, signal.SIGINT, FAST // 2)
    _hunt(systems, tmp_path, signal.SIGTERM, FAST // 2)


@pytest.mark.slow
def test_kill_hunt_long(systems, tmp_path: Path) -> None:
    _hunt(systems, tmp_path, signal.SIGKILL, SLOW)


@pytest.mark.slow
def test_interrupt_hunt_long(systems, tmp_path: Path) -> None:
    _hunt(systems, tmp_path, signal.SIGINT, SLOW)
