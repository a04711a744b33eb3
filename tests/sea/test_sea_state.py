"""The sea state in the kernels: wave kinematics (REFERENCES V8) at the links and bodies, the Morison loads
they give, the ship track the phases use, the ramp, the kinematics grid and the seeds."""

from __future__ import annotations

import math

import numpy as np
import pytest

import tocabs
from tocabs import Cable, CableType, Environment, PointBody, Section, Ship, SimulationSettings, System, Waves
from tocabs.analysis.initial import InitialState
from tocabs.core.layout import SC_RATE, SC_SIZE, SEA_RING, SN_ACC, SN_ETA, SN_VEL, ST_EVALS
from tocabs.core.motion import smootherstep
from tocabs.core.prepared import prepare
from tocabs.core.rhs import evaluate
from tocabs.core.waves import ship_track, track_at, wave_arrays, wave_field
from tocabs.sea import WaveComponents, wavenumber

G = 9.81
RHO = 1025.0


def airy(a, w, phi, beta, depth, x, y, z, t):
    """V8 closed forms: elevation, velocity and acceleration (R, Z down) of one component at depth z."""
    k = float(wavenumber(w, depth, G))
    zp = -max(z, 0.0)  # held at the mean surface above it
    if math.isinf(depth):
        fh = fv = math.exp(k * zp)
    else:
        zp = max(zp, -depth)
        fh = math.cosh(k * (zp + depth)) / math.sinh(k * depth)
        fv = math.sinh(k * (zp + depth)) / math.sinh(k * depth)
    arg = k * (x * math.cos(beta) + y * math.sin(beta)) - w * t + phi
    uh, up = a * w * fh * math.cos(arg), a * w * fv * math.sin(arg)
    ah, ap = a * w * w * fh * math.sin(arg), -a * w * w * fv * math.cos(arg)
    vel = np.array([uh * math.cos(beta), uh * math.sin(beta), -up])
    acc = np.array([ah * math.cos(beta), ah * math.sin(beta), -ap])
    return a * math.cos(arg), vel, acc


def _packed(amps, omegas, phases, betas, depth):
    comp = WaveComponents(np.array(amps), np.array(omegas), np.array(phases), np.array(betas))
    return wave_arrays(comp, None if math.isinf(depth) else depth, G)


@pytest.mark.parametrize("depth", [12.0, 80.0, math.inf])
def test_kernel_kinematics_against_the_closed_forms(depth: float) -> None:
    """V8 at points below, on and above the mean surface, for two components in different directions."""
    comps = [(1.1, 0.6, 0.3, 0.2), (0.4, 1.3, 2.0, -1.0)]
    wave = _packed(*zip(*comps, strict=True), depth)
    out = np.zeros(SC_SIZE)
    for x, y, z, t in [
        (10.0, -4.0, 0.0, 0.0),
        (3.0, 2.0, 5.0, 7.3),
        (-250.0, 70.0, 11.0, 123.4),
        (0.0, 0.0, -1.5, 2.0),
    ]:
        wave_field(wave, 0.0, 0.0 if math.isinf(depth) else depth, t, x, y, z, 0.0, 0.0, 0.0, out)
        eta = sum(airy(*c, depth, x, y, z, t)[0] for c in comps)
        vel = sum(airy(*c, depth, x, y, z, t)[1] for c in comps)
        acc = sum(airy(*c, depth, x, y, z, t)[2] for c in comps)
        assert out[SN_ETA] == pytest.approx(eta, abs=1e-13)
        np.testing.assert_allclose(out[SN_VEL : SN_VEL + 3], vel, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(out[SN_ACC : SN_ACC + 3], acc, rtol=1e-12, atol=1e-14)


def test_rates_along_a_moving_path_are_the_derivatives() -> None:
    """Self-consistency: the path rates equal central differences of the field along x + v t."""
    wave = _packed([1.0, 0.3], [0.7, 1.4], [0.1, 1.0], [0.0, 0.5], 40.0)
    p, v = np.array([5.0, -3.0, 6.0]), np.array([2.5, 0.4, -0.3])
    t, dt = 11.0, 1e-5
    out, plus, minus = np.zeros(SC_SIZE), np.zeros(SC_SIZE), np.zeros(SC_SIZE)
    wave_field(wave, 0.0, 40.0, t, *p, *v, out)
    wave_field(wave, 0.0, 40.0, t + dt, *(p + v * dt), *v, plus)
    wave_field(wave, 0.0, 40.0, t - dt, *(p - v * dt), *v, minus)
    fd = (plus[:SC_RATE] - minus[:SC_RATE]) / (2 * dt)
    np.testing.assert_allclose(out[SC_RATE:], fd, rtol=1e-7, atol=1e-9)
    # and the Eulerian acceleration is the time derivative at a fixed point
    wave_field(wave, 0.0, 40.0, t + dt, *p, 0.0, 0.0, 0.0, plus)
    wave_field(wave, 0.0, 40.0, t - dt, *p, 0.0, 0.0, 0.0, minus)
    np.testing.assert_allclose(out[SN_ACC : SN_ACC + 3], (plus[SN_VEL:SN_ACC] - minus[SN_VEL:SN_ACC]) / (2 * dt),
                               rtol=1e-7, atol=1e-9)  # fmt: skip


def test_ship_track_in_a_steady_turn() -> None:
    """The track of M's origin turning at r with speed U is the circle (U/r) (sin r t, 1 - cos r t)."""
    u, r = 4.0, 0.01
    count, dt = 400, 0.5
    track = np.zeros((count, 4))
    ship_track(dt, count, np.array([0.0]), np.array([u]), np.zeros(1), np.array([0.0, 1000.0]),
               np.array([0.0, 1000.0 * r]), np.zeros(2), track)  # fmt: skip
    for t in np.linspace(0.0, 199.0, 37) + 0.123:
        x, y = track_at(t, track, dt)
        assert x == pytest.approx(u / r * math.sin(r * t), abs=1e-9)
        assert y == pytest.approx(u / r * (1 - math.cos(r * t)), abs=1e-9)
    x, y = track_at(250.0, track, dt)  # beyond the grid: straight on at the last velocity
    t_end = (count - 1) * dt
    assert x == pytest.approx(u / r * math.sin(r * t_end) + (250 - t_end) * u * math.cos(r * t_end), abs=1e-8)


CAN = 1.0  # the cable's normal added-mass coefficient (the default, stated)


def hanging(waves: Waves | None, *, depth: float | None = None, links: int = 1) -> System:
    """A 20 m cable hanging below a still tow point 5 m deep with a small sphere at its end."""
    return System(
        cables=[Cable("main", [Section("wire", 20.0, links)], body="ball")],
        cable_types=[CableType("wire", 0.05, 2.0, normal_drag=1.2, tangential_drag=0.01, normal_added_mass=CAN)],
        bodies=[PointBody("ball", 80.0, volume=0.02, drag_area=0.03, added_mass_coefficient=0.5)],
        ship=Ship(speed=0.0, tow_point=(0.0, 0.0, 5.0)),
        environment=Environment(water_depth=depth),
        simulation=SimulationSettings(duration=10.0, output_interval=0.5),
        waves=waves,
    )


def _evaluate(system: System, t: float, direction: np.ndarray):
    pr = prepare(system)
    n = pr.layout.n_links
    y = InitialState(np.tile(direction, (n, 1)), np.zeros((n, 3))).state_vector(pr.layout, 0.0, 0.0)
    evaluate(t, y, np.zeros_like(y), pr.arrays, pr.drive, pr.work)
    return pr.work


@pytest.mark.parametrize("depth", [None, 30.0])
def test_morison_loads_on_a_hanging_link_and_sphere(depth: float | None) -> None:
    """A regular wave on a one-link cable at rest, tilted 20 deg, with a sphere: the loads at the sphere's node
    are half the link's drag from the relative velocity at its midpoint plus rho A l (1 + Can) a_n,
    and the sphere's drag, weight, buoyancy and (1 + Ca) rho V a (hand-computed from V8)."""
    waves = Waves(spectrum="regular", height=3.0, period=7.0, direction=0.4, ramp=0.0, kinematics_interval=0.0)
    t, th = 5.3, math.radians(20.0)
    u = np.array([math.sin(th), 0.0, math.cos(th)])
    wk = _evaluate(hanging(waves, depth=depth), t, u)
    h = math.inf if depth is None else depth
    a, w = 1.5, 2 * math.pi / 7.0
    mid, end = np.array([0.0, 0.0, 5.0]) + 10.0 * u, np.array([0.0, 0.0, 5.0]) + 20.0 * u
    _, vw, aw = airy(a, w, 0.0, 0.4, h, *mid, t)
    vt = -vw @ u  # the link is at rest: its velocity relative to the water is -vw
    vn = -vw - vt * u
    d, length, area = 0.05, 20.0, math.pi * 0.05**2 / 4
    drag_n = -0.5 * RHO * 1.2 * d * length * np.linalg.norm(vn) * vn
    drag = drag_n - 0.5 * RHO * 0.01 * math.pi * d * length * abs(vt) * vt * u
    an = aw - (aw @ u) * u
    link = drag + RHO * area * length * (1.0 + CAN) * an + np.array([0, 0, (2.0 - RHO * area) * length * G])
    _, vb, ab = airy(a, w, 0.0, 0.4, h, *end, t)
    ball = -0.5 * RHO * 0.03 * np.linalg.norm(vb) * -vb + 1.5 * RHO * 0.02 * ab
    ball[2] += (80.0 - RHO * 0.02) * G
    np.testing.assert_allclose(wk.q[1], 0.5 * link + ball, rtol=1e-12, atol=1e-9)
    assert np.abs(0.5 * link + ball - [0, 0, 0.5 * link[2] + ball[2]]).max() > 1.0  # the waves matter here


def test_the_instantaneous_surface_splits_the_link() -> None:
    """A vertical link from the tow point 3 m above the mean surface down to 2 m below it, under a crest of 1.5 m:
    3.5 m of it is in the water (frac 0.7), so its buoyancy is that of 3.5 m of wire."""
    waves = Waves(spectrum="regular", height=3.0, period=7.0, ramp=0.0, kinematics_interval=0.0)
    system = System(
        cables=[Cable("main", [Section("wire", 5.0, 1)])],
        cable_types=[CableType("wire", 0.05, 2.0, normal_drag=0.0, tangential_drag=0.0)],
        ship=Ship(speed=0.0, tow_point=(0.0, 0.0, -3.0)),
        waves=waves,
    )
    wk = _evaluate(system, 0.0, np.array([0.0, 0.0, 1.0]))  # crest at x = 0, t = 0: eta = +1.5 m
    area = math.pi * 0.05**2 / 4
    rho_mean = 0.7 * RHO + 0.3 * 1.225
    # the link's normal is horizontal: the vertical acceleration of the wave under the crest is along the link
    assert wk.q[1, 2] == pytest.approx(0.5 * (2.0 - rho_mean * area) * 5.0 * G, rel=1e-12)


def test_the_ramp_multiplies_the_kinematics() -> None:
    """Within the ramp the velocity is r u and the acceleration r a + r' u (the ramped field's derivative)."""
    ramp, t = 14.0, 5.0
    full = _evaluate(hanging(Waves(spectrum="regular", height=2.0, period=7.0, ramp=0.0, kinematics_interval=0.0)), t,
                     np.array([0.0, 0.0, 1.0]))  # fmt: skip
    ramped = _evaluate(hanging(Waves(spectrum="regular", height=2.0, period=7.0, ramp=ramp, kinematics_interval=0.0)),
                       t, np.array([0.0, 0.0, 1.0]))  # fmt: skip
    r, rd, _ = smootherstep(t / ramp)
    np.testing.assert_allclose(ramped.sea_now[:, SN_VEL:SN_ACC], r * full.sea_now[:, SN_VEL:SN_ACC], rtol=1e-14)
    np.testing.assert_allclose(ramped.sea_now[:, SN_ACC:], r * full.sea_now[:, SN_ACC:]
                               + rd / ramp * full.sea_now[:, SN_VEL:SN_ACC], rtol=1e-13, atol=1e-15)  # fmt: skip
    assert Waves(spectrum="regular", height=2.0, period=7.0).ramp_time == 14.0  # default: two periods
    assert Waves(significant_height=2.0, peak_period=9.0).ramp_time == 18.0


def test_the_kinematics_grid_follows_the_exact_field() -> None:
    """The grid interpolation (default interval) against the exact field at every evaluation, along a run of a
    cable in an irregular sea: the largest difference of the water velocity at any link, over 60 s, is below
    2x the interpolation error bound 1e-3 of the acceleration scale (relative to the velocity's std)."""
    sea = {"significant_height": 2.5, "peak_period": 9.0, "components": 100, "seed": 4, "ramp": 0.0}
    runs = {}
    for name, interval in (("grid", None), ("exact", 0.0)):
        system = hanging(Waves(**sea, kinematics_interval=interval), links=10)
        pr = prepare(system)
        n = pr.layout.n_links
        y = InitialState(np.tile([0.0, 0.0, 1.0], (n, 1)), np.zeros((n, 3))).state_vector(pr.layout, 0.0, 0.0)
        vel = []
        for t in np.arange(0.0, 60.0, 0.037):
            evaluate(t, y, np.zeros_like(y), pr.arrays, pr.drive, pr.work)
            vel.append(pr.work.sea_now[:, SN_VEL:SN_ACC].copy())
        runs[name] = np.array(vel)
    scale = runs["exact"].std()
    assert np.abs(runs["grid"] - runs["exact"]).max() < 2e-3 * scale


def test_the_kinematics_grid_evaluates_each_grid_time_once() -> None:
    """Self-consistency of the ring of grid times (tocabs.core.waves._sea_now): evaluations that go back within
    the last SEA_RING grid times (outputs inside a step, stages at earlier times, steps after a rejection)
    evaluate nothing and give bit-identical kinematics; going back beyond the ring evaluates the two grid times
    around t again."""
    system = hanging(Waves(significant_height=2.5, peak_period=9.0, components=50, seed=4, kinematics_interval=0.4),
                     links=10)  # fmt: skip
    pr = prepare(system)
    n = pr.layout.n_links
    y = InitialState(np.tile([0.0, 0.0, 1.0], (n, 1)), np.zeros((n, 3))).state_vector(pr.layout, 0.0, 0.0)

    def sea_at(t: float) -> np.ndarray:
        evaluate(t, y, np.zeros_like(y), pr.arrays, pr.drive, pr.work)
        return pr.work.sea_now.copy()

    first = {t: sea_at(t) for t in (10.05, 10.3, 10.5, 10.9, 11.3)}  # grid times 10.0 to 11.6: five intervals
    assert pr.work.sea_t[ST_EVALS] == 5
    for t in (10.5, 10.05, 11.3, 10.3, 10.9):
        np.testing.assert_array_equal(sea_at(t), first[t])
    assert pr.work.sea_t[ST_EVALS] == 5
    sea_at(10.05 + 0.4 * SEA_RING)  # the grid times SEA_RING later take the slots of 10.0 and 10.4
    assert pr.work.sea_t[ST_EVALS] == 7
    sea_at(10.05)
    assert pr.work.sea_t[ST_EVALS] == 9


def test_seeds_give_reproducible_seas() -> None:
    one = Waves(significant_height=2.0, peak_period=8.0, seed=5, spreading=2.0).realise()
    again = Waves(significant_height=2.0, peak_period=8.0, seed=5, spreading=2.0).realise()
    other = Waves(significant_height=2.0, peak_period=8.0, seed=6).realise()
    for field in ("amplitude", "omega", "phase", "direction"):
        np.testing.assert_array_equal(getattr(one, field), getattr(again, field))
    assert not np.allclose(one.phase, other.phase)
    assert np.abs(one.direction).max() < 0.5 * math.pi and one.direction.std() > 0.2  # spread about 0
    # V9: 4 sqrt(m0) of the realised components is Hs within the discretisation (sampling the density)
    assert 4 * math.sqrt(Waves(significant_height=2.0, peak_period=8.0, gamma=1.0).realise().m0) == pytest.approx(
        2.0, rel=0.02
    )


def test_runs_in_a_sea_are_reproducible_and_still_water_has_no_sea() -> None:
    system = hanging(Waves(significant_height=1.5, peak_period=6.0, components=30, seed=2), links=5)
    a = tocabs.simulate(system, duration=4.0)
    b = tocabs.simulate(system, duration=4.0)
    np.testing.assert_array_equal(a.dataset.tow_tension.values, b.dataset.tow_tension.values)
    still = prepare(hanging(None, links=5))
    assert still.arrays.wave.shape[0] == 0 and still.work.sea_now.shape[0] == 0
    assert prepare(system, steady=True).arrays.wave.shape[0] == 0  # the steady frame has no waves


def test_froude_krylov_and_added_mass_on_a_rigid_sphere() -> None:
    """A rigid sphere at rest below a regular wave (isotropic added mass, no derivatives): the waves add
    (rho V + m_a) a_w to its force and, with the centre of buoyancy 0.1 m above the mass centre, cb x rho V a_w to
    its moment (body axes = R at the identity attitude); the drag-free, omega-free Kirchhoff terms vanish."""
    from tocabs import RigidBody

    ma = 0.5 * RHO * 0.05

    def system(waves: Waves | None) -> System:
        body = RigidBody("sphere", 300.0, (10.0, 10.0, 10.0), 0.46, volume=0.05, centre_of_buoyancy=(0.0, 0.0, -0.1),
                         attachment=(0.0, 0.0, -0.23), added_mass=tuple(tuple(ma * (i == j and i < 3) for j in range(6))
                                                                       for i in range(6)))  # fmt: skip
        return System(
            cables=[Cable("main", [Section("wire", 10.0, 2)], body="sphere")],
            cable_types=[CableType("wire", 0.02, 1.0)],
            bodies=[body],
            ship=Ship(speed=0.0, tow_point=(0.0, 0.0, 2.0)),
            waves=waves,
        )

    waves = Waves(spectrum="regular", height=2.0, period=6.0, direction=1.0, ramp=0.0, kinematics_interval=0.0)
    fields = []
    for w in (None, waves):
        pr = prepare(system(w))
        y = InitialState(np.tile([0.0, 0.0, 1.0], (2, 1)), np.zeros((2, 3))).state_vector(pr.layout, 0.0, 0.0)
        evaluate(3.1, y, np.zeros_like(y), pr.arrays, pr.drive, pr.work)
        fields.append(pr.work.rb_f0[0].copy())
    _, _, aw = airy(1.0, 2 * math.pi / 6.0, 0.0, 1.0, math.inf, 0.0, 0.0, 12.23, 3.1)  # the mass centre
    force = (RHO * 0.05 + ma) * aw
    moment = np.cross([0.0, 0.0, -0.1], RHO * 0.05 * aw)
    np.testing.assert_allclose(fields[1] - fields[0], np.concatenate([force, moment]), rtol=1e-10, atol=1e-9)
