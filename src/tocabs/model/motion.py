"""Vessel motion in the sea from response amplitude operators (RAOs): [ship.motion]; docs/sea.md.

Conventions (tocabs'): the six motions of the motion reference point are surge, sway, heave along x, y, z of
M (forward, starboard, down) and roll, pitch, yaw about them (right-handed: pitch positive bow up, as
REFERENCES V10). A wave component of amplitude a with phase theta(t) at the reference point's mean position
(elevation a cos theta) moves motion j by a |H_j| cos(theta + phase_j): a positive phase leads the wave
crest at the reference point. The relative heading is the direction the waves travel to minus the ship's
heading: 0 following seas, 90 deg waves travelling to starboard (coming from port), 180 deg head seas.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tocabs.model.errors import ModelError, check_finite

MOTIONS6 = ("surge", "sway", "heave", "roll", "pitch", "yaw")
COLUMNS = 2 + 2 * len(MOTIONS6)  # frequency, heading, then amplitude and phase of each motion
MIRRORED = (1, 3, 5)  # sway, roll and yaw change sign between headings beta and -beta (a port-starboard symmetric hull)
M = ("ship", "motion")


@dataclass(frozen=True)
class ShipMotion:
    """RAOs of the vessel's motion reference point and where that point is.

    rao: rows (frequency rad/s, relative heading rad, then amplitude and phase rad of surge, sway, heave
    (m per m of wave amplitude), roll, pitch, yaw (rad per m)), one row for every frequency at every heading.
    Headings within [0, pi] only: a port-starboard symmetric hull, mirrored to (pi, 2 pi). reference_point:
    the motion reference point in M, m.
    """

    rao: tuple[tuple[float, ...], ...]
    reference_point: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        where = (*M, "rao")
        rows = []
        for i, row in enumerate(self.rao):
            if len(row) != COLUMNS:
                raise ModelError((*where, i), list(row), f"{COLUMNS} numbers: frequency, heading, then amplitude "
                                 "and phase of surge, sway, heave, roll, pitch, yaw")  # fmt: skip
            rows.append(tuple(check_finite((*where, i, j), v, "a number") for j, v in enumerate(row)))
        if not rows:
            raise ModelError(where, [], "at least one row")
        table = np.array(rows)
        if np.any(table[:, 0] <= 0):
            i = int(np.argmax(table[:, 0] <= 0))
            raise ModelError((*where, i, 0), rows[i][0], "a frequency > 0 (rad/s)")
        heading = np.mod(table[:, 1], 2 * math.pi)
        if np.any(table[:, 2::2] < 0):
            i = int(np.argmax(np.any(table[:, 2::2] < 0, axis=1)))
            raise ModelError((*where, i), list(rows[i]), "amplitudes >= 0")
        freqs, heads = np.unique(table[:, 0]), np.unique(np.round(heading, 9))
        for f in freqs:
            have = np.round(heading[table[:, 0] == f], 9)
            missing = sorted(set(heads) - set(have))
            if missing or len(have) != len(set(have)):
                what = ", ".join(f"{math.degrees(h):g}" for h in missing) or "none (a heading listed twice)"
                raise ModelError(where, f"frequency {f:g} rad/s", f"one row at each heading of the table (missing: "
                                 f"{what} deg)")  # fmt: skip
        if len(self.reference_point) != 3:
            raise ModelError((*M, "reference_point"), self.reference_point, "three coordinates [x, y, z] in m")
        ref = tuple(
            check_finite((*M, "reference_point", i), v, "a length in m") for i, v in enumerate(self.reference_point)
        )
        object.__setattr__(self, "rao", tuple(rows))
        object.__setattr__(self, "reference_point", ref)

    def grid(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Frequencies (F,) rad/s, headings (H,) rad ascending over one full turn, the RAOs (F, H, 6) complex."""
        table = np.array(self.rao)
        table[:, 1] = np.mod(table[:, 1], 2 * math.pi)
        if np.all(table[:, 1] <= math.pi + 1e-9):  # symmetric hull: mirror beta -> 2 pi - beta
            mirror = table[(table[:, 1] > 1e-9) & (table[:, 1] < math.pi - 1e-9)].copy()
            mirror[:, 1] = 2 * math.pi - mirror[:, 1]
            for j in MIRRORED:
                mirror[:, 3 + 2 * j] += math.pi  # sign change: half a turn of phase
            table = np.vstack([table, mirror])
        freqs = np.unique(table[:, 0])
        heads = np.unique(np.round(table[:, 1], 9))
        h = np.zeros((len(freqs), len(heads), len(MOTIONS6)), dtype=complex)
        fi = np.searchsorted(freqs, table[:, 0])
        hi = np.searchsorted(heads, np.round(table[:, 1], 9))
        h[fi, hi] = table[:, 2::2] * np.exp(1j * table[:, 3::2])
        return freqs, heads, h

    def transfer(self, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Headings (H + 1,) rad closing the turn (the first repeated + 2 pi) and the RAOs (M, H + 1, 6) complex
        at each frequency omega (M,): linear in frequency, held at the table's ends."""
        freqs, heads, h = self.grid()
        out = np.zeros((len(omega), len(heads) + 1, len(MOTIONS6)), dtype=complex)
        if len(freqs) == 1:
            out[:, :-1] = h[0]
        else:  # np.interp's rule, on every heading and motion at once
            x = np.clip(np.asarray(omega, dtype=np.float64), freqs[0], freqs[-1])
            i = np.clip(np.searchsorted(freqs, x, side="right") - 1, 0, len(freqs) - 2)
            f = ((x - freqs[i]) / (freqs[i + 1] - freqs[i]))[:, None, None]
            out[:, :-1] = h[i] + f * (h[i + 1] - h[i])
        out[:, -1] = out[:, 0]
        return np.append(heads, heads[0] + 2 * math.pi), out

    def outside(self, omega: np.ndarray, amplitude: np.ndarray) -> float:
        """Fraction of the sea's m0 at frequencies outside the table's range."""
        freqs = np.unique(np.array(self.rao)[:, 0])
        out = (omega < freqs[0]) | (omega > freqs[-1])
        return float(np.sum(amplitude[out] ** 2) / np.sum(amplitude**2))
