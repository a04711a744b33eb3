"""Killing a long `tocabs run` midway leaves a netCDF file that xarray opens, with the steps so far."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

EXAMPLE = Path(__file__).parents[2] / "examples" / "towed_body.toml"


@pytest.mark.slow
def test_killed_run_leaves_a_readable_file(tmp_path: Path) -> None:
    """SIGKILL (no chance to clean up) after a few appends, between two of them (appends take ~50 ms of
    each ~1 s chunk; a kill inside an append can still damage the HDF5 file, which is why the test
    waits for the file to be quiet)."""
    out = tmp_path / "long.nc"
    cmd = [sys.executable, "-m", "tocabs", "run", str(EXAMPLE), "-o", str(out), "--duration", "200000 s", "-q"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        bursts, last, changed, counted = 0, None, 0.0, True
        deadline = time.monotonic() + 240.0
        while time.monotonic() < deadline and proc.poll() is None:
            stamp = out.stat().st_mtime_ns if out.exists() else None
            now = time.monotonic()
            if stamp is not None and stamp != last:
                last, changed, counted = stamp, now, False
            elif not counted and now - changed > 0.3:  # a write (a burst of changes) has finished
                bursts, counted = bursts + 1, True
                if bursts >= 3:  # the next append is ~1 s away: kill between two appends
                    break
            time.sleep(0.005)
        assert proc.poll() is None, proc.stderr.read().decode()
        assert bursts >= 3, "the run never appended to its results file"
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    with xr.open_dataset(out) as ds:
        assert ds.attrs["status"].startswith("incomplete")
        n = ds.sizes["time"]
        assert n > 2 and ds.time.values[-1] < 200000.0
        np.testing.assert_allclose(np.diff(ds.time.values), 0.5)  # every output step up to the last write
        assert np.isfinite(ds.tow_tension.values).all()
