"""Kill and interrupt hunts: runs forked from a pre-imported, pre-compiled parent (tests/faults/hunt.py,
its own process) are killed (SIGKILL) or interrupted (SIGINT, SIGTERM) at points chosen at random:
in their first instants (loading, steady start, compilation, the file's creation), inside an append
(the parent polls the file size and strikes as soon as it grows, before the commit) and between
commits. Every file left behind opens with plain xarray, says honestly what it holds, and holds a
prefix of the uninterrupted run, bit for bit; every interrupt is honoured (exit 1 path: status
"interrupted", or KeyboardInterrupt before the time loop with no file), using little CPU time after
the signal.

The strike points follow what the file shows, not the clock, so the hunts place their strikes alike
on a fast or a loaded machine; the runs (2e4 s) are far longer than any try.
"""

from __future__ import annotations

import json
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import tocabs

EXAMPLES = Path(__file__).parents[2] / "examples"
HUNT = Path(__file__).with_name("hunt.py")
CASES = ("towed_body", "tethered_buoy")
DURATION = 2e4  # s: runs far longer than any try
FAST, SLOW = 10, 50  # tries per case and signal: default run, and the slow run
CPU_AFTER_SIGNAL = 1.0  # s of the child's CPU time from the signal to its end (the last commit, the exit)


def _hunt_files(case: str, sig: int, tries: int, tmp_path: Path) -> list[dict]:
    out = tmp_path / f"{case}_{sig}"
    out.mkdir()
    args = [sys.executable, HUNT, EXAMPLES / f"{case}.toml", DURATION, int(sig), tries, 12 + int(sig), out]
    done = subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=1800)
    assert done.returncode == 0, done.stderr[-3000:]
    return [json.loads(line) for line in done.stdout.splitlines()]


def _open(path: Path) -> xr.Dataset:
    with xr.open_dataset(path) as ds:  # plain xarray, no recover step
        return ds.load()


def _assert_prefixes(system: tocabs.System, files: list[xr.Dataset]) -> None:
    """Each file holds the first rows of the uninterrupted run, bit for bit (the run is computed up to
    the latest time any file holds; a shorter duration does not change the steps before it)."""
    longest = max((float(ds.time[-1]) for ds in files if ds.sizes["time"]), default=0.0)
    reference = tocabs.simulate(system.with_settings(duration=longest + system.simulation.output_interval)).dataset
    for ds in files:
        n = ds.sizes["time"]
        for name, var in ds.data_vars.items():
            expected = reference[name].values[:n] if "time" in var.dims else reference[name].values
            assert np.array_equal(var.values, expected, equal_nan=True), name


def _hunt(tmp_path: Path, sig: int, tries: int) -> None:
    for case in CASES:
        files, seen = [], []
        for r in _hunt_files(case, sig, tries, tmp_path):
            path = Path(r["path"])
            where = f"{case} try {path.stem} ({r['mode']}, growth {r['k']})"
            if sig == signal.SIGKILL:
                assert r["signal"] == signal.SIGKILL, (where, r)
                if not path.exists():  # killed before the file was created: allowed, nothing claimed
                    assert r["mode"] == "early", where
                    continue
                ds = _open(path)
                text = ds.attrs["status"]
                assert text.startswith("incomplete: "), (where, text)
                if ds.sizes["time"]:
                    assert text.endswith(f"after the output at t={float(ds.time[-1]):g} s"), (where, text)
                assert ds.sizes["time"] >= r["seen"], (where, r)  # every commit made before the kill is kept
            else:
                assert r["code"] in (3, 4), (where, r)  # exited: interrupted, or KeyboardInterrupt before the loop
                assert r["cpu_after"] < CPU_AFTER_SIGNAL, (where, r)  # stopped within a step, not at the next output
                if r["code"] == 4:
                    err = path.with_suffix(".err")
                    text = err.read_text() if err.exists() else ""
                    assert "KeyboardInterrupt" in text, (where, text)
                    assert r["mode"] == "early" and not path.exists(), (where, text)
                    continue
                ds = _open(path)
                assert ds.attrs["status"].startswith("interrupted at t="), (where, ds.attrs["status"])
                assert ds.sizes["time"] >= r["seen"], (where, r)  # the interrupt keeps every row computed
            files.append(ds)
            seen.append(r["seen"])
        assert sum(n > 0 for n in seen) >= len(seen) // 4, seen  # not a vacuous hunt: many strikes follow commits
        _assert_prefixes(tocabs.load_case(EXAMPLES / f"{case}.toml").with_settings(duration=DURATION), files)


def test_kill_hunt(tmp_path: Path) -> None:
    _hunt(tmp_path, signal.SIGKILL, FAST)


def test_interrupt_hunt(tmp_path: Path) -> None:
    _hunt(tmp_path, signal.SIGINT, FAST)
    _hunt(tmp_path, signal.SIGTERM, FAST)


@pytest.mark.slow
def test_kill_hunt_long(tmp_path: Path) -> None:
    _hunt(tmp_path, signal.SIGKILL, SLOW)


@pytest.mark.slow
def test_interrupt_hunt_long(tmp_path: Path) -> None:
    _hunt(tmp_path, signal.SIGINT, SLOW)
    _hunt(tmp_path, signal.SIGTERM, SLOW)
