"""Tension-only links in a run (docs/slack.md): the start, the step-size check and the per-link record.

The physics is in tocabs.core.slack and tocabs.core.relock; this module frees the links that are slack at
the start and sets the re-locking's tolerance and time constant, warns when the fixed step cannot follow
a snap, and turns the stepper's slack record into the result's per-link numbers.
"""

from __future__ import annotations

import logging
import math

import numpy as np

from tocabs.core.added_mass import along_inverse_mass
from tocabs.core.layout import (
    LP_EA,
    RB_MASS,
    SL_FREE,
    SL_LOCKED,
    SL_MODE,
    SL_RATE,
    SL_STRETCH,
    SL_TAUT,
    SREC_EPISODES,
    SREC_LOCKS,
    SREC_PEAK,
    SREC_PEAK_TIME,
    SREC_TAU,
    SREC_TIME,
    SREC_TOL,
    slack_states,
)
from tocabs.core.prepared import Prepared
from tocabs.core.rhs import evaluate
from tocabs.core.slack import after_step
from tocabs.model.errors import ModelError

log = logging.getLogger("tocabs")

STEPS_PER_AXIAL_PERIOD = 10  # below this a fixed step does not follow a snap (peak error > ~1 %)
# free links re-lock once their axial oscillation is below this fraction of the quasi-static stretch
# (tocabs.core.relock.quiet): locking then changes no tension by more than 1 %; 0 turns re-locking off
RELOCK_TOLERANCE = 0.01

# columns of the per-link slack record of a result (SlackRecord.values)
SLACK_COLUMNS = ("slack_time", "slack_episodes", "snap_tension", "snap_time", "relocks")


def start(pr: Prepared, y: np.ndarray, t: float) -> None:
    """Free, in y, the tension-only links whose tension is negative in the state y at time t (repeated
    while freeing one makes another negative), so that the first output is already tension-only (after
    :func:`configure`)."""
    if pr.layout.n_slack == 0:
        return
    dydt = np.zeros_like(y)
    for _ in range(pr.layout.n_slack):
        evaluate(t, y, dydt, pr.arrays, pr.drive, pr.work)
        if not after_step(t, 0.0, y, pr.arrays, pr.work):
            break


def axial_period(pr: Prepared, y: np.ndarray) -> float:
    """Shortest axial period (s) of a tension-only link: 2 pi / sqrt(EA/l (1/m_a + 1/m_b)) with the lumped
    node masses along the link (the tow point fixed); inf without tension-only links."""
    m, wk = pr.arrays, pr.work
    if pr.layout.n_slack == 0:
        return math.inf
    evaluate(0.0, y, np.zeros_like(y), m, pr.drive, wk)
    j = m.slack_idx
    a = m.up[j]
    if m.am_node.shape[0] > 0:  # along the link through the 3x3 node masses (tocabs.core.added_mass)
        uj = wk.un[j]
        inv = along_inverse_mass(wk.minv[j + 1], uj) + np.where(a > 0, along_inverse_mass(wk.minv[a], uj), 0.0)
    else:
        inv = 1.0 / wk.mass[j + 1] + np.where(a > 0, 1.0 / wk.mass[a], 0.0)
    omega = np.sqrt(m.link_props[j, LP_EA] / m.length[j] * inv)
    return float(2.0 * np.pi / omega.max())


def check_initial(pr: Prepared, y: np.ndarray) -> None:
    """Refuse a given initial slack state (``initial.slack``) whose chord l + x is not positive (its modes are
    checked by tocabs.analysis.initial.InitialState.state_vector, which does not know the link lengths)."""
    if pr.layout.n_slack == 0:
        return
    sl = slack_states(y, pr.layout)
    chord = pr.arrays.length[pr.arrays.slack_idx] + sl[:, SL_STRETCH]
    if np.any(chord <= 0.0):
        bad = int(np.argmin(chord))
        raise ModelError(("initial", "slack", bad, SL_STRETCH), f"{sl[bad, SL_STRETCH]:g} m (chord {chord[bad]:g} m)",
                         "a chord excess x with l + x > 0 (l the link's length)")  # fmt: skip


def configure(pr: Prepared, y: np.ndarray) -> None:
    """Write the re-locking's tolerance and time constant (tocabs.core.relock) for the state y into the slack
    record, before anything evaluates a locked link."""
    if pr.layout.n_slack == 0:
        return
    rec = pr.work.slack_rec
    rec[:, SREC_TOL] = RELOCK_TOLERANCE
    rec[:, SREC_TAU] = 1.0  # provisional: lock_time evaluates y, whose locked links need one
    rec[:, SREC_TAU] = lock_time(pr, y)


def lock_time(pr: Prepared, y: np.ndarray) -> float:
    """Time constant tau (s) of a locked link's chord (tocabs.core.relock): the line's slowest axial time
    scale sqrt(C M), C the largest compliance sum l / EA of the tension-only links along a path from the
    tow point, M the whole tree's mass (node masses with the point bodies' added mass, rigid-body masses)."""
    m, wk = pr.arrays, pr.work
    evaluate(0.0, y, np.zeros_like(y), m, pr.drive, wk)
    ea = m.link_props[:, LP_EA]
    compliance = np.where(ea > 0.0, m.length / np.where(ea > 0.0, ea, 1.0), 0.0)
    compliance[m.pay_idx] = 0.0  # pay-out links stay rigid
    path = np.zeros(pr.layout.n_links + 1)
    for j in range(pr.layout.n_links):  # parents come first (tocabs.core.topology)
        path[j + 1] = path[m.up[j]] + compliance[j]
    mass = float(wk.mass[1:].sum() + m.rb_scal[:, RB_MASS].sum())
    return float(np.sqrt(path.max() * mass))


def check_resolution(pr: Prepared, y: np.ndarray) -> None:
    """Warn when the fixed step of rk4 cannot follow the snap of the stiffest tension-only link."""
    cfg = pr.system.simulation
    period = axial_period(pr, y)
    if math.isfinite(period) and cfg.method == "rk4" and cfg.step > period / STEPS_PER_AXIAL_PERIOD:
        log.warning(
            "simulation.step: %.4g s is longer than 1/%d of the axial period %.4g s of the stiffest tension-only "
            "link (cable_types.*.axial_stiffness): a snap would not be resolved; use a step <= %.3g s, an "
            "adaptive method, or a lower EA or more links.",
            cfg.step, STEPS_PER_AXIAL_PERIOD, period, period / STEPS_PER_AXIAL_PERIOD,
        )  # fmt: skip


def stretches(pr: Prepared, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(N,) chord minus length of every link in the state y and its rate, m and m/s (0 but for the free and
    locked tension-only links)."""
    x, rate = np.zeros(pr.layout.n_links), np.zeros(pr.layout.n_links)
    if pr.layout.n_slack:
        st = slack_states(y, pr.layout)
        x[pr.arrays.slack_idx] = st[:, SL_STRETCH]
        rate[pr.arrays.slack_idx] = st[:, SL_RATE]
    return x, rate


def carry(old: Prepared, y_old: np.ndarray, new: Prepared, y_new: np.ndarray, old_slot: np.ndarray,
          new_slot: np.ndarray) -> np.ndarray:  # fmt: skip
    """The state of the remeshed tree ``new`` (feed-mode pay-out, tocabs.analysis.feed.remesh): ``y_new`` (its
    blocks up to the slack block) with the slack block and the slack record of ``old`` (state y_old) carried
    over link by link, matched by output slot (old_slot, new_slot: (N,) slot of each link). A tension-only link
    new to the tree (split off the rigid tow-point link) takes the mode of the others: taut, or free or locked
    with the stretch of the tow-point link's tension (nothing jumps). A link merged into the tow-point link
    leaves the record."""
    lay = new.layout
    y = np.zeros(lay.size)
    y[: lay.slack] = y_new[: lay.slack]
    if lay.n_slack == 0:
        return y
    m = new.arrays
    st_old = slack_states(y_old, old.layout)
    row = {int(old_slot[j]): i for i, j in enumerate(old.arrays.slack_idx)}
    modes = st_old[:, SL_MODE]
    mode = SL_FREE if (modes == SL_FREE).any() else SL_LOCKED if (modes == SL_LOCKED).any() else SL_TAUT
    tension = max(float(old.work.t[old.arrays.pay_idx[0]]), 0.0)
    st, rec = slack_states(y, lay), new.work.slack_rec
    for i, j in enumerate(m.slack_idx):
        k = row.get(int(new_slot[j]))
        if k is not None:
            st[i] = st_old[k]
            rec[i] = old.work.slack_rec[k]
        elif mode != SL_TAUT:
            st[i] = (mode, 0.0, 0.0, tension * m.length[j] / m.link_props[j, LP_EA])
    configure(new, y)
    return y


def link_record(pr: Prepared, link_slot: np.ndarray, n_slots: int) -> np.ndarray | None:
    """The stepper's slack record in the result's numbering: (L, 5) columns SLACK_COLUMNS (slack time s,
    episodes, peak tension after going slack N and its time s, re-locks; NaN: not a tension-only link, or
    no snap yet); None without tension-only links."""
    m, rec = pr.arrays, pr.work.slack_rec
    if pr.layout.n_slack == 0:
        return None
    out = np.full((n_slots, len(SLACK_COLUMNS)), np.nan)
    slots = link_slot[m.slack_idx]
    out[slots, 0] = rec[:, SREC_TIME]
    out[slots, 1] = rec[:, SREC_EPISODES]
    snapped = rec[:, SREC_PEAK] > 0.0
    out[slots[snapped], 2] = rec[snapped, SREC_PEAK]
    out[slots[snapped], 3] = rec[snapped, SREC_PEAK_TIME]
    out[slots, 4] = rec[:, SREC_LOCKS]
    return out
