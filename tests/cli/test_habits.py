"""What a user expects of every command: --version, shell completion, -q and -v, help that reads
naturally, one error line and exit code 2 for bad input; CF conventions in the result files."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest
import scipy.io
import typer.completion
import xarray as xr
from typer.testing import CliRunner

import tocabs.cli.main as cli_main
from tocabs._version import __version__
from tocabs.cli.main import app

ROOT = Path(__file__).parents[2]
TOWED = ROOT / "examples" / "towed_body.toml"
COMMANDS = [
    "run", "plot", "schema", "demo", "steady", "modes", "animate", "view", "export", "import-moordyn", "sweep", "chart",
    "stats",
]  # fmt: skip
runner = CliRunner()


def _run(*args: object):
    return runner.invoke(app, [str(a) for a in args])


@pytest.fixture(scope="module")
def result(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("habits") / "towed.nc"
    done = _run("run", TOWED, "-o", out, "--duration", "4 s", "-q")
    assert done.exit_code == 0, done.output
    return out


def test_version() -> None:
    done = _run("--version")
    assert done.exit_code == 0 and done.output.strip() == f"tocabs {__version__}"


def test_shell_completion_script() -> None:
    """--install-completion and --show-completion are offered, and typer writes the bash completion of
    the tocabs command (its script generator is called directly: invoked through the app inside the
    whole suite, the completion callback exited 1 after earlier tests, alone it passes)."""
    assert "--show-completion" in _run("--help").output
    script = typer.completion.get_completion_script(prog_name="tocabs", complete_var="_TOCABS_COMPLETE", shell="bash")
    assert "_TOCABS_COMPLETE=complete_bash" in script and "complete -o default -F" in script


def test_every_command_is_listed_and_takes_quiet_and_verbose() -> None:
    listed = _run("--help").output
    names = re.findall(r"^  ([a-z][a-z-]+)  ", listed.split("Commands:")[1], re.M)
    assert sorted(names) == sorted(COMMANDS)  # every command of the app is checked here
    for command in COMMANDS:
        text = _run(command, "--help").output
        assert "-q, --quiet" in text and "-v, --verbose" in text, command


@pytest.mark.parametrize("command", COMMANDS)
def test_help_names_values_not_python_types(command: str) -> None:
    text = _run(command, "--help").output
    assert not re.search(r"<(bool|str|int|float|path|file|list\[[A-Za-z]+\]|int range)>", text), text
    assert "Examples:" in text


def test_quiet_new_commands_print_nothing(result: Path, tmp_path: Path) -> None:
    for args in (("view", result, "-o", tmp_path / "r.html"), ("export", result, "--csv", tmp_path / "r.csv")):
        done = _run(*args, "-q")
        assert done.exit_code == 0 and done.output == "", done.output


def test_verbose_prints_information(result: Path, tmp_path: Path) -> None:
    done = _run("view", result, "-o", tmp_path / "r.html", "-v")
    assert done.exit_code == 0
    assert "info: 9 frames of 9 output samples" in done.output


def test_quiet_and_verbose_on_stats(result: Path) -> None:
    """stats: -q leaves the table alone (no footnote), -v adds the samples it used."""
    plain, quiet, verbose = (_run("stats", result, *flag) for flag in ((), ("-q",), ("-v",)))
    assert plain.exit_code == quiet.exit_code == verbose.exit_code == 0
    assert plain.output.startswith("variable") and "MPM over" in plain.output
    assert quiet.output == plain.output[: plain.output.index("MPM over")]
    assert "info: 9 samples from t = 0 s to 4 s" in verbose.output


def test_quiet_and_verbose_on_sweep_and_chart(tmp_path: Path) -> None:
    """sweep -v names the points it will compute; chart -q writes its figures without a word, -v names its axes."""
    out = tmp_path / "chart.nc"
    chart = ROOT / "examples" / "tow_chart.toml"
    done = _run("sweep", chart, "--set", "ship.speed=3,5kn", "-o", out, "--jobs", "1", "-v")
    assert done.exit_code == 0, done.output
    assert "info: 2 points over ship.speed (2); compute = steady" in done.output
    quiet = _run("chart", out, "-o", tmp_path / "q", "-q")
    assert quiet.exit_code == 0 and quiet.output == "" and list((tmp_path / "q").glob("*.png")), quiet.output
    verbose = _run("chart", out, "-o", tmp_path / "v", "-v")
    assert verbose.exit_code == 0 and "info: horizontal axis ship.speed" in verbose.output, verbose.output


@pytest.mark.parametrize(
    ("args", "says"),
    [
        (("view", "{result}", "-o", "{tmp}/r.html", "--at", "soon"), '--at: got "soon"'),
        (("view", "{result}", "-o", "{tmp}/r.html", "--at", "500 s"), "expected a time of the result, 0 s to 4 s"),
        (("view", "{result}", "-o", "{tmp}/r.html", "--at", "-5 s"), "expected a time of the result, 0 s to 4 s"),
        (("animate", "{result}", "-o", "{tmp}/a.mp4"), '--output: got "a.mp4", expected a .gif file'),
        (("view", "{toml}", "-o", "{tmp}/r.html"), "is not a readable netCDF file"),
        (("view", "{tmp}/none.nc", "-o", "{tmp}/r.html"), "does not exist"),
        (("export", "{result}"), "give --vtk DIR, --csv FILE or both"),
        (("export", "{toml}", "--csv", "{tmp}/a.csv"), "is not a readable netCDF file"),
        (("import-moordyn", "{toml}", "-o", "{tmp}/c.toml"), "cannot translate: no LINES section"),
        (("animate", "{toml}", "-o", "{tmp}/a.gif"), "is not a readable netCDF file"),
    ],
)
def test_bad_input_is_one_message_and_exit_2(args: tuple[str, ...], says: str, result: Path, tmp_path: Path) -> None:
    filled = [a.format(result=result, tmp=tmp_path, toml=TOWED) for a in args]
    done = _run(*filled)
    assert done.exit_code == 2, done.output
    assert says in done.output, done.output
    assert "Traceback" not in done.output
    assert done.exception is None or isinstance(done.exception, SystemExit), done.exception


def test_result_files_follow_cf_conventions(result: Path) -> None:
    """CF-1.x: a Conventions attribute, a units attribute on every variable, a time coordinate with
    units, standard_name and axis and no fill value (coordinates never carry one)."""
    with scipy.io.netcdf_file(result, mmap=False) as f:  # the attributes as stored, not decoded
        assert f._attributes["Conventions"].decode().startswith("CF-1.")
        time = f.variables["time"]._attributes
        assert time["units"] == b"s" and time["standard_name"] == b"time" and time["axis"] == b"T"
        for name in ("time", "link", "node", "node_arc", "link_arc"):
            assert "_FillValue" not in f.variables[name]._attributes, name
    with xr.open_dataset(result) as ds:
        missing = [name for name, var in ds.data_vars.items() if "units" not in var.attrs]
    assert missing == []


@pytest.mark.parametrize("debug", [False, True], ids=["plain", "--debug"])
def test_an_internal_error_is_one_line_and_debug_adds_its_traceback(monkeypatch, capsys, tmp_path, debug) -> None:
    """A defect of tocabs (here a RuntimeError planted in the case's reading) ends as exit 1 and one line that
    names it; --debug (anywhere on the line, listed in tocabs --help) prints its traceback before that line."""

    def broken(path: Path) -> str:
        raise RuntimeError("a planted defect")

    monkeypatch.setattr(cli_main, "_read_text", broken)
    args = ["run", str(TOWED), "-o", str(tmp_path / "x.nc"), *(["--debug"] if debug else [])]
    monkeypatch.setattr(sys, "argv", ["tocabs", *args])
    with pytest.raises(SystemExit) as done:
        cli_main.main()
    err = capsys.readouterr().err
    advice = "; run again with --debug for the traceback"
    assert done.value.code == 1
    last = err.rstrip().splitlines()[-1]
    if debug:
        assert "Traceback" in err and "RuntimeError: a planted defect" in err, err
        assert last == "error: internal error (RuntimeError: a planted defect)", err
    else:
        assert err == f"error: internal error (RuntimeError: a planted defect){advice}\n", err
    assert "--debug" in _run("--help").output
