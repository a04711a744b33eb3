"""The steady trim's 3x3 least-squares solver against LAPACK's (numpy.linalg.lstsq): an independent reference."""

from __future__ import annotations

import numpy as np
import pytest

from tocabs.core.equilibrium import lstsq3


def _matrices() -> list[np.ndarray]:
    rng = np.random.default_rng(7)
    full = [rng.normal(size=(3, 3)) for _ in range(20)]
    graded = [rng.normal(size=(3, 3)) @ np.diag([1.0, 1e-4, 1e-8]) @ rng.normal(size=(3, 3)) for _ in range(5)]
    rank2 = [np.outer(rng.normal(size=3), rng.normal(size=3)) + np.outer(rng.normal(size=3), rng.normal(size=3))
             for _ in range(5)]  # fmt: skip
    rank1 = [np.outer(rng.normal(size=3), rng.normal(size=3)) for _ in range(5)]
    free_yaw = np.array([[2.0, 0.3, 1e-17], [0.1, 3.0, -2e-17], [0.4, 0.2, 0.0]])  # a column of round-off
    return [*full, *graded, *rank2, *rank1, free_yaw, np.zeros((3, 3)), np.diag([5.0, 0.0, 1.0])]


@pytest.mark.parametrize("a", _matrices())
def test_lstsq3_is_lapacks_minimum_norm_least_squares(a: np.ndarray) -> None:
    b = np.array([0.7, -1.3, 2.1])
    x = np.empty(3)
    lstsq3(a, b, 1e-10, x)
    expected = np.linalg.lstsq(a, b, rcond=1e-10)[0]
    # both are backward-stable SVDs: they agree to round-off times the condition number of the kept part
    # (measured at most 2.9e-15 cond |x| on these matrices)
    s = np.linalg.svd(a, compute_uv=False)
    kept = s[s > 1e-10 * s[0]] if s[0] > 0 else s[:0]
    cond = kept[0] / kept[-1] if kept.size else 1.0
    scale = max(np.linalg.norm(expected), 1e-300)
    assert np.linalg.norm(x - expected) <= 1e-14 * cond * scale + 1e-300, (x, expected)


@pytest.mark.parametrize("scale", [1e-200, 1e-160, 1e-120, 1e80, 1e100, 1e150, 1e200])
def test_lstsq3_is_scale_invariant(scale: float) -> None:
    """a and b scaled alike leave x unchanged, as LAPACK's (which scales too): an unscaled Jacobi sweep lost
    the answer where the column norms' squares or their products left the floating-point range (relative
    error 0.86 at 1e100, 1.0 at 1e-200, 0.05 at 1e-160: the rotations skipped or made of underflowed numbers)."""
    rng = np.random.default_rng(3)
    a, b = rng.normal(size=(3, 3)), rng.normal(size=3)
    x, x_scaled = np.empty(3), np.empty(3)
    lstsq3(a, b, 1e-10, x)
    lstsq3(a * scale, b * scale, 1e-10, x_scaled)
    # scaled by a power of 2 the arithmetic is the same but for subnormal intermediates: equal to round-off
    assert np.allclose(x_scaled, x, rtol=1e-13, atol=0.0), (x_scaled, x)
    assert np.allclose(x_scaled, np.linalg.lstsq(a * scale, b * scale, rcond=1e-10)[0], rtol=1e-13, atol=0.0)
