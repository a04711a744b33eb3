"""Initial conditions of a dynamic run."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from tocabs.core.layout import (
    SL_FREE,
    SL_LOCKED,
    SL_MODE,
    SL_SIZE,
    SL_TAUT,
    StateLayout,
    body_rates,
    directions,
    quaternions,
    rates,
    slack_states,
    variable_lengths,
)
from tocabs.model import ModelError


def quaternion_from_euler(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """Unit quaternion (scalar first) of the z-y-x rotation yaw, pitch, roll (rad)."""
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    return np.array(
        [
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        ]
    )


def quaternion_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product a * b of quaternions (..., 4), scalar first."""
    a0, a1, a2, a3 = np.moveaxis(a, -1, 0)
    b0, b1, b2, b3 = np.moveaxis(b, -1, 0)
    return np.stack(
        [
            a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
            a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
            a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
            a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0,
        ],
        axis=-1,
    )


def quaternion_matrix(q: np.ndarray) -> np.ndarray:
    """Rotation matrices (..., 3, 3) of unit quaternions (..., 4)."""
    q0, q1, q2, q3 = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            np.stack([1 - 2 * (q2 * q2 + q3 * q3), 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)], -1),
            np.stack([2 * (q1 * q2 + q0 * q3), 1 - 2 * (q1 * q1 + q3 * q3), 2 * (q2 * q3 - q0 * q1)], -1),
            np.stack([2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), 1 - 2 * (q1 * q1 + q2 * q2)], -1),
        ],
        -2,
    )


@dataclass(frozen=True)
class InitialState:
    """Link directions and rates, and rigid-body attitudes and rates, at the start of a run, relative to M.

    directions: (N, 3) unit vectors from each link's upper to its lower node (normalised here).
    rates: (N, 3) time derivatives of the directions as seen in M, 1/s (the part along each
    direction is removed). body_attitudes: (R, 4) unit quaternions (scalar first) of the body axes
    relative to M; body_rates: (R, 3) angular velocity relative to M, body axes, rad/s. Links and
    rigid bodies are numbered as in the result (links: the ``link`` coordinate; bodies: the rigid
    ones in the order of ``system.bodies``). Omitted body arrays mean aligned with M, at rest in M.
    variable_lengths: (K,) lengths of the pay-out links, m (None: as the cable's sections give them).
    slack: (T, 4) per tension-only link (tocabs.core.slack, layout SL_*): mode (0 taut, 1 free, 2 locked), chord
    minus length m, its rate m/s, pre-stretch m (None: every tension-only link taut).
    """

    directions: np.ndarray
    rates: np.ndarray
    body_attitudes: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))
    body_rates: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    variable_lengths: np.ndarray | None = None
    slack: np.ndarray | None = None

    @classmethod
    def straight(cls, n_links: int, n_rigid: int = 0) -> InitialState:
        """Every link along -x of M, bodies aligned with M, all at rest relative to M (``start = "straight"``)."""
        d = np.zeros((n_links, 3))
        d[:, 0] = -1.0
        att = np.zeros((n_rigid, 4))
        att[:, 0] = 1.0
        return cls(d, np.zeros((n_links, 3)), att, np.zeros((n_rigid, 3)))

    def state_vector(
        self, lay: StateLayout, psi: float, psi_rate: float, lengths: np.ndarray | None = None
    ) -> np.ndarray:
        """The integrator state in R (layout ``lay``) for heading psi and heading rate psi_rate (rad, rad/s).

        lengths: (K,) default lengths of the variable links, used unless ``variable_lengths`` is set.
        """
        n_links, n_rigid = lay.n_links, lay.n_rigid
        d = np.asarray(self.directions, dtype=np.float64)
        r = np.asarray(self.rates, dtype=np.float64)
        att = np.asarray(self.body_attitudes, dtype=np.float64)
        brate = np.asarray(self.body_rates, dtype=np.float64)
        if att.size == 0 and brate.size == 0 and n_rigid > 0:
            att = np.tile([1.0, 0.0, 0.0, 0.0], (n_rigid, 1))
            brate = np.zeros((n_rigid, 3))
        shapes = (("directions", d, (n_links, 3)), ("rates", r, (n_links, 3)), ("body_attitudes", att, (n_rigid, 4)),
                  ("body_rates", brate, (n_rigid, 3)))  # fmt: skip
        for name, a, shape in shapes:
            if a.shape != shape or not np.all(np.isfinite(a)):
                raise ModelError(("initial", name), f"array of shape {a.shape}", f"a finite array of shape {shape}")
        norm = np.linalg.norm(d, axis=1)
        if np.any(norm < 1e-12):
            raise ModelError(("initial", "directions"), "a zero vector", "non-zero direction vectors")
        qn = np.linalg.norm(att, axis=1)
        if np.any(qn < 1e-12):
            raise ModelError(("initial", "body_attitudes"), "a zero quaternion", "unit quaternions")
        d = d / norm[:, None]
        r = r - np.sum(r * d, axis=1)[:, None] * d
        # seen from R the direction also turns with M: w_R = Rot(psi) (w_M + omega x u_M)
        r = r + psi_rate * np.stack([-d[:, 1], d[:, 0], np.zeros(n_links)], axis=1)
        c, s = math.cos(psi), math.sin(psi)
        rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        q_r, w_b = att, brate  # (none: the same empty arrays, without the quaternion products' some 0.05 ms)
        if n_rigid:
            att = att / qn[:, None]
            q_r = quaternion_multiply(np.array([math.cos(psi / 2), 0.0, 0.0, math.sin(psi / 2)]), att)
            # body angular velocity in R-terms adds M's turn rate, expressed in body axes: R_bM^T (0, 0, psi')
            w_b = brate + psi_rate * quaternion_matrix(att)[:, 2, :]
        lv = np.zeros(lay.n_variable) if lengths is None else np.asarray(lengths, dtype=np.float64)
        if self.variable_lengths is not None:
            given = np.asarray(self.variable_lengths, dtype=np.float64)
            if given.shape != lv.shape or not np.all(given > 0):
                raise ModelError(("initial", "variable_lengths"), given.tolist(), f"{lv.size} positive lengths in m")
            lv = given
        y = np.zeros(lay.size)
        if self.slack is not None:
            sl = np.asarray(self.slack, dtype=np.float64)
            if sl.shape != (lay.n_slack, SL_SIZE) or not np.all(np.isfinite(sl)):
                raise ModelError(("initial", "slack"), f"array of shape {sl.shape}", f"a finite array of shape "
                                 f"{(lay.n_slack, SL_SIZE)}")  # fmt: skip
            if not np.all(np.isin(sl[:, SL_MODE], (SL_TAUT, SL_FREE, SL_LOCKED))):
                raise ModelError(("initial", "slack"), f"modes {sl[:, SL_MODE].tolist()}",
                                 "modes 0 (taut), 1 (free) or 2 (locked) in column 0")  # fmt: skip
            if np.unique(sl[:, SL_MODE]).size > 1:  # a snap loads the whole line: its links go free and lock together
                raise ModelError(("initial", "slack"), f"modes {sl[:, SL_MODE].tolist()}",
                                 "one mode for every tension-only link (all taut, all free or all locked)")  # fmt: skip
            slack_states(y, lay)[:] = sl
        directions(y, lay)[:] = d @ rot.T
        rates(y, lay)[:] = r @ rot.T
        quaternions(y, lay)[:] = q_r
        body_rates(y, lay)[:] = w_b
        variable_lengths(y, lay)[:] = lv
        return y

    @classmethod
    def from_state_vector(cls, y: np.ndarray, lay: StateLayout, psi: float, psi_rate: float) -> InitialState:
        """Inverse of :meth:`state_vector`: the state y in R back to directions and rates relative to M."""
        n = lay.n_links
        c, s = math.cos(psi), math.sin(psi)
        rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        d = directions(y, lay) @ rot
        w = rates(y, lay) @ rot
        w = w - psi_rate * np.stack([-d[:, 1], d[:, 0], np.zeros(n)], axis=1)
        att, w_b = quaternions(y, lay).copy(), body_rates(y, lay).copy()  # (empty without rigid bodies)
        if lay.n_rigid:
            att = quaternion_multiply(np.array([math.cos(psi / 2), 0.0, 0.0, -math.sin(psi / 2)]), att)
            w_b = w_b - psi_rate * quaternion_matrix(att)[:, 2, :]
        lv = variable_lengths(y, lay).copy() if lay.n_variable else None
        sl = slack_states(y, lay).copy() if lay.n_slack else None
        return cls(d, w, att, w_b, lv, sl)
