"""The paper's example: Kamman & Huston (1999), "Numerical Simulations", Figs. 6-9.

Two branches and two towed bodies at 12 kn; from a settled state 50, 100 and 150 ft of cable are
paid out at the ship at 2, 4 and 6 ft/s (1-s ramps, 24-s hold). The paper reports, for the tension
at the ship (Fig. 7), the pitch (Fig. 8) and the depth (Fig. 9) of towed body 1: "the tensions drop
dramatically during pay-out. The tension is a maximum when pay-out stops but then assumes a somewhat
reduced steady-state value. During the pay-out period, the main branch towed body pitches up and
then down. When the pay-out is concluded, the body transitions to a steady-state pitch angle.
Finally, the body steadily increases depth with pay-out, but assumes a steady-state depth once
pay-out is concluded. The depth changes for the secondary branch towed body follow closely those of
the main branch towed body. The faster pay-out rates generally produce larger overshoots with longer
settling times." The paper gives no dimensions beyond lengths and speeds, so these are qualitative
checks of examples/kamman_huston_fig6.toml (whose assumed data its comments list), run as
`tocabs demo` runs it: from the steady tow at 12 kn.
"""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import xarray as xr
from matplotlib.backends.backend_agg import FigureCanvasAgg
from typer.testing import CliRunner

import tocabs
from tocabs.cli.demo import BODY, FT, LBF, RATES, figures, paid_out, paper_case, run_rates, with_rate
from tocabs.cli.main import app
from tocabs.model import RigidBody

STOP = 26.0  # s: the pay-out ends (the case's rate schedule)


@pytest.fixture(scope="module")
def runs() -> dict[float, xr.Dataset]:
    system, text = paper_case()
    results = run_rates(system, text)
    assert all(r.ok for r in results.values())
    return {rate: r.dataset for rate, r in results.items()}


def _series(ds: xr.Dataset, var: str, **select: str) -> tuple[np.ndarray, np.ndarray]:
    return ds["time"].values, ds[var].sel(select).values


def _settling_time(t: np.ndarray, y: np.ndarray, band: float) -> float:
    """Time after the pay-out stops until ``y`` stays within ``band`` of its final value."""
    outside = (np.abs(y - y[-1]) > band) & (t > STOP)
    return float(t[np.flatnonzero(outside)[-1]] - STOP) if outside.any() else 0.0


def test_the_case_is_the_papers_system() -> None:
    system, _ = paper_case()
    main, secondary = system.cable("main"), system.cable("secondary")
    assert main.length == pytest.approx(640 * FT) and secondary.length == pytest.approx(60 * FT)
    assert main.sections[-1].type == "faired" and main.sections[-1].length == pytest.approx(200 * FT)
    assert secondary.origin.cable == "main" and secondary.origin.arc_length == pytest.approx(580 * FT)
    assert float(system.ship.speed(0.0)) == pytest.approx(12 * 1852 / 3600)
    body1, body2 = system.body(main.body), system.body(secondary.body)
    assert isinstance(body1, RigidBody) and isinstance(body2, RigidBody)
    wing = next(s for s in body1.surfaces if s.name == "wing")
    assert wing.span_axis == (0.0, -1.0, 0.0) and wing.deflection(0.0) > 0  # lift pushes down
    assert body1.attachment[0] > 0 and body1.attachment[2] < 0  # in front of and above the mass centre
    assert body2.attachment == (0.0, 0.0, 0.0) and "wing" not in {s.name for s in body2.surfaces}
    assert system.payout.mode == "paper" and system.payout.rate.times == (0.0, 1.0, 25.0, STOP)


def test_the_steady_start_is_where_a_long_tow_settles() -> None:
    system, _ = paper_case()
    towed = tocabs.simulate(with_rate(system, 0.0), start="straight", duration=300.0, output_interval=10.0)
    steady = tocabs.steady_state(system).dataset
    end = towed.dataset.isel(time=-1)
    # measured after 300 s: tension 6.6e-9 relative, depths 3.3e-7 m, angles 1.4e-7 deg from the steady
    # state (2.5e-8, 2.9e-7 m, 2.3e-7 deg after 400 s: the floor of the run's rtol 1e-6, not an unfinished
    # transient; 2.0e-8, 4.8e-8 m, 1.5e-8 deg with link-centred drag); held to 5e-8, 1e-6 m and 5e-7 deg
    assert float(end["tow_tension"]) == pytest.approx(float(steady["tow_tension"][0]), rel=5e-8)
    assert end["body_depth"].values == pytest.approx(steady["body_depth"].values[0], abs=1e-6)
    assert end["body_euler"].values == pytest.approx(steady["body_euler"].values[0], abs=5e-7)


def test_the_three_runs_pay_out_50_100_and_150_ft(runs: dict[float, xr.Dataset]) -> None:
    assert list(runs) == list(RATES)
    for rate, ds in runs.items():
        assert paid_out(ds) / FT == pytest.approx(25 * rate, abs=0.01)
        assert float(ds["time"][-1]) == 60.0
        assert not ds["slack"].values.any()  # no link goes slack
        angles = ds["body_euler"].sel(angle=["yaw", "roll"]).values
        assert np.abs(angles).max() < 0.1 and np.abs(ds["body_euler"].sel(angle="pitch").values).max() < 15
        assert ds["node_position"].values[:, 1:, 2].min() > 0  # the cable stays below the tow point


def test_fig7_tension_drops_during_payout(runs: dict[float, xr.Dataset]) -> None:
    drops = []
    for ds in runs.values():
        t, tension = _series(ds, "tow_tension")
        drops.append(1 - tension[t <= STOP].min() / tension[0])
    assert drops[0] > 0.15
    assert drops == sorted(drops)  # faster pay-out, deeper drop (about 19, 36 and 52 %)


def test_fig7_tension_peaks_when_payout_stops_then_settles_lower(runs: dict[float, xr.Dataset]) -> None:
    for ds in runs.values():
        t, tension = _series(ds, "tow_tension")
        peak = tension.max()
        assert STOP - 0.5 <= t[np.argmax(tension)] <= STOP + 1.0
        steady = tension[t >= 55]
        assert np.ptp(steady) < 0.005 * steady.mean()  # steady by the end of the run
        assert tension[0] < steady.mean() < peak - 0.02 * peak  # more scope, more drag; below the peak


def test_fig8_body1_pitches_up_then_down_then_settles(runs: dict[float, xr.Dataset]) -> None:
    for ds in runs.values():
        t, pitch = _series(ds, "body_euler", body=BODY, angle="pitch")
        during = t <= STOP
        up = np.argmax(np.where(during, pitch, -np.inf))
        rise = pitch[up] - pitch[0]
        assert rise > 1.0 and 2.0 < t[up] < 10.0  # up, a few seconds into the pay-out
        assert pitch[up] - pitch[during][-1] > 0.7 * rise  # then down again before the pay-out ends
        assert pitch[t > STOP].min() < pitch[-1] - 1.0  # nose down once the pay-out stops
        assert np.ptp(pitch[t >= 50]) < 0.2  # and settles
        assert pitch[-1] == pytest.approx(pitch[0], abs=0.3)  # near the same trim


def test_fig9_body1_depth_increases_during_payout_and_settles(runs: dict[float, xr.Dataset]) -> None:
    for ds in runs.values():
        t, depth = _series(ds, "body_depth", body=BODY)
        during = depth[t <= STOP]
        gain = during[-1] - during[0]
        assert gain > 1.0  # deeper at the end of the pay-out
        assert np.max(np.maximum.accumulate(during) - during) < 0.1 * gain  # steadily (no rise back)
        total = depth[-1] - depth[0]
        assert total > gain and depth[-1] - depth[t >= 50][0] < 0.05 * total  # settling by 60 s


def test_body2_depth_follows_body1(runs: dict[float, xr.Dataset]) -> None:
    for ds in runs.values():
        _, d1 = _series(ds, "body_depth", body=BODY)
        _, d2 = _series(ds, "body_depth", body="sensor")
        assert d2[-1] - d2[0] == pytest.approx(d1[-1] - d1[0], rel=0.05)
        assert np.corrcoef(d1 - d1[0], d2 - d2[0])[0, 1] > 0.95


def test_faster_payout_larger_overshoot_longer_settling(runs: dict[float, xr.Dataset]) -> None:
    overshoot, settling = {"tension": [], "pitch": []}, {"tension": [], "pitch": []}
    for ds in runs.values():
        t, tension = _series(ds, "tow_tension")
        overshoot["tension"].append(tension.max() - tension[-1])
        settling["tension"].append(_settling_time(t, tension, 0.01 * tension[-1]))
        t, pitch = _series(ds, "body_euler", body=BODY, angle="pitch")
        overshoot["pitch"].append(pitch[-1] - pitch[t > STOP].min())
        settling["pitch"].append(_settling_time(t, pitch, 0.1))
    for key in overshoot:
        assert np.all(np.diff(overshoot[key]) > 0), (key, overshoot[key])
        assert np.all(np.diff(settling[key]) > 0), (key, settling[key])


def test_fig7_axes_name_the_units_the_tension_is_drawn_in(runs: dict[float, xr.Dataset]) -> None:
    """The tension peaks above 1e4 N, so plot_timeseries draws it in kN: the left axis says kN and the
    paper's lbf axis converts from kN (both once read N, ticks 4-10 against 1-2.2 lbf: 1000x off)."""
    fig = figures({rate: SimpleNamespace(dataset=ds) for rate, ds in runs.items()}, STOP)["fig7_tow_tension"]
    FigureCanvasAgg(fig).draw()
    (ax,) = fig.axes
    (paper,) = ax.child_axes  # the secondary axis
    peak = max(float(ds["tow_tension"].max()) for ds in runs.values())
    assert peak > 1e4 and ax.get_ylabel() == "tension (kN)" and paper.get_ylabel() == "tension (lbf)"
    assert max(line.get_ydata().max() for line in ax.get_lines()) == pytest.approx(peak / 1e3)
    np.testing.assert_allclose(paper.get_ylim(), np.array(ax.get_ylim()) * 1e3 / LBF, rtol=1e-12)


@pytest.mark.slow
def test_demo_writes_results_and_figures(tmp_path: Path) -> None:
    result = CliRunner().invoke(app, ["demo", "-o", str(tmp_path)])
    assert result.exit_code == 0, result.output
    figures = ["fig7_tow_tension.png", "fig8_body1_pitch.png", "fig9_body1_depth.png", "fig6_side_view.png"]
    results = [f"payout_{rate:g}ftps.nc" for rate in RATES]
    for name in figures + results:
        assert str(tmp_path / name) in result.output
    assert all((tmp_path / name).stat().st_size > 30_000 for name in figures)
    for rate, name in zip(RATES, results, strict=True):
        with xr.open_dataset(tmp_path / name) as ds:
            assert ds.attrs["status"] == "completed" and float(ds["time"][-1]) == 60.0
            assert paid_out(ds) / FT == pytest.approx(25 * rate, abs=0.01)
            assert f"scaled to {rate:g} ft/s" in ds.attrs["case"]
    assert f"results and figures in {tmp_path}" in result.output
