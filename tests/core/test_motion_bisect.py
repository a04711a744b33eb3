"""tocabs.core.motion.bisect, the schedules' search, against numpy's np.searchsorted (the reference it
replaces): equal indices on both sides for ascending breakpoints with repeats, the breakpoints themselves,
values beyond the ends, infinities and NaN."""

from __future__ import annotations

import numpy as np
import pytest

from tocabs.core.motion import bisect


@pytest.mark.parametrize("n", [1, 2, 3, 7, 20])
def test_bisect_is_numpy_searchsorted(n: int) -> None:
    rng = np.random.default_rng(n)
    ts = np.sort(rng.choice(np.linspace(0.0, 10.0, 15), n))  # repeated breakpoints too
    ts.flags.writeable = False  # as the model's arrays reach the kernels
    for t in [*rng.uniform(-1.0, 11.0, 100), *ts, np.nan, np.inf, -np.inf]:
        for right in (True, False):
            assert bisect(ts, t, right) == np.searchsorted(ts, t, side="right" if right else "left")
