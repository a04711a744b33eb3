"""`tocabs` commands: run (every example, shortened), failures and exit codes, plot, schema, help; the
demo is tested with the paper's example (tests/examples/test_kamman_huston.py)."""

from __future__ import annotations

import io
import json
from importlib.resources import files
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from rich.console import Console
from typer.testing import CliRunner

from tocabs.cli import main
from tocabs.cli.demo import DEMO_CASE
from tocabs.cli.errors import typed_seconds
from tocabs.cli.main import app
from tocabs.results import open_result

ROOT = Path(__file__).parents[2]
EXAMPLES = sorted((ROOT / "examples").glob("*.toml"))
TOWED = ROOT / "examples" / "towed_body.toml"
runner = CliRunner()


def _run(*args: str):
    return runner.invoke(app, [str(a) for a in args])


def test_all_four_examples_are_there() -> None:
    assert {p.stem for p in EXAMPLES} >= {"towed_body", "tethered_buoy", "helicopter_tow", "ship_turn"}
    assert "kamman_huston_autopilot" in {p.stem for p in EXAMPLES}  # the case with [[controllers]]


@pytest.mark.parametrize("example", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_example_runs_shortened(example: Path, tmp_path: Path) -> None:
    out = tmp_path / f"{example.stem}.nc"
    result = _run("run", example, "-o", out, "--duration", "2 s")
    assert result.exit_code == 0, result.output
    lines = [line for line in result.output.splitlines() if not line.startswith("warning: compiling kernels")]
    assert lines[0].startswith("completed: 2 s simulated")  # the first run in a cold cache also says it compiles
    assert f"results in {out}" in result.output
    ds = open_result(out)  # variables over an empty dimension (no surfaces) put back
    assert ds.attrs["status"] == "completed"
    assert float(ds["time"][-1]) == 2.0
    assert ds.attrs["case"] == example.read_text()
    commanded = bool(np.isfinite(ds["control_command"].values).any())
    assert commanded == ("[[controllers]]" in example.read_text())  # run passes the case's autopilots


def test_summary_names_tension_and_body_depth(tmp_path: Path) -> None:
    result = _run("run", TOWED, "-o", tmp_path / "a.nc", "--duration", "1 s", "--output-interval", "0.25 s")
    assert result.exit_code == 0, result.output
    assert "final tow tension" in result.output and "fish at depth" in result.output
    with xr.open_dataset(tmp_path / "a.nc") as ds:
        assert ds.sizes["time"] == 5


def test_quiet_prints_nothing(tmp_path: Path) -> None:
    result = _run("run", TOWED, "-o", tmp_path / "a.nc", "--duration", "1 s", "-q")
    assert result.exit_code == 0 and result.output == ""
    assert (tmp_path / "a.nc").exists()


def test_progress_bar_on_a_terminal(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    terminal = Console(file=io.StringIO(), force_terminal=True)
    monkeypatch.setattr(main, "_stderr_console", lambda: terminal)
    monkeypatch.setattr(main, "PROGRESS_AFTER", 0.0)
    result = _run("run", TOWED, "-o", tmp_path / "a.nc", "--duration", "20 s")
    assert result.exit_code == 0, result.output
    assert "simulating" in terminal.file.getvalue() and "real time" in terminal.file.getvalue()
    assert result.output.startswith("completed")  # the bar is not in the output


def test_no_progress_bar_off_a_terminal(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(main, "PROGRESS_AFTER", 0.0)
    result = _run("run", TOWED, "-o", tmp_path / "a.nc", "--duration", "2 s")
    assert result.exit_code == 0 and result.output.startswith("completed")


def test_failed_simulation_exits_1_and_keeps_partial_results(tmp_path: Path) -> None:
    case = tmp_path / "violent.toml"
    case.write_text(TOWED.read_text().replace('start = "straight"', 'start = "straight"\nmethod = "rk4"\nstep = "2 s"'))
    out = tmp_path / "violent.nc"
    result = _run("run", case, "-o", out, "--duration", "10 s")
    assert result.exit_code == 1, result.output
    assert "Traceback" not in result.output
    assert f"saved in {out}" in result.output
    lines = [line for line in result.output.splitlines() if not line.startswith("warning: compiling kernels")]
    assert len(lines) == 1 and lines[0].startswith("error: the run failed at t="), result.output  # (the run's own
    # log record said it too: "error: simulation failed at t=...", a line before)
    with xr.open_dataset(out) as ds:
        assert ds.attrs["status"].startswith("failed at t=")


@pytest.mark.parametrize(
    ("flag", "value", "named"),
    [
        ("--duration", "5 kg", "--duration"),
        ("--duration", "-5 s", '--duration: got "-5 s", expected a positive number in s'),  # the option typed,
        ("--output-interval", "0.7 s", '--output-interval: got "0.7 s"'),  # not the case key it replaces
    ],
)
def test_bad_override_exits_2(flag: str, value: str, named: str, tmp_path: Path) -> None:
    result = _run("run", TOWED, "-o", tmp_path / "a.nc", "--duration", "3 s", flag, value)
    assert result.exit_code == 2, result.output
    assert named in result.output and "Traceback" not in result.output


def test_the_checks_of_the_case_see_the_duration_typed(tmp_path: Path) -> None:
    """A reel-in at 20 ft/s from 1 s, in feed mode, holds for a run of 10 s (57.9 m of the 89.3 m above the
    minimum length) but not for the file's 120 s: --duration "10 s" runs it; before, the case was checked for
    the file's duration first and refused with the same figure ("728.472 m reeled in") whatever was typed."""
    text = TOWED.read_text() + (
        '\n[payout]\ncable = "main"\nmode = "feed"\nrate = [["0 s", "0 ft/s"], ["1 s", "-20 ft/s"]]\n'
        'min_length = "1 ft"\nmax_length = "10 ft"\n'
    )
    case = tmp_path / "reel.toml"
    case.write_text(text)
    refused = _run("run", case, "-o", tmp_path / "a.nc")
    assert refused.exit_code == 2 and 'payout.rate: got "728.472 m reeled in", expected at most 89.3064 m' in (
        refused.output
    ), refused.output
    longer = _run("run", case, "-o", tmp_path / "b.nc", "--duration", "20 s")  # 118.9 m: refused for 20 s
    assert longer.exit_code == 2 and 'got "118.872 m reeled in"' in longer.output, longer.output
    done = _run("run", case, "-o", tmp_path / "c.nc", "--duration", "10 s", "-q")
    assert done.exit_code == 0, done.output
    with xr.open_dataset(tmp_path / "c.nc") as ds:
        assert ds.attrs["status"] == "completed" and float(ds.time[-1]) == 10.0


def test_a_bare_number_on_the_command_line_is_seconds(tmp_path: Path) -> None:
    """A shell passes 2 and "2" alike, so a time typed on the command line may be a bare number, in s (a case
    file refuses a quoted number without its unit); it was refused here with advice a shell cannot follow."""
    result = _run("run", TOWED, "-o", tmp_path / "a.nc", "--duration", "2", "--output-interval", "0.5")
    assert result.exit_code == 0, result.output
    with xr.open_dataset(tmp_path / "a.nc") as ds:
        assert ds.time.values.tolist() == [0.0, 0.5, 1.0, 1.5, 2.0]


@pytest.mark.parametrize(("text", "seconds"), [("30", 30.0), ("1.5e1", 15.0), ("30 s", 30.0), ("2 min", 120.0)])
def test_typed_seconds(text: str, seconds: float) -> None:
    assert typed_seconds(text) == seconds


@pytest.mark.parametrize(("text", "why"), [("nan", "not finite"), ("inf", "not finite"), ("5 kg", "kg"),
                                           ("soon", "cannot read")])  # fmt: skip
def test_typed_seconds_refuses_what_is_no_time(text: str, why: str) -> None:
    with pytest.raises(ValueError, match=why):
        typed_seconds(text)


def test_missing_case_file_exits_2(tmp_path: Path) -> None:
    result = _run("run", tmp_path / "nosuch.toml", "-o", tmp_path / "a.nc")
    assert result.exit_code == 2 and "Traceback" not in result.output


def test_warnings_are_printed(tmp_path: Path) -> None:
    case = tmp_path / "deg.toml"
    case.write_text(TOWED.read_text().replace('heading = "0 deg"', "heading = 90"))
    result = _run("run", case, "-o", tmp_path / "a.nc", "--duration", "1 s")
    assert result.exit_code == 0
    assert "warning: ship.heading: 90 is read as 90 rad" in result.output


def test_plot_overlays_results_and_draws_shapes(tmp_path: Path) -> None:
    for name, method in (("dopri5", "dopri5"), ("rk4", "rk4")):
        case = tmp_path / f"{name}.toml"
        case.write_text(TOWED.read_text().replace('start = "straight"', f'start = "straight"\nmethod = "{method}"'))
        assert _run("run", case, "-o", tmp_path / f"{name}.nc", "--duration", "2 s", "-q").exit_code == 0
    figs = tmp_path / "figs"
    result = _run(
        "plot", tmp_path / "dopri5.nc", tmp_path / "rk4.nc", "-o", figs,
        "--var", "tow_tension", "--var", "link_tension:link=-1", "--var", "node_position:node=-1,axis=z",
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    expected = {
        "tow_tension.png", "link_tension_link_-1.png", "node_position_node_-1_axis_z.png",
        "dopri5_shape_side.png", "dopri5_shape_top.png", "rk4_shape_side.png", "rk4_shape_top.png",
    }  # fmt: skip
    assert {p.name for p in figs.iterdir()} == expected
    assert all((figs / name).stat().st_size > 10_000 for name in expected)
    assert f"wrote {figs / 'tow_tension.png'}" in result.output


def test_plot_default_variables(tmp_path: Path) -> None:
    assert _run("run", TOWED, "-o", tmp_path / "a.nc", "--duration", "1 s", "-q").exit_code == 0
    result = _run("plot", tmp_path / "a.nc", "-o", tmp_path)
    assert result.exit_code == 0, result.output
    assert (tmp_path / "tow_tension.png").exists() and (tmp_path / "body_depth.png").exists()


@pytest.mark.parametrize(
    ("spec", "says"),
    [
        ("nosuch", "no variable 'nosuch'"),
        ("link_tension", "link_tension:link=0"),
        ("link_tension:linc=0", "no dimension 'linc'"),
        ("link_tension:link=999", "no link 999"),
        ("link_tension:link", "NAME:DIM=VALUE"),
    ],
)
def test_plot_bad_variable_exits_2(spec: str, says: str, tmp_path: Path) -> None:
    assert _run("run", TOWED, "-o", tmp_path / "a.nc", "--duration", "1 s", "-q").exit_code == 0
    result = _run("plot", tmp_path / "a.nc", "-o", tmp_path / "figs", "--var", spec)
    assert result.exit_code == 2, result.output
    assert says in result.output and "Traceback" not in result.output


def test_plot_refuses_a_file_that_is_not_a_result(tmp_path: Path) -> None:
    result = _run("plot", TOWED, "-o", tmp_path)
    assert result.exit_code == 2 and "cannot read the results" in result.output


def test_schema_prints_the_json_schema() -> None:
    result = _run("schema")
    assert result.exit_code == 0
    schema = json.loads(result.output)
    assert {"simulation", "environment", "ship", "cable_types", "cables", "bodies"} <= set(schema["properties"])
    assert schema["additionalProperties"] is False


def test_packaged_examples_are_the_examples() -> None:
    packaged = [p for p in (files("tocabs") / "examples").iterdir() if p.name.endswith(".toml")]
    assert DEMO_CASE in {p.name for p in packaged}  # `tocabs demo` runs the packaged copy (tests/examples)
    for case in packaged:
        assert case.read_bytes() == (ROOT / "examples" / case.name).read_bytes(), case.name


@pytest.mark.parametrize("command", [[], ["run"], ["plot"], ["schema"], ["demo"]])
def test_help_shows_examples(command: list[str]) -> None:
    result = _run(*command, "--help")
    assert result.exit_code == 0
    assert "Examples" in result.output and "tocabs " in result.output
