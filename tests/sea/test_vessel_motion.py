"""Vessel motion from RAOs (REFERENCES V10): the tow point at an offset from the motion reference point moves by
translation plus rotation x offset, at the encounter frequency; RAO tables and their bad input."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from tocabs import Cable, CableType, ModelError, Section, Ship, ShipMotion, System, Waves
from tocabs.case import CaseError, load_case, load_case_text
from tocabs.core.layout import TP_ACC, TP_POS, TP_SIZE, TP_VEL
from tocabs.core.motion import frame_motion
from tocabs.core.prepared import prepare
from tocabs.sea import wavenumber

G = 9.81
EXAMPLES = Path(__file__).parents[2] / "examples"


def rao_rows(headings_deg, motion: int, amplitude: float, phase: float = 0.0) -> tuple[tuple[float, ...], ...]:
    """A table at 0.5 and 1.5 rad/s with one motion (0 surge .. 5 yaw) of the given amplitude and phase (rad)."""
    rows = []
    for f in (0.5, 1.5):
        for h in headings_deg:
            row = [f, math.radians(h)] + [0.0] * 12
            row[2 + 2 * motion], row[3 + 2 * motion] = amplitude, phase
            rows.append(tuple(row))
    return tuple(rows)


def ship_in_waves(motion: ShipMotion, heading: float, direction: float, speed: float = 2.0) -> System:
    """The vessel's RAO motion evaluated exactly at every call (kinematics_interval 0; its grid is tested apart)."""
    return System(
        cables=[Cable("main", [Section("wire", 10.0, 2)])],
        cable_types=[CableType("wire", 0.02, 1.0)],
        ship=Ship(speed=speed, heading=heading, tow_point=(-40.0, 0.0, 3.0), motion=motion),
        waves=Waves(spectrum="regular", height=2.0, period=8.0, direction=direction, ramp=0.0, kinematics_interval=0.0),
    )


@pytest.mark.parametrize(("heading", "direction"), [(0.0, 0.0), (0.0, math.pi), (math.radians(60), math.radians(240))])
def test_pure_pitch_moves_a_point_aft_down_when_the_bow_goes_up(heading: float, direction: float) -> None:
    """V10: pitch theta_y = 0.02 rad/m a cos(theta) at the reference point; the tow point 40 m aft moves by
    theta x r = (3 theta_y, 0, 40 theta_y) for r = (-40, 0, 3) (down when the bow goes up), at the encounter
    frequency w - k U cos(beta)."""
    motion = ShipMotion(rao_rows([0, 90, 180], 4, 0.02), reference_point=(0.0, 0.0, 0.0))
    pr = prepare(ship_in_waves(motion, heading, direction))
    w, u = 2 * math.pi / 8.0, 2.0
    k = float(wavenumber(w, math.inf, G))
    out = np.zeros(TP_SIZE)
    for t in np.linspace(0.0, 30.0, 23):
        frame_motion(t, pr.arrays, pr.drive, out)
        # the reference point (M's origin) is at U t along the heading: its wave phase
        theta = k * u * t * math.cos(direction - heading) - w * t
        we = w - k * u * math.cos(direction - heading)
        assert out[TP_POS + 2] - 3.0 == pytest.approx(40 * 0.02 * math.cos(theta), abs=1e-9)
        assert out[TP_VEL + 2] == pytest.approx(40 * 0.02 * we * math.sin(theta), abs=1e-9)
        assert out[TP_POS] == pytest.approx(-40.0 + 3 * 0.02 * math.cos(theta), abs=1e-9)
        assert out[TP_POS + 1] == pytest.approx(0.0, abs=1e-12)


def test_a_symmetric_table_is_mirrored_to_port() -> None:
    """Headings 0..180 only: at 270 deg (waves to port) sway is the negative of sway at 90 deg."""
    motion = ShipMotion(rao_rows([0, 90, 180], 1, 0.7), reference_point=(-40.0, 0.0, 3.0))  # at the tow point
    w = 2 * math.pi / 8.0
    out = np.zeros(TP_SIZE)
    for direction, sign in ((math.pi / 2, 1.0), (1.5 * math.pi, -1.0)):
        pr = prepare(ship_in_waves(motion, 0.0, direction, speed=0.0))
        frame_motion(1.3, pr.arrays, pr.drive, out)
        k = float(wavenumber(w, math.inf, G))
        theta = k * (-40.0 * math.cos(direction)) - w * 1.3  # reference point at (-40, 0) in R
        # headings are matched to 1e-9 rad in the table: the interpolation is exact to ~1e-9
        assert out[TP_POS + 1] == pytest.approx(sign * 0.7 * math.cos(theta), abs=1e-8)


def test_rao_table_bad_input_names_the_key() -> None:
    rows = list(rao_rows([0, 90, 180], 2, 1.0))
    with pytest.raises(ModelError, match=r"ship\.motion\.rao: .*missing: 90 deg"):
        ShipMotion(tuple(rows[:1] + rows[2:]))
    with pytest.raises(ModelError, match=r"ship\.motion\.rao\[0\]: .*14 numbers"):
        ShipMotion(((0.5, 0.0, 1.0),))
    with pytest.raises(ModelError, match=r"ship\.motion: .*a \[waves\] table"):
        System(cables=[Cable("main", [Section("wire", 10.0, 2)])], cable_types=[CableType("wire", 0.02, 1.0)],
               ship=Ship(motion=ShipMotion(tuple(rows))))  # fmt: skip


CASE = """
[ship]
speed = "4 kn"
[ship.motion]
rao = {rao}
[waves]
significant_height = "2 m"
peak_period = "9 s"
[cable_types.wire]
diameter = "0.02 m"
mass_per_length = "1 kg/m"
[[cables]]
name = "main"
sections = [{{ type = "wire", length = "100 m", links = 5 }}]
"""


def test_rao_rows_in_the_case_are_in_degrees_and_a_missing_file_is_named(tmp_path: Path) -> None:
    rows = [[f, h] + [0.0] * 8 + [2.0, 90.0, 0.0, 0.0] for f in (0.2, 3.0) for h in (0, 180)]
    system = load_case_text(CASE.format(rao=str(rows)))
    pitch = np.array(system.ship.motion.rao)[:, 10:12]
    np.testing.assert_allclose(pitch, [[math.radians(2.0), math.radians(90.0)]] * 4)
    path = tmp_path / "case.toml"
    path.write_text(CASE.format(rao='"nowhere.csv"'))
    with pytest.raises(CaseError, match=r"ship\.motion\.rao: got .*nowhere\.csv.*a readable CSV file"):
        load_case(path)


def test_a_bad_row_of_a_rao_file_is_named_by_its_file_line(tmp_path: Path) -> None:
    """Row [1] of the table (13 numbers, not 14) is line 4 of the file, after a comment and the header."""
    good = ", ".join(["0.2", "0"] + ["0"] * 12)
    (tmp_path / "rao.csv").write_text(f"# RAOs\nfreq, heading, ...\n{good}\n{good[:-3]}\n")
    path = tmp_path / "case.toml"
    path.write_text(CASE.format(rao='"rao.csv"'))
    expected = r'ship\.motion\.rao: got "rao.csv line 4: \[0.2, 0.0, .*, expected 14 numbers'
    with pytest.raises(CaseError, match=expected):
        load_case(path)


def test_the_example_rao_file_loads_and_covers_the_sea(caplog: pytest.LogCaptureFixture) -> None:
    system = load_case(EXAMPLES / "survey_tow_sea_state.toml")
    freqs, heads, _ = system.ship.motion.grid()
    assert len(heads) == 8 and freqs[0] == 0.2  # 0..180 deg mirrored to 225..315
    assert caplog.records == []  # the table covers the sea's band (no warning)
    narrow = [[f, h] + [0.0] * 12 for f in (0.6, 0.8) for h in (0, 180)]
    with caplog.at_level("WARNING", logger="tocabs"):
        load_case_text(CASE.format(rao=str(narrow)))
    assert "leave out" in caplog.text


@pytest.mark.slow
def test_the_example_survey_tow_enters_its_sea_smoothly() -> None:
    """Issue 16's smooth start: the steady tow put into the sea (ramp two peak periods, 18 s) shows no tow-tension
    excursion during the ramp beyond the range of the rest of the record, and the sea moves the tension."""
    import tocabs

    run = tocabs.simulate(load_case(EXAMPLES / "survey_tow_sea_state.toml"))
    assert run.status.ok if hasattr(run.status, "ok") else run.ok
    t = run.dataset.time.values
    ten = run.dataset.tow_tension.values
    steady = ten[0]
    ramp, rest = ten[t <= 18.0], ten[t >= 36.0]
    assert np.abs(ramp - steady).max() <= np.abs(rest - steady).max()
    assert rest.std() > 0.02 * rest.mean()  # the sea state is felt: several per cent of the mean tension


def test_the_vessel_motion_grid_follows_the_exact_motion() -> None:
    """The tabulated RAO motion (default grid, cubic Hermite) against the exact evaluation over a run of the example
    survey tow (200 components, bow-quartering head seas, the tow point 28 m aft): the largest difference of the
    tow point's displacement, velocity and acceleration over 240 s, each relative to the largest excursion from
    its mean, is below the grid's error bound 1e-3 of the acceleration scale (measured: 7.6e-5, 1.4e-4 and
    3.2e-4 with the grid's 0.356 s)."""
    system = load_case(EXAMPLES / "survey_tow_sea_state.toml")
    exact = dataclasses.replace(system, waves=dataclasses.replace(system.waves, kinematics_interval=0.0))
    grid, ref = prepare(system), prepare(exact)
    assert grid.arrays.rao_grid.shape[0] > 100 and ref.arrays.rao_grid.shape[0] == 0
    a, b = np.zeros(TP_SIZE), np.zeros(TP_SIZE)
    got, want = [], []
    for t in np.arange(0.0, 240.0, 0.0537):
        frame_motion(t, grid.arrays, grid.drive, a)
        frame_motion(t, ref.arrays, ref.drive, b)
        got.append(a.copy())
        want.append(b.copy())
    got, want = np.array(got), np.array(want)
    for k, name in ((TP_POS, "displacement"), (TP_VEL, "velocity"), (TP_ACC, "acceleration")):
        block = want[:, k : k + 3]
        err = np.abs(got[:, k : k + 3] - block).max() / np.abs(block - block.mean(axis=0)).max()
        assert err < 1e-3, (name, err)
