"""Linear spectral analysis in a sea state (tocabs.spectral_response, `tocabs stats CASE --linear`): the
transfer function against the linear model's own frequency response and a time-domain run, the standard
deviation against a quadrature by hand, and against time-domain statistics in a small and a large sea
(issue 16's "Done when")."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.integrate
from typer.testing import CliRunner

import tocabs
import tocabs.analysis.modal
from tocabs import ShipMotion
from tocabs.case import load_case_text
from tocabs.cli.main import app
from tocabs.core.layout import TP_ACC, TP_POS, TP_SIZE, TP_VEL
from tocabs.core.motion import frame_motion
from tocabs.core.prepared import prepare
from tocabs.sea import wavenumber
from tocabs.sea.spectral import tow_point_harmonics, tow_point_rao, tow_transfer

EXAMPLES = Path(__file__).parents[2] / "examples"
G = 9.80665
runner = CliRunner()

CASE = """
[simulation]
duration = "{duration} s"
output_interval = "0.25 s"
[ship]
speed = "2 m/s"
heading = "0 deg"
tow_point = ["-28 m", "0 m", "3 m"]
[ship.motion]
rao = "survey_vessel_rao.csv"
[waves]
{waves}
direction = "165 deg"
[cable_types.armored]
diameter = "17.3 mm"
mass_per_length = "1.1 kg/m"
normal_drag = 1.5
tangential_drag = 0.01
[[cables]]
name = "main"
sections = [{{ type = "armored", length = "200 m", links = {links} }}]
to = "fish"
[bodies.fish]
kind = "point"
mass = "300 kg"
volume = "0.05 m^3"
drag_area = "0.5 m^2"
added_mass_coefficient = 0.5
"""


def survey(waves: str, *, duration: float = 600.0, links: int = 20) -> tocabs.System:
    """A 200 m, 20-link tow at 2 m/s behind the example vessel (its RAO table), tow point 28 m aft and 3 m deep,
    in bow-quartering seas (waves travelling to 165 deg)."""
    text = CASE.format(duration=duration, waves=waves, links=links)
    return load_case_text(text, source=str(EXAMPLES / "test_spectral.toml"))  # the RAO file beside the examples


def vessel_only(system: tocabs.System) -> tocabs.System:
    """The system with its vessel's motion in the sea as tow-point harmonics, and no waves on the cable."""
    ship = dataclasses.replace(system.ship, motion=None, tow_point_motion=tow_point_harmonics(system))
    return dataclasses.replace(system, ship=ship, waves=None)


def linear_record(lin: tocabs.LinearModel, harmonics, output: str, t: np.ndarray) -> np.ndarray:
    """The linear model's response (about its steady value) to the tow-point harmonics, at times t."""
    j = lin.output_names.index(output)
    omega = np.array([2 * math.pi / h.period for h in harmonics])
    g = tow_transfer(lin, omega, [j])[:, 0, :]  # (H, 3)
    out = np.zeros_like(t)
    for i, h in enumerate(harmonics):
        gk = g[i, "xyz".index(h.axis)]
        out += h.amplitude * abs(gk) * np.sin(omega[i] * t + h.phase + np.angle(gk))
    return out


def test_the_vessels_motion_as_harmonics_is_the_compiled_vessel_motion() -> None:
    """Self-consistency: tow_point_harmonics (numpy, in Python) moves the tow point exactly as the compiled RAO
    motion of tocabs.core.vessel does (itself tested against REFERENCES V10; evaluated exactly here, its grid is
    tested in test_vessel_motion.py), during and after the ramp."""
    system = survey('significant_height = "2 m"\npeak_period = "8 s"\ncomponents = 60\nseed = 2\n'
                    'kinematics_interval = "0 s"')
    sea, harm = prepare(system), prepare(vessel_only(system))
    a, b = np.zeros(TP_SIZE), np.zeros(TP_SIZE)
    for t in (0.0, 3.3, 9.1, 15.9, 40.0, 123.4):
        frame_motion(t, sea.arrays, sea.drive, a)
        frame_motion(t, harm.arrays, harm.drive, b)
        for name, k in (("position", TP_POS), ("velocity", TP_VEL), ("acceleration", TP_ACC)):
            np.testing.assert_allclose(b[k : k + 3], a[k : k + 3], rtol=0, atol=1e-9, err_msg=name)
    assert np.abs(a[TP_POS + 2] - 3.0) > 0.01  # the vessel does move the tow point


def test_the_fast_transfer_is_the_linear_models_frequency_response() -> None:
    """Two solvers of the same linear model: the batched back substitution on the Schur form equals
    LinearModel.frequency_response (a banded Hessenberg solve per frequency) to round-off."""
    system = survey('spectrum = "regular"\nheight = "0.2 m"\nperiod = "7 s"')
    lin = tocabs.linearize(system)
    outs = ["tow_tension", "fish.depth", "link_tension.7"]
    w = np.array([0.05, 0.4, 0.9, 1.7, 3.0])
    ref = lin.frequency_response(["tow_x", "tow_y", "tow_z"], outs, w).values
    fast = tow_transfer(lin, w, [lin.output_names.index(o) for o in outs])
    np.testing.assert_allclose(fast, ref, rtol=1e-9, atol=1e-9 * np.abs(ref).max())


def test_the_modal_transfer_is_the_direct_solve() -> None:
    """Self-consistency, two solvers of the same linear model: the modal sum over the cable block's eigenvalues
    (tocabs.analysis.modal, decomposed once per model) equals the back substitution on the Schur form at 400
    frequencies over 0.02-4 rad/s to round-off (eigenvector condition number measured 6.4e3 for this 30-link tow;
    the modal sum's error is about that times the round-off, ~1e-12)."""
    system = survey('spectrum = "regular"\nheight = "0.2 m"\nperiod = "7 s"', links=30)
    lin = tocabs.linearize(system)
    outs = [lin.output_names.index(o) for o in ("tow_tension", "fish.depth", "link_tension.7", "fish.x")]
    w = np.linspace(0.02, 4.0, 400)
    response = lin.tow_response
    assert response.modal and lin.tow_response is response  # made once, then kept by the model
    ref = tow_transfer(lin, w, outs)
    np.testing.assert_allclose(response.transfer(w, outs), ref, rtol=1e-9, atol=1e-10 * np.abs(ref).max())


@pytest.mark.slow
def test_the_modal_transfer_is_the_direct_solve_at_80_links() -> None:
    """Self-consistency as above on the 80-link tow, whose eigenvectors' condition number (measured 4.9e8) is
    within MAX_CONDITION (1e10, error bound cond * eps ~ 1e-7): the modal sum is used and agrees with the direct
    solve to ~1e-11 (measured); tolerance 1e-8, well inside the bound."""
    system = survey('spectrum = "regular"\nheight = "0.2 m"\nperiod = "7 s"', links=80)
    lin = tocabs.linearize(system)
    outs = [lin.output_names.index(o) for o in ("tow_tension", "fish.depth", "link_tension.40")]
    w = np.linspace(0.02, 4.0, 200)
    response = lin.tow_response
    assert response.modal and 1e6 < response.condition < tocabs.analysis.modal.MAX_CONDITION, response.condition
    ref = tow_transfer(lin, w, outs)
    np.testing.assert_allclose(response.transfer(w, outs), ref, rtol=1e-8, atol=1e-8 * np.abs(ref).max())


def test_spectral_response_is_the_same_with_the_direct_solve(monkeypatch: pytest.MonkeyPatch) -> None:
    """Self-consistency: spectral_response with the model's modal decomposition (the default) and with the direct
    Schur solve at every frequency (the decomposition refused: MAX_CONDITION 0) give the same spectra and
    statistics to round-off, in a short-crested JONSWAP sea."""
    system = survey('significant_height = "2 m"\npeak_period = "8 s"\nspreading = 2')
    lin = tocabs.linearize(system)
    fast = tocabs.spectral_response(system, linear=lin)
    monkeypatch.setattr(tocabs.analysis.modal, "MAX_CONDITION", 0.0)
    slow = tocabs.spectral_response(system, linear=tocabs.linearize(system))
    for name in ("std", "mpm", "zero_upcrossing_period", "response_spectrum", "response_amplitude"):
        np.testing.assert_allclose(fast[name].values, slow[name].values, rtol=1e-9, err_msg=name)


def _fit(t: np.ndarray, y: np.ndarray, omega: float) -> complex:
    """Least-squares amplitude of the harmonic exp(i omega t) in y (with a constant)."""
    cols = np.stack([np.ones_like(t), np.cos(omega * t), np.sin(omega * t)], axis=1)
    c = np.linalg.lstsq(cols, y, rcond=None)[0]
    return complex(c[1], -c[2])


def test_one_frequency_against_a_time_domain_run() -> None:
    """Self-consistency of the linear model with the nonlinear run it linearises: a small regular wave (H 0.2 m,
    7 s, encounter period 5.95 s) moves the vessel; the tow tension's and the body depth's steady harmonic
    amplitudes over the last 8 encounter periods of a 120 s run equal the linear response amplitude times the
    wave amplitude. Measured differences: 2.0e-3 (tension) and 1.8e-3 (depth) of the amplitude; tolerance 5e-3
    (the run's nonlinearity and the transient left after the 14 s ramp)."""
    system = survey('spectrum = "regular"\nheight = "0.2 m"\nperiod = "7 s"', duration=120.0)
    ds = tocabs.spectral_response(system)
    we = abs(float(ds.encounter_frequency[0]))
    run = tocabs.simulate(vessel_only(system))
    t = run.dataset.time.values
    last = t >= t[-1] - 8 * 2 * math.pi / we
    for output, series in (("tow_tension", run.dataset.tow_tension.values),
                           ("fish.depth", run.dataset.body_depth.sel(body="fish").values)):  # fmt: skip
        amp = abs(_fit(t[last], series[last], we))
        linear = 0.1 * float(ds.response_amplitude.sel(output=output)[0])
        assert amp == pytest.approx(linear, rel=5e-3), output
        assert linear > 0.0


def heave_only(direction_deg: float, spreading: str = "") -> tocabs.System:
    """The survey tow with a vessel that only heaves, |RAO| = 1 at every frequency and heading, the tow point at
    the reference point: the tow point heaves with the surface elevation there."""
    system = survey(f'significant_height = "1 m"\npeak_period = "7 s"\n{spreading}')
    rows = tuple((f, h, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, 0, 0, 0) for f in (0.1, 10.0) for h in (0.0, math.pi))
    motion = ShipMotion(rows, reference_point=system.ship.tow_point)
    waves = dataclasses.replace(system.waves, direction=math.radians(direction_deg))
    return dataclasses.replace(system, ship=dataclasses.replace(system.ship, motion=motion), waves=waves)


def test_std_is_the_spectrum_integral_by_quadrature() -> None:
    """The tow tension's std in head seas (the tow point heaving with the surface) against an adaptive quadrature
    by hand: sigma^2 = int S_J(w) |G_z(w + k U)|^2 dw over the band, G_z from LinearModel.frequency_response at
    each quadrature point, S_J the JONSWAP density (REFERENCES V8 for the encounter frequency, V9 for S).
    Measured: 7.6e-8 relative (the trapezoidal rule on 400 points; the sea's m0 2.6e-8); tolerances 3e-7."""
    system = heave_only(180.0)
    lin = tocabs.linearize(system)
    ds = tocabs.spectral_response(system, linear=lin)
    lo, hi = system.waves.band()

    def integrand(w: float) -> float:
        we = w + float(wavenumber(w, math.inf, system.environment.gravity)) * 2.0  # head seas at 2 m/s
        h = lin.frequency_response("tow_z", "tow_tension", [we]).values[0, 0, 0]
        return float(system.waves.density(np.array([w]))[0]) * abs(h) ** 2

    var, _ = scipy.integrate.quad(integrand, lo, hi, limit=400, epsrel=1e-9, points=[2 * math.pi / 7.0])
    assert float(ds["std"].sel(output="tow_tension")) == pytest.approx(math.sqrt(var), rel=3e-7)
    assert ds.attrs["sea_m0"] == pytest.approx(scipy.integrate.quad(lambda w: float(system.waves.density(
        np.array([w]))[0]), lo, hi, limit=400, points=[2 * math.pi / 7.0])[0], rel=3e-7)  # fmt: skip


def test_spreading_averages_the_response_over_directions() -> None:
    """With the vessel at rest in a 2 m/s current (the cable streams as when towed; no encounter shift) and a heave
    RAO independent of heading, the tow point's heave is the surface elevation whatever the direction: spreading
    leaves every std unchanged (its weights sum to 1). At 2 m/s through still water it does not (the encounter
    frequency depends on the direction)."""
    still = []
    for spreading in ("", "spreading = 2"):
        system = heave_only(180.0, spreading)
        env = dataclasses.replace(system.environment, current=((0.0, -2.0, 0.0, 0.0),))
        system = dataclasses.replace(system, environment=env, ship=dataclasses.replace(system.ship, speed=0.0))
        still.append(tocabs.spectral_response(system)["std"].values)
    np.testing.assert_allclose(still[1], still[0], rtol=1e-12)
    moving = [tocabs.spectral_response(heave_only(180.0, s))["std"].values for s in ("", "spreading = 2")]
    assert abs(moving[1][0] / moving[0][0] - 1) > 1e-3


def test_tow_point_rao_at_an_offset_is_v10() -> None:
    """REFERENCES V10 in the frequency domain: pure pitch 0.02 rad/m at the reference point, the tow point 40 m aft
    and 3 m below: X = (3, 0, 40) x 0.02 (down when the bow goes up)."""
    rows = tuple((f, h, 0, 0, 0, 0, 0, 0, 0, 0, 0.02, 0, 0, 0) for f in (0.5, 1.5) for h in (0.0, math.pi / 2, math.pi))
    x = tow_point_rao(ShipMotion(rows), (-40.0, 0.0, 3.0), np.array([0.7, 1.1]), np.array([0.3, 3.0]))
    np.testing.assert_allclose(x, [[0.06, 0.0, 0.8]] * 2, atol=1e-15)


def test_bad_input_names_the_argument() -> None:
    system = survey('spectrum = "regular"\nheight = "0.2 m"\nperiod = "7 s"')
    still = dataclasses.replace(system, waves=None, ship=dataclasses.replace(system.ship, motion=None))
    with pytest.raises(ValueError, match=r"spectral_response\(\): waves: the system has none"):
        tocabs.spectral_response(still)
    fixed = dataclasses.replace(system, ship=dataclasses.replace(system.ship, motion=None))
    with pytest.raises(ValueError, match=r"spectral_response\(\): ship\.motion: the system has none"):
        tocabs.spectral_response(fixed)
    with pytest.raises(ValueError, match=r"outputs: got \['nope'\]"):
        tocabs.spectral_response(system, outputs=["nope"])
    with pytest.raises(ValueError, match=r"frequencies: got 1 .*an integer >= 2"):
        tocabs.spectral_response(system, frequencies=1)
    with pytest.raises(ValueError, match=r"duration: got -1"):
        tocabs.spectral_response(system, duration=-1.0)
    with pytest.raises(TypeError, match=r"linear: got 'x'"):
        tocabs.spectral_response(system, linear="x")
    with pytest.raises(ValueError, match=r"outputs: got \[\], expected at least one"):
        tocabs.spectral_response(system, outputs=[])
    other = tocabs.linearize(survey('spectrum = "regular"\nheight = "0.2 m"\nperiod = "7 s"', links=10))
    with pytest.raises(ValueError, match=r"linear: got a model of 10 links and 0 rigid bodies, expected one of this "
                       r"system's 20 links"):  # fmt: skip
        tocabs.spectral_response(system, linear=other)


def test_stats_linear_prints_the_table_and_json(tmp_path: Path) -> None:
    """`tocabs stats CASE --linear`: the rows of `tocabs stats RESULT` (tow_tension, body_depth[fish],
    link_tension[j]) from the linear analysis, as a table (-q: no footnote) or JSON."""
    case = EXAMPLES / "survey_tow_sea_state.toml"
    plain = runner.invoke(app, ["stats", str(case), "--linear"])
    assert plain.exit_code == 0, plain.output
    assert plain.output.startswith("variable") and "body_depth[fish]" in plain.output
    assert "link_tension[49]" in plain.output and "linear spectral analysis" in plain.output
    quiet = runner.invoke(app, ["stats", str(case), "--linear", "-q"])
    assert quiet.output == plain.output[: plain.output.index("linear spectral analysis")]
    js = runner.invoke(app, ["stats", str(case), "--linear", "--json", "--var", "tow_tension", "--duration", "3 h"])
    data = json.loads(js.output)
    (row,) = data["statistics"]
    assert data["analysis"] == "linear" and data["duration"] == 10800.0
    system = tocabs.load_case(case)
    ds = tocabs.spectral_response(system, outputs="tow_tension", duration=10800.0)
    assert row["std"] == pytest.approx(float(ds["std"][0]), rel=1e-9) and row["units"] == "N"
    assert row["mpm"] > row["mean"] + 3 * row["std"]


@pytest.mark.parametrize(
    ("case", "args", "says"),
    [
        ("towed_body.toml", ["--linear"], "waves: the case has none, expected a [waves] table"),
        ("nosea", ["--linear"], "ship.motion: the case has none, expected a [ship.motion] RAO table"),
        ("survey_tow_sea_state.toml", ["--linear", "--skip", "10 s"], "--skip: a linear analysis has no record"),
        ("survey_tow_sea_state.toml", ["--linear", "--var", "nope"], '--var: got "nope", expected tow_tension'),
        ("survey_tow_sea_state.toml", [], "(a case file? add --linear"),
        ("missing.toml", ["--linear"], "cannot be read as a case file"),
    ],
)
def test_stats_linear_bad_input_exits_2(tmp_path: Path, case: str, args: list[str], says: str) -> None:
    path = EXAMPLES / case
    if case == "nosea":
        path = tmp_path / "nosea.toml"
        text = (EXAMPLES / "survey_tow_sea_state.toml").read_text()
        path.write_text(text.split("[ship.motion]")[0] + "[waves]" + text.split("[waves]")[1])
    done = runner.invoke(app, ["stats", str(path), *args])
    assert done.exit_code == 2, done.output
    assert says in done.output, done.output
    assert "Traceback" not in done.output


def _sampling_error(ds, output: str, duration: float) -> float:
    """Relative standard error of a std estimated from a record of ``duration`` s of a Gaussian process with the
    linear response spectrum (Bendat & Piersol: var(s^2) = (2 pi / D) int S(w_e)^2 dw_e, one-sided S in the
    encounter frequency; d s / s = sqrt(var(s^2)) / (2 s^2))."""
    w = ds.frequency.values
    s = ds.response_spectrum.sel(output=output).values
    we = np.abs(ds.encounter_frequency.values)
    jac = np.abs(np.gradient(we, w))  # dw_e / dw
    var = 2 * math.pi / duration * np.trapezoid(s**2 / jac, w)
    return float(math.sqrt(var) / (2 * float(np.trapezoid(s, w))))


def _compare(hs: float, duration: float) -> dict[str, tuple[float, float, float, float]]:
    """(time-domain std, linear spectral std, linear std of the same record, sampling error) of the tow tension
    and the body depth, from t = 60 s (after the ramp) of a run of ``duration`` s driven by the vessel's motion."""
    system = survey(f'significant_height = "{hs} m"\npeak_period = "7 s"\ncomponents = 200\nseed = 11',
                    duration=duration)  # fmt: skip
    lin = tocabs.linearize(system)
    ds = tocabs.spectral_response(system, linear=lin)
    drive = vessel_only(system)
    run = tocabs.simulate(drive, output_interval=0.5)
    assert run.ok, run.status
    t = run.dataset.time.values
    keep = t >= 60.0
    out = {}
    for output, series in (("tow_tension", run.dataset.tow_tension.values),
                           ("fish.depth", run.dataset.body_depth.sel(body="fish").values)):  # fmt: skip
        record = linear_record(lin, drive.ship.tow_point_motion, output, t[keep])
        out[output] = (float(series[keep].std()), float(ds["std"].sel(output=output)), float(record.std()),
                       _sampling_error(ds, output, t[-1] - 60.0))  # fmt: skip
    return out


@pytest.mark.slow
def test_linear_stds_agree_with_the_time_domain_in_a_small_sea() -> None:
    """Issue 16's "Done when": in Hs 0.5 m (Tp 7 s, 200 components, the vessel's RAO motion on the tow point; the
    linear regime) the linear spectral stds of the tow tension and the body depth agree with the stds of a 3600 s
    time-domain record (~600 encounter periods) within 3 times its sampling error (2.5 % and 3.0 %, from the
    spectrum, see _sampling_error), and with the linear model's prediction of the same record (where the sampling
    error cancels, leaving the nonlinearity). Measured: time domain against the spectrum -0.28 % (tension) and -0.29 %
    (depth), against the linear record -0.51 % and -0.63 %; tolerance 1.5 %."""
    for output, (td, spec, record, err) in _compare(0.5, 3600.0).items():
        assert td == pytest.approx(spec, rel=3 * err), (output, td, spec, err)
        assert td == pytest.approx(record, rel=1.5e-2), (output, td, record)


@pytest.mark.slow
def test_linear_stds_diverge_from_the_time_domain_in_a_large_sea() -> None:
    """In Hs 6 m the tow's response is far from linear (quadratic drag at relative velocities near the tow
    speed): the tension's time-domain std departs from the linear prediction of
    the same record by more than 10 %, far beyond the sampling error (5 %): measured +83 % (the body depth +2.4 %)."""
    res = _compare(6.0, 900.0)
    td, _, record, _ = res["tow_tension"]
    assert abs(td / record - 1) > 0.1, res
