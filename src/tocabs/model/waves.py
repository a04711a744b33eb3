"""The sea state: a wave spectrum (or a regular wave) realised as a sum of linear wave components.

docs/sea.md gives the physics; :mod:`tocabs.sea` the spectra (DNV-RP-C205 3.5.5) and the Airy kinematics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tocabs.model.errors import ModelError, check_finite, check_nonnegative, check_positive
from tocabs.sea.spectra import BAND, WaveComponents, jonswap, pierson_moskowitz, realise

SPECTRA = ("jonswap", "pierson_moskowitz", "regular")
COMPONENTS = 200  # default number of components of an irregular sea
RAMP_PERIODS = 2.0  # default build-up time, in peak (or regular) periods
INTERPOLATION_ERROR = 1e-3  # default kinematics interval: Hermite error bound of the acceleration, relative
W = ("waves",)


@dataclass(frozen=True)
class Waves:
    """Linear waves on the mean free surface ([waves]).

    spectrum: "jonswap", "pierson_moskowitz", "regular", or a table of rows (frequency rad/s, density
    m^2 s/rad) with increasing frequencies (linear in between, zero outside). Irregular seas:
    significant_height Hs m and peak_period Tp s (named spectra), gamma (JONSWAP peak enhancement),
    ``components`` random-phase components drawn with ``seed``. Regular: height H (crest to trough) m
    and period s. direction: where the waves travel to, rad from X towards Y of R; spreading: exponent
    n of a cos^n directional spreading about it (DNV-RP-C205 3.5.8), or None (long-crested).
    ramp: s, the build-up time of the kinematics from t = 0 (default two peak periods);
    kinematics_interval: s, the time grid on which the kinematics, and the vessel's RAO motion, are evaluated and
    interpolated (default: cubic Hermite error of the wave acceleration below INTERPOLATION_ERROR of its scale, at
    most a quarter of the shortest period; the RAO motion by the same rule at its encounter frequencies,
    tocabs.core.vessel.vessel_interval; 0: evaluated at every right-hand side).
    """

    spectrum: str | tuple[tuple[float, float], ...] = "jonswap"
    significant_height: float | None = None
    peak_period: float | None = None
    gamma: float = 3.3
    height: float | None = None
    period: float | None = None
    direction: float = 0.0
    spreading: float | None = None
    components: int = COMPONENTS
    seed: int = 0
    ramp: float | None = None
    kinematics_interval: float | None = None

    def __post_init__(self) -> None:
        sp = self.spectrum
        if isinstance(sp, str):
            if sp not in SPECTRA:
                raise ModelError((*W, "spectrum"), sp, 'one of "jonswap", "pierson_moskowitz", "regular" or a table '
                                 "of [frequency, density] rows")  # fmt: skip
        else:
            object.__setattr__(self, "spectrum", _table(sp))
        regular = sp == "regular"
        named = isinstance(sp, str) and not regular
        for key, needed in (("significant_height", named), ("peak_period", named), ("height", regular),
                            ("period", regular)):  # fmt: skip
            value = getattr(self, key)
            if needed and value is None:
                raise ModelError((*W, key), None, f"a value: spectrum = {_name(sp)} needs it")
            if not needed and value is not None:
                raise ModelError((*W, key), value, f"no {key} with spectrum = {_name(sp)}")
            if value is not None:
                unit = "s" if "period" in key else "m"
                object.__setattr__(self, key, check_positive((*W, key), value, unit))
        if named:
            _check_scale(self.significant_height, self.peak_period)
        gamma = check_finite((*W, "gamma"), self.gamma, "a number >= 1")
        if gamma < 1.0:
            raise ModelError((*W, "gamma"), self.gamma, "a number >= 1 (1 is Pierson-Moskowitz)")
        object.__setattr__(self, "gamma", gamma)
        object.__setattr__(self, "direction", check_finite((*W, "direction"), self.direction, "an angle in rad"))
        if self.spreading is not None:
            object.__setattr__(self, "spreading", check_positive((*W, "spreading"), self.spreading, "(an exponent)"))
        for key in ("components", "seed"):
            value = getattr(self, key)
            low = 1 if key == "components" else 0
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
                raise ModelError((*W, key), value, f"an integer >= {low}")
        if self.ramp is not None:
            object.__setattr__(self, "ramp", check_nonnegative((*W, "ramp"), self.ramp, "s"))
        if self.kinematics_interval is not None:
            object.__setattr__(
                self,
                "kinematics_interval",
                check_nonnegative((*W, "kinematics_interval"), self.kinematics_interval, "s"),
            )

    @property
    def regular(self) -> bool:
        return self.spectrum == "regular"

    @property
    def reference_period(self) -> float:
        """The peak period of the spectrum (regular: the period), s."""
        if self.regular:
            return float(self.period)
        if isinstance(self.spectrum, str):
            return float(self.peak_period)
        w, s = np.array(self.spectrum).T
        return 2.0 * math.pi / float(w[np.argmax(s)])

    @property
    def ramp_time(self) -> float:
        """The build-up time, s (the given ramp, or RAMP_PERIODS reference periods)."""
        return RAMP_PERIODS * self.reference_period if self.ramp is None else float(self.ramp)

    def density(self, omega: np.ndarray) -> np.ndarray:
        """Spectral density (m^2 s/rad) at omega (rad/s) of an irregular sea."""
        if self.spectrum == "jonswap":
            return jonswap(omega, self.significant_height, self.peak_period, self.gamma)
        if self.spectrum == "pierson_moskowitz":
            return pierson_moskowitz(omega, self.significant_height, self.peak_period)
        w, s = np.array(self.spectrum).T
        return np.interp(omega, w, s, left=0.0, right=0.0)

    def band(self) -> tuple[float, float]:
        """Frequency band (rad/s) the components are drawn from: BAND times the peak frequency, or the table's."""
        if isinstance(self.spectrum, str):
            wp = 2.0 * math.pi / self.reference_period
            return BAND[0] * wp, BAND[1] * wp
        return self.spectrum[0][0], self.spectrum[-1][0]

    def realise(self) -> WaveComponents:
        """The wave components of this sea (a fixed seed gives the same sea every time)."""
        if self.regular:
            one = np.ones(1)
            return WaveComponents(0.5 * self.height * one, 2 * math.pi / self.period * one, 0 * one,
                                  self.direction * one)  # fmt: skip
        comp = realise(self.density, self.band(), self.components, self.seed, self.direction)
        if self.spreading is None:
            return comp
        rng = np.random.default_rng([self.seed, 1])  # its own stream: the frequencies and phases stay the same
        return WaveComponents(
            comp.amplitude, comp.omega, comp.phase, self.direction + spread(self.spreading, rng, self.components)
        )

    def interval(self, amplitude: np.ndarray, omega: np.ndarray) -> float:
        """The kinematics interval, s, of the components (amplitude m, omega rad/s): the given one, or the h
        whose cubic Hermite error bound sum a w^2 (w h)^4 / 384 is INTERPOLATION_ERROR of sum a w^2, at most
        pi / (2 w_max)."""
        if self.kinematics_interval is not None:
            return float(self.kinematics_interval)
        a, w = np.asarray(amplitude), np.asarray(omega)
        h = (384.0 * INTERPOLATION_ERROR * np.sum(a * w**2) / np.sum(a * w**6)) ** 0.25
        return float(min(h, 0.5 * math.pi / w.max()))


def spread(n: float, rng: np.random.Generator, count: int) -> np.ndarray:
    """``count`` angles (rad) from the mean direction drawn from D(theta) ~ cos^n(theta), |theta| < pi/2."""
    theta = np.linspace(-0.5 * math.pi, 0.5 * math.pi, 2001)
    cdf = np.concatenate([[0.0], np.cumsum(0.5 * (np.cos(theta[1:]) ** n + np.cos(theta[:-1]) ** n))])
    return np.interp(rng.uniform(0.0, cdf[-1], count), cdf, theta)


def _table(rows: object) -> tuple[tuple[float, float], ...]:
    where = (*W, "spectrum")
    try:
        pairs = [tuple(r) for r in rows]  # type: ignore[union-attr]
    except TypeError:
        raise ModelError(where, rows, "a spectrum name or a table of [frequency, density] rows") from None
    if len(pairs) < 2:
        raise ModelError(where, rows, "at least two [frequency, density] rows")
    out: list[tuple[float, float]] = []
    for i, row in enumerate(pairs):
        if len(row) != 2:
            raise ModelError((*where, i), list(row), "[frequency, density] (rad/s, m^2 s/rad)")
        w = check_positive((*where, i, 0), row[0], "rad/s")
        s = check_nonnegative((*where, i, 1), row[1], "m^2 s/rad")
        if out and w <= out[-1][0]:
            raise ModelError((*where, i, 0), row[0], f"a frequency greater than {out[-1][0]:g} rad/s")
        out.append((w, s))
    if not any(s > 0 for _, s in out):
        raise ModelError(where, rows, "a density > 0 somewhere")
    return tuple(out)


def _check_scale(hs: float, tp: float) -> None:
    """The named spectra's scale Hs^2 (2 pi / Tp)^4 is finite (1e-300 s gave an OverflowError)."""
    for key, value, power in (("peak_period", 2.0 * math.pi / tp, 4), ("significant_height", hs, 2)):
        if not math.isfinite(value) or abs(value) > 1e300 ** (1.0 / power) / 1e10:
            raise ModelError((*W, key), tp if key == "peak_period" else hs, f"a {key.replace('_', ' ')} whose "
                             "spectrum's scale Hs^2 (2 pi / Tp)^4 is a finite number")  # fmt: skip


def _name(spectrum: object) -> str:
    return f'"{spectrum}"' if isinstance(spectrum, str) else "a table"
