"""REFERENCES V7 in a sea state (issue 16): the same tow-point motion time series, a sea-state realisation of the
vessel's motion from its RAOs, drives the towed line of tests/crosscheck/test_moordyn.py in tocabs and in MoorDyn
(its coupled point moved along the same series); the tension statistics agree within that cross-check's gap.

The vessel: the example RAO table (examples/survey_vessel_rao.csv) with the tow point 28 m aft of and 3 m below
the motion reference point, at 2 m/s in a JONSWAP sea of Hs 2 m, Tp 8 s (50 components, seed 5) travelling to
165 deg (bow-quartering head seas); the tow point stays 20 m deep on average so that the line stays far below
MoorDyn's free surface. tocabs.sea.spectral.tow_point_harmonics turns the realisation into tow-point
harmonics (ramped in over two peak periods): the same series in both codes (MoorDyn: tests/_support's
RampedCase, piecewise linear between coupling times 0.5 ms apart). No wave kinematics act on the line in
either code: what is compared is the cable's response to the vessel's motion.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from pathlib import Path

import numpy as np
import pytest

moordyn = pytest.importorskip("moordyn")

import tocabs  # noqa: E402
from _support.moordyn_cases import (  # noqa: E402
    TOWED,
    moordyn_steps,
    run_moordyn,
    run_tocabs,
    sea_state_tow,
    settled_state,
    state_nodes,
    state_tensions,
    tocabs_system,
)
from tocabs import ShipMotion, Waves  # noqa: E402
from tocabs.sea.spectral import tow_point_harmonics  # noqa: E402

pytestmark = pytest.mark.moordyn

EXAMPLES = Path(__file__).parents[2] / "examples"
DURATION, OUTPUT, SKIP = 150.0, 0.1, 20.0  # s: the run, its samples, the ramp (16 s) and the transient left out


def vessel_harmonics() -> tuple[tocabs.Harmonic, ...]:
    """The tow point's motion of the vessel described in the module docstring, as harmonics in M."""
    rao = tocabs.load_case(EXAMPLES / "survey_tow_sea_state.toml").ship.motion.rao
    base = tocabs_system(TOWED)  # tow point (0, 0, 20) m in M
    motion = ShipMotion(rao, reference_point=(28.0, 0.0, 17.0))
    waves = Waves(significant_height=2.0, peak_period=8.0, components=50, seed=5, direction=math.radians(165.0))
    system = dataclasses.replace(base, waves=waves, ship=dataclasses.replace(base.ship, motion=motion))
    return tow_point_harmonics(system)


@functools.cache
def _pair() -> tuple[object, object]:
    case = sea_state_tow(20, vessel_harmonics())
    state = settled_state(case)
    ten = state_tensions(case, state)
    a = run_tocabs(case, state, DURATION, OUTPUT, rtol=1e-9, atol=1e-9)
    dtm, coupling = moordyn_steps(case)
    b = run_moordyn(case, state_nodes(case, state), ten, DURATION, OUTPUT, dtm=dtm, coupling=coupling)
    assert a.status == "completed", a.status
    assert b.status == "completed", b.status
    return a, b


def _stats(series, name: str) -> tuple[float, float, float]:
    keep = series.time >= SKIP
    x = getattr(series, name)[keep]
    return float(np.mean(x)), float(np.std(x)), float(np.max(x))


def test_the_tow_point_series_is_the_same_in_both_codes() -> None:
    """The harmonics' series as MoorDyn is given it (RampedCase.tow_point) is tocabs' tow point: the tocabs run's
    first node follows it (to the integration tolerance), and the vessel moves it by metres."""
    a, _ = _pair()
    case = sea_state_tow(20, vessel_harmonics())
    pos, _, _ = case.tow_point(a.time)
    node0 = a.extra["result"].dataset.node_position.values[:, 0, :]
    assert np.abs(node0 - pos).max() < 1e-9
    assert np.ptp(pos[:, 2]) > 2.0


def test_tension_std_and_max_in_a_sea_state_agree_with_moordyn() -> None:
    """Tow-point and body-end tension: std and maximum after the ramp, tocabs against MoorDyn, 20 links.

    The existing towed-line cross-check (heaving tow point, test_moordyn.py) differs by 1.8e-3 of the mean tension
    in its series at 20 links (lumping, elasticity and MoorDyn's coupling), 2.8e-3 of its tension range (1500 N on
    2300 N): that is the gap allowed here, as a fraction of this run's range (tow tension 955 to 5107 N about
    2307 N: the vessel moves it far more). Measured: tow-point tension std +0.13 %, maximum +9.7 N (2.3e-3 of the
    range; MoorDyn's coupling puts up to 15 N on the tension at peak tow-point accelerations); body-end tension std
    +0.02 %, maximum -0.07 N. Tolerances: stds within 0.4 % (3x), maxima within the gap 2.8e-3 of the range."""
    a, b = _pair()
    for name in ("tow_tension", "body_tension"):
        mean_a, std_a, max_a = _stats(a, name)
        _, std_b, max_b = _stats(b, name)
        span = max_a - float(np.min(getattr(a, name)[a.time >= SKIP]))
        assert std_a > 0.1 * mean_a, name  # the sea moves the tension by more than 10 % of its mean
        assert std_a == pytest.approx(std_b, rel=4e-3), (name, std_a, std_b)
        assert abs(max_a - max_b) < 2.8e-3 * span, (name, max_a, max_b, span)
