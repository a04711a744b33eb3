"""Initial conditions of a dynamic run."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tocabs.model import ModelError


@dataclass(frozen=True)
class InitialState:
    """Link directions and their rates at the start of a run, components in the mean ship frame M.

    directions: (N, 3) unit vectors from each link's upper to its lower node (normalised here).
    rates: (N, 3) time derivatives of the directions as seen in M, 1/s (the part along each
    direction is removed). Links are numbered as in the result's ``link`` coordinate.
    """

    directions: np.ndarray
    rates: np.ndarray

    @classmethod
    def straight(cls, n_links: int) -> InitialState:
        """Every link along -x of M, at rest relative to M (``start = "straight"``)."""
        d = np.zeros((n_links, 3))
        d[:, 0] = -1.0
        return cls(d, np.zeros((n_links, 3)))

    def state_vector(self, n_links: int, psi: float, psi_rate: float) -> np.ndarray:
        """The integrator state (6N,) in R for heading psi and heading rate psi_rate (rad, rad/s)."""
        d = np.asarray(self.directions, dtype=np.float64)
        r = np.asarray(self.rates, dtype=np.float64)
        for name, a in (("directions", d), ("rates", r)):
            if a.shape != (n_links, 3) or not np.all(np.isfinite(a)):
                raise ModelError(
                    f"initial.{name}", f"array of shape {a.shape}", f"a finite array of shape ({n_links}, 3)"
                )
        norm = np.linalg.norm(d, axis=1)
        if np.any(norm < 1e-12):
            raise ModelError("initial.directions", "a zero vector", "non-zero direction vectors")
        d = d / norm[:, None]
        r = r - np.sum(r * d, axis=1)[:, None] * d
        # seen from R the direction also turns with M: w_R = Rot(psi) (w_M + omega x u_M)
        r = r + psi_rate * np.stack([-d[:, 1], d[:, 0], np.zeros(n_links)], axis=1)
        c, s = math.cos(psi), math.sin(psi)
        rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        return np.concatenate([(d @ rot.T).ravel(), (r @ rot.T).ravel()])
