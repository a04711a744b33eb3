"""tocabs.sweeps: value syntax, the scope key, zipped keys, Monte Carlo draws, dynamic and modal points
against the single-case paths (bit-identical), and the record of points that --resume reads."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from sweep_cases import HEAVED, TOW

import tocabs
from tocabs.case import load_case_text
from tocabs.results.statistics import series_statistics
from tocabs.sweeps import SweepError, sweep
from tocabs.sweeps.journal import Journal, journal_path
from tocabs.sweeps.keys import set_value
from tocabs.sweeps.spec import make_sweep, parse_values

KN = 1852 / 3600


def test_value_syntax() -> None:
    assert parse_values("k", "2,5,8kn") == ("2 kn", "5 kn", "8 kn")
    assert parse_values("k", "2 kn, 3 m/s") == ("2 kn", "3 m/s")
    assert parse_values("k", "1:2:3 kn") == ("1.0 kn", "1.5 kn", "2.0 kn")
    assert parse_values("k", "10:50:5") == (10, 20, 30, 40, 50)  # whole numbers stay integers (link counts)
    assert parse_values("k", "0.5:1.5:2 m") == ("0.5 m", "1.5 m")
    assert parse_values("k", "7:7:1 m") == ("7 m",)
    assert parse_values("k", "dopri5,rk4") == ("dopri5", "rk4")
    assert parse_values("k", "true,false") == (True, False)
    with pytest.raises(SweepError, match="k: got '2,kn,5': mixes numbers and words"):
        parse_values("k", "2,kn,5")


def test_scope_scales_sections_at_their_link_length() -> None:
    """cables.NAME.length: every section scaled by the same factor, links at the nearest integer to the
    new length over the old link length (10 m and 25 m here)."""
    doc = {"cables": [{"name": "main", "sections": [{"length": "100 m", "links": 10}, {"length": 50, "links": 2}]}]}
    set_value(doc, "cables.main.length", "330 m")
    assert doc["cables"][0]["sections"] == [{"length": 220.0, "links": 22}, {"length": 110.0, "links": 4}]
    set_value(doc, "cables[0].length", 33)  # rounding: 22 m / 10 m -> 2, 11 m / 27.5 m -> 0.4 -> at least 1
    assert doc["cables"][0]["sections"] == [{"length": 22.0, "links": 2}, {"length": 11.0, "links": 1}]


def test_zipped_keys_share_one_dimension() -> None:
    ds = sweep(
        TOW, {"ship.speed": "3,5kn", "cables.main.length": "100,300 m"}, zip=[["ship.speed", "cables.main.length"]]
    )
    assert ds["status"].dims == ("ship.speed",)
    assert ds["cables.main.length"].dims == ("ship.speed",)
    assert ds["cables.main.length"].values.tolist() == [100.0, 300.0]
    alone = sweep(TOW, {"ship.speed": "5kn", "cables.main.length": "300 m"}, jobs=1)
    assert ds["tow_tension"].values[1] == alone["tow_tension"].values[0, 0]


def test_monte_carlo_draws() -> None:
    """Draws from numpy's default generator with the stated seed; over the draws, the mean and its
    standard error s/sqrt(n) (self-consistency: recomputed here from the per-draw values)."""
    draws = {"bodies.fish.mass": "normal(400,20) kg", "bodies.fish.drag_area": "uniform(0.3,0.5) m^2"}
    ds = sweep(TOW, {}, draws=draws, count=6, seed=7, jobs=1)
    rng = np.random.default_rng(7)
    assert ds["bodies.fish.mass"].values.tolist() == rng.normal(400, 20, 6).tolist()
    assert ds["bodies.fish.drag_area"].values.tolist() == rng.uniform(0.3, 0.5, 6).tolist()
    assert ds["bodies.fish.mass"].dims == ("draw",) and ds["bodies.fish.mass"].attrs["units"] == "kg"
    depth = ds["body_depth"].sel(body="fish").values
    assert ds["body_depth_draw_mean"].sel(body="fish").item() == pytest.approx(depth.mean(), rel=1e-15)
    sem = depth.std(ddof=1) / np.sqrt(6)
    assert ds["body_depth_draw_sem"].sel(body="fish").item() == pytest.approx(sem, rel=1e-12)
    again = sweep(TOW, {}, draws={"cables[0].sections[0].links": "integers(5,12)"}, count=4, seed=3, jobs=1)
    assert again["cables[0].sections[0].links"].values.tolist() == np.random.default_rng(3).integers(5, 13, 4).tolist()
    assert set(again["status"].values) == {"completed"}


def test_run_points_equal_a_single_run() -> None:
    """Statistics of a dynamic point against tocabs.simulate of the same case, written out (bit-identical);
    the MPM is tocabs.results.statistics' (mean + std sqrt(2 ln(D / Tz)))."""
    ds = sweep(HEAVED, {"bodies.fish.mass": "300,400kg"}, compute="run", duration=30.0, transient=5.0, jobs=1)
    result = tocabs.simulate(load_case_text(HEAVED.replace('mass = "400 kg"', 'mass = "300 kg"')), duration=30.0)
    keep = result.dataset["time"].values >= 5.0
    tension = result.dataset["tow_tension"].values[keep]
    point = ds.isel({"bodies.fish.mass": 0})
    assert point["tow_tension_mean"].item() == tension.mean()
    assert point["tow_tension_std"].item() == tension.std()
    assert point["tow_tension_max"].item() == tension.max()
    assert point["body_depth_min"].sel(body="fish").item() == result.dataset["body_depth"].values[keep, 0].min()
    # the one MPM of tocabs (tested against Rayleigh maxima in tests/sea): self-consistency of the sweep
    expected = series_statistics(tension, float(result.dataset["time"].values[1]))["mpm"]
    assert point["tow_tension_mpm"].item() == pytest.approx(expected, rel=1e-12)
    assert tension.max() < expected < tension.mean() + 3 * tension.std()


def test_modes_points_equal_linearize() -> None:
    ds = sweep(TOW, {"ship.speed": "3,6 kn"}, compute="modes", modes=3, jobs=1)
    m = tocabs.linearize(load_case_text(TOW.replace('"5 kn"', '"6 kn"'))).modes(count=3)
    assert ds["natural_frequency"].isel({"ship.speed": 1}).values.tolist() == m["natural_frequency"].values.tolist()
    assert ds["damping_ratio"].isel({"ship.speed": 1}).values.tolist() == m["damping_ratio"].values.tolist()
    assert ds["ship.speed"].values.tolist() == [3 * KN, 6 * KN]


def test_resume_refuses_the_points_of_another_sweep(tmp_path: Path) -> None:
    out = tmp_path / "s.nc"
    other = Journal(
        journal_path(out), {"case": {}, "sweep": make_sweep({"ship.speed": "1kn"}).describe(), "task": {}}, False
    )
    other.close()
    with pytest.raises(SweepError, match=r"--resume: the points in .* belong to another sweep"):
        sweep(TOW, {"ship.speed": "3,5kn"}, output=out, resume=True, jobs=1)


def test_resume_keeps_recorded_points_and_computes_the_rest(tmp_path: Path) -> None:
    """A record cut short (a killed sweep: two points, the last line half written) is resumed: the two
    points are kept as recorded, the other two computed; the whole equals a fresh sweep."""
    out = tmp_path / "s.nc"
    values = {"ship.speed": "3,4,5,6kn"}
    fresh = sweep(TOW, values, jobs=1)
    path = journal_path(out)
    sweep(TOW, values, output=out, jobs=1)
    assert not path.exists()
    sweep_lines = _record(TOW, values, tmp_path)
    path.write_text("\n".join(sweep_lines[:3]) + "\n" + sweep_lines[3][:20])
    ds = sweep(TOW, values, output=out, resume=True, jobs=1)
    assert ds.attrs["kept"] == 2 and ds.attrs["completed"] == 4
    assert ds["tow_tension"].values.tolist() == fresh["tow_tension"].values.tolist()
    assert not path.exists()


def _record(case: str, values: dict, tmp_path: Path) -> list[str]:
    """The lines of the record of points of a whole sweep (caught before it is removed)."""
    from tocabs.sweeps import make_plan
    from tocabs.sweeps.evaluate import Task, evaluate_point

    plan = make_plan(case, make_sweep(values), Task())
    header = {"case": plan.base, "sweep": plan.sweep.describe(), "task": plan.task.describe()}
    journal = Journal(tmp_path / "record", header, False)
    for i in range(plan.sweep.size):
        journal.add(i, evaluate_point(plan.base, plan.sweep.assignment(i), plan.task))
    journal.close()
    return (tmp_path / "record").read_text().splitlines()


def test_tocabs_sweep_takes_the_case_not_a_system() -> None:
    assert tocabs.sweep is sweep
    with pytest.raises(TypeError, match=r"a sweep takes the case file .* not a System"):
        tocabs.sweep(load_case_text(TOW), {"ship.speed": "3kn"})
