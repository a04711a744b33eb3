"""Tension-only links: slack and elastic snap (compiled; docs/slack.md).

A link of a cable type with an axial stiffness EA is *tension-only*. It starts taut: a rigid link
whose tension is an unknown of the tension solve (tocabs.core.tension), like every other link. When
the tension of one turns negative at the end of an accepted step, every tension-only link goes
*free* (elastic: a snap loads the whole line in series, so its compliance is EA / L of the line, not
of one link): its chord length c = l + x (l the link's length) and the rate x' become state (the
slack block of tocabs.core.layout), with x = 0 at that instant and a constant pre-stretch p = t l /
EA from its rigid tension t (0 for the link that went slack), so that nothing jumps. Its stretch is
e = x + p and its tension is known,

    t = max(0, (EA e + BA e') / l)  for e > 0,   t = 0  for e <= 0,

so the link carries nothing while slack and snaps tight through EA (and the damping BA) when its
chord reaches l again. A known tension replaces its row of the symmetric tension system by
``t_j = T`` and moves its column to the right-hand side: the other rows keep their pattern and the
leaf-to-root factorisation stays O(N). The free link's chord acceleration follows from the node
accelerations, c'' = u . (a_b - a_a) + c |u'|^2 (the radial part of r'' for r = c u), which the
direction equation u'' = (a_b - a_a - c'' u - 2 c' u') / c then uses. Once the snap has died out the
free links are *locked* (rigid again, their chord lagging behind its quasi-static stretch:
tocabs.core.relock) and go free again at the next negative tension. Until a link first goes slack they
are rigid, at the cost of a rigid link, so a run in which no link goes slack is the rigid run, bit for
bit.

The same row replacement holds a known impulse: an impulse-momentum step through the tension
matrix (a genuine jump of the tow point's velocity, or an inelastic re-tightening) solves the same
K with the jump of the constraint rates as right-hand side and the known rows set in the same way.
"""

from __future__ import annotations

from numba import njit

from tocabs.core.compiling import entry, gated, inner
from tocabs.core.layout import (
    LP_BA,
    LP_EA,
    SL_FREE,
    SL_LOCKED,
    SL_MODE,
    SL_PRESTRETCH,
    SL_RATE,
    SL_SIZE,
    SL_STRETCH,
    SREC_EPISODES,
    SREC_LOCKS,
    SREC_NOW,
    SREC_PEAK,
    SREC_PEAK_TIME,
    SREC_TAU,
    SREC_TIME,
    SREC_TOL,
)
from tocabs.core.relock import locked_acceleration, locked_compliance, quiet


@njit(cache=True, inline="always")
def free_tension(stretch, rate, ea, ba, length):
    """Tension (N) of a free tension-only link of length ``length`` m at stretch m and stretch rate m/s."""
    if stretch <= 0.0:
        return 0.0
    return max(0.0, (ea * stretch + ba * rate) / length)


@inner
def _free_lengths(y, m, wk):
    """Chord lengths, stretches and rates of the tension-only links into wk.length, wk.stretch, wk.lrate
    (taut: the link's own length, 0, 0); wk.known is 1 for the free ones, -1 for the locked ones, whose
    wk.lacc is the known part of the chord acceleration (tocabs.core.relock). Returns whether any link is
    free or locked."""
    lay = m.lay
    any_free = False
    for i in range(lay.n_slack):
        j = m.slack_idx[i]
        k = lay.slack + SL_SIZE * i
        wk.stretch[j] = y[k + SL_STRETCH]
        wk.length[j] = m.length[j] + wk.stretch[j]
        wk.lrate[j] = y[k + SL_RATE]
        mode = y[k + SL_MODE]
        if mode == SL_LOCKED:
            tau = wk.slack_rec[i, SREC_TAU]
            wk.lacc[j] = locked_acceleration(wk.stretch[j], wk.lrate[j], y[k + SL_PRESTRETCH], tau)
            wk.known[j] = -1.0
            any_free = True
        else:
            wk.lacc[j] = 0.0
            free = mode > 0.5
            wk.known[j] = 1.0 if free else 0.0
            any_free = any_free or free
    return any_free


free_lengths = gated("slack", _free_lengths, off=False)


@njit(cache=True, inline="always")
def known_rows(row_ptr, row_idx, known, diag, val, rhs, t):
    """Replace the rows of the known unknowns (known > 0, values in t) of the assembled system by
    ``t_j = T_j`` and move their columns to the right-hand side, keeping the matrix symmetric.

    Only the stored (lower) pattern is visited: O(nnz). The fill positions are still zero here.
    """
    n = diag.shape[0]
    for i in range(n):
        ki = known[i] > 0.0
        for k in range(row_ptr[i], row_ptr[i + 1]):
            c = row_idx[k]
            v = val[k]
            kc = known[c] > 0.0
            if ki and not kc:
                rhs[c] -= v * t[i]
            elif kc and not ki:
                rhs[i] -= v * t[c]
            if ki or kc:
                val[k] = 0.0
    for i in range(n):
        if known[i] > 0.0:
            diag[i] = 1.0
            rhs[i] = t[i]


@inner
def _release(y, m, wk):
    """Set the free links' known tensions, and the locked links' compliance (tocabs.core.relock), in the
    assembled tension system (wk.diag, wk.val, wk.rhs)."""
    lay = m.lay
    any_known = False
    for i in range(lay.n_slack):
        j = m.slack_idx[i]
        k = lay.slack + SL_SIZE * i
        ea, ba = m.link_props[j, LP_EA], m.link_props[j, LP_BA]
        if wk.known[j] > 0.0:
            wk.t[j] = free_tension(y[k + SL_STRETCH] + y[k + SL_PRESTRETCH], y[k + SL_RATE], ea, ba, m.length[j])
            any_known = True
        elif wk.known[j] < 0.0:
            wk.diag[j] += locked_compliance(m.length[j], ea, wk.slack_rec[i, SREC_TAU])
    if any_known:
        known_rows(m.row_ptr, m.row_idx, wk.known, wk.diag, wk.val, wk.rhs, wk.t)


release = gated("slack", _release)


@inner
def _stretch_rates(m, wk, w, dydt):
    """The slack block of dydt; the free links' chord accelerations into wk.lacc (needs the node
    accelerations wk.acc). w: link direction rates (N, 3)."""
    lay = m.lay
    acc = wk.acc
    for i in range(lay.n_slack):
        j = m.slack_idx[i]
        k = lay.slack + SL_SIZE * i
        dydt[k + SL_MODE] = 0.0
        dydt[k + SL_PRESTRETCH] = 0.0
        if wk.known[j] > 0.0:
            a, b = m.up[j], j + 1
            r = wk.length[j] * (w[j, 0] ** 2 + w[j, 1] ** 2 + w[j, 2] ** 2)
            for c in range(3):
                r += wk.un[j, c] * (acc[b, c] - acc[a, c])
            wk.lacc[j] = r
            dydt[k + SL_STRETCH] = wk.lrate[j]
            dydt[k + SL_RATE] = r
        elif wk.known[j] < 0.0:  # locked: the lag's tension term (tocabs.core.relock)
            wk.lacc[j] += locked_compliance(m.length[j], m.link_props[j, LP_EA], wk.slack_rec[i, SREC_TAU]) * wk.t[j]
            dydt[k + SL_STRETCH] = wk.lrate[j]
            dydt[k + SL_RATE] = wk.lacc[j]
        else:
            dydt[k + SL_STRETCH] = 0.0
            dydt[k + SL_RATE] = 0.0


stretch_rates = gated("slack", _stretch_rates)


@inner
def _after_step(t, h, y, m, wk):
    """After an accepted step to time t of length h: when a taut or locked tension-only link's tension (wk.t,
    from the step's last stage, evaluated at t) turned negative, free every one that is not free (module
    docstring; a locked one keeps its chord, rate and natural length); else, when the free ones are taut and the
    axial motion has settled (tocabs.core.relock.quiet), lock the free ones. Then update wk.slack_rec (layout
    SREC_*): slack time (a step that starts or ends slack counts half), episodes, peak tension after the
    first slack and its time, re-locks. Returns whether modes changed (the derivative jumps)."""
    lay = m.lay
    freed = False
    for i in range(lay.n_slack):
        k = lay.slack + SL_SIZE * i
        if y[k + SL_MODE] != SL_FREE and wk.t[m.slack_idx[i]] < 0.0:
            freed = True
    changed = freed
    if freed:
        for i in range(lay.n_slack):
            j = m.slack_idx[i]
            k = lay.slack + SL_SIZE * i
            if y[k + SL_MODE] < 0.5:
                y[k + SL_STRETCH] = 0.0
                y[k + SL_RATE] = 0.0
                y[k + SL_PRESTRETCH] = max(wk.t[j], 0.0) * m.length[j] / m.link_props[j, LP_EA]
            y[k + SL_MODE] = SL_FREE
    elif lay.n_slack > 0 and wk.slack_rec[0, SREC_TOL] > 0.0 and quiet(y, m, wk, wk.slack_rec[0, SREC_TOL]):
        for i in range(lay.n_slack):
            k = lay.slack + SL_SIZE * i
            if y[k + SL_MODE] == SL_FREE:
                y[k + SL_MODE] = SL_LOCKED
                wk.slack_rec[i, SREC_LOCKS] += 1.0
        changed = True
    for i in range(lay.n_slack):
        j = m.slack_idx[i]
        k = lay.slack + SL_SIZE * i
        rec = wk.slack_rec[i]
        slack = False
        mode = y[k + SL_MODE]
        if mode != 0.0:
            if mode == SL_FREE:
                ten = free_tension(y[k + SL_STRETCH] + y[k + SL_PRESTRETCH], y[k + SL_RATE], m.link_props[j, LP_EA],
                                   m.link_props[j, LP_BA], m.length[j])  # fmt: skip
                slack = ten <= 0.0
            else:
                ten = wk.t[j]
            if ten > rec[SREC_PEAK]:
                rec[SREC_PEAK] = ten
                rec[SREC_PEAK_TIME] = t
        was = rec[SREC_NOW] > 0.0
        if slack and was:
            rec[SREC_TIME] += h
        elif slack or was:
            rec[SREC_TIME] += 0.5 * h
        if slack and not was:
            rec[SREC_EPISODES] += 1.0
        rec[SREC_NOW] = 1.0 if slack else 0.0
    return changed


after_step_inner = gated("slack", _after_step, off=False)


@entry
def after_step(t, h, y, m, wk):
    """:func:`after_step_inner` called from Python (kernels call after_step_inner, which has no Python entry)."""
    return after_step_inner(t, h, y, m, wk)
