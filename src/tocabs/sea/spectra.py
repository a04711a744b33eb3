"""Wave spectra (DNV-RP-C205 section 3.5.5) and their random-phase realisations.

Pierson-Moskowitz S(w) = 5/16 Hs^2 wp^4 w^-5 exp(-5/4 (w/wp)^-4), wp = 2 pi / Tp; JONSWAP multiplies
it by (1 - 0.287 ln gamma) gamma^exp(-(w - wp)^2 / (2 sigma^2 wp^2)), sigma = 0.07 below wp and 0.09
above. Densities in m^2 s/rad, frequencies in rad/s.

A realisation sums components of amplitude sqrt(2 S(w_i) dw_i) with independent uniform phases.
Components sit at a random point within each of ``count`` equal frequency bins (a fixed seed gives
the same sea), so the frequencies are incommensurate and the record does not repeat: with equal
spacing dw it would repeat after 2 pi / dw.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

SIGMA_LOW, SIGMA_HIGH = 0.07, 0.09
BAND = (0.5, 4.0)  # default frequency band in units of wp: holds all but ~1e-4 of m0 (PM and JONSWAP)


def pierson_moskowitz(omega: np.ndarray, hs: float, tp: float) -> np.ndarray:
    """Pierson-Moskowitz spectral density (m^2 s/rad) at omega (rad/s) for Hs (m) and Tp (s)."""
    w = np.asarray(omega, dtype=np.float64)
    wp = 2.0 * math.pi / tp
    out = np.zeros_like(w)
    pos = w > 0
    x = w[pos]
    out[pos] = 5.0 / 16.0 * hs**2 * wp**4 * x**-5 * np.exp(-1.25 * (x / wp) ** -4)
    return out


def jonswap(omega: np.ndarray, hs: float, tp: float, gamma: float = 3.3) -> np.ndarray:
    """JONSWAP spectral density (m^2 s/rad): Pierson-Moskowitz times the peak enhancement gamma^r."""
    w = np.asarray(omega, dtype=np.float64)
    wp = 2.0 * math.pi / tp
    sigma = np.where(w <= wp, SIGMA_LOW, SIGMA_HIGH)
    r = np.exp(-0.5 * ((w - wp) / (sigma * wp)) ** 2)
    return (1.0 - 0.287 * math.log(gamma)) * pierson_moskowitz(w, hs, tp) * gamma**r


@dataclass(frozen=True)
class WaveComponents:
    """M wave components: amplitude (M,) m, omega (M,) rad/s, phase (M,) rad, direction (M,) rad."""

    amplitude: np.ndarray
    omega: np.ndarray
    phase: np.ndarray
    direction: np.ndarray

    @property
    def m0(self) -> float:
        """Variance of the surface elevation, m^2: sum of a^2 / 2."""
        return float(0.5 * np.sum(self.amplitude**2))


def realise(
    density, band: tuple[float, float], count: int, seed: int, direction: float = 0.0
) -> WaveComponents:
    """``count`` components of the spectrum ``density(omega)`` over band = (w_lo, w_hi) rad/s.

    Equal bins of width dw; in each, a frequency drawn uniformly and the amplitude sqrt(2 S dw)
    from the density there; phases uniform on [0, 2 pi). ``seed`` fixes the draw.
    """
    lo, hi = band
    rng = np.random.default_rng(seed)
    dw = (hi - lo) / count
    omega = lo + dw * (np.arange(count) + rng.uniform(0.0, 1.0, count))
    amplitude = np.sqrt(2.0 * np.asarray(density(omega), dtype=np.float64) * dw)
    phase = rng.uniform(0.0, 2.0 * math.pi, count)
    return WaveComponents(amplitude, omega, phase, np.full(count, direction))
