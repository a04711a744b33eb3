"""Sweeps on a real dask.distributed cluster (equal to the local run), and faults: a worker killed
mid-sweep keeps the finished points, and --resume computes only the missing ones."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import pytest
import xarray as xr
from sweep_cases import HEAVED, TOW
from typer.testing import CliRunner

from tocabs.cli.main import app
from tocabs.sweeps.journal import journal_path

runner = CliRunner()


def _open(path: Path) -> xr.Dataset:
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return ds.load()


def _points(path: Path) -> int:
    """Complete point lines in a record of points (after its header)."""
    text = path.read_text() if path.exists() else ""
    return max(0, text.count("\n") - 1)


@pytest.mark.slow
def test_dask_cluster_equals_local(tmp_path: Path) -> None:
    """A LocalCluster of 2 worker processes through --scheduler: steady and dynamic points identical to
    the default local run (the same function on the same data)."""
    distributed = pytest.importorskip("distributed")
    case = tmp_path / "heaved.toml"
    case.write_text(HEAVED)
    args = ["sweep", str(case), "--set", "ship.speed=3,5kn", "--set", "bodies.fish.mass=300,400kg", "-q"]
    args += ["--zip", "ship.speed,bodies.fish.mass"]  # two points: the cluster's start dominates
    dynamic = ["--compute", "run", "--duration", "12 s"]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        for name, extra in (("steady", []), ("run", dynamic)):
            remote = tmp_path / f"{name}_dask.nc"
            result = runner.invoke(app, [*args, *extra, "-o", str(remote), "--scheduler", cluster.scheduler_address])
            assert result.exit_code == 0, result.output
            local = tmp_path / f"{name}_local.nc"
            assert runner.invoke(app, [*args, *extra, "-o", str(local)]).exit_code == 0
            xr.testing.assert_identical(_open(remote), _open(local))
            assert set(_open(remote)["status"].values.ravel()) == {"completed"}


def test_unreachable_scheduler_is_bad_input(tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    case = tmp_path / "tow.toml"
    case.write_text(TOW)
    result = runner.invoke(app, ["sweep", str(case), "--set", "ship.speed=3kn", "-o", str(tmp_path / "s.nc"),
                                 "--scheduler", "nonsense://nowhere"])  # fmt: skip
    assert result.exit_code == 2, result.output
    assert "--scheduler: cannot connect to the Dask scheduler at 'nonsense://nowhere'" in result.output


@pytest.mark.slow
def test_killed_worker_keeps_finished_points_and_resume_computes_the_rest(tmp_path: Path) -> None:
    """SIGKILL one of the two local worker processes once a few points are recorded: the sweep stops
    (exit 1) with the finished points in the record and in the file (the rest "not computed");
    --resume computes only the missing points, and the whole equals an uninterrupted sweep."""
    psutil = pytest.importorskip("psutil")
    case = tmp_path / "tow.toml"
    case.write_text(TOW.replace("links = 10", "links = 60"))  # ~10 ms a point: the sweep lasts a while
    out = tmp_path / "mc.nc"
    args = ["sweep", str(case), "--draw", "bodies.fish.mass=uniform(300,500) kg", "--draws", "150", "--jobs", "2"]
    command = [sys.executable, "-m", "tocabs", *args, "-q", "-o", str(out)]
    proc = subprocess.Popen(command, stderr=subprocess.PIPE, text=True)
    record = journal_path(out)
    try:
        deadline = time.monotonic() + 120
        while _points(record) < 4 and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.01)
        assert proc.poll() is None, f"the sweep ended before a worker could be killed: {proc.stderr.read()}"
        workers = psutil.Process(proc.pid).children()
        assert len(workers) == 2
        workers[0].kill()
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 1, err
    assert "a worker process died" in err and "--resume computes the rest" in err
    kept = _points(record)
    assert 4 <= kept < 150
    partial = _open(out)
    assert partial.attrs["completed"] == kept and partial.attrs["not_computed"] == 150 - kept
    result = runner.invoke(app, [*args, "-o", str(out), "--resume"])
    assert result.exit_code == 0, result.output
    assert f"({kept} kept from before)" in result.output
    whole = _open(out)
    assert whole.attrs["completed"] == 150 and not record.exists()
    fresh = tmp_path / "fresh.nc"
    assert runner.invoke(app, [*args, "-q", "-o", str(fresh)]).exit_code == 0
    for name in whole.data_vars:
        xr.testing.assert_identical(whole[name], _open(fresh)[name])
