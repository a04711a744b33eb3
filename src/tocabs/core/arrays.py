"""Model + topology -> the plain arrays the kernels take.

Three records reach every kernel: :data:`Arrays` (the model: read-only during a run), :data:`Drive`
(the few inputs that change during a run or are perturbed by the linearisation: actuator commands,
extra tow-point motion and speed) and :data:`Work` (scratch of one right-hand-side evaluation).
Python holds them as namedtuples; kernels take each as its compiled twin, a structref referencing the
same arrays (tocabs.core.compiling.record).
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np

from tocabs.core.added_mass import added_mass_nodes
from tocabs.core.compiling import Features, record
from tocabs.core.contact import grid_cells
from tocabs.core.layout import (
    ANC_SIZE,
    CMD_SIZE,
    CMD_T_TO,
    ENV_G,
    ENV_HAS_SURFACE,
    ENV_RHO,
    ENV_RHO_AIR,
    ENV_SIZE,
    ENV_Z_SURFACE,
    HARM_AMP,
    HARM_RAMP,
    HARM_SIZE,
    LP_D,
    LP_EA,
    LP_MASS,
    SB_DEPTH,
    SB_FLAT,
    SB_GRID,
    SB_GX,
    SB_GY,
    SB_MU_AXIAL,
    SB_MU_LATERAL,
    SB_ON,
    SB_PLANE,
    SB_SHAPE,
    SB_SIZE,
    SB_TRACK_DT,
    SB_VREG,
    SBB_SIZE,
    SBL_C,
    SBL_K,
    SBL_SIZE,
    SBR_SIZE,
    SC_SIZE,
    SEA_DEPTH,
    SEA_INTERVAL,
    SEA_RAMP,
    SEA_RAO_DT,
    SEA_RING,
    SEA_SIZE,
    SEA_TRACK_DT,
    SEA_Z,
    SN_SIZE,
    SPEED_SIZE,
    SREC_SIZE,
    SRF_SIZE,
    ST_EVALS,
    ST_SIZE,
    TOW_SIZE,
    TP_SIZE,
    TRK_SIZE,
    WV_AMP,
    WV_OMEGA,
    WV_SIZE,
    state_layout,
)
from tocabs.core.topology import Topology
from tocabs.core.vessel import VESSEL_COLUMNS, VESSEL_ROWS, vessel_interval
from tocabs.core.waves import ship_track, vessel_grid, wave_arrays
from tocabs.model import System
from tocabs.model.rigid import FORCES, MOTIONS, RigidBody
from tocabs.model.seabed import DAMPING_PER_AREA, STIFFNESS_PER_AREA, body_contact_law, rigid_contact_law
from tocabs.model.ship import AXES, Ship
from tocabs.model.waves import INTERPOLATION_ERROR

TRACK_DT = 0.5  # s: spacing of the ship-track grid (cubic Hermite in between: errors ~1e-9 m in a turn)

ARRAY_FIELDS = (
    "lay up length link_props child_ptr child_idx node_body body_props env current speed_t speed_v speed_h head_t "
    "head_v head_h tp0 harm row_ptr row_idx pos_parent sib upd_ptr upd rb_node rb_pos rb_scal rb_vec rb_inertia "
    "rb_ma rb_minv rb_w hyd_ptr hyd_idx hyd_c srf_ptr srf defl_ptr defl_t defl_v pay_idx pay_t pay_v pay_lim slack_idx"
    " seabed sb_link anchor sb_body wave sea track rao rao_hdg rao_ref am_node rao_grid sb_grid_x sb_grid_y sb_grid_c"
    " sb_track sb_rigid lone_body features"
)
Arrays = record(namedtuple("Arrays", ARRAY_FIELDS), readonly=True)
Arrays.__doc__ = (
    "The model as kernel arrays (built by build_arrays; read-only: numpy refuses writes). lay: the "
    "StateLayout; length (N,): link lengths of the sections, m (variable links: their initial length); "
    "speed_h, head_h: blend half-widths at the schedules' breakpoints, s (tocabs.core.motion.blended); "
    "slack_idx (T,): the tension-only links (EA given, not pay-out links), in the order of the slack block. "
    "wave (M, WV_SIZE), sea (SEA_SIZE,), track (G, TRK_SIZE): the sea state's components, record and ship track "
    "(tocabs.core.waves; no rows without waves); rao (M, H + 1, 12), rao_hdg (H + 1,), rao_ref (3,): the vessel's "
    "RAOs per component and relative heading, and its motion reference point (tocabs.core.vessel; no rows without); "
    "am_node (N+1,): 1 where a node takes the cable's added mass, empty without any (tocabs.core.added_mass); "
    "rao_grid (G, 12): the tow point's RAO motion tabulated for the run (tocabs.core.vessel; no rows without); "
    "sb_rigid (R, SBR_SIZE): the rigid bodies' hulls, on the seabed and afloat (model.seabed.rigid_contact_law); "
    "sb_grid_x (X,), sb_grid_y (Y,), sb_grid_c (X - 1, Y - 1, 4): a bathymetry grid in R, m: its axes and the "
    "coefficients of its cells' bilinear patches of z (tocabs.core.contact.grid_cells; one placeholder cell "
    "without); sb_track (G, TRK_SIZE): the ship's track the seabed is seen from (one row of zeros where the "
    "seabed is flat, the ship still or the frame steady; tocabs.core.contact); lone_body (2,): -1, -1, the node_body "
    "of a link alone (the steady sweep's half-loads, tocabs.core.equilibrium), typed as node_body is, so that "
    "node_loads compiles once; features: the optional mechanisms "
    "the model uses (used_features), which decide the kernels it compiles (tocabs.core.compiling.gated)."
)

Drive = record(namedtuple("Drive", "srf_cmd tow speed"))
Drive.__doc__ = (
    "Inputs that change during a run: srf_cmd (S, CMD_SIZE) actuator ramps of the surfaces; tow (TOW_SIZE,) "
    "extra tow-point displacement, velocity and acceleration in M; speed (SPEED_SIZE,) extra ship speed and "
    "its rate (tocabs.core.layout). Zero offsets and at-rest actuators by default (make_drive)."
)

WORK_FIELDS = (
    "pos vel q mass mass_g acc diag val rhs t tp scratch un wn length lrate lacc rb_rot rb_cg rb_vg rb_vr rb_f0 "
    "rl_mass rl_vel rl_acc "
    "rb_pa rb_nudot rb_k rb_fb rb_medium srf_defl pay_rate pay_acc stretch known slack_rec bed"
    " sea_now sea_node sea_t sea_pts madd minv rb_bed rb_mi rb_wj"
)
Work = record(namedtuple("Work", WORK_FIELDS))
Work.__doc__ = (
    "Scratch of one right-hand-side evaluation; ``t`` holds tensions (N) then joint forces (3R); length, lrate, "
    "lacc (N,) the link lengths and their first and second derivatives at the evaluated state; stretch (N,) the "
    "elastic part of each length (free tension-only links); known (N + 3R,) 1 "
    "where the tension is known (a free tension-only link, tocabs.core.slack); slack_rec (T, SREC_SIZE) the "
    "tension-only links' slack record, accumulated over a run by the stepper; rl_mass (N+1,), rl_vel and rl_acc "
    "(N+1, 3) the re-lock test's node masses and summed chord rates and accelerations (tocabs.core.relock.quiet). "
    "sea_now (P, SN_SIZE): the sea at the "
    "kinematics points, sea_node (SEA_RING, P, SC_SIZE) and sea_t (ST_SIZE,) its grid values kept between evaluations, "
    "sea_pts (P, 6) the points' positions and velocities (tocabs.core.waves; P = 0 without waves); madd, minv "
    "(N+1, 6) each node's added-mass tensor and inverse mass matrix (tocabs.core.added_mass); rb_bed (R, 4) each "
    "rigid body's seabed normal force and friction (x, y, z in R), N (tocabs.core.contact.rigid_contact); rb_mi "
    "(R, 6, 6), rb_wj (R, 3, 3): each rigid body's inverse mass matrix and joint matrix W at the evaluated state "
    "(its added mass scaled by its submerged part; tocabs.core.bodies)."
)


def make_work(m: Arrays, nnz: int) -> Work:
    """Scratch arrays for the model ``m`` whose tension pattern has ``nnz`` entries."""
    lay = m.lay
    n, nr, nv, ns = lay.n_links, lay.n_rigid, lay.n_variable, m.srf.shape[0]
    nn = n + 1
    nu = n + 3 * nr
    return Work(
        pos=np.zeros((nn, 3)), vel=np.zeros((nn, 3)), q=np.zeros((nn, 3)), mass=np.zeros(nn), mass_g=np.zeros(nn),
        acc=np.zeros((nn, 3)), diag=np.zeros(nu), val=np.zeros(max(nnz, 1)), rhs=np.zeros(nu), t=np.zeros(nu),
        tp=np.zeros(TP_SIZE), scratch=np.zeros(9), un=np.zeros((n, 3)), wn=np.zeros((n, 3)),
        length=np.array(m.length), lrate=np.zeros(n), lacc=np.zeros(n),
        rb_rot=np.zeros((nr, 3, 3)), rb_cg=np.zeros((nr, 3)),
        rb_vg=np.zeros((nr, 3)), rb_vr=np.zeros((nr, 3)), rb_f0=np.zeros((nr, 6)),
        rb_pa=np.zeros((nr, 6)), rb_nudot=np.zeros((nr, 6)), rb_k=np.zeros((nr, 3, 3)),
        rb_fb=np.zeros((nr, 3)), rb_medium=np.zeros(nr, dtype=np.int64), srf_defl=np.zeros(ns),
        pay_rate=np.zeros(nv), pay_acc=np.zeros(nv), stretch=np.zeros(n), known=np.zeros(nu),
        slack_rec=np.zeros((lay.n_slack, SREC_SIZE)),
        rl_mass=np.zeros(nn), rl_vel=np.zeros((nn, 3)), rl_acc=np.zeros((nn, 3)),
        bed=np.zeros((nn, 5)), madd=np.zeros((nn, 6)), minv=np.zeros((nn, 6)),
        **sea_work(m), rb_bed=np.zeros((nr, 4)), rb_mi=np.zeros((nr, 6, 6)), rb_wj=np.zeros((nr, 3, 3)),
    )  # fmt: skip


def make_drive(n_surfaces: int) -> Drive:
    """Actuators at rest at zero command, no extra tow-point motion or speed."""
    cmd = np.zeros((n_surfaces, CMD_SIZE))
    cmd[:, CMD_T_TO] = 1.0
    return Drive(srf_cmd=cmd, tow=np.zeros(TOW_SIZE), speed=np.zeros(SPEED_SIZE))


def build_arrays(system: System, topo: Topology, *, steady: bool = False) -> Arrays:
    """Flatten environment, ship motion and tree into kernel arrays (SI units, radians), read-only.

    steady: the steady frame (speed and heading held at their t = 0 values, no tow-point harmonics,
    no pay-out; tocabs.core.prepared.prepare).
    """
    env = system.environment
    e = np.zeros(ENV_SIZE)
    e[ENV_RHO] = env.density
    e[ENV_RHO_AIR] = env.air_density
    e[ENV_G] = env.gravity
    if env.free_surface is not None or system.waves is not None:  # waves: the surface is on (at z = 0 by default)
        e[ENV_HAS_SURFACE] = 1.0
        e[ENV_Z_SURFACE] = env.free_surface or 0.0
    current = np.asarray(env.current, dtype=np.float64).reshape(len(env.current), 4)
    ship = system.ship
    speed_t, speed_v = ship.speed.arrays()
    head_t, head_v = ship.heading.arrays()
    harm = np.array(
        [
            [AXES.index(h.axis), h.amplitude, 2 * np.pi / h.period, h.phase, h.start, h.ramp]
            for h in ship.tow_point_motion
        ],
        dtype=np.float64,
    ).reshape(len(ship.tow_point_motion), HARM_SIZE)
    rigid = rigid_arrays(system, topo)
    pay = payout_arrays(system, topo)
    speed_h = np.asarray(ship.speed.blend_half_widths(ship.blend), dtype=np.float64)
    head_h = np.asarray(ship.heading.blend_half_widths(ship.blend), dtype=np.float64)
    if steady:
        speed_t, speed_v, speed_h = np.zeros(1), np.full(1, float(ship.speed(0.0))), np.zeros(1)
        head_t, head_v, head_h = np.zeros(1), np.full(1, float(ship.heading(0.0))), np.zeros(1)
        harm = np.zeros((0, HARM_SIZE))
        pay.update(pay_t=np.zeros(1), pay_v=np.zeros(1))
    slack_idx = np.setdiff1d(np.flatnonzero(topo.link_props[:, LP_EA] > 0.0), pay["pay_idx"]).astype(np.int64)
    arrays = Arrays(
        lay=state_layout(topo.n_links, topo.n_rigid, len(pay["pay_idx"]), len(slack_idx)),
        up=topo.up,
        length=topo.length.copy(),
        link_props=topo.link_props,
        child_ptr=topo.child_ptr,
        child_idx=topo.child_idx,
        node_body=topo.node_body,
        body_props=topo.body_props,
        env=e,
        current=current,
        speed_t=speed_t,
        speed_v=speed_v,
        speed_h=speed_h,
        head_t=head_t,
        head_v=head_v,
        head_h=head_h,
        tp0=np.asarray(ship.tow_point, dtype=np.float64),
        harm=harm,
        row_ptr=topo.row_ptr,
        row_idx=topo.row_idx,
        pos_parent=topo.pos_parent,
        sib=topo.sib,
        upd_ptr=topo.upd_ptr,
        upd=topo.upd,
        rb_node=topo.rb_node,
        rb_pos=topo.rb_pos,
        **rigid,
        **pay,
        slack_idx=slack_idx,
        **contact_arrays(system, topo, steady=steady),
        **sea_arrays(system, steady=steady),
        am_node=added_mass_nodes(
            topo.link_props, env.density if env.fluid == "water" else 0.0, topo.n_links + 1,
            np.concatenate([np.flatnonzero(topo.node_body >= 0), topo.rb_node]),
        ),
        lone_body=np.full(2, -1, dtype=np.int64),
        features=Features(),
    )  # fmt: skip
    for value in arrays[1:-1]:
        value.flags.writeable = False
    return arrays._replace(features=used_features(arrays))


def used_features(m: Arrays) -> Features:
    """The optional mechanisms (tocabs.core.compiling.FEATURES) the model ``m`` uses: seabed contact or anchors,
    waves, tension-only links, the cable's added mass, ramp-0 harmonics of the tow point (velocity jumps), rigid
    bodies and a free surface (a hull partly submerged: tocabs.core.bodies)."""
    jumps = (m.harm[:, HARM_RAMP] == 0.0) & (m.harm[:, HARM_AMP] != 0.0)
    used = {
        "contact": m.seabed[SB_ON] > 0.0 or m.anchor.shape[0] > 0,
        "waves": m.wave.shape[0] > 0,
        "slack": m.lay.n_slack > 0,
        "added_mass": m.am_node.shape[0] > 0,
        "jumps": bool(np.any(jumps)),
        "floating": m.env[ENV_HAS_SURFACE] > 0.0 and m.lay.n_rigid > 0,
    }
    return Features(name for name, on in used.items() if on)


def contact_arrays(system: System, topo: Topology, *, steady: bool = False) -> dict[str, np.ndarray]:
    """Seabed record (SB_*), per-link contact stiffness and damping per length (SBL_*), anchors (ANC_*),
    the bathymetry grid and the ship's track under a shaped seabed (none in the steady frame: the seabed
    there is the one under the ship at t = 0).

    Defaults (tocabs.model.seabed): stiffness STIFFNESS_PER_AREA d and damping DAMPING_PER_AREA d per
    unit length of a link of diameter d; an anchor's pin critically damped for the end node's mass
    (half the last link's mass).
    """
    env = system.environment
    n = topo.n_links
    seabed = np.zeros(SB_SIZE)
    sb_link = np.zeros((n, SBL_SIZE))
    law = env.seabed
    if law is not None and law.contact:
        seabed[SB_ON] = 1.0
        seabed[SB_DEPTH] = env.seabed_depth
        seabed[SB_MU_AXIAL] = law.friction_axial
        seabed[SB_MU_LATERAL] = law.friction_lateral
        seabed[SB_VREG] = law.regularisation_speed
        seabed[SB_SHAPE] = SB_GRID if law.bathymetry is not None else SB_PLANE if law.slope > 0.0 else SB_FLAT
        seabed[SB_GX], seabed[SB_GY] = law.gradient()
        seabed[SB_TRACK_DT] = TRACK_DT
        d = topo.link_props[:, LP_D]
        sb_link[:, SBL_K] = law.stiffness if law.stiffness is not None else STIFFNESS_PER_AREA * d
        sb_link[:, SBL_C] = law.damping if law.damping is not None else DAMPING_PER_AREA * d
    anchors = {a.name: a for a in system.anchors}
    rows = []
    for ci, cable in enumerate(system.cables):
        if cable.body in anchors:
            a = anchors[cable.body]
            last = int(topo.cable_links[ci][-1])
            m_end = 0.5 * topo.link_props[last, LP_MASS] * topo.length[last]
            c = a.damping if a.damping is not None else 2.0 * np.sqrt(a.stiffness * m_end)
            rows.append([last + 1, *a.position, a.stiffness, c])
    grid = np.array([0.0, 1.0]), np.array([0.0, 1.0]), np.zeros((1, 1, 4))
    track = np.zeros((1, TRK_SIZE))
    if seabed[SB_SHAPE] == SB_GRID:
        xs, ys, depth = law.grid()
        grid = xs, ys, grid_cells(xs, ys, depth + (env.free_surface or 0.0))
    if seabed[SB_SHAPE] != SB_FLAT and not steady:
        track = _track(system.ship)
    return {
        "sb_grid_x": grid[0],
        "sb_grid_y": grid[1],
        "sb_grid_c": grid[2],
        "sb_track": track,
        "seabed": seabed,
        "sb_link": sb_link,
        "anchor": np.asarray(rows, dtype=np.float64).reshape(len(rows), ANC_SIZE),
        "sb_body": body_contact(system, topo),
        "sb_rigid": rigid_contact(system, topo),
    }


def sea_arrays(system: System, *, steady: bool = False) -> dict[str, np.ndarray]:
    """Wave components (WV_*), sea record (SEA_*) and the ship's track (TRK_*) of tocabs.core.waves; no
    components (and a one-row track) without waves or in the steady frame.

    The track grid runs from t = 0 to the end of the last blend window of the speed and heading schedules
    (straight lines beyond, where they are constant), spaced TRACK_DT.
    """
    waves = system.waves
    sea = np.zeros(SEA_SIZE)
    sea[SEA_TRACK_DT] = TRACK_DT
    none = {"rao": np.zeros((0, 2, 12)), "rao_hdg": np.zeros(2), "rao_ref": np.zeros(3),
            "rao_grid": np.zeros((0, VESSEL_COLUMNS))}  # fmt: skip
    if waves is None or steady:
        return {"wave": np.zeros((0, WV_SIZE)), "sea": sea, "track": np.zeros((1, TRK_SIZE)), **none}
    env = system.environment
    wave = wave_arrays(waves.realise(), env.water_depth, env.gravity)
    sea[SEA_RAMP] = waves.ramp_time
    sea[SEA_INTERVAL] = waves.interval(wave[:, WV_AMP], wave[:, WV_OMEGA])
    sea[SEA_DEPTH] = env.water_depth or 0.0
    sea[SEA_Z] = env.free_surface or 0.0
    ship = system.ship
    track = _track(ship)
    if ship.motion is not None:
        speed_t, speed_v, speed_h, head_t, head_v, head_h = _schedules(ship)
        heads, h = ship.motion.transfer(wave[:, WV_OMEGA])
        rao = np.zeros((len(wave), len(heads), 12))
        rao[:, :, 0::2], rao[:, :, 1::2] = h.real, h.imag
        ref = np.asarray(ship.motion.reference_point, dtype=np.float64)
        tp0 = np.asarray(ship.tow_point, dtype=np.float64)
        given = waves.kinematics_interval
        top = float(np.max(np.abs(speed_v)))
        h_rao = vessel_interval(wave, rao, ref, tp0, top, INTERPOLATION_ERROR) if given is None else float(given)
        sea[SEA_RAO_DT] = h_rao
        rows = min(int(np.ceil(system.simulation.duration / h_rao)) + 2, VESSEL_ROWS) if h_rao > 0 else 0
        grid = np.zeros((rows, VESSEL_COLUMNS))
        vessel_grid(h_rao, speed_t, speed_v, speed_h, head_t, head_v, head_h, wave, sea, track, rao, heads, ref, tp0,
                    grid)  # fmt: skip
        none = {"rao": rao, "rao_hdg": heads, "rao_ref": ref, "rao_grid": grid}
    return {"wave": wave, "sea": sea, "track": track, **none}


def sea_work(m: Arrays) -> dict[str, np.ndarray]:
    """The sea's scratch (P kinematics points: links, point bodies, rigid bodies; none without waves)."""
    npts = 0 if m.wave.shape[0] == 0 else m.lay.n_links + m.body_props.shape[0] + m.lay.n_rigid
    t = np.full(ST_SIZE, -np.inf)
    t[ST_EVALS] = 0.0
    return {"sea_now": np.zeros((npts, SN_SIZE)), "sea_node": np.zeros((SEA_RING, npts, SC_SIZE)), "sea_t": t,
            "sea_pts": np.zeros((npts, 6))}  # fmt: skip


def _schedules(ship: Ship) -> tuple[np.ndarray, ...]:
    """The speed and heading schedules as the kernels take them: (speed_t, speed_v, speed_h, head_t, head_v,
    head_h), the h the blend half widths."""
    speed_t, speed_v = ship.speed.arrays()
    head_t, head_v = ship.heading.arrays()
    speed_h = np.asarray(ship.speed.blend_half_widths(ship.blend), dtype=np.float64)
    head_h = np.asarray(ship.heading.blend_half_widths(ship.blend), dtype=np.float64)
    return speed_t, speed_v, speed_h, head_t, head_v, head_h


def _track(ship: Ship) -> np.ndarray:
    """The ship's track (G, TRK_SIZE) on the TRACK_DT grid to the end of its schedules' last blend window."""
    end = max([0.0, *ship.breakpoints()])
    count = int(np.ceil(end / TRACK_DT)) + 2
    track = np.zeros((count, TRK_SIZE))
    ship_track(TRACK_DT, count, *_schedules(ship), track)
    return track


def body_contact(system: System, topo: Topology) -> np.ndarray:
    """Seabed contact of the point bodies (P, SBB_SIZE), in body_props order (tocabs.model.seabed.body_contact_law)."""
    law = system.environment.seabed
    rows = np.zeros((topo.body_props.shape[0], SBB_SIZE))
    if law is not None and law.contact:
        point = [b for b in system.bodies if not isinstance(b, RigidBody)]
        for k, body in enumerate(point):
            rows[k] = body_contact_law(law, body)
    return rows


def rigid_contact(system: System, topo: Topology) -> np.ndarray:
    """The rigid bodies' hulls and their seabed law (R, SBR_SIZE), in rb_node order (model.seabed.rigid_contact_law)."""
    law = system.environment.seabed
    bodies = [system.bodies[i] for i in np.flatnonzero(topo.body_rigid >= 0)]
    rows = np.zeros((len(bodies), SBR_SIZE))
    for r, body in enumerate(bodies):
        rows[r] = rigid_contact_law(law, body)
    return rows


def payout_arrays(system: System, topo: Topology) -> dict[str, np.ndarray]:
    """Variable links (tow end first), pay-out rate schedule, (min, max, hand-over) lengths in m, feed flag."""
    po = system.payout
    if po is None:
        return {
            "pay_idx": np.zeros(0, dtype=np.int64),
            "pay_t": np.zeros(1),
            "pay_v": np.zeros(1),
            "pay_lim": np.array([1.0, 1.0, 1.0, 0.0]),  # no pay-out: placeholders, not feed mode
        }
    links = topo.cable_links[topo.cable_names.index(po.cable)][: po.variable_links]
    pay_t, pay_v = po.rate.arrays()
    delta = po.smoothing * (po.max_length - po.min_length)
    return {
        "pay_idx": links.astype(np.int64),
        "pay_t": pay_t,
        "pay_v": pay_v,
        "pay_lim": np.array([po.min_length, po.max_length, delta, 1.0 if po.mode == "feed" else 0.0]),
    }


def joint_matrix(minv: np.ndarray, attachment: np.ndarray) -> np.ndarray:
    """W = C M^-1 C^T (3, 3) with C = [I, -[r]x]: the joint's acceleration per unit joint force."""
    rx, ry, rz = attachment
    skew = np.array([[0.0, -rz, ry], [rz, 0.0, -rx], [-ry, rx, 0.0]])
    c = np.hstack([np.eye(3), -skew])
    return c @ minv @ c.T


def rigid_arrays(system: System, topo: Topology) -> dict[str, np.ndarray]:
    """Per-rigid-body arrays: mass data, inverse mass matrices in water and in air, derivatives, surfaces."""
    env = system.environment
    air_scale = env.air_density / env.density if env.density > 0 else 1.0
    bodies = [system.bodies[i] for i in np.flatnonzero(topo.body_rigid >= 0)]
    nr = len(bodies)
    scal = np.zeros((nr, 2))
    vec = np.zeros((nr, 2, 3))
    inertia = np.zeros((nr, 3, 3))
    ma = np.zeros((nr, 6, 6))
    minv = np.zeros((nr, 2, 6, 6))
    w = np.zeros((nr, 2, 3, 3))
    hyd_ptr = np.zeros(nr + 1, dtype=np.int64)
    hyd_idx: list[tuple[int, int, int]] = []
    hyd_c: list[float] = []
    srf_ptr = np.zeros(nr + 1, dtype=np.int64)
    srf: list[list[float]] = []
    defl_ptr = [0]
    defl_t: list[float] = []
    defl_v: list[float] = []
    for r, body in enumerate(bodies):
        scal[r] = body.mass, body.volume
        vec[r, 0], vec[r, 1] = body.attachment, body.centre_of_buoyancy
        inertia[r] = body.inertia
        ma[r] = body.added_mass_matrix(env.density)
        for k, scale in enumerate((1.0, air_scale)):
            minv[r, k] = np.linalg.inv(body.rigid_mass_matrix() + scale * ma[r])
            w[r, k] = joint_matrix(minv[r, k], vec[r, 0])
        for name, value in body.hydrodynamics:
            f, a, b = name[0], name[2], name[3:]
            hyd_idx.append((FORCES.index(f), MOTIONS.index(a), MOTIONS.index(b) if b else -1))
            hyd_c.append(value)
        hyd_ptr[r + 1] = len(hyd_c)
        for sf in body.surfaces:
            srf.append(
                [sf.area, *sf.position, *sf.span_axis, *sf.chord_axis, sf.lift_slope, sf.zero_lift_drag,
                 sf.induced_drag, sf.stall_angle]
            )  # fmt: skip
            defl_t.extend(sf.deflection.times)
            defl_v.extend(sf.deflection.values)
            defl_ptr.append(len(defl_t))
        srf_ptr[r + 1] = len(srf)
    return {
        "rb_scal": scal,
        "rb_vec": vec,
        "rb_inertia": inertia,
        "rb_ma": ma,
        "rb_minv": minv,
        "rb_w": w,
        "hyd_ptr": hyd_ptr,
        "hyd_idx": np.asarray(hyd_idx, dtype=np.int64).reshape(len(hyd_idx), 3),
        "hyd_c": np.asarray(hyd_c, dtype=np.float64),
        "srf_ptr": srf_ptr,
        "srf": np.asarray(srf, dtype=np.float64).reshape(len(srf), SRF_SIZE),
        "defl_ptr": np.asarray(defl_ptr, dtype=np.int64),
        "defl_t": np.asarray(defl_t, dtype=np.float64),
        "defl_v": np.asarray(defl_v, dtype=np.float64),
    }
