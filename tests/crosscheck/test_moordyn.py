"""REFERENCES V7: tocabs against MoorDyn v2, the same systems built in both codes.

Three cases (tests/_support/moordyn_cases.py holds them and the conventions matched): a hanging
line with an end mass whose top is moved sideways; a towed line with a point body, steady and with
the tow point heaving (MoorDyn: a uniform current past a fixed, then heaving, fairlead); a tethered
buoy in a sheared current, steady and in the transient after the current is switched on.

Where the two codes differ, and so what each tolerance is made of:

1. Lumping. MoorDyn applies drag at each node with the node's velocity and the mean direction of its
   two segments; tocabs applies each half-link's drag from its end node's velocity and the link's
   direction. Both are second-order discretisations of the same cable, so the difference falls as
   1/N^2 where the cable is smooth. (With tocabs' earlier link-centred drag, from each link's mean
   velocity, the hanging line's differences were 10-200x larger: body displacement 4.2e-2 / 1.1e-2 at
   20 / 40 links, now 1.8e-4 / 5.9e-5; the tow-point tension 5.1e-3 / 1.4e-3, now 1.9e-4 / 3.4e-4,
   at a floor set by the other differences.) Each dynamic case runs at 20 and
   40 links and checks that the difference shrinks (``test_*_differences_shrink``): that is what
   shows the residual is discretisation, not a mismatched convention. Tolerances are 1.5 to 2 times
   the difference measured at that number of links; where that difference is near round-off (the
   steady body-end tensions) the tolerance is a round bound well above it.
2. Elasticity. MoorDyn's EA = 1e8 N stretches the line by T L / EA (2 to 6 mm here), which offsets
   absolute positions; dynamic comparisons therefore use displacements from the (shared) start.
3. Coupling. MoorDyn's tow point moves with a piecewise-constant velocity between ``moordyn.Step``
   calls; each velocity jump a * dt_c launches an axial force wave sqrt(EA m_l) a dt_c (a few N at
   the 0.5 ms used here, up to 15 N at the peak tow-point acceleration, 0.1-0.6% of the tension;
   2 ms gave 11 N differences on the heaving tow), which sets the floor of the tension comparison.

Times are compared from the first output after t = 0 (the t = 0 sample is the shared initial state).
Runs are cached per module: each system is simulated once in each code. MoorDyn's time step
(``moordyn_steps``) is 0.6 of the axial crossing time of a segment.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

moordyn = pytest.importorskip("moordyn")

from _support.moordyn_cases import (  # noqa: E402
    BUOY,
    EA_DEFAULT,
    HANGING,
    TOWED,
    TOWED_HEAVE,
    CrossCase,
    Series,
    harmonic_fit,
    moordyn_steps,
    run_moordyn,
    run_tocabs,
    settled_state,
    slack_heave,
    state_nodes,
    state_tensions,
    vertical_state,
    wrap,
)

pytestmark = pytest.mark.moordyn

CASES = {"hanging": HANGING, "towed": TOWED, "heave": TOWED_HEAVE, "buoy": BUOY}
TIGHT = dict(rtol=1e-9, atol=1e-9)  # tocabs integration error far below every tolerance here


@functools.cache
def _pair(key: str, links: int, duration: float, output_interval: float, start: str) -> tuple[Series, Series]:
    """(tocabs, MoorDyn) series of case ``key`` at ``links`` links.

    start "steady": both codes start from the tocabs steady state (current on, no tow-point motion);
    "still": from the still-water vertical state, with the current switched on at t = 0.
    """
    case = CASES[key].with_links(links)
    state = settled_state(case) if start == "steady" else vertical_state(case)
    ten = state_tensions(case, state, current=(start == "steady"))
    a = run_tocabs(case, state, duration, output_interval, **TIGHT)
    dtm, coupling = moordyn_steps(case)
    b = run_moordyn(case, state_nodes(case, state), ten, duration, output_interval, dtm=dtm, coupling=coupling)
    assert a.status == "completed", a.status
    assert b.status == "completed", b.status
    return a, b


def _series_error(a: np.ndarray, b: np.ndarray, scale: float) -> float:
    """max |a - b| / scale over the samples after t = 0."""
    return float(np.max(np.abs(a[1:] - b[1:])) / scale)


def _harmonics(t: np.ndarray, a: np.ndarray, b: np.ndarray, period: float) -> tuple[np.ndarray, np.ndarray]:
    """Amplitude and phase (deg) differences of harmonics 1 and 2 of the period: (2,) amplitude
    differences |A_a - A_b|, (2,) phase differences wrapped to +-180 deg."""
    fa, fb = harmonic_fit(t[1:], a[1:], period), harmonic_fit(t[1:], b[1:], period)
    damp = np.abs(fa[1:, 0] - fb[1:, 0])
    dphase = np.degrees([wrap(fa[k, 1] - fb[k, 1]) for k in (1, 2)])
    return damp, np.abs(dphase)


def _displacement(s: Series, axis: int) -> np.ndarray:
    return s.body_position[:, axis] - s.body_position[0, axis]


# -- hanging line, top moved sideways --------------------------------------------------------------------

HANGING_PERIOD = 10.0
HANGING_RUN = ("hanging", 40.0, 0.1, "steady")
# per number of links: tension series / mean tension; harmonic amplitudes / tension range; phases of
# the dominant tension harmonic (2: the tension swings twice per period of the sideways motion), deg;
# body x displacement series / its range; amplitude / range and phase (deg) of its first harmonic
HANGING_TOL = {
    20: dict(tension=1.0e-2, amplitude=2.0e-2, phase=8.0, body=6.0e-2, body_amplitude=2.0e-3, body_phase=3.5),
    40: dict(tension=3.0e-3, amplitude=8.0e-3, phase=2.5, body=1.6e-2, body_amplitude=1.0e-3, body_phase=1.0),
}


def _hanging_errors(links: int) -> dict[str, float]:
    a, b = _pair(HANGING_RUN[0], links, *HANGING_RUN[1:])
    t = a.time
    out = {}
    for name in ("tow_tension", "body_tension"):
        x, y = getattr(a, name), getattr(b, name)
        out[f"{name}"] = _series_error(x, y, float(np.mean(x)))
        damp, dphase = _harmonics(t, x, y, HANGING_PERIOD)
        out[f"{name}_amplitude"] = float(np.max(damp) / np.ptp(x))
        out[f"{name}_phase"] = float(dphase[1])
    x, y = _displacement(a, 0), _displacement(b, 0)
    out["body"] = _series_error(x, y, float(np.ptp(x)))
    damp, dphase = _harmonics(t, x, y, HANGING_PERIOD)
    out["body_amplitude"] = float(damp[0] / np.ptp(x))
    out["body_phase"] = float(dphase[0])
    return out


@pytest.mark.parametrize("links", [20, 40])
def test_hanging_line_disturbed_at_top(links: int) -> None:
    """A 100 m line (17.3 mm, 1 kg/m) with a 200 kg end mass hangs from a point 10 m deep that moves
    sideways by x = 2 m (sin wt - sin 2wt / 2), period 10 s, for 40 s from rest (about two pendulum
    periods of the line).

    Measured differences (20 / 40 links): tow-point tension series 5.1e-3 / 1.4e-3 of the mean,
    body-end tension 2.4e-3 / 6.0e-4; tension harmonics (1 and 2 per period) within 1.1% / 0.4% of
    the tension swing (180 N on 2500 N: the fluctuation is small, so its relative differences are
    large), phase of the dominant second harmonic within 5.3 / 1.3 deg (tow point) and 1.7 / 0.4 deg
    (body); body sideways displacement within 4.2% / 1.1% of its range, first-harmonic amplitude
    within 0.08% / 0.02% of that range, phase 2.1 / 0.5 deg. All of it is lumping at the driven top (see the module
    docstring): it falls as 1/N^2 (``test_hanging_line_differences_shrink``). Tolerances are those
    figures with a margin of 1.5 to 2. With the cable's added mass (Can = 1 in both codes) the figures
    stay within them except the body's first-harmonic amplitude at 40 links, 0.058% of its range
    (0.02% without): MoorDyn gives the end node's half-segment added mass to the body (0.3 kg on
    210 kg at 40 links), tocabs none (docs/added-mass.md); held to 0.1%.
    """
    err = _hanging_errors(links)
    tol = HANGING_TOL[links]
    for name in ("tow_tension", "body_tension"):
        assert err[name] < tol["tension"], (name, err)
        assert err[f"{name}_amplitude"] < tol["amplitude"], (name, err)
        assert err[f"{name}_phase"] < tol["phase"], (name, err)
    assert err["body"] < tol["body"], err
    assert err["body_amplitude"] < tol["body_amplitude"], err
    assert err["body_phase"] < tol["body_phase"], err


def test_hanging_line_differences_shrink() -> None:
    """Doubling the links (20 -> 40) cuts the body-tension and body-displacement differences by more
    than 1.7 (measured 2.19 and 2.06 with the cable's added mass Can = 1 in both codes; 4.5 and 3.1
    without it): the residual is discretisation, now first order, as MoorDyn lumps the last half
    segment's added mass into the body and tocabs does not (a difference of order 1/N). The
    tow-point tension's difference is already at a floor of ~3e-4 of the mean at 20 links (measured
    1.9e-4 / 3.4e-4; 5.1e-3 / 1.4e-3 with link-centred drag, see the module docstring): below 6e-4."""
    coarse, fine = _hanging_errors(20), _hanging_errors(40)
    for name in ("body_tension", "body"):
        assert coarse[name] > 1.7 * fine[name], (name, coarse[name], fine[name])
    assert max(coarse["tow_tension"], fine["tow_tension"]) < 6e-4


# -- towed line: steady tow, then the tow point heaving ---------------------------------------------------


def test_towed_line_steady_state_agrees() -> None:
    """A 100 m line (17.3 mm, 1 kg/m, Cn 1.5, Ct 0.01) towed at 2 m/s from 20 m depth with a 200 kg
    body (0.05 m^3, CdA 0.5 m^2), 20 links: MoorDyn sees a uniform 2 m/s current past a fixed
    fairlead. MoorDyn starts from the tocabs steady state and runs 30 s with the fairlead held.

    tocabs' equilibrium is also MoorDyn's: over the 30 s MoorDyn's body moves less than 1 cm
    (measured 4.5 mm, the slow drift to its own lumping's equilibrium). Differences at the end:
    tow-point tension 5.6e-4 (the 1/N^2 lumping difference: internal nodes take the mean direction of
    two segments; tolerance 1.5e-3), body-end tension 8e-7 (the last segment's loads are lumped the
    same way in both codes: tolerance 1e-5), body position within 4.6 mm on a 100 m line (lumping
    plus the elastic stretch T L / EA = 2 mm: tolerance 1 cm).
    """
    a, b = _pair("towed", 20, 30.0, 1.0, "steady")
    assert abs(b.tow_tension[-1] - a.tow_tension[-1]) < 1.5e-3 * a.tow_tension[-1]
    assert abs(b.body_tension[-1] - a.body_tension[-1]) < 1e-5 * a.body_tension[-1]
    assert np.max(np.abs(b.body_position[-1] - a.body_position[-1])) < 0.01
    assert np.max(np.abs(b.body_position[-1] - b.body_position[0])) < 0.01
    assert np.ptp(a.tow_tension) < 1e-6 * a.tow_tension[-1]  # tocabs' start was its steady state


HEAVE_PERIOD = 8.0
HEAVE_RUN = ("heave", 40.0, 0.1, "steady")
# per number of links: tension series / mean; harmonic amplitudes (1, 2) / swing; phases, deg; body
# x and z displacement series / range; body harmonic amplitudes / range; body phases, deg
HEAVE_TOL = {
    20: dict(tension=8e-3, amplitude=8e-3, phase=1.0, body=3.0e-2, body_amplitude=8e-3, body_phase=2.0),
    40: dict(tension=3e-3, amplitude=2.5e-3, phase=0.4, body=8.0e-3, body_amplitude=2.5e-3, body_phase=0.6),
}


def _heave_errors(links: int) -> dict[str, float]:
    a, b = _pair(HEAVE_RUN[0], links, *HEAVE_RUN[1:])
    t = a.time
    out = {}
    for name, x, y in (
        ("tow_tension", a.tow_tension, b.tow_tension),
        ("body_tension", a.body_tension, b.body_tension),
        ("body_x", _displacement(a, 0), _displacement(b, 0)),
        ("body_z", _displacement(a, 2), _displacement(b, 2)),
    ):
        damp, dphase = _harmonics(t, x, y, HEAVE_PERIOD)
        scale = float(np.mean(x)) if "tension" in name else float(np.ptp(x))
        out[name] = _series_error(x, y, scale)
        out[f"{name}_amplitude"] = float(np.max(damp) / np.ptp(x))
        out[f"{name}_phase"] = float(np.max(dphase))
    return out


@pytest.mark.parametrize("links", [20, 40])
def test_towed_line_heaving_tow_point(links: int) -> None:
    """The towed line of ``test_towed_line_steady_state_agrees`` from its steady state, the tow point
    heaving by z = 1.5 m (sin wt - sin 2wt / 2), period 8 s, for 40 s: the tow tension swings by
    1500 N about 2300 N (a slack-free but strongly dynamic tow).

    Measured differences (20 / 40 links; tolerances set with link-centred drag, about twice what it
    gave: 3.5e-3 / 1.6e-3 tow-point and 4.3e-3 / 1.2e-3 body tension, body x 1.4% / 0.4%): with each
    half-link's drag at its node, tension series 1.8e-3 / 1.5e-3 (tow point) and 6.8e-4 / 7.1e-4
    (body) of the mean; tension harmonics (1 and 2 per period) within 0.05% / 0.04% of the swing,
    phases within 0.25 deg; body displacement series within 0.52% / 0.21% of their range (x, 0.73 m)
    and 0.35% / 0.13% (z, 1.5 m), harmonics within 0.03% / 0.02% of the range, phases within 0.09 /
    0.07 deg. Lumping, elasticity and the 0.5 ms coupling (module docstring); the tension phase does
    not improve with links (a few ms: MoorDyn's coupling).
    """
    err = _heave_errors(links)
    tol = HEAVE_TOL[links]
    for name in ("tow_tension", "body_tension"):
        assert err[name] < tol["tension"], (name, err)
        assert err[f"{name}_amplitude"] < tol["amplitude"], (name, err)
        assert err[f"{name}_phase"] < tol["phase"], (name, err)
    for name in ("body_x", "body_z"):
        assert err[name] < tol["body"], (name, err)
        assert err[f"{name}_amplitude"] < tol["body_amplitude"], (name, err)
        assert err[f"{name}_phase"] < tol["body_phase"], (name, err)


def test_towed_line_differences_shrink() -> None:
    """20 -> 40 links cuts the body-motion differences by more than 1.8 (measured 2.5 for x, 2.7 for z):
    discretisation. The tensions' differences are already at a floor near 1e-3 from MoorDyn's coupling
    and elasticity (measured tow point 1.8e-3 / 1.5e-3, body 6.8e-4 / 7.1e-4 of the mean at 20 / 40
    links; with tocabs' earlier link-centred drag they were 3.5e-3 / 1.6e-3 and 4.3e-3 / 1.2e-3, and
    shrank towards that floor): below 3e-3 at both."""
    coarse, fine = _heave_errors(20), _heave_errors(40)
    for name in ("body_x", "body_z"):
        assert coarse[name] > 1.8 * fine[name], (name, coarse[name], fine[name])
    for name in ("tow_tension", "body_tension"):
        assert max(coarse[name], fine[name]) < 3e-3, (name, coarse[name], fine[name])


# -- tethered buoy in a sheared current -------------------------------------------------------------------


def test_tethered_buoy_steady_state_agrees() -> None:
    """An 80 m line (16 mm, 0.75 kg/m, Cn 1.2) from an anchor 100 m deep to a 300 kg, 1 m^3 buoy
    (CdA 0.6 m^2) in a current falling linearly from 0.8 m/s at the surface to 0.2 m/s at the anchor,
    20 links; MoorDyn reads the same profile (z up) from current_profile.txt.

    With 10 kN of buoyancy the line is nearly straight and the current's load small, so the lumping
    barely matters: tensions agree to 8e-7 (anchor) and 2e-8 (buoy) after 30 s of MoorDyn from the
    tocabs state (tolerance 1e-4). The buoy's position agrees within 3.5 mm sideways (tolerance
    1 cm); MoorDyn's buoy floats 5.4 mm higher, the line's elastic stretch T L / EA = 5.7 mm
    (tolerance: the stretch plus 2 mm).
    """
    a, b = _pair("buoy", 20, 30.0, 1.0, "steady")
    case = BUOY
    assert abs(b.tow_tension[-1] - a.tow_tension[-1]) < 1e-4 * a.tow_tension[-1]
    assert abs(b.body_tension[-1] - a.body_tension[-1]) < 1e-4 * a.body_tension[-1]
    assert abs(b.body_position[-1, 0] - a.body_position[-1, 0]) < 0.01
    stretch = case.length * a.body_tension[-1] / EA_DEFAULT
    assert abs(a.body_position[-1, 2] - b.body_position[-1, 2]) < stretch + 2e-3


def test_tethered_buoy_swings_downstream_when_the_current_starts() -> None:
    """The buoy of ``test_tethered_buoy_steady_state_agrees`` from its still-water equilibrium (line
    vertical) with the current switched on at t = 0: it swings 2.9 m downstream and sinks 5.6 cm in
    about 40 s (drag against the buoy's inertia and 0.5 rho V of added mass).

    Measured: downstream displacement within 0.12% of its range over the whole transient (tolerance
    0.5%), depth change within 0.12 mm of 5.6 cm (tolerance 1 mm), tensions within 6.6e-4 of the
    mean (tolerance 2e-3; the largest difference is MoorDyn's first-second axial transient as the
    line, pre-stretched for still water, meets the current).
    """
    a, b = _pair("buoy", 20, 40.0, 0.2, "still")
    x, y = _displacement(a, 0), _displacement(b, 0)
    assert np.ptp(x) > 2.5  # the buoy did swing
    assert _series_error(x, y, float(np.ptp(x))) < 5e-3
    assert _series_error(_displacement(a, 2), _displacement(b, 2), 1.0) < 1e-3
    for name in ("tow_tension", "body_tension"):
        x, y = getattr(a, name), getattr(b, name)
        assert _series_error(x, y, float(np.mean(x))) < 2e-3, name


def test_cases_match_their_descriptions() -> None:
    """The shared cases hold what the docstrings above say (guards against a silent edit)."""
    case: CrossCase = TOWED
    assert (case.length, case.links, case.speed, case.tow_depth) == (100.0, 20, 2.0, 20.0)
    heave = 1.5 * (math.sin(math.pi / 2) - 0.5 * math.sin(math.pi))  # at t = 2 s = T/4
    assert math.isclose(TOWED_HEAVE.tow_point(2.0)[0][2] - 20.0, heave)
    assert HANGING.tow_point(0.0)[1].tolist() == [0.0, 0.0, 0.0]  # smooth start: no velocity jump


# -- slack: a heavy body below a heaving tow point (issue 14, REFERENCES V11) ----------------------------

SLACK_RUN = dict(duration=25.0, output_interval=0.005)
SLACK_FROM = 5.0  # s: statistics after the start-up transient (2 heave periods)


@functools.cache
def _slack_pair(links: int) -> tuple[Series, Series, float]:
    """(tocabs, MoorDyn, static top tension) of the slack heave case at ``links`` links, from rest hanging."""
    case = slack_heave(links)
    state = vertical_state(case)
    ten = state_tensions(case, state, current=False)
    a = run_tocabs(case, state, **SLACK_RUN, rtol=1e-7, atol=1e-7)
    dtm, coupling = moordyn_steps(case, ea=case.axial_stiffness, factor=0.3)
    b = run_moordyn(case, state_nodes(case, state), ten, **SLACK_RUN, ea=case.axial_stiffness, dtm=dtm,
                    coupling=coupling)  # fmt: skip
    assert a.status == "completed", a.status
    assert b.status == "completed", b.status
    return a, b, float(ten[0])


def _slack_stats(s: Series, static: float) -> dict[str, float]:
    """Peak tensions and slack fractions (tension below 2 % of the static top tension, the same test in
    both codes) of the top and the body-end link after SLACK_FROM."""
    sel = s.time >= SLACK_FROM
    top, body = s.top_tension[sel], s.body_tension[sel]
    return {
        "top_peak": float(np.max(top)), "body_peak": float(np.max(body)), "top_min": float(np.min(top)),
        "top_slack": float(np.mean(top <= 0.02 * static)), "body_slack": float(np.mean(body <= 0.02 * static)),
    }  # fmt: skip


@pytest.mark.parametrize("links", [10, 20])
def test_slack_heave_snap_loads_and_slack_time(links: int) -> None:
    """A 500 kg body (0.05 m^3, CdA 0.4 m^2, Ca 0.5) on 40 m of 1 kg/m, 20 mm cable with EA 2 MN and BA
    200 N s, below a tow point 10 m deep heaving 1.2 m (sin wt - sin 2wt / 2) at 2.5 s (peak
    acceleration ~2 g): the cable goes slack and snaps every cycle. tocabs frees its tension-only links
    at the first slack; MoorDyn's segments are elastic throughout.

    Measured (10 / 20 links), tocabs against MoorDyn: peak tension +4.0 / +4.4 % at the top and +3.8 /
    +4.5 % at the body; slack fractions of the top link 0.564 / 0.570 against 0.561 / 0.551, of the
    body-end link 0.514 / 0.529 against 0.543 / 0.558 (-5 %). tocabs never carries compression; MoorDyn's
    damping BA e'/l also acts on a slack segment whose chord shortens (its minimum -77 N, 0.3 % of the
    peak: the remaining difference in slack time; at BA 1 kN s it grows to 40 % at the top link while the
    peaks stay within 3 %). Tolerance: the issue's 10 %.
    """
    a, b, static = _slack_pair(links)
    sa, sb = _slack_stats(a, static), _slack_stats(b, static)
    assert sa["top_min"] >= 0.0
    assert sb["top_min"] >= -0.005 * sb["top_peak"]
    for name in ("top_peak", "body_peak", "top_slack", "body_slack"):
        assert sa[name] == pytest.approx(sb[name], rel=0.1), (name, sa, sb)


def test_slack_heave_converges_with_links() -> None:
    """Each code's peak tensions and slack fractions change by less than 5 % from 10 to 20 links
    (measured: tocabs 0.1 to 0.3 % on the peaks and 1.1 and 2.9 % on the slack fractions; MoorDyn 0.4 to
    0.5 % and 1.8 and 2.8 %)."""
    for code in (0, 1):
        coarse = _slack_stats(_slack_pair(10)[code], _slack_pair(10)[2])
        fine = _slack_stats(_slack_pair(20)[code], _slack_pair(20)[2])
        for name in ("top_peak", "body_peak", "top_slack", "body_slack"):
            assert fine[name] == pytest.approx(coarse[name], rel=0.05), (code, name, coarse, fine)
