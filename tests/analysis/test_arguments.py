"""Misuse of the Python API raises TypeError (wrong type) or ValueError (wrong value) before any work,
with a message naming the function, the argument, the value received and what is expected."""

from __future__ import annotations

import math

import pytest

import tocabs
import tocabs.analysis.linearize
import tocabs.analysis.simulate
import tocabs.analysis.steady
from tocabs import Cable, CableType, PointBody, Section, System
from tocabs.control import Controller, DepthAutopilot, DepthPitchAutopilot, PitchAutopilot

SYSTEM = System((Cable("c", (Section("w", 10.0, 2),), body="b"),), (CableType("w", 0.01, 0.5),), (PointBody("b", 5.0),))


def hold(sensors):
    return {}


PILOT = Controller("hold", 0.1, hold)

SIMULATE = [
    ("path", lambda: tocabs.simulate("case.toml"), TypeError, r"simulate\(\): system: got 'case\.toml' \(a str\), "
     r"expected a tocabs\.System: read the case file first, tocabs\.simulate\(tocabs\.load_case\('case\.toml'\)\)"),
    ("not a system", lambda: tocabs.simulate({"cables": []}), TypeError, r"simulate\(\): system: got \{'cables'"),
    ("duration with a unit", lambda: tocabs.simulate(SYSTEM, duration="60 s"), TypeError,
     r"simulate\(\): duration: got '60 s' \(a str\), expected a number in s; the Python API takes SI numbers "
     r"\(tocabs\.case\.to_si"),
    ("boolean step", lambda: tocabs.simulate(SYSTEM, step=True), TypeError, r"simulate\(\): step: got True"),
    ("rtol text", lambda: tocabs.simulate(SYSTEM, rtol="tight"), TypeError, r"simulate\(\): rtol: got 'tight' .*"
     r"expected a number;"),
    ("unknown method", lambda: tocabs.simulate(SYSTEM, method="euler"), ValueError,
     r"simulate\(\): method: got 'euler' \(a str\), expected one of 'dopri5', 'bs32', 'rk4'"),
    ("method not text", lambda: tocabs.simulate(SYSTEM, method=4), TypeError, r"simulate\(\): method: got 4"),
    ("unknown start", lambda: tocabs.simulate(SYSTEM, start="rest"), ValueError, r"simulate\(\): start: got 'rest'"),
    ("initial of the wrong type", lambda: tocabs.simulate(SYSTEM, initial=[0.0]), TypeError,
     r"simulate\(\): initial: got \[0\.0\] \(a list\), expected None or a tocabs\.InitialState"),
    ("one controller, not a list", lambda: tocabs.simulate(SYSTEM, controllers=PILOT), TypeError,
     r"simulate\(\): controllers: got Controller\(.*expected a list of controllers: controllers=\[pilot\]"),
    ("a law for a controller", lambda: tocabs.simulate(SYSTEM, controllers=[PILOT, hold]), TypeError,
     r"simulate\(\): controllers\[1\]: got <function hold.*expected a tocabs\.control\.Controller"),
    ("two controllers of one name", lambda: tocabs.simulate(SYSTEM, controllers=[PILOT, Controller("hold", 1.0, hold)]),
     ValueError, r"simulate\(\): controllers\[1\]\.name: got 'hold' \(a str\), expected a name no other controller "
     r"has \(controllers\[0\] has it\)"),
    ("progress not callable", lambda: tocabs.simulate(SYSTEM, progress=True), TypeError, r"simulate\(\): progress"),
    ("output not a path", lambda: tocabs.simulate(SYSTEM, output=3), TypeError, r"simulate\(\): output: got 3"),
    ("case text not text", lambda: tocabs.simulate(SYSTEM, case_text=b"x"), TypeError, r"simulate\(\): case_text"),
]  # fmt: skip

STEADY = [
    ("path", lambda: tocabs.steady_state("case.toml"), TypeError,
     r"steady_state\(\): system: got 'case\.toml'.*tocabs\.steady_state\(tocabs\.load_case\('case\.toml'\)\)"),
    ("guess of the wrong type", lambda: tocabs.steady_state(SYSTEM, guess="down"), TypeError,
     r"steady_state\(\): guess: got 'down'"),
    ("zero tolerance", lambda: tocabs.steady_state(SYSTEM, tolerance=0.0), ValueError,
     r"steady_state\(\): tolerance: got 0\.0 \(a float\), expected a positive number in rad"),
    ("infinite tolerance", lambda: tocabs.steady_state(SYSTEM, tolerance=math.inf), ValueError,
     r"steady_state\(\): tolerance: got inf"),
    ("fractional iterations", lambda: tocabs.steady_state(SYSTEM, max_iterations=2.5), TypeError,
     r"steady_state\(\): max_iterations: got 2\.5 \(a float\), expected an integer >= 1"),
    ("no iterations", lambda: tocabs.steady_state(SYSTEM, max_iterations=0), ValueError,
     r"steady_state\(\): max_iterations: got 0"),
]  # fmt: skip

LINEARIZE = [
    ("path", lambda: tocabs.linearize("case.toml"), TypeError, r"linearize\(\): system: got 'case\.toml'.*load_case"),
    ("steady of the wrong type", lambda: tocabs.linearize(SYSTEM, steady="steady"), TypeError,
     r"linearize\(\): steady: got 'steady' \(a str\), expected None or a tocabs\.SteadyState"),
    ("negative step", lambda: tocabs.linearize(SYSTEM, step=-1e-6), ValueError, r"linearize\(\): step: got -1e-06"),
]  # fmt: skip

ALL = SIMULATE + STEADY + LINEARIZE


@pytest.fixture
def no_work(monkeypatch: pytest.MonkeyPatch) -> None:
    """Any model building fails loudly: the argument checks must come first."""

    def forbidden(*args, **kwargs):
        raise AssertionError("work started before the arguments were checked")

    for module in (tocabs.analysis.simulate, tocabs.analysis.steady, tocabs.analysis.linearize):
        monkeypatch.setattr(module, "prepare", forbidden)
    monkeypatch.setattr(tocabs.analysis.simulate, "prepare_run", forbidden)  # a run's arrays (prepare's twin)
    monkeypatch.setattr(tocabs.analysis.linearize, "solve_steady", forbidden)


@pytest.mark.parametrize(("call", "error", "message"), [c[1:] for c in ALL], ids=[c[0] for c in ALL])
def test_misuse_is_refused_before_any_work_naming_the_argument(no_work, call, error, message: str) -> None:
    with pytest.raises(error, match=f"^{message}"):
        call()


def test_controller_names_are_checked_before_the_steady_state(no_work) -> None:
    """Two controllers of one name used to be found only after the steady state was solved."""
    with pytest.raises(ValueError, match=r"controllers\[1\]\.name"):
        tocabs.simulate(SYSTEM, controllers=[PILOT, PILOT])


CONTROLLER = [
    ("empty name", dict(name=""), TypeError, r"Controller '': name: got '', expected a non-empty str"),
    ("zero period", dict(period=0.0), ValueError, r"Controller 'c': period: got 0\.0, expected a positive time in s"),
    ("period with a unit", dict(period="0.1 s"), TypeError, r"Controller 'c': period: got '0\.1 s', expected a "
     r"positive time in s"),
    ("law not callable", dict(law={"fish.wing": 0.1}), TypeError, r"Controller 'c': law: got \{'fish\.wing': 0\.1\}, "
     r"expected a callable law\(sensors\)"),
    ("unknown noise", dict(noise={"speed": 0.1}), ValueError, r"Controller 'c': noise: got \['speed'\], expected "
     r"quantities among depth, yaw, pitch, roll, tension, tow_tension"),
    ("negative noise", dict(noise={"depth": -0.1}), ValueError, r"Controller 'c': noise\['depth'\]: got -0\.1"),
    ("noise not a mapping", dict(noise=0.1), TypeError, r"Controller 'c': noise: got 0\.1, expected a mapping"),
    ("negative delay", dict(delay=-1), ValueError, r"Controller 'c': delay: got -1, expected a whole number >= 0"),
    ("fractional delay", dict(delay=1.5), TypeError, r"Controller 'c': delay: got 1\.5"),
    ("seed not an integer", dict(seed="x"), TypeError, r"Controller 'c': seed: got 'x'"),
]  # fmt: skip


@pytest.mark.parametrize(("change", "error", "message"), [c[1:] for c in CONTROLLER], ids=[c[0] for c in CONTROLLER])
def test_controller_construction_names_the_argument(change: dict, error: type, message: str) -> None:
    with pytest.raises(error, match=f"^{message}"):
        Controller(**(dict(name="c", period=0.1, law=hold) | change))


AUTOPILOTS = [
    ("setpoint with a unit", lambda: DepthAutopilot("d", "fish", "fish.wing", "40 m", 0.1), TypeError,
     r"DepthAutopilot 'd': setpoint: got '40 m', expected a number \(m or rad\) or a tocabs\.Schedule"),
    ("gain as text", lambda: PitchAutopilot("p", "fish", "fish.wing", 0.0, "1.0"), TypeError,
     r"PitchAutopilot 'p': kp: got '1\.0', expected a number"),
    ("zero limit", lambda: DepthAutopilot("d", "fish", "fish.wing", 40.0, 0.1, limit=0.0), ValueError,
     r"DepthAutopilot 'd': limit: got 0\.0, expected a positive angle in rad"),
    ("two gains", lambda: DepthPitchAutopilot("c", "fish", "fish.wing", 40.0, (0.1, 0.0), (1.0, 0.0, 0.1)),
     TypeError, r"DepthPitchAutopilot 'c': depth_gains: got \(0\.1, 0\.0\), expected three numbers \(kp, ki, kd\)"),
]  # fmt: skip


@pytest.mark.parametrize(("make", "error", "message"), [c[1:] for c in AUTOPILOTS], ids=[c[0] for c in AUTOPILOTS])
def test_autopilot_factories_name_the_argument(make, error: type, message: str) -> None:
    with pytest.raises(error, match=f"^{message}"):
        make()
