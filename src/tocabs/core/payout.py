"""Variable link lengths during pay-out and reel-in (compiled), paper mode.

The pay-out speed P(t) is shared among the K variable links at the tow end: pay-out fills the link
farthest from the tow point first, reel-in empties the tow-point link first (paper, "Numerical
Solution Procedure"). Link i's share is s_i * prod_{j before i} (1 - s_j), with s_i a function of the
room left in that link (room over the hand-over length delta), so the shares (and therefore
node velocities) change continuously, reaching 0 or 1 in finite time; the link at the end of the order
takes what is left. The
lengths are state variables: l' = P share(l), and l'' = P' share + P d(share)/dt enters the
constraint equations (paper Eqs. 21, 24).
"""

from __future__ import annotations

import math

from numba import njit

from tocabs.core.motion import piecewise_linear

LIM_MIN, LIM_MAX, LIM_DELTA, LIM_FEED = 0, 1, 2, 3


@njit(cache=True)
def _share(x):
    """Hand-over weight of a link with room x (in hand-over lengths): sqrt(x (2 - x)) on [0, 1].

    It is 1 with zero slope at x = 1 (a smooth start) and behaves like sqrt(2 x) near 0, so a link
    fills to its limit in finite time with its rate going continuously to zero.
    """
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    return math.sqrt(x * (2.0 - x))


@njit(cache=True)
def payout_rates(t, lengths, pay_t, pay_v, lim, rate, acc):
    """Rates (K,) and second derivatives (K,) of the variable link lengths (K,) at time t."""
    k = lengths.shape[0]
    p, pdot = piecewise_linear(t, pay_t, pay_v)
    lo, hi, delta = lim[LIM_MIN], lim[LIM_MAX], lim[LIM_DELTA]
    reel_in = p < 0.0
    remain = 1.0
    dremain = 0.0
    for step in range(k):
        i = step if reel_in else k - 1 - step
        x = ((lengths[i] - lo) if reel_in else (hi - lengths[i])) / delta
        if step == k - 1:
            s, sdot = 1.0, 0.0
        else:
            s = _share(x)
            # ds/dt = s'(x) x' with x' = -/+ rate / delta and rate = p remain s: (1 - x) p remain / delta
            sdot = -(1.0 - x) * abs(p) * remain / delta if 0.0 < x < 1.0 else 0.0
        rate[i] = p * remain * s
        acc[i] = pdot * remain * s + p * (dremain * s + remain * sdot)
        dremain = dremain * (1.0 - s) - remain * sdot
        remain *= 1.0 - s
