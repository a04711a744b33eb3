"""Linear waves (REFERENCES V8) and wave spectra (V9, DNV-RP-C205 3.5.5), and result statistics."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.integrate

from tocabs.results.statistics import series_statistics, spectrum_moments
from tocabs.sea import airy_kinematics, jonswap, pierson_moskowitz, realise, wavenumber
from tocabs.sea.spectra import BAND

G = 9.80665


@pytest.mark.parametrize("depth", [2.0, 10.0, 50.0, 400.0])
def test_dispersion_is_solved_to_round_off(depth: float) -> None:
    omega = np.linspace(0.05, 3.0, 60)
    k = wavenumber(omega, depth, G)
    residual = (G * k * np.tanh(k * depth) - omega**2) / omega**2
    assert np.abs(residual).max() < 1e-12
    assert np.all(k >= omega**2 / G * (1 - 1e-14))  # tanh < 1: finite depth shortens the waves


def test_deep_and_shallow_water_limits() -> None:
    omega = np.array([0.3, 1.0, 2.0])
    np.testing.assert_allclose(wavenumber(omega, 1e4, G), omega**2 / G, rtol=1e-12)
    w = 0.01  # k h << 1: c = sqrt(g h)
    np.testing.assert_allclose(wavenumber(w, 5.0, G), w / math.sqrt(G * 5.0), rtol=1e-4)


@pytest.mark.parametrize("depth", [15.0, 60.0, math.inf])
def test_airy_kinematics_against_the_closed_forms(depth: float) -> None:
    """V8 for one component travelling at 30 deg to X, at points below, on and above the mean surface."""
    a, w, phi, beta, t = 1.3, 0.7, 0.4, math.radians(30.0), 3.7
    k = float(wavenumber(w, depth, G))
    pts = np.array([[10.0, -4.0, 0.0], [3.0, 2.0, 5.0], [-20.0, 7.0, 14.0], [0.0, 0.0, -1.5]])
    res = airy_kinematics([a], [w], [phi], [beta], pts, t, depth, G, 1025.0)
    for p, vel, acc, eta, pr in zip(pts, res["velocity"], res["acceleration"], res["elevation"], res["pressure"],
                                    strict=True):  # fmt: skip
        zp = -max(p[2], 0.0)  # held at the surface above it
        if math.isinf(depth):
            fh = fv = fp = math.exp(k * zp)
        else:
            fh = math.cosh(k * (zp + depth)) / math.sinh(k * depth)
            fv = math.sinh(k * (zp + depth)) / math.sinh(k * depth)
            fp = math.cosh(k * (zp + depth)) / math.cosh(k * depth)
        arg = k * (p[0] * math.cos(beta) + p[1] * math.sin(beta)) - w * t + phi
        uh, uz = a * w * fh * math.cos(arg), a * w * fv * math.sin(arg)
        np.testing.assert_allclose(vel, [uh * math.cos(beta), uh * math.sin(beta), -uz], rtol=1e-13, atol=1e-15)
        ah, az = a * w * w * fh * math.sin(arg), -a * w * w * fv * math.cos(arg)
        np.testing.assert_allclose(acc, [ah * math.cos(beta), ah * math.sin(beta), -az], rtol=1e-13, atol=1e-15)
        assert eta == pytest.approx(a * math.cos(arg), abs=1e-14)
        assert pr == pytest.approx(1025.0 * G * a * fp * math.cos(arg), rel=1e-13, abs=1e-9)


def test_accelerations_are_the_time_derivatives_of_the_velocities() -> None:
    comp = realise(lambda w: jonswap(w, 2.5, 9.0), (0.3, 2.5), 50, seed=3)
    pts = np.array([[5.0, 1.0, 3.0], [40.0, -8.0, 25.0]])
    h = 1e-5

    def vel(t: float) -> np.ndarray:
        return airy_kinematics(comp.amplitude, comp.omega, comp.phase, comp.direction, pts, t, 80.0)["velocity"]

    numeric = (vel(10.0 + h) - vel(10.0 - h)) / (2 * h)
    exact = airy_kinematics(comp.amplitude, comp.omega, comp.phase, comp.direction, pts, 10.0, 80.0)["acceleration"]
    np.testing.assert_allclose(numeric, exact, rtol=1e-7, atol=1e-9)


@pytest.mark.parametrize(("gamma", "expected"), [(1.0, 1.99999), (3.3, 2.0024)])
def test_four_sqrt_m0_is_the_significant_height(gamma: float, expected: float) -> None:
    """V9: Hs = 2 m, Tp = 8 s; 4 sqrt(m0) = 1.99999 (PM) and 2.0024 (JONSWAP: approximate normalisation)."""
    m0, _ = scipy.integrate.quad(lambda w: jonswap(np.array([w]), 2.0, 8.0, gamma)[0], 0.0, 20.0, limit=400)
    assert 4 * math.sqrt(m0) == pytest.approx(expected, abs=2e-5)
    m0_pm, _ = scipy.integrate.quad(lambda w: pierson_moskowitz(np.array([w]), 2.0, 8.0)[0], 0.0, 20.0, limit=400)
    assert 4 * math.sqrt(m0_pm) == pytest.approx(1.99999, abs=2e-5)


def test_discretised_spectrum_keeps_its_variance() -> None:
    """200 components over the default band: 4 sqrt(m0) within 0.2 % of the integral over all
    frequencies (the band leaves out ~1e-4 of m0; the random frequencies scatter by ~0.1 %)."""
    wp = 2 * math.pi / 9.0
    exact, _ = scipy.integrate.quad(lambda w: jonswap(np.array([w]), 2.5, 9.0)[0], 0.0, 30.0, limit=400)
    for seed in range(5):
        comp = realise(lambda w: jonswap(w, 2.5, 9.0), (BAND[0] * wp, BAND[1] * wp), 200, seed)
        assert math.sqrt(comp.m0 / exact) == pytest.approx(1.0, abs=2e-3)


def test_record_variance_and_no_repetition() -> None:
    """A 3 h record at one point: its variance scatters around m0 (mean of 6 seeds within 3 standard
    errors); it does not repeat after 2 pi / dw as equally spaced components would."""
    wp = 2 * math.pi / 9.0
    band = (BAND[0] * wp, BAND[1] * wp)
    t = np.arange(0.0, 10800.0, 0.5)
    ratios = []
    for seed in range(6):
        c = realise(lambda w: jonswap(w, 2.5, 9.0), band, 200, seed)
        eta = (c.amplitude * np.cos(np.outer(-t, c.omega) + c.phase)).sum(axis=1)
        ratios.append(eta.var() / c.m0)
    ratios = np.array(ratios)
    assert abs(ratios.mean() - 1.0) < 3 * ratios.std(ddof=1) / math.sqrt(len(ratios)) + 1e-3
    c = realise(lambda w: jonswap(w, 2.5, 9.0), band, 200, 0)
    period = 2 * math.pi / ((band[1] - band[0]) / 200)  # the repeat period of equal spacing
    tt = np.arange(0.0, 600.0, 0.5)
    e0 = (c.amplitude * np.cos(np.outer(-tt, c.omega) + c.phase)).sum(axis=1)
    e1 = (c.amplitude * np.cos(np.outer(-(tt + period), c.omega) + c.phase)).sum(axis=1)
    assert abs(np.corrcoef(e0, e1)[0, 1]) < 0.5


def test_statistics_of_a_sine() -> None:
    """mean, std a/sqrt 2, extremes, Tz the period; MPM mean + sigma sqrt(2 ln(D / Tz))."""
    dt, period, a = 0.05, 8.0, 3.0
    t = np.arange(0.0, 800.0, dt)
    st = series_statistics(5.0 + a * np.sin(2 * math.pi * t / period), dt, duration=3600.0)
    assert st["mean"] == pytest.approx(5.0, abs=1e-9)
    assert st["std"] == pytest.approx(a / math.sqrt(2), rel=1e-6)
    assert (st["min"], st["max"]) == pytest.approx((2.0, 8.0), abs=1e-6)
    assert st["zero_upcrossing_period"] == pytest.approx(period, rel=2e-3)
    assert st["mpm"] == pytest.approx(5.0 + st["std"] * math.sqrt(2 * math.log(3600.0 / period)), rel=1e-3)


def test_spectral_moments_equal_the_variances_of_the_series_and_its_derivative() -> None:
    rng = np.random.default_rng(1)
    c = realise(lambda w: jonswap(w, 2.5, 9.0), (0.3, 2.8), 100, 7)
    dt = 0.1
    t = np.arange(0.0, 4000.0, dt)
    x = (c.amplitude * np.cos(np.outer(-t, c.omega) + c.phase)).sum(axis=1) + 0 * rng.normal(size=t.size)
    m0, m2 = spectrum_moments(x - x.mean(), dt)
    assert m0 == pytest.approx(x.var(), rel=1e-12)
    xdot = (c.amplitude * c.omega * np.sin(np.outer(-t, c.omega) + c.phase)).sum(axis=1)
    assert m2 == pytest.approx(xdot.var(), rel=0.02)  # periodogram vs exact derivative: leakage at the ends


def test_mpm_of_narrow_band_records_against_the_rayleigh_maximum() -> None:
    """Peaks of a narrow-band Gaussian record are Rayleigh (V9): over 60 independent records the
    median of the record maxima lies within a few percent of the MPM sigma sqrt(2 ln n)."""
    maxima, mpm = [], []
    dt = 0.25
    t = np.arange(0.0, 3600.0, dt)
    for seed in range(60):
        c = realise(lambda w: jonswap(w, 2.0, 10.0, gamma=7.0), (0.5, 0.8), 60, seed)
        x = (c.amplitude * np.cos(np.outer(-t, c.omega) + c.phase)).sum(axis=1)
        st = series_statistics(x, dt)
        maxima.append(st["max"] - st["mean"])
        mpm.append(st["mpm"] - st["mean"])
    assert np.median(maxima) == pytest.approx(np.mean(mpm), rel=0.06)
