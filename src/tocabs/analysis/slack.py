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
    SREC_EPISODES,
    SREC_LOCKS,
    SREC_PEAK,
    SREC_PEAK_TIME,
    SREC_TAU,
    SREC_TIME,
    SREC_TOL,
)
from tocabs.core.prepared import Prepared
from tocabs.core.rhs import evaluate
from tocabs.core.slack import after_step

log = logging.getLogger("tocabs")

STEPS_PER_AXIAL_PERIOD = 10  # below this a fixed step does not follow a snap (peak error > ~1 %)
# free links re-lock once their axial oscillation is below this fraction of the quasi-static stretch
# (tocabs.core.relock.quiet): locking then changes no tension by more than 1 %; 0 turns re-locking off
RELOCK_TOLERANCE = 0.01

# columns of the per-link slack record of a result (SlackRecord.values)
SLACK_COLUMNS = ("slack_time", "slack_episodes", "snap_tension", "snap_time", "relocks")


def start(pr: Prepared, y: np.ndarray, t: float) -> None:
    """Set the re-locking's tolerance and time constant (tocabs.core.relock) and free, in y, the tension-only
    links whose tension is negative in the state y at time t (repeated while freeing one makes another
    negative), so that the first output is already tension-only."""
    if pr.layout.n_slack == 0:
        return
    pr.work.slack_rec[:, SREC_TOL] = RELOCK_TOLERANCE
    pr.work.slack_rec[:, SREC_TAU] = lock_time(pr, y)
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
