"""The run loop's test of sampled rows (tocabs.analysis.simulate._first_nonfinite): the first row with a non-finite
position, tension or tow-force magnitude, whether or not the quick test on the chunk's sums passes."""

from __future__ import annotations

import numpy as np
import pytest

from tocabs.analysis.simulate import _first_nonfinite
from tocabs.core.rhs import make_outputs


@pytest.mark.parametrize(
    ("field", "index", "value", "first"),
    [
        ("pos", (2, 1, 0), np.inf, 2),
        ("pos", (3, 0, 2), np.nan, 3),
        ("ten", (1, 2), -np.inf, 1),
        ("tow", (1, 0), 1e300, 1),  # finite, but its magnitude squared is not: no finite tension
    ],
)
def test_first_bad_row(field: str, index: tuple[int, ...], value: float, first: int) -> None:
    out = make_outputs(4, 3, fill=1.0)
    getattr(out, field)[index] = value
    assert _first_nonfinite(out, 4) == first
    assert _first_nonfinite(out, first) is None  # rows past the bad one are not looked at


def test_finite_rows_whose_sum_overflows_pass() -> None:
    """Positions of 1e308 m are finite, though their sum is not: no row is reported (the quick test on the sums
    fails, and the row-by-row test decides)."""
    out = make_outputs(4, 3, fill=1e308)
    out.tow[:] = 1.0
    with np.errstate(over="ignore"):
        assert not np.isfinite(out.pos.sum())
    assert _first_nonfinite(out, 4) is None
