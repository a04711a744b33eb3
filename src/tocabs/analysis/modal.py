"""The linear model's response to tow-point displacements at many frequencies, from one eigen-decomposition.

With the cable block A_cc = V diag(lambda) V^-1 (eigenvalues lambda, eigenvectors V), a tow-point
displacement d_k e^(s t) along axis k of M moves the frame states tow_k (d_k) and tow_k_rate (s d_k) and
drives the input (s^2 d_k), so the outputs respond with

    G_ok(s) = sum_i (C V)_oi (W0_ik + s W1_ik + s^2 W2_ik) / (s - lambda_i) + C0_ok + s C1_ok + s^2 D_ok,

W = V^-1 [A_cx, A_cv, B_c] the three forcings in modal coordinates. Decomposing once costs O(nx^3); each
further frequency then costs O(nx) per output and axis, where the direct solve (tocabs.sea.spectral.tow_transfer,
on the Schur form) costs O(nx^2). The modal sum loses accuracy with the eigenvectors' condition number
(error about cond(V) times the round-off): beyond :data:`MAX_CONDITION` the direct solve is used.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.linalg

INPUTS = 3  # the tow-point displacements x, y, z of M: the linear model's first three inputs
MAX_CONDITION = 1e10  # eigenvector condition number above which the modal sum is not trusted (error bound ~2e-6;
# measured 4.9e8 at 80 links and 2.9e9 at 100 links of the 200 m survey tow, whose modal sums agree with the
# direct solve to ~1e-11: the bound cond(V) * eps is pessimistic by about 1e5)


class TowResponse:
    """The cable block of x' = A x + B v, y = C x + D v (tocabs.LinearModel) decomposed for tow-point inputs.

    A (nx + 7 + ...), B, C, D: the linear model's matrices; nx: the cable block's size (2 nq). ``modal`` says
    whether the eigen-decomposition is used (its eigenvectors' condition number ``condition`` within
    :data:`MAX_CONDITION`); else :meth:`transfer` returns None and the caller solves directly.
    """

    def __init__(self, A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, nx: int) -> None:
        lam, v = scipy.linalg.eig(A[:nx, :nx])
        self.condition = float(np.linalg.cond(v))
        self.modal = bool(np.isfinite(self.condition) and self.condition <= MAX_CONDITION)
        self.eigenvalues = lam
        forcing = np.concatenate([A[:nx, nx : nx + 3], A[:nx, nx + 3 : nx + 6], B[:nx, :INPUTS]], axis=1)
        self._w = np.linalg.solve(v, forcing).reshape(nx, 3, INPUTS) if self.modal else None  # (nx, 3, 3)
        self._cv = C[:, :nx] @ v  # (no, nx)
        self._direct = np.stack([C[:, nx : nx + 3], C[:, nx + 3 : nx + 6], D[:, :INPUTS]], axis=1)  # (no, 3, 3)

    def transfer(self, omega: np.ndarray, outputs: Sequence[int]) -> np.ndarray | None:
        """Response (F, O, 3) of outputs (indices into the model's outputs) per unit tow-point displacement along
        x, y, z of M at frequencies omega (F,) rad/s; None when the decomposition is not trusted (``modal``)."""
        if not self.modal:
            return None
        outs = list(outputs)
        s = 1j * np.asarray(omega, dtype=np.float64)
        # P[i, m, o, k] = (C V)_oi W_m,ik for the powers m = 0, 1, 2 of s
        p = np.einsum("oi,imk->imok", self._cv[outs], self._w).reshape(len(self.eigenvalues), -1)
        r = 1.0 / (s[:, None] - self.eigenvalues[None, :])  # (F, nx)
        q = (r @ p).reshape(len(s), 3, len(outs), INPUTS) + self._direct[outs].transpose(1, 0, 2)[None]
        return q[:, 0] + s[:, None, None] * q[:, 1] + (s * s)[:, None, None] * q[:, 2]
