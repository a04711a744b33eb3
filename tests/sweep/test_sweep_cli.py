"""`tocabs sweep` and `tocabs chart`: a tow chart from one command equal, bit for bit, to `tocabs steady` on
each point's own case file; failed points; bad input (exit 2, the key path named, before anything runs)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from sweep_cases import PAYOUT, TOW
from typer.testing import CliRunner

import tocabs
from tocabs.cli.main import app
from tocabs.results import open_result

runner = CliRunner()


def _run(*args: object):
    return runner.invoke(app, [str(a) for a in args])


def _open(path: Path) -> xr.Dataset:
    return open_result(path)  # sweep files (netCDF-4) and steady states (netCDF classic) alike


@pytest.fixture
def tow(tmp_path: Path) -> Path:
    path = tmp_path / "tow.toml"
    path.write_text(TOW)
    return path


def test_tow_chart_equals_steady_on_each_single_case(tow: Path, tmp_path: Path) -> None:
    """5 speeds x 4 scopes from one command; each point against the steady state of a case file written
    by hand for it (speed as given, the section at the scope's length with its links at the base link
    length, 20 m, rounded): every summary bit-identical (the same load and solve path). The four corner
    points go through `tocabs steady` and its netCDF file; the others through tocabs.load_case and
    tocabs.steady_state, which is what that command runs before it writes (writing takes ~0.3 s each)."""
    out = tmp_path / "chart.nc"
    scopes = "cables.main.length=100,150,250,400m"
    result = _run("sweep", tow, "--set", "ship.speed=2:6:5kn", "--set", scopes, "-o", out)
    assert result.exit_code == 0, result.output
    assert "20 points (5 x 4): 20 completed, 0 failed" in result.output
    ds = _open(out)
    assert ds["ship.speed"].attrs["units"] == "m/s" and ds["cables.main.length"].attrs["units"] == "m"
    assert json.loads(ds["ship.speed"].attrs["given"]) == ["2 kn", "3 kn", "4 kn", "5 kn", "6 kn"]
    assert ds["ship.speed"].values[0] == 2 * 1852 / 3600
    assert not out.with_name("chart.nc.points").exists()  # the record of points goes once the file is whole
    for i, speed in enumerate(["2 kn", "3 kn", "4 kn", "5 kn", "6 kn"]):
        for j, scope in enumerate([100.0, 150.0, 250.0, 400.0]):
            links = round(scope / 20.0)
            single = tmp_path / f"single_{i}_{j}.toml"
            text = TOW.replace('speed = "5 kn"', f'speed = "{speed}"')
            single.write_text(text.replace('length = "200 m", links = 10', f"length = {scope!r}, links = {links}"))
            if i in (0, 4) and j in (0, 3):
                steady = tmp_path / f"steady_{i}_{j}.nc"
                res = _run("steady", single, "-o", steady, "-q")
                assert res.exit_code == 0, res.output
                one = _open(steady)
            else:
                one = tocabs.steady_state(tocabs.load_case(single)).dataset
            point = ds.isel({"ship.speed": i, "cables.main.length": j})
            assert one.sizes["link"] == links
            assert point["tow_tension"].item() == one["tow_tension"][0].item()
            assert point["body_depth"].sel(body="fish").item() == one["body_depth"][0, 0].item()
            layback = one["node_position"][0, 0, 0].item() - one["body_position"][0, 0, 0].item()
            assert point["body_layback"].sel(body="fish").item() == layback
            assert point["cable_tension"].sel(cable="main").item() == one["link_tension"][0, 0].item()
            assert point["max_tension"].item() == one["link_tension"][0].max().item()
            assert point["cable_end_depth"].sel(cable="main").item() == one["node_position"][0, -1, 2].item()
    figures = tmp_path / "figures"
    res = _run("chart", out, "-o", figures)
    assert res.exit_code == 0, res.output
    assert (figures / "tow_chart.png").stat().st_size > 10_000


def test_a_point_invalid_with_the_others_fails_alone(tmp_path: Path) -> None:
    """min_length 20 m is valid with the case's max_length (25 m) and max_length 20 m with its min_length
    (1 m), so both pass the checks; the one point that combines them (max not above min) fails alone,
    with the reason."""
    case = tmp_path / "payout.toml"
    case.write_text(PAYOUT)
    out = tmp_path / "p.nc"
    result = _run("sweep", case, "--set", "payout.min_length=1,20m", "--set", "payout.max_length=20,25m", "-o", out)
    assert result.exit_code == 1, result.output
    assert "3 completed, 1 failed" in result.output
    status = _open(out)["status"]
    assert status.values.tolist()[1][1] == "completed" and status.values.tolist()[0][0] == "completed"
    bad = status.values[1, 0]
    assert bad.startswith("failed: invalid case:") and "payout.max_length" in bad and "min_length (20 m)" in bad
    assert "payout.min_length=20 m, payout.max_length=20 m" in result.output
    assert np.isnan(_open(out)["tow_tension"].values[1, 0])


@pytest.mark.parametrize(
    ("args", "named"),
    [
        (["--set", "ship.sped=2,5kn"], 'ship.sped: the value "2 kn" makes the case invalid: ship.sped: unknown key'),
        (["--set", "ship.speed=2,5parsec"], 'ship.speed: the value "2 parsec" makes the case invalid: ship.speed'),
        (["--set", "ship.speed=2,5kg"], "ship.speed"),
        (["--set", "ship.speed=1:5"], "ship.speed: got '1:5', expected a range START:STOP:COUNT"),
        (["--set", "ship.speed=2,,5 kn"], "ship.speed: got '2,,5 kn': an empty item"),
        (["--set", "cables[3].sections[0].length=100m"], "cables[3].sections[0].length: cables has 1 item(s)"),
        (["--set", "cables.tow.length=100m"], "cables.tow.length: no cable named 'tow'"),
        (["--set", "cables.main.length=-5m"], "cables.main.length: got '-5 m', expected a length > 0"),
        (["--set", "cables[0].sections[0].links=2.5"], "cables[0].sections[0].links"),
        (["--set", "bodies.fish=3"], "bodies.fish: a table, not a single value"),
        (["--set", "ship.speed"], '--set: got "ship.speed", expected KEY=VALUES'),
        (["--set", "ship.speed=2,5kn", "--zip", "ship.speed,bodies.fish.mass"], "bodies.fish.mass: zipped, but not"),
        (
            ["--set", "ship.speed=2,5kn", "--set", "bodies.fish.mass=1,2,3kg", "--zip", "ship.speed,bodies.fish.mass"],
            "ship.speed: zipped keys need as many values each (ship.speed has 2, bodies.fish.mass has 3)",
        ),
        (["--draw", "bodies.fish.mass=normal(400,20) kg"], "draws: got 0, expected the number of Monte Carlo draws"),
        (["--draw", "bodies.fish.mass=gauss(400,20)", "--draws", "3"], "bodies.fish.mass: got 'gauss(400,20)'"),
        (["--draw", "bodies.fish.mass=normal(400,-1) kg", "--draws", "3"], "normal(MEAN,SD) needs SD > 0"),
        (["--draw", "bodies.fish.mass=normal(1,1) kg", "--draws", "50"], "bodies.fish.mass: the value"),
        (["--set", "ship.speed=2kn", "--compute", "walk"], '--compute: got "walk"'),
        (["--set", "ship.speed=2kn", "--compute", "run", "--quantity", "speed"], "--quantity: outputs: got 'speed'"),
        (["--set", "ship.speed=2kn", "--duration", "ten"], "--duration"),
        ([], "nothing to sweep"),
    ],
)
def test_bad_input_exits_2_naming_the_key(tow: Path, tmp_path: Path, args: list[str], named: str) -> None:
    out = tmp_path / "bad.nc"
    result = _run("sweep", tow, "-o", out, *args)
    assert result.exit_code == 2, result.output
    assert named in result.output.replace("\n", " ")
    assert "Traceback" not in result.output
    assert not out.exists() and not out.with_name("bad.nc.points").exists()  # nothing ran


def test_chart_bad_input(tow: Path, tmp_path: Path) -> None:
    out = tmp_path / "s.nc"
    assert _run("sweep", tow, "--set", "bodies.fish.mass=300,400kg", "-o", out, "-q").exit_code == 0
    result = _run("chart", out, "-o", tmp_path / "f", "--var", "tension")
    assert result.exit_code == 2 and "no summary 'tension' in the sweep" in result.output
    result = _run("chart", out, "-o", tmp_path / "f", "--x", "ship.speed", "--var", "tow_tension")
    assert result.exit_code == 2 and '--x: got "ship.speed", expected one of the sweep\'s dimensions' in result.output
    steady = tmp_path / "one.nc"
    assert _run("steady", tow, "-o", steady, "-q").exit_code == 0
    result = _run("chart", steady, "-o", tmp_path / "f")
    assert result.exit_code == 2 and "is not a sweep" in result.output
    result = _run("chart", out, "-o", tmp_path / "f", "--var", "cable_tension")  # no ship.speed: lines
    assert result.exit_code == 0, result.output
    assert (tmp_path / "f" / "cable_tension.png").exists()


def test_sweep_table_of_the_case(tmp_path: Path) -> None:
    """[sweep] in the case file: used without --set; --set replaces the table's entry for its key; its
    draws and seed; a bad value in it is bad input naming the key."""
    case = tmp_path / "table.toml"
    case.write_text(
        TOW + '\n[sweep]\ndraws = 3\nseed = 5\nzip = [["ship.speed", "bodies.fish.mass"]]\n'
        '[sweep.set]\n"ship.speed" = "3,4 kn"\n"bodies.fish.mass" = ["300 kg", "350 kg"]\n'
        '[sweep.draw.bodies.fish]\ndrag_area = "uniform(0.3,0.5) m^2"\n'
    )
    out = tmp_path / "t.nc"
    result = _run("sweep", case, "-o", out)
    assert result.exit_code == 0, result.output
    ds = _open(out)
    assert ds["status"].dims == ("ship.speed", "draw") and ds.sizes["draw"] == 3
    assert ds["bodies.fish.drag_area"].values.tolist() == np.random.default_rng(5).uniform(0.3, 0.5, 3).tolist()
    assert ds["bodies.fish.mass"].values.tolist() == [300.0, 350.0]
    result = _run("sweep", case, "-o", out, "--set", "ship.speed=5,6kn", "--draws", "2", "--force")
    assert result.exit_code == 0, result.output
    ds = _open(out)
    assert json.loads(ds["ship.speed"].attrs["given"]) == ["5 kn", "6 kn"] and ds.sizes["draw"] == 2
    case.write_text(TOW + '\n[sweep.set]\n"ship.speed" = "3,4 furlongs"\n')
    result = _run("sweep", case, "-o", tmp_path / "bad.nc")
    assert result.exit_code == 2 and 'ship.speed: the value "3 furlongs" makes the case invalid' in result.output
    case.write_text(TOW + '\n[sweep]\ndraws = -1\n[sweep.set]\n"ship.speed" = "3 kn"\n')
    result = _run("sweep", case, "-o", tmp_path / "bad.nc")
    assert result.exit_code == 2 and "sweep.draws: got -1, expected at least 0" in result.output


def test_steady_summary_prints_depth_and_layback(tow: Path, tmp_path: Path) -> None:
    out = tmp_path / "one.nc"
    result = _run("steady", tow, "-o", out)
    assert result.exit_code == 0, result.output
    one = _open(out)
    layback = one["node_position"][0, 0, 0].item() - one["body_position"][0, 0, 0].item()
    assert f"fish at depth {one['body_depth'][0, 0].item():.4g} m, layback {layback:.4g} m" in result.output
