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
from dataclasses import dataclass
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


@dataclass(frozen=True)
class Try:
    """What one strike of a hunt observed: the striker's record (tests/faults/hunt.py) and what the run left."""

    case: str
    path: Path
    mode: str  # "early", "inside" or "after" (hunt.py)
    k: int  # the file growth the strike followed
    seen: int  # time steps the file had committed when the signal was sent
    code: int | None  # the child's exit code (0 completed, 3 interrupted, 4 other), None if a signal ended it
    signal: int | None  # the signal that ended the child, None if it exited
    cpu_after: float  # s of the child's CPU time from the signal to its end
    exists: bool  # whether the run left a file at its path
    unreadable: str  # why plain xarray could not open that file, "" if it could (or there is none)
    status: str | None  # the file's status attribute; None without a readable file
    rows: int  # time samples in the file
    last: float | None  # the time of its last sample
    error: str  # the child's traceback (hunt.py writes it beside the file), "" without one
    differs: tuple[str, ...]  # the variables whose rows are not those of the uninterrupted run, bit for bit


def _hunt(tmp_path: Path, sig: int, tries: int) -> list[Try]:
    """Strike ``tries`` runs of each case with ``sig``; what each try left (files opened with plain xarray)."""
    observed = []
    for case in CASES:
        out = tmp_path / f"{case}_{sig}"
        out.mkdir()
        args = [sys.executable, HUNT, EXAMPLES / f"{case}.toml", DURATION, int(sig), tries, 12 + int(sig), out]
        done = subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=1800)
        assert done.returncode == 0, done.stderr[-3000:]  # the striker itself ran (not an observation of a try)
        records = [json.loads(line) for line in done.stdout.splitlines()]
        opened = {r["path"]: _open(Path(r["path"])) for r in records if Path(r["path"]).exists()}
        files = {path: ds for path, ds in opened.items() if isinstance(ds, xr.Dataset)}
        differs = _differences(case, files)
        for r in records:
            path = Path(r.pop("path"))
            ds, read = files.get(str(path)), opened.get(str(path))
            err = path.with_suffix(".err")
            observed.append(Try(
                case, path, **r, exists=path.exists(), unreadable=read if isinstance(read, str) else "",
                status=None if ds is None else ds.attrs["status"],
                rows=0 if ds is None else ds.sizes["time"],
                last=float(ds.time[-1]) if ds is not None and ds.sizes["time"] else None,
                error=err.read_text() if err.exists() else "", differs=differs.get(str(path), ()),
            ))  # fmt: skip
    return observed


def _open(path: Path) -> xr.Dataset | str:
    """The file's contents, read with plain xarray (no recover step), or why it cannot be read."""
    try:
        with xr.open_dataset(path) as ds:
            return ds.load()
    except Exception as e:  # an unreadable file is an observation the tests assert on
        return f"{type(e).__name__}: {e}"


def _differences(case: str, files: dict[str, xr.Dataset]) -> dict[str, tuple[str, ...]]:
    """For each file, the variables that differ from the first rows of the uninterrupted run, bit for bit (the
    run is computed up to the latest time any file holds; a shorter duration does not change the steps before it)."""
    system = tocabs.load_case(EXAMPLES / f"{case}.toml").with_settings(duration=DURATION)
    longest = max((float(ds.time[-1]) for ds in files.values() if ds.sizes["time"]), default=0.0)
    reference = tocabs.simulate(system.with_settings(duration=longest + system.simulation.output_interval)).dataset
    out = {}
    for path, ds in files.items():
        n = ds.sizes["time"]
        expected = {name: reference[name].values[:n] if "time" in var.dims else reference[name].values
                    for name, var in ds.data_vars.items()}  # fmt: skip
        out[path] = tuple(name for name, var in ds.data_vars.items()
                          if not np.array_equal(var.values, expected[name], equal_nan=True))  # fmt: skip
    return out


def _strikes_after_commits(hunt: list[Try]) -> dict[str, list[int]]:
    """Per case, the commits each file had when struck: a hunt whose strikes all came before any commit is vacuous."""
    return {case: [t.seen for t in hunt if t.case == case and t.status is not None] for case in CASES}


@pytest.mark.parametrize("tries", [FAST, pytest.param(SLOW, marks=pytest.mark.slow)])
def test_kill_hunt(tmp_path: Path, tries: int) -> None:
    hunt = _hunt(tmp_path, signal.SIGKILL, tries)
    for t in hunt:
        assert t.signal == signal.SIGKILL, t  # the kill ended it, not an exit of its own
        if not t.exists:  # killed before the file was created: allowed in the first instants, nothing claimed
            assert t.mode == "early", t
            continue
        assert not t.unreadable, t  # opens with plain xarray
        assert t.status.startswith("incomplete: "), t
        assert t.rows == 0 or t.status.endswith(f"after the output at t={t.last:g} s"), t
        assert t.rows >= t.seen, t  # every commit made before the kill is kept
        assert not t.differs, t  # a prefix of the uninterrupted run, bit for bit
    for case, seen in _strikes_after_commits(hunt).items():
        assert sum(n > 0 for n in seen) >= len(seen) // 4, (case, seen)


@pytest.mark.parametrize("tries", [FAST, pytest.param(SLOW, marks=pytest.mark.slow)])
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_interrupt_hunt(tmp_path: Path, sig: int, tries: int) -> None:
    hunt = _hunt(tmp_path, sig, tries)
    for t in hunt:
        assert t.code in (3, 4), t  # exited: interrupted, or KeyboardInterrupt before the time loop
        assert t.cpu_after < CPU_AFTER_SIGNAL, t  # stopped within a step, not at the next output
        if t.code == 4:  # before the time loop: the KeyboardInterrupt itself, in the first instants, no file
            assert "KeyboardInterrupt" in t.error and t.mode == "early" and not t.exists, t
            continue
        assert t.exists and not t.unreadable, t  # opens with plain xarray
        assert t.status.startswith("interrupted at t="), t
        assert t.rows >= t.seen, t  # the interrupt keeps every row computed
        assert not t.differs, t  # a prefix of the uninterrupted run, bit for bit
    for case, seen in _strikes_after_commits(hunt).items():
        assert sum(n > 0 for n in seen) >= len(seen) // 4, (case, seen)
