"""REFERENCES V11: slack cable and snap loads (tension-only links, docs/slack.md).

A point mass M on one (nearly massless) tension-only link of length L and stiffness k = EA/L below a
fixed tow point, in vacuum. Started slack, it falls freely; the link becomes taut at speed v and the
tension peaks at M g + sqrt((M g)^2 + k M v^2) (energy balance, undamped). Without damping the mass
bounces back to its starting height, so the free flights and the elastic contacts repeat with
closed-form durations: free flight 2 v / g, contact (pi + 2 asin(s / A)) / omega with omega =
sqrt(k / M), s = M g / k the static stretch and A = sqrt(s^2 + M v^2 / k) the amplitude.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import tocabs
import tocabs.analysis.slack as slack_run
from tocabs import Cable, CableType, Environment, InitialState, PointBody, Section, System
from tocabs.model import ModelError, SimulationSettings
from tocabs.model.ship import Harmonic

G = 9.81
MASSLESS = 1e-9  # kg/m: the link's mass shifts the peak by ~1e-10 relative
M, L, EA = 10.0, 2.0, 1e5  # kg, m, N: k = 5e4 N/m, axial period 2 pi / sqrt(k / M) = 0.089 s
K = EA / L


def line(ea: float = EA, ba: float = 0.0, links: int = 1, duration: float = 1.0, rtol: float = 1e-9) -> System:
    rod = CableType("rod", diameter=1e-3, mass_per_length=MASSLESS, normal_drag=0.0, tangential_drag=0.0,
                    axial_stiffness=ea, axial_damping=ba)  # fmt: skip
    cable = Cable("rod", (Section("rod", L, links),), body="m")
    settings = SimulationSettings(duration=duration, output_interval=0.001, start="straight", rtol=rtol, atol=1e-9)
    return System((cable,), (rod,), (PointBody("m", M),), environment=Environment(fluid="vacuum"), simulation=settings)


def dropped(drop: float, links: int = 1) -> InitialState:
    """Links hanging straight down, all free (they go free together), the first one shortened by ``drop`` m,
    at rest."""
    d = np.tile([0.0, 0.0, 1.0], (links, 1))
    slack = np.zeros((links, 4))
    slack[:, 0] = 1.0
    slack[0, 1] = -drop
    return InitialState(d, np.zeros_like(d), slack=slack)


def peak_tension(v: float) -> float:
    return M * G + math.sqrt((M * G) ** 2 + K * M * v**2)


@pytest.mark.parametrize("drop", [0.05, 0.5])
def test_snap_peak_matches_energy_balance(drop: float) -> None:
    """Peak of the sampled tension and the stepper's snap record within 1 % (issue 14). Measured -4.7e-5
    and -3.2e-5 for both at rtol 1e-9: the 1 ms output times bound the steps, and the record takes the
    peak at step ends; the sampled maximum is held to 1e-3. The run ends before the second snap (2.5 times the
    fall, the rebound's flight being twice it): undamped, the mass bounces back and snaps again with the same
    energy, and which of the two equal peaks the record keeps is up to the integration error."""
    v = math.sqrt(2 * G * drop)
    result = tocabs.simulate(line(duration=round(2.5 * math.sqrt(2 * drop / G), 3)), initial=dropped(drop))
    assert result.ok, result.status
    ds = result.dataset
    expected = peak_tension(v)
    assert float(ds.link_tension.max()) == pytest.approx(expected, rel=1e-3)
    assert float(ds.snap_tension[0]) == pytest.approx(expected, rel=1e-2)
    assert float(ds.link_tension.min()) >= 0.0
    t_taut = math.sqrt(2 * drop / G)
    s, amp = M * G / K, math.sqrt((M * G / K) ** 2 + M * v**2 / K)
    omega = math.sqrt(K / M)
    t_peak = t_taut + (math.pi / 2 + math.asin(s / amp)) / omega
    assert float(ds.snap_time[0]) == pytest.approx(t_peak, abs=2e-3)
    stretch = ds.link_length.values[:, 0] - L
    assert stretch.max() == pytest.approx(s + amp, rel=1e-3)


def test_bounces_follow_closed_form_durations() -> None:
    """Undamped: slack episodes and slack time fraction over 3 s agree with the free-flight and contact
    durations; energy (kinetic + potential + elastic) is conserved through every snap."""
    drop, duration = 0.2, 3.0
    v = math.sqrt(2 * G * drop)
    result = tocabs.simulate(line(duration=duration), initial=dropped(drop))
    ds = result.dataset
    s, amp = M * G / K, math.sqrt((M * G / K) ** 2 + M * v**2 / K)
    t_contact = (math.pi + 2 * math.asin(s / amp)) / math.sqrt(K / M)
    t_free = 2 * v / G
    t_first = math.sqrt(2 * drop / G)  # the first fall is half a flight
    starts = [0.0]
    t = t_first + t_contact
    while t < duration:
        starts.append(t)
        t += t_free + t_contact
    slack_time = t_first + sum(min(t_free, duration - t0) for t0 in starts[1:])
    assert int(ds.slack_episodes[0]) == len(starts)
    assert float(ds.slack_fraction[0]) == pytest.approx(slack_time / duration, abs=2e-3)
    z = ds.node_position.values[:, 1, 2]
    vel = ds.node_velocity.values[:, 1, :]
    stretch = np.maximum(ds.link_length.values[:, 0] - L, 0.0)
    energy = 0.5 * M * np.sum(vel**2, axis=1) - M * G * z + 0.5 * K * stretch**2
    assert np.ptp(energy) / (M * G * drop) < 4e-6  # measured 1.2e-6 at rtol 1e-9


def test_damped_snap_dissipates_the_damping_work() -> None:
    """With axial damping BA the energy lost equals the work of the tension law's dissipative part,
    int (T - k e+) e' dt: BA e'^2 / L while the tension is positive, and the whole spring force while the
    law clamps the tension to 0 (rebound faster than the damper allows). Trapezoid on 0.1 ms outputs
    through a ~45 ms contact: the damper's tension jumps at touch-down, so the quadrature error is first
    order (measured 0.45 %; 9 % at 1 ms)."""
    drop, ba = 0.2, 2000.0
    result = tocabs.simulate(line(ba=ba, duration=0.4).with_settings(output_interval=1e-4), initial=dropped(drop))
    ds = result.dataset
    z = ds.node_position.values[:, 1, 2]
    vel = ds.node_velocity.values[:, 1, :]
    stretch = np.maximum(ds.link_length.values[:, 0] - L, 0.0)
    energy = 0.5 * M * np.sum(vel**2, axis=1) - M * G * z + 0.5 * K * stretch**2
    rate = vel[:, 2]  # the link is vertical: the stretch rate is the mass's vertical speed
    power = (ds.link_tension.values[:, 0] - K * stretch) * rate
    work = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(ds.time.values))])
    assert energy[0] - energy[-1] > 0.05 * M * G * drop
    assert energy[0] - energy[-1] == pytest.approx(work[-1], rel=1.5e-2)


def test_pendulum_above_horizontal_goes_slack_on_its_own() -> None:
    """A chain of 3 tension-only links released at rest pointing 120 deg from the downward vertical:
    the rigid tension is negative, so the links go free at once; the chain falls, snaps and never
    carries compression; energy is conserved (vacuum, no damping)."""
    th = math.radians(120)
    d = np.tile([math.sin(th), 0.0, math.cos(th)], (3, 1))
    rod = CableType("rod", diameter=1e-3, mass_per_length=1.0, normal_drag=0.0, tangential_drag=0.0,
                    axial_stiffness=2e4)  # fmt: skip
    settings = SimulationSettings(duration=1.5, output_interval=0.002, start="straight", rtol=1e-9, atol=1e-9)
    system = System((Cable("c", (Section("rod", 3.0, 3),), body="m"),), (rod,), (PointBody("m", 1.0),),
                    environment=Environment(fluid="vacuum"), simulation=settings)  # fmt: skip
    result = tocabs.simulate(system, initial=InitialState(d, np.zeros_like(d)))
    assert result.ok, result.status
    ds = result.dataset
    assert float(ds.link_tension.min()) >= 0.0
    assert ds.attrs["slack_links"] == 3
    assert np.all(ds.slack_episodes.values >= 1)
    assert np.all(ds.snap_tension.values > 0.0)
    masses = np.array([0.5, 1.0, 1.0, 1.5])  # lumped: half links, the body on the last node
    pos = ds.node_position.values
    vel = ds.node_velocity.values
    stretch = np.maximum(ds.link_length.values - 1.0, 0.0)
    energy = (0.5 * np.sum(masses * np.sum(vel**2, axis=2), axis=1) - G * np.sum(masses * pos[:, :, 2], axis=1)
              + 0.5 * 2e4 * np.sum(stretch**2, axis=1))  # fmt: skip
    assert np.ptp(energy) / (G * masses.sum()) < 1e-6  # measured 2.9e-7 at rtol 1e-9


def settling(ship: tocabs.Ship | None = None, duration: float = 2.0, dt: float = 0.01) -> tuple[System, InitialState]:
    """A 4-link, 1 kg/m line with damping BA 600 N s (damping ratio 0.2 of the mass on the line) and the mass
    dropped 0.1 m, every link free: it bounces three times and settles on its static stretch."""
    rod = CableType("rod", diameter=1e-3, mass_per_length=1.0, normal_drag=0.0, tangential_drag=0.0,
                    axial_stiffness=EA, axial_damping=600.0)  # fmt: skip
    settings = SimulationSettings(duration=duration, output_interval=dt, start="straight", rtol=1e-8, atol=1e-8)
    env = Environment(fluid="vacuum")
    system = System((Cable("rod", (Section("rod", L, 4),), body="m"),), (rod,), (PointBody("m", M),),
                    environment=env, simulation=settings, ship=ship or tocabs.Ship())  # fmt: skip
    d = np.tile([0.0, 0.0, 1.0], (4, 1))
    slack = np.zeros((4, 4))
    slack[:, 0] = 1.0
    slack[0, 1] = -0.1
    return system, InitialState(d, np.zeros_like(d), slack=slack)


def test_settled_line_relocks_on_its_static_stretch(monkeypatch: pytest.MonkeyPatch) -> None:
    """Once the bounces have died out the free links lock rigid again (docs/slack.md, re-locking): the
    locked chords hold the analytic static stretch l (1 + g m_below / EA) and tensions g m_below (lumped
    masses below each link; measured 6e-14 and 2e-15 relative); the snaps before are those of the run that
    never re-locks, bit for bit; the two runs' tensions differ by at most 0.6 % of M g (locking changes no
    tension by more than its 1 % tolerance) and the mass's position by 0.9 % of the static stretch;
    the run takes 1938 steps instead of 4777 (the locked links' steps are not held by their axial modes)."""
    system, initial = settling()
    locked = tocabs.simulate(system, initial=initial)
    monkeypatch.setattr(slack_run, "RELOCK_TOLERANCE", 0.0)
    elastic = tocabs.simulate(system, initial=initial)
    a, b = locked.dataset, elastic.dataset
    assert a.slack_relocks.values.tolist() == [1, 1, 1, 1]
    assert b.slack_relocks.values.tolist() == [0, 0, 0, 0]
    np.testing.assert_array_equal(a.slack_episodes.values, b.slack_episodes.values)
    np.testing.assert_array_equal(a.snap_tension.values, b.snap_tension.values)
    link = L / 4
    below = M + link * (3 - np.arange(4)) + 0.5 * link
    np.testing.assert_allclose(a.link_tension.values[-1], G * below, rtol=1e-9)
    stretch = link * G * below / EA
    np.testing.assert_allclose(a.link_length.values[-1] - link, stretch, rtol=1e-6)
    assert np.max(np.abs(a.link_tension.values - b.link_tension.values)) < 0.015 * M * G
    z = a.node_position.values[:, -1, 2] - b.node_position.values[:, -1, 2]
    assert np.max(np.abs(z)) < 0.02 * stretch.sum()
    assert locked.stats["n_steps"] < 0.6 * elastic.stats["n_steps"]
    assert float(a.link_tension.min()) >= 0.0


def test_run_continued_from_a_locked_state_stays_locked() -> None:
    """A run started from the final state of one that ended locked (mode 2 in InitialState.slack): the
    links stay locked on the static stretch, tensions g m_below (self-consistency)."""
    system, initial = settling()
    first = tocabs.simulate(system, initial=initial)
    assert first.final_state.slack[:, 0].tolist() == [2.0] * 4
    again = tocabs.simulate(system, initial=first.final_state, duration=0.5)
    assert again.ok, again.status
    link = L / 4
    below = M + link * (3 - np.arange(4)) + 0.5 * link
    np.testing.assert_allclose(again.dataset.link_tension.values, np.tile(G * below, (51, 1)), rtol=1e-9)
    assert again.final_state.slack[:, 0].tolist() == [2.0] * 4


def test_unknown_slack_mode_in_the_initial_state_names_the_key() -> None:
    system, initial = settling()
    slack = np.array(initial.slack)
    slack[1, 0] = 3.0
    with pytest.raises(ModelError) as err:
        tocabs.simulate(system, initial=InitialState(initial.directions, initial.rates, slack=slack))
    assert str(err.value).startswith("initial.slack")
    assert "modes 0 (taut), 1 (free) or 2 (locked)" in str(err.value)


def test_initial_slack_states_no_run_reaches_are_refused() -> None:
    """Tension-only links go free and lock together (a snap loads the whole line in series): an initial
    state with one link free and the others taut would snap through one link's compliance (a peak about
    twice V11's), so it is refused; so is a chord l + x <= 0 (a division by zero, or a negative length)."""
    system, initial = settling()
    mixed = np.array(initial.slack)
    mixed[1:, 0] = 0.0
    with pytest.raises(ModelError) as err:
        tocabs.simulate(system, initial=InitialState(initial.directions, initial.rates, slack=mixed))
    assert str(err.value).startswith("initial.slack: got 'modes [1.0, 0.0, 0.0, 0.0]'")
    assert "one mode for every tension-only link" in str(err.value)
    for excess in (-L / 4, -0.6):  # the chord exactly 0, and negative
        short = np.array(initial.slack)
        short[2, 1] = excess
        with pytest.raises(ModelError) as err:
            tocabs.simulate(system, initial=InitialState(initial.directions, initial.rates, slack=short))
        assert str(err.value).startswith("initial.slack[2][1]: got")
        assert "l + x > 0" in str(err.value)


def test_settled_line_relocks_with_the_implicit_method(monkeypatch: pytest.MonkeyPatch) -> None:
    """The same with ros34pw2 (rtol 1e-6), which treats the slack block explicitly: it locks once, holds the
    static stretch and tensions (measured 6e-14 and 2e-15), and takes 2969 steps instead of 7621."""
    system, initial = settling()
    locked = tocabs.simulate(system, initial=initial, method="ros34pw2", rtol=1e-6, atol=1e-6)
    monkeypatch.setattr(slack_run, "RELOCK_TOLERANCE", 0.0)
    elastic = tocabs.simulate(system, initial=initial, method="ros34pw2", rtol=1e-6, atol=1e-6)
    a = locked.dataset
    assert a.slack_relocks.values.tolist() == [1, 1, 1, 1]
    link = L / 4
    below = M + link * (3 - np.arange(4)) + 0.5 * link
    np.testing.assert_allclose(a.link_tension.values[-1], G * below, rtol=1e-9)
    np.testing.assert_allclose(a.link_length.values[-1] - link, link * G * below / EA, rtol=1e-6)
    assert locked.stats["n_steps"] < 0.6 * elastic.stats["n_steps"]


def test_locked_line_goes_slack_again_at_the_next_slack(monkeypatch: pytest.MonkeyPatch) -> None:
    """After the re-lock the tow point heaves (0.1 m at 0.5 s from t = 1.5 s: peak acceleration 1.6 g): the
    locked links go free at the first negative tension and snap as the run that never re-locked does:
    the same 8 / 8 / 8 / 7 slack episodes, slack fractions within 0.012 and peak tensions within 3.6 %
    (measured), never in compression. The difference is the axial resonance a locked line leaves out: the
    heave at 12.6 rad/s is 0.19 of the line's axial frequency 67 rad/s, whose dynamic amplification
    1 / (1 - 0.19^2) - 1 = 3.6 % the locked line does not have (docs/slack.md). Tolerances: 1.5 times."""
    ship = tocabs.Ship(tow_point_motion=(Harmonic("z", 0.1, 0.5, start=1.5, ramp=0.5),))
    system, initial = settling(ship, duration=3.0, dt=0.005)
    locked = tocabs.simulate(system, initial=initial)
    monkeypatch.setattr(slack_run, "RELOCK_TOLERANCE", 0.0)
    elastic = tocabs.simulate(system, initial=initial)
    a, b = locked.dataset, elastic.dataset
    assert a.slack_relocks.values.tolist() == [1, 1, 1, 1]
    np.testing.assert_array_equal(a.slack_episodes.values, b.slack_episodes.values)
    np.testing.assert_allclose(a.slack_fraction.values, b.slack_fraction.values, atol=0.018)
    late = a.time.values >= 1.5
    peak_a = a.link_tension.values[late].max(axis=0)
    peak_b = b.link_tension.values[late].max(axis=0)
    np.testing.assert_allclose(peak_a, peak_b, rtol=0.055)
    assert float(a.link_tension.min()) >= 0.0


def test_taut_run_is_the_rigid_run() -> None:
    """Self-consistency: a tension-only line that never goes slack gives the rigid line's results bit for
    bit (the slack block adds no error-norm weight and no arithmetic to taut links)."""
    d = np.array([[0.3, 0.0, 0.95]])
    rigid = line(ea=EA)
    rod = CableType("rod", diameter=1e-3, mass_per_length=MASSLESS, normal_drag=0.0, tangential_drag=0.0)
    rigid = System(rigid.cables, (rod,), rigid.bodies, environment=rigid.environment, simulation=rigid.simulation)
    a = tocabs.simulate(line(duration=0.5), initial=InitialState(d, np.zeros_like(d)))
    b = tocabs.simulate(rigid, duration=0.5, initial=InitialState(d, np.zeros_like(d)))
    assert a.stats["n_steps"] == b.stats["n_steps"]
    np.testing.assert_array_equal(a.dataset.link_tension.values, b.dataset.link_tension.values)
    np.testing.assert_array_equal(a.dataset.node_position.values, b.dataset.node_position.values)
    assert a.dataset.attrs["slack_links"] == 0


@pytest.mark.parametrize(
    ("kwargs", "key", "expected"),
    [
        ({"axial_stiffness": 0.0}, "cable_types.rod.axial_stiffness", "a positive number in N"),
        ({"axial_stiffness": -1e5}, "cable_types.rod.axial_stiffness", "a positive number in N"),
        ({"axial_stiffness": 1e5, "axial_damping": -1.0}, "cable_types.rod.axial_damping", "a number >= 0 in N s"),
        ({"axial_damping": 10.0}, "cable_types.rod.axial_damping", "0 unless axial_stiffness"),
    ],
)
def test_bad_axial_properties_name_the_key(kwargs: dict, key: str, expected: str) -> None:
    with pytest.raises(ModelError) as err:
        CableType("rod", diameter=0.01, mass_per_length=1.0, **kwargs)
    assert str(err.value).startswith(key)
    assert expected in str(err.value)


def test_stiff_line_at_a_long_fixed_step_warns_with_the_axial_period(caplog: pytest.LogCaptureFixture) -> None:
    system = line(ea=1e9).with_settings(method="rk4", step=0.01, duration=0.01)
    d = np.array([[0.0, 0.0, 1.0]])
    with caplog.at_level("WARNING", logger="tocabs"):
        tocabs.simulate(system, initial=InitialState(d, np.zeros_like(d)))
    period = 2 * math.pi / math.sqrt(1e9 / L / (M + MASSLESS * L / 2))
    text = " ".join(r.getMessage() for r in caplog.records)
    assert "simulation.step" in text and f"{period:.4g} s" in text


def towed(ea: float | None) -> System:
    """A 200 m cable with a 300 kg body towed at 2 m/s (taut in its steady state)."""
    ct = CableType("c", diameter=0.02, mass_per_length=1.0, axial_stiffness=ea)
    cable = Cable("main", (Section("c", 200.0, 10),), body="fish")
    body = PointBody("fish", 300.0, volume=0.05, drag_area=0.3)
    return System((cable,), (ct,), (body,), ship=tocabs.Ship(speed=2.0))


def test_steady_state_and_linearisation_of_tension_only_links_are_the_rigid_ones() -> None:
    """Self-consistency: a steady state has no slack link (steady_state refuses compression), so with
    tension-only links it and the linear model about it are those of the rigid links."""
    st_rigid, st_elastic = tocabs.steady_state(towed(None)), tocabs.steady_state(towed(2e7))
    np.testing.assert_array_equal(st_rigid.dataset.link_tension.values, st_elastic.dataset.link_tension.values)
    f_rigid = tocabs.linearize(towed(None)).modes().natural_frequency.values
    f_elastic = tocabs.linearize(towed(2e7)).modes().natural_frequency.values
    np.testing.assert_allclose(f_elastic, f_rigid, rtol=1e-12)


def feed_lowering(rate: tocabs.Schedule, duration: float, ea: float | None) -> System:
    """The V5 feed lowering (tests/validation/test_v5_feed.py): 95 m of 2 kg/m cable hanging in vacuum with a
    100 kg body, its 5 m tow-point link fed between 2 and 12 m; ``ea``: the cable's EA (None: rigid)."""
    wire = CableType("w", 0.02, 2.0, normal_drag=0.0, tangential_drag=0.0, axial_stiffness=ea)
    return System(
        cables=[Cable("c", [Section("w", 5.0, 1), Section("w", 90.0, 9)], body="b")], cable_types=[wire],
        bodies=[PointBody("b", 100.0)], environment=Environment(fluid="vacuum"),
        payout=tocabs.Payout("c", rate, min_length=2.0, max_length=12.0, mode="feed"),
        simulation=SimulationSettings(duration=duration, output_interval=0.01, rtol=1e-8, atol=1e-8),
    )  # fmt: skip


HANGING = InitialState(np.tile([0.0, 0.0, 1.0], (10, 1)), np.zeros((10, 3)))


def test_taut_feed_lowering_with_tension_only_links_is_the_rigid_one() -> None:
    """Self-consistency: the V5 feed lowering (pay out 22 m, then reel in 22 m: two insertions, two
    removals) with tension-only links that never go slack is the rigid run bit for bit: the slack states
    carried across each remesh stay taut and add nothing."""
    rate = tocabs.Schedule((0.0, 1.0, 11.0, 12.0, 13.0, 23.0, 24.0), (0.0, 2.0, 2.0, 0.0, -2.0, -2.0, 0.0))
    a = tocabs.simulate(feed_lowering(rate, 25.0, 1e8), initial=HANGING)
    b = tocabs.simulate(feed_lowering(rate, 25.0, None), initial=HANGING)
    assert a.stats["n_remesh"] == b.stats["n_remesh"] == 4
    assert a.stats["n_steps"] == b.stats["n_steps"]
    np.testing.assert_array_equal(a.dataset.link_tension.values, b.dataset.link_tension.values)
    np.testing.assert_array_equal(a.dataset.node_position.values, b.dataset.node_position.values)
    assert a.dataset.attrs["slack_links"] == 0


def test_feed_lowering_faster_than_free_fall_goes_slack_and_snaps() -> None:
    """Feed-mode pay-out with tension-only links (docs/slack.md): the winch accelerates the pay-out at 20 m/s^2
    > g to 4 m/s, so the cable goes slack and the body falls freely until it overtakes the paid-out cable and
    snaps it tight; a link is inserted while the links are free. The tension-only links never carry
    compression (the rigid tow-point link may: it is flagged, as in paper mode), the slack record is there for
    every tension-only link, and while its link is slack the body falls at g (Newton; second differences of
    its depth: measured 8e-11 relative, the round-off of the second difference is ~1e-9)."""
    rate = tocabs.Schedule((0.0, 0.2, 3.0, 3.5), (0.0, 4.0, 4.0, 0.0))
    result = tocabs.simulate(feed_lowering(rate, 4.0, 1e7), initial=HANGING)
    assert result.ok, result.status
    assert result.stats["n_remesh"] == 1
    ds = result.dataset
    ten = ds.link_tension.values
    top = np.argmax(~np.isnan(ten), axis=1)  # the variable tow-point link: the first used slot
    tension_only = ~np.isnan(ten)
    tension_only[np.arange(len(top)), top] = False
    assert np.min(ten[tension_only]) >= 0.0
    used = np.isfinite(ds.slack_fraction.values)
    assert used.sum() == 10 and np.all(ds.slack_episodes.values[used] >= 1)
    assert np.nanmax(ds.snap_tension.values) > 5 * (100.0 + 2.0 * 95.0) * G
    z = ds.node_position.values[:, -1, 2]
    dt = float(ds.time[1] - ds.time[0])
    slack = ten[:, -1] == 0.0
    inner = np.flatnonzero(slack[1:-1] & slack[:-2] & slack[2:]) + 1
    assert len(inner) > 20
    acc = (z[inner + 1] - 2 * z[inner] + z[inner - 1]) / dt**2
    np.testing.assert_allclose(acc, G, rtol=1e-8)


def test_link_split_off_while_locked_joins_locked() -> None:
    """The lowering paid out fast, braked, held until the snap has died out (BA 2.4e5 N s: damping ratio 0.3),
    then paid out 3.5 m more: the links locked while held, and the link split off the tow-point link joins
    them locked (at the tow-point link's stretch), with an empty record; the body then hangs at its static
    tension (100 kg + half its 10 m link) g, measured 2.5e-4 relative 0.5 s after the last brake."""
    wire = CableType("w", 0.02, 2.0, normal_drag=0.0, tangential_drag=0.0, axial_stiffness=1e7, axial_damping=2.4e5)
    rate = tocabs.Schedule((0.0, 0.2, 1.0, 1.5, 6.0, 6.5, 10.0, 10.5), (0.0, 4.0, 4.0, 0.0, 0.0, 1.0, 1.0, 0.0))
    base = feed_lowering(rate, 11.0, None)
    system = System(base.cables, (wire,), base.bodies, environment=base.environment, payout=base.payout,
                    simulation=base.simulation)  # fmt: skip
    result = tocabs.simulate(system, initial=HANGING)
    assert result.ok, result.status
    assert result.stats["n_remesh"] == 1
    ds = result.dataset
    used = np.isfinite(ds.slack_relocks.values)
    assert ds.slack_relocks.values[used].tolist() == [0] + [1] * 9  # the split-off link first
    assert ds.slack_episodes.values[used][0] == 0
    assert result.final_state.slack[:, 0].tolist() == [2.0] * 10
    ten = ds.link_tension.values
    top = np.argmax(~np.isnan(ten), axis=1)
    tension_only = ~np.isnan(ten)
    tension_only[np.arange(len(top)), top] = False
    assert np.min(ten[tension_only]) >= 0.0
    assert ten[-1, -1] == pytest.approx((100.0 + 10.0) * G, rel=1e-3)


def test_cli_summary_says_links_went_slack(tmp_path) -> None:
    """examples/slack_heave.toml (the MoorDyn slack case as a case file): the run's summary line says
    how many links went slack and where the largest snap load was; the file has the per-link record."""
    from pathlib import Path

    import xarray as xr
    from typer.testing import CliRunner

    from tocabs.cli.main import app

    case = Path(__file__).parents[2] / "examples" / "slack_heave.toml"
    out = tmp_path / "slack.nc"
    result = CliRunner().invoke(app, ["run", str(case), "-o", str(out), "--duration", "4 s"])
    assert result.exit_code == 0, result.output
    assert "10 link(s) went slack, peak snap tension" in result.output
    with xr.open_dataset(out) as ds:
        assert ds.attrs["slack_links"] == 10
        assert float(ds.slack_fraction.max()) > 0.2
        assert float(ds.link_tension.min()) >= 0.0
