"""`tocabs steady`, `tocabs modes` (issue 6) and `tocabs animate` (issue 5)."""

from __future__ import annotations

from pathlib import Path

import xarray as xr
from typer.testing import CliRunner

from tocabs.cli.main import app

EXAMPLE = str(Path(__file__).parents[2] / "examples" / "towed_body.toml")
runner = CliRunner()


def test_steady_writes_a_one_instant_result(tmp_path: Path) -> None:
    out = tmp_path / "steady.nc"
    result = runner.invoke(app, ["steady", EXAMPLE, "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert "steady state: tow tension" in result.output
    with xr.open_dataset(out) as ds:
        assert ds.sizes["time"] == 1 and ds.attrs["analysis"] == "steady_state"
        assert float(ds.tow_tension[0]) > 0


def test_modes_prints_a_table_and_plots_shapes(tmp_path: Path) -> None:
    result = runner.invoke(app, ["modes", EXAMPLE, "-n", "3", "--plot", str(tmp_path)])
    assert result.exit_code == 0, result.output
    lines = [line for line in result.output.splitlines() if line.strip()[:1].isdigit()]
    assert len(lines) == 3
    omegas = [float(line.split()[1]) for line in lines]
    assert omegas == sorted(omegas) and omegas[0] > 0
    assert sorted(p.name for p in tmp_path.glob("mode_*.png")) == ["mode_0.png", "mode_1.png", "mode_2.png"]


def test_no_equilibrium_is_a_clear_failure(tmp_path: Path) -> None:
    """A buoyant body hung from a point above the free surface has no taut steady state: exit 1 with a
    message, no traceback."""
    case = tmp_path / "kite.toml"
    case.write_text(
        """
[environment]
free_surface = "0 m"
[ship]
tow_point = ["0 m", "0 m", "-10 m"]
[cable_types.line]
diameter = "0.01 m"
mass_per_length = "0.1 kg/m"
[[cables]]
name = "line"
sections = [{ type = "line", length = "20 m", links = 10 }]
to = "float"
[bodies.float]
kind = "point"
mass = "10 kg"
volume = "0.1 m^3"
drag_area = "0.1 m^2"
"""
    )
    result = runner.invoke(app, ["steady", str(case), "-o", str(tmp_path / "s.nc")])
    assert result.exit_code == 1, result.output
    assert "Traceback" not in result.output and "error:" in result.output
    # a run that starts there has no results to keep: its SimulationError is a failed run, exit 1
    run = runner.invoke(app, ["run", str(case), "-o", str(tmp_path / "r.nc"), "--duration", "1 s"])
    assert run.exit_code == 1, run.output
    assert "Traceback" not in run.output and "error: no steady state" in run.output


def test_animate_writes_a_gif(tmp_path: Path) -> None:
    run = runner.invoke(app, ["run", EXAMPLE, "-o", str(tmp_path / "r.nc"), "--duration", "10 s", "-q"])
    assert run.exit_code == 0, run.output
    result = runner.invoke(app, ["animate", str(tmp_path / "r.nc"), "-o", str(tmp_path / "r.gif"), "--frames", "5"])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "r.gif").stat().st_size > 1000
    bad = runner.invoke(app, ["animate", str(tmp_path / "r.nc"), "-o", str(tmp_path / "x.gif"), "--view", "front"])
    assert bad.exit_code == 2 and "Traceback" not in bad.output
