"""[[controllers]] and the actuator keys of [[bodies.NAME.surfaces]] (issue 7): the case builds the
same autopilots as the tocabs.control factories, with units, defaults and warnings."""

from __future__ import annotations

import logging
import math
from pathlib import Path

import pytest

from tocabs.case import CaseError, load_case_text, load_controllers
from tocabs.control import DepthAutopilot, DepthPitchAutopilot, PitchAutopilot
from tocabs.model import Schedule

CASE = """
[simulation]
duration = "60 s"
[ship]
speed = "4 kn"
[cable_types.c]
diameter = "0.68 in"
mass_per_length = "1.2 lb/ft"
[[cables]]
name = "tow"
sections = [{ type = "c", length = "100 m", links = 10 }]
to = "fish"
[bodies.fish]
kind = "rigid"
mass = "200 kg"
inertia = [5, 40, 40]
length = "2 m"
volume = "100 L"
attachment = ["0.2 m", "0 m", "-0.3 m"]
hydrodynamics = { X_uu = -10.0, Z_ww = -200.0, M_q = -100.0 }
[[bodies.fish.surfaces]]
name = "wing"
area = "0.3 m^2"
span_axis = [0, -1, 0]
deflection = "5 deg"
controlled = true
max_deflection = "20 deg"
max_rate = "10 deg/s"
[[bodies.fish.surfaces]]
name = "tail"
area = "0.1 m^2"
position = ["-0.9 m", "0 m", "0 m"]
controlled = true
"""
DEPTH = """
[[controllers]]
kind = "depth"
name = "hold"
body = "fish"
surface = "wing"
setpoint = [["0 s", "60 m"], ["30 s", "61 m"]]
kp = 0.1
ki = 0.01
kd = 0.05
period = "50 ms"
limit = "15 deg"
delay = 2
noise = { depth = "2 cm", pitch = "0.5 deg" }
"""


def test_actuator_limits_are_read_with_units() -> None:
    wing, tail = load_case_text(CASE).body("fish").surfaces
    assert wing.max_deflection == pytest.approx(math.radians(20)) and wing.max_rate == pytest.approx(math.radians(10))
    assert tail.max_deflection == pytest.approx(math.radians(30)) and tail.max_rate == pytest.approx(math.radians(60))


def test_depth_autopilot_is_the_factorys() -> None:
    (pilot,) = load_controllers(CASE + DEPTH)
    setpoint = Schedule((0.0, 30.0), (60.0, 61.0), ("controllers", 0, "setpoint"))
    noise = {"depth": 0.02, "pitch": math.radians(0.5)}
    expected = DepthAutopilot(
        "hold",
        "fish",
        "fish.wing",
        setpoint,
        0.1,
        0.01,
        0.05,
        period=0.05,
        limit=math.radians(15),
        delay=2,
        noise=noise,
    )
    assert pilot == expected


def test_pitch_and_depth_pitch_autopilots_are_the_factorys() -> None:
    pitch = (
        DEPTH.replace('"depth"', '"pitch"')
        .replace('"wing"', '"tail"')
        .replace('[["0 s", "60 m"], ["30 s", "61 m"]]', '"2 deg"')
    )
    inner = """
[[controllers]]
kind = "depth_pitch"
name = "cascade"
body = "fish"
surface = "wing"
setpoint = "60 m"
depth_gains = [0.05, 0.0, 0.1]
pitch_gains = [1.0, 0.2, 0.3]
max_pitch = "10 deg"
"""
    first, second = load_controllers(CASE + pitch.replace('"hold"', '"attitude"') + inner)
    noise = {"depth": 0.02, "pitch": math.radians(0.5)}
    assert first == PitchAutopilot(
        "attitude", "fish", "fish.tail", Schedule((0.0,), (math.radians(2),), ("controllers", 0, "setpoint")),
        0.1, 0.01, 0.05, period=0.05, limit=math.radians(15), delay=2, noise=noise,
    )  # fmt: skip
    assert second == DepthPitchAutopilot(
        "cascade", "fish", "fish.wing", Schedule((0.0,), (60.0,), ("controllers", 1, "setpoint")), (0.05, 0.0, 0.1),
        (1.0, 0.2, 0.3), max_pitch=math.radians(10), period=0.1, limit=math.radians(20),
    )  # fmt: skip


def test_defaults() -> None:
    """Period 0.1 s, no integral or derivative action, no delay or noise, the command clamped at the
    surface's max_deflection."""
    least = """
[[controllers]]
kind = "depth"
name = "p"
body = "fish"
surface = "wing"
setpoint = "60 m"
kp = 0.1
"""
    (pilot,) = load_controllers(CASE + least)
    assert (pilot.period, pilot.delay, dict(pilot.noise)) == (0.1, 0, {})
    assert (pilot.law.pid.ki, pilot.law.pid.kd) == (0.0, 0.0)
    assert pilot.law.pid.hi == -pilot.law.pid.lo == pytest.approx(math.radians(20))


def test_load_controllers_takes_a_path_or_text(tmp_path: Path) -> None:
    path = tmp_path / "case.toml"
    path.write_text(CASE + DEPTH)
    from_text = load_controllers(CASE + DEPTH)
    assert load_controllers(path) == load_controllers(str(path)) == from_text
    assert load_controllers(CASE) == []


def test_load_controllers_validates_the_whole_case(tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(CASE.replace('mass = "200 kg"', 'mass = "-1 kg"') + DEPTH)
    with pytest.raises(CaseError, match=r"bad\.toml: bodies\.fish\.mass"):
        load_controllers(path)
    with pytest.raises(CaseError, match=r"^case: controllers\[0\]\.surface: got \"fin\""):
        load_controllers(CASE + DEPTH.replace('"wing"', '"fin"'))


def test_every_reference_problem_is_listed() -> None:
    text = CASE + DEPTH.replace('"wing"', '"fin"') + DEPTH.replace('"fish"', '"whale"')
    with pytest.raises(CaseError) as info:
        load_case_text(text)
    assert [p.path for p in info.value.problems] == [
        "controllers[0].surface",
        "controllers[1].name",
        "controllers[1].body",
    ]


def test_a_body_without_controlled_surfaces_says_so() -> None:
    text = CASE.replace("controlled = true\n", "") + DEPTH
    with pytest.raises(CaseError, match=r'controllers\[0\]\.surface: got "wing", expected a controlled surface of body '
                       r'"fish": none is \(set controlled = true in \[\[bodies\.fish\.surfaces\]\]\)'):  # fmt: skip
        load_case_text(text)
    with pytest.raises(CaseError, match=r'controllers\[0\]\.body: got "tow", expected a rigid body with a controlled '
                       r"surface: fish"):  # fmt: skip
        load_case_text(CASE + DEPTH.replace('body = "fish"', 'body = "tow"'))


def test_warns_of_plain_number_angles_and_rates(caplog: pytest.LogCaptureFixture) -> None:
    text = CASE.replace('max_rate = "10 deg/s"', "max_rate = 30") + DEPTH.replace('limit = "15 deg"', "limit = 15")
    with caplog.at_level(logging.WARNING, logger="tocabs"):
        load_case_text(text)
    assert [r.getMessage().split(";")[0] for r in caplog.records] == [
        "bodies.fish.surfaces[0].max_rate: 30 is read as 30 rad/s, because plain numbers are SI",
        "controllers[0].limit: 15 is read as 15 rad, because plain numbers are SI",
    ]
    assert 'write "30 deg/s"' in caplog.records[0].getMessage()


def test_warns_of_a_setpoint_schedule_past_the_end(caplog: pytest.LogCaptureFixture) -> None:
    with caplog.at_level(logging.WARNING, logger="tocabs"):
        load_case_text(CASE + DEPTH.replace('["30 s", "61 m"]', '["2 min", "200 ft"]'))
    (record,) = caplog.records
    assert record.getMessage().startswith("controllers[0].setpoint[1][0]: the schedule goes on after the end")
