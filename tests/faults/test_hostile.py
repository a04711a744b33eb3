"""Findings of a hostile test of main, each refused before any work with one message naming the key
path (or option, or argument), the value and what is expected: exit 2 on the command line, never a
traceback. Commands run in this process through the console entry point ``main()``."""

from __future__ import annotations

import os
import sys
from dataclasses import replace
from pathlib import Path

import pytest

import tocabs
import tocabs.cli.main as cli
from tocabs import Cable, CableType, LiftingSurface, PointBody, RigidBody, Section, Ship, SimulationSettings, System
from tocabs.control import DepthAutopilot
from tocabs.model import ModelError
from tocabs.model.waves import Waves
from tocabs.sweeps.spec import SweepError, parse_values

ROOT = Path(__file__).parents[2]
TOWED = ROOT / "examples" / "towed_body.toml"


def _tocabs(capsys, *args: object) -> tuple[int, str]:
    """Run the command line in this process: (exit code, the last error line)."""
    argv, sys.argv = sys.argv, ["tocabs", *map(str, args)]
    try:
        cli.main()
        code = 0
    except SystemExit as e:
        code = int(e.code or 0)
    finally:
        sys.argv = argv
    err = capsys.readouterr().err
    assert "Traceback" not in err
    errors = [line for line in err.splitlines() if line.startswith("error: ")]
    return code, errors[-1] if errors else ""


def _case(tmp_path: Path, old: str, new: str) -> Path:
    text = TOWED.read_text()
    assert old in text
    path = tmp_path / "case.toml"
    path.write_text(text.replace(old, new))
    return path


@pytest.fixture
def no_run(monkeypatch):
    """Fail the test if a command gets as far as simulating (the refusal must come before)."""
    monkeypatch.setattr(cli, "simulate", lambda *a, **k: pytest.fail("the run started"))


def test_a_diameter_whose_area_overflows_is_bad_input(capsys, tmp_path: Path, no_run) -> None:
    """1e308 m gave an OverflowError traceback in build_topology (d**2); now the case file's bounds refuse it,
    and a model built in Python is refused by the cable type (docs/case-file.md, "Bounds")."""
    case = _case(tmp_path, 'diameter = "0.68 in"', 'diameter = "1e308 m"')
    code, err = _tocabs(capsys, "run", case, "-o", tmp_path / "out.nc")
    assert code == 2
    assert 'cable_types.armored.diameter: got "1e308 m", expected a length > 0' in err and "at most 1e+07 m" in err
    with pytest.raises(ModelError, match=r"armored\.diameter: got 1e\+308, expected a diameter in m whose square is"):
        CableType("armored", diameter=1e308, mass_per_length=1.0)


def test_a_ship_faster_than_sound_is_bad_input(capsys, tmp_path: Path, no_run) -> None:
    """1e6 kn made the run crawl (ever smaller steps through meaningless forces); refused up front, by the
    bound on every speed (1e4 m/s) and, below it, by the speed of sound in the fluid."""
    case = _case(tmp_path, '[["0 s", "8 kn"], ["60 s", "8 kn"]', '[["0 s", "1e6 kn"], ["60 s", "8 kn"]')
    code, err = _tocabs(capsys, "run", case, "-o", tmp_path / "out.nc")
    assert code == 2
    assert 'ship.speed[0][1]: got "1e6 kn", expected a speed' in err and "at most 10000 m/s" in err, err
    case = _case(tmp_path, '[["0 s", "8 kn"], ["60 s", "8 kn"]', '[["0 s", "3000 kn"], ["60 s", "8 kn"]')
    code, err = _tocabs(capsys, "run", case, "-o", tmp_path / "out.nc")
    assert code == 2
    assert "ship.speed: got [1543.33" in err and "expected speeds below the speed of sound in water (1480 m/s)" in err


def _winged() -> System:
    wing = LiftingSurface("wing", area=0.12, span_axis=(0, -1, 0), controlled=True, max_deflection=0.3)
    body = RigidBody("fish", mass=50.0, inertia=(2.0, 8.0, 8.0), length=1.5, volume=0.04, surfaces=(wing,))
    return System(
        (Cable("tow", (Section("wire", 30.0, 10),), body="fish"),),
        (CableType("wire", diameter=0.01, mass_per_length=0.2),),
        (body,),
        ship=Ship(speed=3.0),
        simulation=SimulationSettings(duration=1.0, output_interval=0.1),
    )


@pytest.mark.parametrize(
    ("body", "surface", "message"),
    [
        ("fish", "fish.rudder", "controllers[0] ('depth') surface: got 'fish.rudder' (a str), expected one of the "
                                "controlled surfaces: fish.wing"),
        ("fsh", "fish.wing", "controllers[0] ('depth') body: got 'fsh' (a str), expected one of the rigid bodies: "
                             "fish"),
    ],
)  # fmt: skip
def test_an_autopilot_of_a_missing_surface_is_refused_before_the_run(
    monkeypatch, body: str, surface: str, message: str
) -> None:
    """It failed at t = 0 of the run (after the steady start); now simulate refuses it at once."""
    import tocabs.analysis.simulate as sm

    monkeypatch.setattr(sm, "Run", lambda *a, **k: pytest.fail("the run started"))
    pilot = DepthAutopilot("depth", body, surface, setpoint=10.0, kp=1.0)
    with pytest.raises(ValueError) as info:
        tocabs.simulate(_winged(), controllers=[pilot])
    assert str(info.value) == "simulate(): " + message


@pytest.mark.parametrize(("count", "error"), [(0, ValueError), (-1, ValueError), (1.5, TypeError)])
def test_modes_count_is_checked(count: object, error: type) -> None:
    lin = tocabs.linearize(_winged())
    with pytest.raises(error, match=f"LinearModel.modes\\(\\): count: got {count!r} .*expected an integer >= 1"):
        lin.modes(count=count)
    assert lin.modes(count=1).sizes["mode"] == 1


def test_an_output_that_is_a_folder_is_refused_before_the_run(capsys, tmp_path: Path, no_run) -> None:
    code, err = _tocabs(capsys, "run", TOWED, "-o", tmp_path)
    assert code == 2
    assert err == f"error: the output {tmp_path} is a folder, expected a file name"


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write into any folder: the refusal cannot be seen as root")
def test_an_output_in_a_folder_that_cannot_be_written_is_refused_before_the_run(
    capsys, tmp_path: Path, no_run
) -> None:
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    code, err = _tocabs(capsys, "run", TOWED, "-o", locked / "out.nc")
    assert code == 2
    assert f"the folder {locked} of the output {locked / 'out.nc'} cannot be written" in err


@pytest.mark.parametrize(
    ("option", "value", "message"),
    [
        ("--duration", "-5 s", 'error: --duration: got "-5 s", expected a positive number in s'),
        ("--duration", "0 s", 'error: --duration: got "0 s", expected a positive number in s'),
        ("--output-interval", "500 s", 'error: --output-interval: got "500 s", expected at most the duration'),
    ],
)
def test_override_errors_name_the_option_typed(
    capsys, tmp_path: Path, no_run, option: str, value: str, message: str
) -> None:
    """They named simulation.duration, a key the user never typed."""
    code, err = _tocabs(capsys, "run", TOWED, "-o", tmp_path / "out.nc", option, value)
    assert code == 2
    assert err.startswith(message), err


def test_a_sweep_range_of_one_value_must_not_span(capsys, tmp_path: Path) -> None:
    """START:STOP:1 with START != STOP silently kept START; it is refused (one value cannot span a
    range), while START:START:1 stays the single value."""
    with pytest.raises(SweepError, match="one value cannot span 2 to 8; give COUNT >= 2, or the single value 2 kn"):
        parse_values("ship.speed", "2:8:1 kn")
    assert parse_values("ship.speed", "2:2:1 kn") == ("2 kn",)
    code, err = _tocabs(capsys, "sweep", TOWED, "--set", "ship.speed=2:8:1 kn", "-o", tmp_path / "s.nc")
    assert code == 2
    assert "ship.speed: got '2:8:1 kn': one value cannot span 2 to 8" in err
    assert not (tmp_path / "s.nc").exists()


def test_a_rao_file_that_is_not_utf8_is_bad_input(capsys, tmp_path: Path, no_run) -> None:
    """A UTF-16 RAO table gave an internal error (UnicodeDecodeError); now the key is named."""
    survey = ROOT / "examples" / "survey_tow_sea_state.toml"
    (tmp_path / "rao16.csv").write_text((ROOT / "examples" / "survey_vessel_rao.csv").read_text(), encoding="utf-16")
    case = tmp_path / "survey.toml"
    case.write_text(survey.read_text().replace('rao = "survey_vessel_rao.csv"', 'rao = "rao16.csv"'))
    code, err = _tocabs(capsys, "run", case, "-o", tmp_path / "out.nc")
    assert code == 2
    assert 'ship.motion.rao: got "rao16.csv", expected a CSV text file in UTF-8' in err


def test_a_steady_state_that_cannot_be_computed_fails_honestly(capsys, tmp_path: Path, monkeypatch) -> None:
    """A 1e30 kg body divided by zero inside the steady solver (an internal error); now the steady
    state fails with its reason, exit 1 (the model is valid; its balance is not computable). A case file
    cannot give that mass (beyond the bounds, exit 2); a model built in Python can, as here."""
    system = tocabs.load_case(TOWED)
    heavy = replace(system, bodies=(replace(system.bodies[0], mass=1e30),))
    monkeypatch.setattr(cli, "load_case_text", lambda *a, **k: heavy)
    code, err = _tocabs(capsys, "steady", TOWED, "-o", tmp_path / "out.nc")
    assert code == 1
    assert "the balance cannot be computed" in err


def test_an_interrupt_inside_a_command_before_the_time_loop_is_one_line(capsys, tmp_path: Path, monkeypatch) -> None:
    """A KeyboardInterrupt raised inside a command before the time loop (the steady start, say) came out
    as a silent exit 130 (typer's own mapping); now it is exit 1 with one line."""
    monkeypatch.setattr(cli, "simulate", lambda *a, **k: (_ for _ in ()).throw(KeyboardInterrupt))
    out = tmp_path / "out.nc"
    code, err = _tocabs(capsys, "run", TOWED, "-o", out)
    assert code == 1
    assert err == ("error: interrupted before the time loop (while loading, compiling or finding the steady start); "
                   f"no results were written to {out}")  # fmt: skip
    assert not out.exists()
    monkeypatch.setattr(cli, "steady_state", lambda *a, **k: (_ for _ in ()).throw(KeyboardInterrupt))
    code, err = _tocabs(capsys, "steady", TOWED, "-o", out)  # any other command: typer's silent 130 is mapped
    assert code == 1
    assert err == "error: interrupted while no time loop was running; nothing more was written"
    assert not out.exists()


SURVEY = ROOT / "examples" / "survey_tow_sea_state.toml"


def _survey(tmp_path: Path, old: str, new: str) -> Path:
    text = SURVEY.read_text()
    assert old in text
    path = tmp_path / "survey.toml"
    path.write_text(text.replace(old, new))
    (tmp_path / "survey_vessel_rao.csv").write_text((ROOT / "examples" / "survey_vessel_rao.csv").read_text())
    return path


@pytest.fixture
def no_work(monkeypatch):
    """Fail the test if a run or a steady state gets as far as preparing its arrays."""
    import tocabs.analysis.linearize as lz
    import tocabs.analysis.simulate as sm
    import tocabs.analysis.steady as st

    for module in (sm, st, lz):
        monkeypatch.setattr(module, "prepare", lambda *a, **k: pytest.fail("the work started"))
    monkeypatch.setattr(sm, "prepare_run", lambda *a, **k: pytest.fail("the work started"))  # a run's arrays


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("components = 200", "components = 100000000000",
         "error: waves.components: got 100000000000, which needs about "),
        ('speed = "4 kn"', 'speed = [["0 s", "4 kn"], ["1e10 s", "4 kn"]]',
         "error: ship.speed: got a last breakpoint at t=1e+10 s (the ship's track under waves is kept every 0.5 s), "
         "which needs about "),
    ],
)  # fmt: skip
def test_sea_sizes_beyond_the_memory_are_refused_before_work(
    capsys, tmp_path: Path, no_work, old: str, new: str, message: str
) -> None:
    """components = 1e11 (and a ship track to t = 1e10 s under waves) ended as "out of memory" after the
    work had started (or at the case's loading, realising the sea for its RAO check); now the run is
    refused before any array is made, naming the key, the value and what the machine allows."""
    code, err = _tocabs(capsys, "run", _survey(tmp_path, old, new), "-o", tmp_path / "out.nc")
    assert code == 1
    assert err.startswith(message), err
    assert "GiB available: expected at most about " in err and err.endswith("on this machine")
    assert not (tmp_path / "out.nc").exists()


@pytest.mark.parametrize("command", ["run", "steady", "modes"])
def test_links_beyond_the_memory_are_refused_before_work(capsys, tmp_path: Path, no_work, command: str) -> None:
    case = _case(tmp_path, "links = 50", "links = 1000000000")
    out = ["-o", tmp_path / "out.nc"] if command != "modes" else []
    code, err = _tocabs(capsys, command, case, *out)
    assert code == 1
    assert err.startswith("error: cables[0].sections[0].links: got 1000000000 (1000000000 links in all), which needs "
                          "about "), err  # fmt: skip
    assert "links in all on this machine" in err


def test_the_memory_refusal_in_python_names_the_key(no_work) -> None:
    from tocabs.analysis.resources import ResourceError

    system = tocabs.load_case(SURVEY)
    big = replace(system, waves=replace(system.waves, components=10**11))
    with pytest.raises(ResourceError, match=r"^waves\.components: got 100000000000, "):
        tocabs.simulate(big)


def test_a_controller_declaring_a_missing_surface_is_refused_before_the_run(monkeypatch) -> None:
    """A law other than the autopilots named its surfaces only when called, at t = 0 of the run (after
    the steady start); the surfaces it declares are checked by simulate at once."""
    import tocabs.analysis.simulate as sm
    from tocabs.control import Controller

    monkeypatch.setattr(sm, "Run", lambda *a, **k: pytest.fail("the run started"))
    mine = Controller("mine", 0.1, lambda s: {"fish.rudder": 0.0}, surfaces=["fish.wing", "fish.rudder"])
    with pytest.raises(ValueError) as info:
        tocabs.simulate(_winged(), controllers=[mine])
    assert str(info.value) == ("simulate(): controllers[0] ('mine') surfaces[1]: got 'fish.rudder' (a str), expected "
                               "one of the controlled surfaces: fish.wing")  # fmt: skip
    with pytest.raises(TypeError, match=r"Controller 'mine': surfaces: got 'fish.wing', expected a list"):
        Controller("mine", 0.1, lambda s: {}, surfaces="fish.wing")


def test_a_controller_commanding_an_undeclared_surface_stops_the_run() -> None:
    from tocabs.control import Controller

    mine = Controller("mine", 0.1, lambda s: {"fish.wing": 0.0, "fish.other": 0.1}, surfaces=["fish.wing"])
    result = tocabs.simulate(_winged(), controllers=[mine], start="straight")
    assert result.status.outcome is tocabs.Outcome.FAILED
    assert "surface 'fish.other' is not among its surfaces (fish.wing)" in str(result.status)


def test_a_linear_model_beyond_the_memory_is_refused_before_the_steady_state(
    capsys, tmp_path: Path, monkeypatch
) -> None:
    """modes of 2e5 links passed the arrays' guard and built a dense Jacobian of 1.6e6 x 8e5 numbers
    (out of memory, after the steady state); the dense matrices are estimated first."""
    import tocabs.analysis.linearize as lz

    monkeypatch.setattr(lz, "solve_steady", lambda *a, **k: pytest.fail("the steady state started"))
    code, err = _tocabs(capsys, "modes", _case(tmp_path, "links = 50", "links = 200000"))
    assert code == 1
    assert err.startswith("error: cables[0].sections[0].links: got 200000 (200000 links in all), whose linear model "
                          "(dense matrices of 800000 states) needs about "), err  # fmt: skip
    assert "links in all on this machine" in err


@pytest.mark.parametrize(
    ("shape", "sizes", "message"),
    [('shape = "sphere"\ndiameter = "1e200 m"', {}, "bodies.fish.diameter: got 1e+200, expected a diameter in m "
                                                     "whose sphere's volume is finite"),
     ('shape = "vertical_cylinder"\ndiameter = "1e200 m"\nheight = "1e200 m"', {"height": 1e200},
      "bodies.fish.diameter: got 1e+200, expected a diameter in m whose vertical_cylinder's volume is finite")],
)  # fmt: skip
def test_a_floating_body_whose_volume_overflows_is_bad_input(
    capsys, tmp_path: Path, no_run, shape: str, sizes: dict, message: str
) -> None:
    """A sphere of 1e200 m gave an internal error (OverflowError of d**3); now the case file's bounds refuse
    the diameter, and a model built in Python is refused by the body."""
    case = _case(tmp_path, "added_mass_coefficient = 0.5    # added mass = 0.5 * density * volume",
                 f"added_mass_coefficient = 0.5\n{shape}")  # fmt: skip
    case.write_text(case.read_text().replace('volume = "0.05 m^3"\n', ""))
    code, err = _tocabs(capsys, "run", case, "-o", tmp_path / "out.nc")
    assert code == 2
    assert 'bodies.fish.diameter: got "1e200 m", expected a length > 0' in err and "at most 1e+07 m" in err, err
    kind = shape.split('"')[1]
    with pytest.raises(ModelError) as info:
        PointBody("fish", mass=200.0, shape=kind, diameter=1e200, **sizes)
    assert message in str(info.value)


@pytest.mark.parametrize(
    ("key", "old", "new", "value", "bound"),
    [("peak_period", '"9 s"', '"1e-300 s"', 1e-300, "at least 1e-09 s"),
     ("significant_height", '"2.5 m"', '"1e200 m"', 1e200, "at most 1e+07 m")],
)  # fmt: skip
def test_a_spectrum_whose_scale_overflows_is_bad_input(
    capsys, tmp_path: Path, no_run, key: str, old: str, new: str, value: float, bound: str
) -> None:
    """Tp = 1e-300 s gave an internal error (OverflowError of (2 pi / Tp)^4 in the spectrum); now the case
    file's bounds refuse it, and a model built in Python is refused by the sea state."""
    code, err = _tocabs(capsys, "run", _survey(tmp_path, f"{key} = {old}", f"{key} = {new}"), "-o", tmp_path / "out.nc")
    assert code == 2
    assert f"waves.{key}: got {new}, expected a " in err and bound in err, err
    with pytest.raises(ModelError) as info:
        Waves(**{"significant_height": 2.5, "peak_period": 9.0, key: value})
    assert f"waves.{key}: got {value:g}, expected a " in str(info.value)
    assert "spectrum's scale Hs^2 (2 pi / Tp)^4 is a finite number" in str(info.value)


def test_an_anchored_line_as_long_as_its_height_fails_honestly(capsys, tmp_path: Path) -> None:
    """A 100 m line from 50 m down to an anchor 150 m down and 569 m away gave an internal error (a
    division by zero in the steady start's catenary guess, a_max = 0); now the guess is the straight line
    and the run goes on (the anchor is an elastic pin, which holds the line at its stretch)."""
    text = (ROOT / "examples" / "mooring_catenary.toml").read_text()
    assert 'length = "600 m"' in text
    case = tmp_path / "short.toml"
    case.write_text(text.replace('length = "600 m"', 'length = "100 m"'))
    code, err = _tocabs(capsys, "run", case, "-o", tmp_path / "out.nc", "--duration", "3 s")
    assert code == 0 and "internal error" not in err, err
