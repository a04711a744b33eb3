"""Where every number lives: the state vector, the minimal coordinates and every packed record.

This module is the only place offsets and column numbers are written; kernels, analyses and
results read them from here.

State vector y of a run (:func:`state_layout`), all components in R, positions relative to the tow
point (the coordinate-free form of paper Eq. 6 for the links, Eqs. 17-19 for rigid bodies):

=========  ========  ==========================================================
block      size      content
=========  ========  ==========================================================
u          3N        link unit vectors, upper to lower node
w          3N        their rates u', 1/s
q          4R        rigid-body attitude quaternions (body -> R, scalar first)
omega      3R        rigid-body angular velocities, body axes, rad/s
length     K         lengths of the variable (pay-out) links, m
slack      4 T       per tension-only link (tocabs.core.slack): mode (0 taut and rigid, 1 free:
                     elastic, 2 re-locked: rigid again, tocabs.core.relock), chord - length (m), its
                     rate (m/s), the stretch it had when first freed (m)
=========  ========  ==========================================================

New state (contact, ...) is added as further blocks at the end: a field in
:class:`StateLayout`, its size in :func:`state_layout`, and nothing else changes.

Minimal coordinates (steady state, linearisation; :mod:`tocabs.core.equilibrium`): per link two
angles, per rigid body a rotation vector, ``nq = 2N + 3R``; then their rates (``2 nq`` in all).
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np
from numba import njit

StateLayout = namedtuple("StateLayout", "n_links n_rigid n_variable u w q omega length size nq n_slack slack")
StateLayout.__doc__ = (
    "Offsets (int) of the blocks of the state vector (module docstring) and the count nq of minimal "
    "coordinates. Kernels take it as ``m.lay``: link j's direction is y[lay.u + 3 j : lay.u + 3 j + 3]. "
    "n_slack: tension-only links; the slack block starts at lay.slack (= lay.size without any)."
)

LINK_COORDS = 2  # minimal coordinates per link (two angles)
# slack block, per tension-only link: mode (SL_TAUT, SL_FREE or SL_LOCKED), chord - length m, its rate
# m/s, and the stretch the link had when it was first freed m (its rigid tension l / EA; constant)
SL_MODE, SL_STRETCH, SL_RATE, SL_PRESTRETCH, SL_SIZE = 0, 1, 2, 3, 4
SL_TAUT, SL_FREE = 0.0, 1.0
SL_LOCKED = 2.0
BODY_COORDS = 3  # minimal coordinates per rigid body (a rotation vector)


def state_layout(n_links: int, n_rigid: int = 0, n_variable: int = 0, n_slack: int = 0) -> StateLayout:
    """The layout of a system with ``n_links`` links, ``n_rigid`` rigid bodies, ``n_variable`` pay-out links
    and ``n_slack`` tension-only links."""
    u = 0
    w = u + 3 * n_links
    q = w + 3 * n_links
    omega = q + 4 * n_rigid
    length = omega + 3 * n_rigid
    slack = length + n_variable
    size = slack + SL_SIZE * n_slack
    nq = LINK_COORDS * n_links + BODY_COORDS * n_rigid
    return StateLayout(n_links, n_rigid, n_variable, u, w, q, omega, length, size, nq, n_slack, slack)


def directions(y: np.ndarray, lay: StateLayout) -> np.ndarray:
    """View (N, 3) of the link unit vectors in y."""
    return y[lay.u : lay.w].reshape(lay.n_links, 3)


def rates(y: np.ndarray, lay: StateLayout) -> np.ndarray:
    """View (N, 3) of the link direction rates in y."""
    return y[lay.w : lay.q].reshape(lay.n_links, 3)


def quaternions(y: np.ndarray, lay: StateLayout) -> np.ndarray:
    """View (R, 4) of the rigid-body quaternions in y."""
    return y[lay.q : lay.omega].reshape(lay.n_rigid, 4)


def body_rates(y: np.ndarray, lay: StateLayout) -> np.ndarray:
    """View (R, 3) of the rigid-body angular velocities (body axes) in y."""
    return y[lay.omega : lay.length].reshape(lay.n_rigid, 3)


def variable_lengths(y: np.ndarray, lay: StateLayout) -> np.ndarray:
    """View (K,) of the variable link lengths in y."""
    return y[lay.length : lay.slack]


def slack_states(y: np.ndarray, lay: StateLayout) -> np.ndarray:
    """View (T, SL_SIZE) of the tension-only links' mode, stretch and stretch rate in y."""
    return y[lay.slack : lay.size].reshape(lay.n_slack, SL_SIZE)


# Unknowns of the tension solve (tocabs.core.tension): N tensions, then 3 joint-force components per
# rigid body; rigid body r's joint force starts at n_links + JOINT * r.
JOINT = 3

# ------------------------------------------------------------------------- model records (arrays)
# environment record env (ENV_SIZE,)
ENV_RHO, ENV_RHO_AIR, ENV_G, ENV_HAS_SURFACE, ENV_Z_SURFACE, ENV_SIZE = 0, 1, 2, 3, 4, 5
# link_props (N, LP_SIZE): diameter m, mass per length kg/m, Cn, Ct, CL, cross-section area m^2, axial
# stiffness EA N (0: rigid link), axial damping BA N s
LP_D, LP_MASS, LP_CN, LP_CT, LP_CL, LP_AREA, LP_EA, LP_BA = 0, 1, 2, 3, 4, 5, 6, 7
# then the cable's added-mass coefficients normal to and along the link, Can and Cat, on the displaced
# mass per length rho pi d^2 / 4 (tocabs.core.added_mass)
LP_CAN, LP_CAT, LP_SIZE = 8, 9, 10
# body_props (P, BP_SIZE) of point bodies: mass kg, volume m^3, drag area m^2, added-mass coefficient,
# shape (tocabs.core.floating SHAPE_*), diameter m, height m (0 where the shape has none)
BP_MASS, BP_VOLUME, BP_CDA, BP_CA, BP_SHAPE, BP_DIAMETER, BP_HEIGHT, BP_SIZE = 0, 1, 2, 3, 4, 5, 6, 7
# tow-point harmonics harm (H, HARM_SIZE): axis of M (0, 1, 2), amplitude m, omega rad/s, phase rad, start s,
# ramp s (build-up time; 0: the motion starts at full amplitude, a velocity jump taken by impulse)
HARM_AXIS, HARM_AMP, HARM_OMEGA, HARM_PHASE, HARM_START, HARM_RAMP, HARM_SIZE = 0, 1, 2, 3, 4, 5, 6
# rigid bodies: rb_scal (R, 2) mass kg, volume m^3; rb_vec (R, 2, 3) attachment point and centre of
# buoyancy from the mass centre, body axes, m
RB_MASS, RB_VOLUME = 0, 1
RB_ATTACH, RB_CB = 0, 1
# lifting surfaces srf (S, SRF_SIZE): area m^2, position (3) m, span axis (3), chord axis (3), lift
# slope 1/rad, zero-lift drag, induced-drag factor, stall angle rad (body axes)
SRF_AREA, SRF_POS, SRF_SPAN, SRF_CHORD = 0, 1, 4, 7
SRF_LIFT_SLOPE, SRF_CD0, SRF_CDI, SRF_STALL, SRF_SIZE = 10, 11, 12, 13, 14
# pay-out limits pay_lim (LIM_SIZE,): min and max length m, hand-over length m, 1 for feed mode
LIM_MIN, LIM_MAX, LIM_DELTA, LIM_FEED, LIM_SIZE = 0, 1, 2, 3, 4

# ------------------------------------------------------------------------ drive record (mutable)
# actuator ramp of each surface, drive.srf_cmd (S, CMD_SIZE): the commanded deflection goes from
# CMD_FROM at CMD_T_FROM to CMD_TO at CMD_T_TO (rad, s), constant outside
CMD_FROM, CMD_TO, CMD_T_FROM, CMD_T_TO, CMD_SIZE = 0, 1, 2, 3, 4
# extra tow-point motion in M added to the prescribed one, drive.tow (TOW_SIZE,): displacement (3) m,
# velocity (3) m/s, acceleration (3) m/s^2; and extra ship speed drive.speed (SPEED_SIZE,): m/s, m/s^2
TOW_POS, TOW_VEL, TOW_ACC, TOW_SIZE = 0, 3, 6, 9
SPEED_VALUE, SPEED_RATE, SPEED_SIZE = 0, 1, 2

# ------------------------------------------------------------------------------ work records
# tow-point record wk.tp (TP_SIZE,) written by tocabs.core.motion.tow_point: heading psi rad, heading
# rate rad/s, position in M (3) m, velocity in R (3) m/s, acceleration in R (3) m/s^2, ship speed m/s
TP_PSI, TP_PSIDOT, TP_POS, TP_VEL, TP_ACC, TP_SPEED, TP_SIZE = 0, 1, 2, 5, 8, 11, 12
# solver statistics (STAT_SIZE,): accepted steps, rejected steps, right-hand sides, largest drift
STAT_STEPS, STAT_REJECTED, STAT_RHS, STAT_DRIFT, STAT_SIZE = 0, 1, 2, 3, 4
# per tension-only link, wk.slack_rec (T, SREC_SIZE), accumulated by the stepper over a run: time
# slack s, slack episodes, peak tension while free N and its time s, 1 while slack now; then the
# re-locks so far, and two settings written at the start of a run (tocabs.analysis.slack.start): the
# re-lock tolerance (0: no re-locking) and the locked chord's time constant s (tocabs.core.relock)
SREC_TIME, SREC_EPISODES, SREC_PEAK, SREC_PEAK_TIME, SREC_NOW = 0, 1, 2, 3, 4
SREC_LOCKS, SREC_TOL, SREC_TAU, SREC_SIZE = 5, 6, 7, 8

# ---------------------------------------------------------------------------- output records
# per rigid body (RB_OUT,): mass centre in M (3) m, yaw pitch roll relative to M (3) rad, velocity
# relative to the fluid (3) m/s and angular velocity (3) rad/s in body axes, force of the cable on the
# body (3) N in body axes
RB_OUT_POS, RB_OUT_EULER, RB_OUT_VEL, RB_OUT_OMEGA, RB_OUT_FORCE, RB_OUT = 0, 3, 6, 9, 12, 15
# per output time, ship record (SHIP_SIZE,): heading of M rad, ship speed m/s
SHIP_HEADING, SHIP_SPEED, SHIP_SIZE = 0, 1, 2

ResponseLayout = namedtuple("ResponseLayout", "tow_force tow_tension tension position body size")
ResponseLayout.__doc__ = (
    "Offsets in the packed output record of tocabs.core.equilibrium.respond (after the nq minimal "
    "accelerations): tow force in M (3), tow tension (1), link tensions (N), node positions in M "
    "(3 (N + 1)), rigid-body records (R RB_OUT); size is the record's length."
)


@njit(cache=True)
def response_layout(n_links: int, n_rigid: int) -> ResponseLayout:
    """Offsets of the packed output record, counted from its start (compiled: kernels call it too)."""
    tow_force = 0
    tow_tension = tow_force + 3
    tension = tow_tension + 1
    position = tension + n_links
    body = position + 3 * (n_links + 1)
    size = body + RB_OUT * n_rigid
    return ResponseLayout(tow_force, tow_tension, tension, position, body, size)

# --------------------------------------------------- seabed and anchors (tocabs.core.contact)
# seabed record seabed (SB_SIZE,): 1 where contact is on, z of the flat seabed in R m (of a plane: at the
# origin of R), axial and lateral friction coefficients, regularisation speed m/s; its shape (SB_FLAT,
# SB_PLANE, SB_GRID: z from the sb_grid_* arrays), the plane's gradient dz/dx, dz/dy, the sb_track spacing s
SB_ON, SB_DEPTH, SB_MU_AXIAL, SB_MU_LATERAL, SB_VREG, SB_SHAPE, SB_GX, SB_GY, SB_TRACK_DT, SB_SIZE = range(10)
SB_FLAT, SB_PLANE, SB_GRID = 0.0, 1.0, 2.0
# per link sb_link (N, SBL_SIZE): contact stiffness N/m per m and damping N s/m per m of cable
SBL_K, SBL_C, SBL_SIZE = 0, 1, 2
# anchors anchor (A, ANC_SIZE): end node (as float), position in R (3) m, pin stiffness N/m, damping N s/m
ANC_NODE, ANC_POS, ANC_K, ANC_C, ANC_SIZE = 0, 1, 4, 5, 6

# ----------------------------------------------------------------- sea state (tocabs.core.waves)
# wave components wave (M, WV_SIZE), in increasing frequency: amplitude m, omega rad/s, wavenumber 1/m,
# phase rad, cosine and sine of the direction travelled to, exp(-2 k h) (0 in deep water), 1 / (1 - exp(-2 k h))
WV_AMP, WV_OMEGA, WV_K, WV_PHASE, WV_COS, WV_SIN, WV_E2, WV_C, WV_SIZE = 0, 1, 2, 3, 4, 5, 6, 7, 8
# sea record sea (SEA_SIZE,): ramp s, kinematics interval s (0: exact at every evaluation), water depth below the
# mean surface m (0: deep water), z of the mean surface in R m, spacing of the ship-track grid s, spacing of the
# vessel-motion grid rao_grid s (0: exact at every evaluation; tocabs.core.vessel)
SEA_RAMP, SEA_INTERVAL, SEA_DEPTH, SEA_Z, SEA_TRACK_DT, SEA_RAO_DT, SEA_SIZE = 0, 1, 2, 3, 4, 5, 6
# ship track track (G, TRK_SIZE) on an even grid from t = 0: X, Y of M's origin in R m and their rates m/s
TRK_POS, TRK_VEL, TRK_SIZE = 0, 2, 4
# the sea at the kinematics points (link midpoints, then point bodies, then rigid-body mass centres),
# wk.sea_now (P, SN_SIZE): surface elevation above the point m (up), water velocity (3) m/s and
# acceleration (3) m/s^2 in R
SN_ETA, SN_VEL, SN_ACC, SN_SIZE = 0, 1, 4, 7
# the kinematics at the last SEA_RING grid times, wk.sea_node (SEA_RING, P, SC_SIZE), grid time i h in slot
# i % SEA_RING: SN values, then their rates along the point's path
SEA_RING = 8
SC_RATE, SC_SIZE = 7, 14
# wk.sea_t (ST_SIZE,): the grid time s held in each slot of wk.sea_node (from ST_T0), evaluations of the wave
# field so far
ST_T0, ST_EVALS, ST_SIZE = 0, SEA_RING, SEA_RING + 1
# point bodies on the seabed sb_body (P, SBB_SIZE): half the body's vertical extent m (its lowest point
# below its node), contact stiffness N/m and damping N s/m (0: the body does not touch)
SBB_EXTENT, SBB_K, SBB_C, SBB_SIZE = 0, 1, 2, 3
# rigid bodies on the seabed sb_rigid (R, SBR_SIZE): their hull, a cylinder along body x cut into strips
# (tocabs.model.seabed.rigid_contact_law): radius m, the axis's aft end from the mass centre (3, body axes) m,
# strip length m, stiffness N/m and damping N s/m of each strip, number of strips (0 stiffness: no contact)
SBR_RADIUS, SBR_START, SBR_STEP, SBR_K, SBR_C, SBR_COUNT, SBR_SIZE = 0, 1, 4, 5, 6, 7, 8
