"""Explicit Runge-Kutta time stepping with projection onto the constraints (compiled).

One generic stepper runs any explicit tableau: fixed step (classical RK4) or adaptive with an
embedded error estimate (Dormand-Prince 5(4), Bogacki-Shampine 3(2)) and a PI step-size
controller (:func:`pi_factor`). After every accepted step each link direction is renormalised and its rate made
orthogonal to it, so link lengths stay exact to round-off. Steps never cross an output time or a
breakpoint of the prescribed motion; at the start of a harmonic with ramp = 0 the state takes the
velocity jump by impulse (:mod:`tocabs.core.impulse`). The whole loop runs compiled; it returns to
Python after a chunk of output times. Every output time ends a step, so a run takes the same steps
however its output times are split into chunks. The checks of an accepted step and the step-size
factors (:func:`accept`, :func:`step_factor`) serve the linearly implicit stepper too.
"""

from __future__ import annotations

import math
from collections import namedtuple
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numba import njit

from tocabs.core.compiling import entry, inlined
from tocabs.core.impulse import apply_jumps_inner
from tocabs.core.layout import LIM_FEED, LIM_MAX, LIM_MIN, STAT_DRIFT, STAT_REJECTED, STAT_RHS, STAT_STEPS
from tocabs.core.rhs import evaluate, record_inner, sample_inner
from tocabs.core.slack import after_step_inner

OK, NONFINITE, STEP_TOO_SMALL, CONSTRAINT_BLOWUP, REMESH, INTERRUPTED = 0, 1, 2, 3, 4, 5  # tocabs.analysis.status
DRIFT_LIMIT = 0.05

Method = namedtuple("Method", "a b c e adaptive fsal order rtol atol max_step")
Method.__doc__ = "An integration method for :func:`advance`: a tableau's arrays and flags, tolerances, max step."

Memory = namedtuple("Memory", "ya fa yb fb f mass length ten damp sc")
Memory.__doc__ = (
    "What a stepper keeps from one call to the next (:func:`make_memory`). ya, fa, yb, fb (lay.size,): the last "
    "accepted step's start and end states and derivatives (its interpolant; ros34pw2's steps cross output times "
    "and chunk ends); f (lay.size,) the derivative at the current state and mass (N+1,), length, ten (N,), damp "
    "(DRAG_BLOCK (N+1) + 4 N,) its node masses, link lengths, tensions, node drag blocks, free links and link "
    "directions (tocabs.core.implicit.w_matrix's inputs, recorded at the evaluation of some earlier state: "
    "ros34pw2 keeps its W for a few steps); sc (MEM_SIZE,) "
    "scalars: MEM_T0, MEM_H the last step's start and length, MEM_STEP 1 when that step is kept, MEM_F 1 when f "
    "and its records are valid, MEM_ROWS the outputs written by the current call and MEM_T the time of the step "
    "or sample under way (what a failure inside the kernels reports), MEM_JUMP 1 when the impulses of ramp-0 "
    "harmonics at the current time wait for the kept step's outputs to be sampled, MEM_ERR the error norm of the "
    "explicit stepper's last accepted step (0: none yet; tocabs.core.stepper.pi_factor), MEM_WK 1 when the work "
    "record holds the evaluation of the current state (ros34pw2 records an output there without evaluating again), "
    "MEM_WAGE the steps ros34pw2 has taken since its W's inputs were recorded, MEM_WG the g = 1 / (h gamma) "
    "of its W, MEM_REJECT 1 when the explicit stepper's last try was rejected (its next step may not grow) and "
    "MEM_NAN 1 when a stepper's last try was rejected on a non-finite error (a step collapse then fails as "
    "NONFINITE, not STEP_TOO_SMALL)."
)
MEM_T0, MEM_H, MEM_STEP, MEM_F, MEM_ROWS, MEM_T, MEM_JUMP, MEM_ERR, MEM_WK, MEM_WAGE, MEM_WG, MEM_REJECT, MEM_NAN = (
    range(13)
)
MEM_SIZE = MEM_NAN + 1
DRAG_BLOCK = 6  # a node's drag block in Memory.damp: xx, yy, zz, xy, xz, yz (N s/m)


def make_memory(ny: int, n_links: int) -> Memory:
    """An empty :data:`Memory` for a state of ny entries and a tree of n_links links."""
    n = n_links
    return Memory(np.zeros(ny), np.zeros(ny), np.zeros(ny), np.zeros(ny), np.zeros(ny), np.zeros(n + 1),
                  np.zeros(n), np.zeros(n), np.zeros(DRAG_BLOCK * (n + 1) + 4 * n), np.zeros(MEM_SIZE))  # fmt: skip


@dataclass(frozen=True)
class Tableau:
    """Butcher tableau: a (s, s), b (s,), c (s,), error weights e = b - b_hat (s,) or None."""

    name: str
    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    e: np.ndarray | None
    order: int

    @property
    def adaptive(self) -> bool:
        return self.e is not None

    @cached_property
    def fsal(self) -> bool:
        """First same as last: the last stage is the derivative at the new state (worked out once: each run asks)."""
        return bool(np.isclose(self.c[-1], 1.0) and np.allclose(self.a[-1], self.b))

    def method(self, rtol: float, atol: float, max_step: float) -> Method:
        """This tableau with its step control settings, as :func:`advance` takes it."""
        e = self.e if self.e is not None else np.zeros_like(self.b)
        return Method(self.a, self.b, self.c, e, self.adaptive, self.fsal, self.order, rtol, atol, max_step)


def _tableau(name: str, a: list[list[float]], b: list[float], bhat: list[float] | None, order: int) -> Tableau:
    s = len(b)
    am = np.zeros((s, s))
    for i, row in enumerate(a):
        am[i, : len(row)] = row
    e = None if bhat is None else np.asarray(b) - np.asarray(bhat)
    return Tableau(name, am, np.asarray(b, float), am.sum(axis=1), e, order)


TABLEAUS = {
    "rk4": _tableau("rk4", [[], [0.5], [0.0, 0.5], [0.0, 0.0, 1.0]], [1 / 6, 1 / 3, 1 / 3, 1 / 6], None, 4),
    "bs32": _tableau(
        "bs32",
        [[], [1 / 2], [0.0, 3 / 4], [2 / 9, 1 / 3, 4 / 9]],
        [2 / 9, 1 / 3, 4 / 9, 0.0],
        [7 / 24, 1 / 4, 1 / 3, 1 / 8],
        3,
    ),
    "dopri5": _tableau(
        "dopri5",
        [
            [],
            [1 / 5],
            [3 / 40, 9 / 40],
            [44 / 45, -56 / 15, 32 / 9],
            [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729],
            [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
            [35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
        ],
        [35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0.0],
        [5179 / 57600, 0.0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40],
        5,
    ),
}


@njit(cache=True)
def project(y, lay):
    """Renormalise link directions (removing the rates' radial parts) and body quaternions.

    lay: the state layout. Returns the largest departure from unit length before the projection.
    """
    drift = 0.0
    for j in range(lay.n_links):
        k = lay.u + 3 * j
        r = math.sqrt(y[k] ** 2 + y[k + 1] ** 2 + y[k + 2] ** 2)
        drift = max(drift, abs(r - 1.0))
        for i in range(3):
            y[k + i] /= r
        kw = lay.w + 3 * j
        d = y[k] * y[kw] + y[k + 1] * y[kw + 1] + y[k + 2] * y[kw + 2]
        for i in range(3):
            y[kw + i] -= d * y[k + i]
    for b in range(lay.n_rigid):
        k = lay.q + 4 * b
        r = math.sqrt(y[k] ** 2 + y[k + 1] ** 2 + y[k + 2] ** 2 + y[k + 3] ** 2)
        drift = max(drift, abs(r - 1.0))
        for i in range(4):
            y[k + i] /= r
    return drift


@njit(cache=True)
def step_factor(err, order):
    """Factor on the step size after a step of error norm err (accepted when err <= 1) of a method of this
    order: 0.9 err^(-1/order) within [0.2, 5]; 5 when err = 0, 0.2 when err is NaN."""
    if err != err:
        return 0.2
    if err == 0.0:
        return 5.0
    return min(5.0, max(0.2, 0.9 * err ** (-1.0 / order)))


@njit(cache=True)
def pi_factor(err, err_old, order):
    """Factor on the step size after an accepted step of error norm err (<= 1) that followed an accepted step
    of error norm err_old, for a method of this order: Gustafsson's PI controller (ACM TOMS 17, 1991),
    0.9 err^(-0.7/order) err_old^(0.4/order) within [0.2, 5], with err and err_old floored at 1e-4;
    :func:`step_factor` when there is no previous step (err_old = 0). Where stability rather than accuracy
    limits the step, the plain factor err^(-1/order) grows the step until a step fails and shrinks it, over
    and over (bs32 at 40 links on the 500 m tow of benchmarks/bench_duel.py: 365 of 1411 steps rejected);
    the previous error's factor damps that cycle (25 of 1260 rejected, 8 % fewer right-hand sides)."""
    if err_old <= 0.0:
        return step_factor(err, order)
    return min(5.0, max(0.2, 0.9 * max(err, 1e-4) ** (-0.7 / order) * max(err_old, 1e-4) ** (0.4 / order)))


@njit(cache=True)
def accept(ynew, lay, stats):
    """The checks of an accepted step's new state ynew (lay.size,): finite, then projected onto the
    constraints in place (:func:`project`) with a drift within DRIFT_LIMIT. Records the drift and counts
    the step in stats. Returns OK, NONFINITE or CONSTRAINT_BLOWUP."""
    for i in range(ynew.shape[0]):
        if not math.isfinite(ynew[i]):
            return NONFINITE
    drift = project(ynew, lay)
    stats[STAT_DRIFT] = max(stats[STAT_DRIFT], drift)
    if drift > DRIFT_LIMIT:
        return CONSTRAINT_BLOWUP
    stats[STAT_STEPS] += 1
    return OK


@inlined
def _copy(src, dst):
    """dst[:] = src, element by element (module docstring of tocabs.core.compiling: no shape check)."""
    for i in range(src.shape[0]):
        dst[i] = src[i]


@inlined
def _combine(y, hs, coef, k, stages, out):
    """out = y + sum over q < stages of (hs coef[q]) k[q] (each (ny,)), the terms added in order of q, stage
    by stage, so that the loops over the state vectorise (each element's sum is the one of element-wise loops)."""
    ny = y.shape[0]
    for i in range(ny):
        out[i] = y[i]
    for q in range(stages):
        c = hs * coef[q]
        for i in range(ny):
            out[i] += c * k[q, i]


@inlined
def _error_sum(y, ynew, hs, te, k, rtol, atol, ev):
    """The sum of squares of the step's scaled error estimates: sum_i (hs e_i / (atol + rtol max(|y_i|,
    |ynew_i|)))^2 with e = sum_q te[q] k[q] (the embedded pair's difference); ev (ny,) scratch. The
    element-wise terms go in vectorised loops, the sum in order of i."""
    ny = y.shape[0]
    for i in range(ny):
        ev[i] = 0.0
    for q in range(te.shape[0]):
        c = te[q]
        for i in range(ny):
            ev[i] += c * k[q, i]
    for i in range(ny):
        ev[i] = hs * ev[i] / (atol + rtol * max(abs(y[i]), abs(ynew[i])))
    err = 0.0
    for i in range(ny):
        err += ev[i] ** 2
    return err


@inlined
def sample_checked(t, y, dydt, m, dr, wk, out, i, stats, sc, evaluated=False):
    """:func:`tocabs.core.rhs.sample_inner` at t into row i, counted in stats; sc (MEM_SIZE,) records t before
    and i + 1 rows after. evaluated: wk holds the evaluation of y at t already (a step's end), whose
    outputs are recorded without evaluating again (tocabs.core.rhs.record_inner). Returns False when a
    tension came out non-finite."""
    sc[MEM_T] = t
    if evaluated:
        record_inner(y, m, wk, out, i)
    else:
        sample_inner(t, y, dydt, m, dr, wk, out, i)
        stats[STAT_RHS] += 1
    for j in range(m.lay.n_links):
        if not math.isfinite(out.ten[i, j]):
            return False
    sc[MEM_ROWS] = i + 1
    return True


@entry(nogil=True)
def advance(t, y, h, t_out, stops, meth, m, dr, wk, out, stats, stop, t_event, mem):
    """Integrate y from t through every time of t_out, sampling outputs there.

    y (lay.size,) is advanced in place. h: current (fixed or proposed adaptive) step. stops: sorted
    times the steps must not cross. meth: :data:`Method`. m, dr, wk: model, drive, work
    (tocabs.core.arrays). out: tocabs.core.rhs.Outputs with at least len(t_out) rows, receiving the
    samples. stats (STAT_SIZE,) accumulates steps, rejected steps, right-hand-side evaluations, max drift.
    stop (1,) int64: read before every step but a call's first (a call makes at least one try, so that
    signals coming faster than the run loop's round trip cannot stall a run); nonzero (an interrupt,
    tocabs.analysis.interrupt) returns INTERRUPTED at once, keeping in mem what the next call needs to
    go on as this one would have (the first stage at the current state, a rejection's no-growth rule,
    whether the last try was non-finite). t_event: a time a step must end at (the next control time, the
    run's end), always an output time or the last of t_out, which end every explicit step anyway. mem:
    the :data:`Memory` (here its record sc: the rows written, the time under way, the last error, and f,
    the derivative at the state a call ends at: a sample's evaluation there is the next step's first
    stage, in this call or the next, unless the call ended at t_event). Runs without the interpreter
    lock.
    Returns (status, t, h, number of outputs written); status REMESH asks the caller to split or merge
    the tow-point link (feed-mode pay-out) and call again.
    """
    ny = y.shape[0]
    lay = m.lay
    n_norm = lay.slack  # the error norm's count: the slack block's errors add to it, uncounted, so that a
    # run in which no tension-only link goes slack takes the rigid run's steps
    feed = lay.n_variable > 0 and m.pay_lim[LIM_FEED] > 0.0
    ta, tb, tc, te = meth.a, meth.b, meth.c, meth.e
    adaptive, fsal, rtol, atol = meth.adaptive, meth.fsal, meth.rtol, meth.atol
    s = tb.shape[0]
    k = np.zeros((s, ny))
    ytmp = np.empty(ny)
    ynew = np.empty(ny)
    ev = np.empty(ny)  # the error estimate's terms
    rec = mem.sc
    rec[MEM_ROWS] = 0.0
    ist = 0
    nan_seen = rec[MEM_NAN] > 0.0  # the last try's error was NaN (a collapse fails as NONFINITE)
    have_k0 = rec[MEM_F] > 0.0  # the derivative at (t, y) from the last call's last sample
    if have_k0:
        _copy(mem.f, k[0])
    rejected = rec[MEM_REJECT] > 0.0
    tried = False  # a try made in this call (the flag is read from the second on)
    for i_out in range(t_out.shape[0]):
        target = t_out[i_out]
        while t < target:
            if tried and stop[0] != 0:  # (another signal than SIGINT or SIGTERM: the run goes on with the next call)
                _copy(k[0], mem.f)
                rec[MEM_F] = 1.0 if have_k0 else 0.0
                rec[MEM_REJECT] = 1.0 if rejected else 0.0
                rec[MEM_NAN] = 1.0 if nan_seen else 0.0
                return INTERRUPTED, t, h, i_out
            tried = True
            rec[MEM_T] = t
            while ist < stops.shape[0] and stops[ist] <= t:
                ist += 1
            t_end = target
            if ist < stops.shape[0] and stops[ist] < target:
                t_end = stops[ist]
            span = t_end - t
            hs = min(h, meth.max_step)
            last = hs * 1.01 >= span  # stretch by up to 1% rather than leave a sliver before t_end
            if last:
                hs = span
            if hs < 1e-10 * max(1.0, abs(t)):
                return (NONFINITE if nan_seen else STEP_TOO_SMALL), t, h, i_out
            t_lim = t_end - 1e-12 * max(1.0, abs(t_end))  # stages stay on this side of a breakpoint
            if not have_k0:
                evaluate(t, y, k[0], m, dr, wk)
                stats[STAT_RHS] += 1
            for st in range(1, s):
                _combine(y, hs, ta[st], k, st, ytmp)
                evaluate(min(t + tc[st] * hs, t_lim), ytmp, k[st], m, dr, wk)
            stats[STAT_RHS] += s - 1
            _combine(y, hs, tb, k, s, ynew)
            if adaptive:
                err = math.sqrt(_error_sum(y, ynew, hs, te, k, rtol, atol, ev) / n_norm)
                if not (err <= 1.0):  # rejected, or NaN
                    stats[STAT_REJECTED] += 1
                    have_k0 = True
                    nan_seen = err != err
                    h = hs * step_factor(err, meth.order)
                    rejected = True
                    continue
                fac = pi_factor(err, rec[MEM_ERR], meth.order)
                if rejected:  # no growth right after a rejection (Hairer, Norsett and Wanner I, II.4)
                    fac = min(fac, 1.0)
                    rejected = False
                rec[MEM_ERR] = err  # kept between calls, so that chunking leaves the steps as they are
                nan_seen = False
                h = max(h, hs * fac) if last else hs * fac
            code = accept(ynew, lay, stats)
            if code != OK:
                return code, t, h, i_out
            _copy(ynew, y)
            t = t_end if last else t + hs
            if last:  # a ramp-0 harmonic starting here: its velocity jump by impulse (k[0] is re-evaluated)
                apply_jumps_inner(t, y, m, dr, wk)
            # first-same-as-last: the last stage was evaluated at (t, ynew) before the projection, which
            # moved ynew by at most `drift` (~1e-9): within the tolerance, so it is reused
            have_k0 = fsal and not last
            if lay.n_slack > 0 and after_step_inner(t, hs, y, m, wk):
                have_k0 = False
            if have_k0:
                _copy(k[s - 1], k[0])
            if feed:  # the tow-point link left its range: Python splits or merges it, then resumes
                lv = y[lay.length]
                if lv > m.pay_lim[LIM_MAX] or lv < m.pay_lim[LIM_MIN]:
                    return REMESH, t, h, i_out
        if not sample_checked(t, y, ytmp, m, dr, wk, out, i_out, stats, rec):
            return NONFINITE, t, h, i_out
        if not have_k0:  # the sample evaluated the state the next step starts from: that step's first stage
            _copy(ytmp, k[0])
            have_k0 = True
    _copy(k[0], mem.f)
    rec[MEM_F] = 1.0 if have_k0 and t < t_event else 0.0  # controllers act at t_event, between calls
    rec[MEM_REJECT] = 1.0 if rejected else 0.0
    rec[MEM_NAN] = 1.0 if nan_seen else 0.0
    return OK, t, h, t_out.shape[0]
