"""Steady state: the equilibrium of the system in the uniformly moving mean ship frame M.

With the ship at constant speed and heading (their values at t = 0), the tow-point oscillation
off and the current profile on, an equilibrium is a state at rest relative to M: every link rate and
body angular velocity is zero and so is every link's tangential acceleration u'' and every body's
angular acceleration (the right-hand side of :func:`tocabs.core.rhs.evaluate`, so the equilibrium is
exactly the one a dynamic run holds). Pay-out is off (links keep their section lengths) and surface
deflections take their t = 0 values.

Method: leaf-to-root sweeps (:func:`tocabs.core.equilibrium.sweep`) give the tensioned equilibrium
of any tree: each link is turned along the force its lower node carries, each rigid body trimmed to
zero moment about its attachment, repeated while depth-dependent loads (current, free surface)
change. Newton iterations on the minimal coordinates (2 angles per link, 3 rotation parameters per
rigid body; forward-difference Jacobian of the compiled right-hand side, backtracking line search)
then converge to round-off and verify the equilibrium. When there is none with the cable taut (e.g.
a body buoyant in water but heavy in air, hung from above a free surface: rigid links then balance
only in compression) :class:`SteadyStateError` says so.
"""

from __future__ import annotations

import math
import time as wallclock
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import NamedTuple

import numpy as np
import scipy.linalg
import xarray as xr

from tocabs.analysis.arguments import check_count, check_instance, check_number, check_system
from tocabs.analysis.checks import warn_above_surface
from tocabs.analysis.floating import RELAX_TRIES, floating_bodies, floating_guess, floats, relax
from tocabs.analysis.initial import InitialState
from tocabs.analysis.interrupt import raise_if_interrupted
from tocabs.analysis.resources import MAX_DENSE_UNKNOWNS, check_dense_jacobian, check_model_memory
from tocabs.analysis.status import SimulationError, Status
from tocabs.core.equilibrium import Probe, embed, jacobian, make_probe, respond, sweep
from tocabs.core.layout import (
    ANC_K,
    LP_AREA,
    LP_MASS,
    SB_ON,
    SBB_K,
    SBL_K,
    SBR_K,
    StateLayout,
    directions,
    response_layout,
)
from tocabs.core.prepared import Prepared, prepare
from tocabs.core.rhs import Outputs
from tocabs.core.topology import Topology
from tocabs.model import RigidBody, System
from tocabs.results.dataset import Layout, make_dataset
from tocabs.results.samples import Samples
from tocabs.results.writer import write_netcdf

MAX_SWEEPS = 50  # leaf-to-root sweeps at most before Newton takes over
SWEEP_TOLERANCE = 1e-8  # rad: sweeps stop when no link turns more; Newton finishes
FD_STEP = 1e-7  # rad: forward-difference step of the Newton Jacobian
MAX_STEP = 0.5  # rad: largest Newton step in any coordinate
STIFFENING = (1e-3, 1e-2, 1e-1, 1.0)  # seabed and anchor stiffness scales of the Newton stages
COMPRESSION_ROUNDOFF = 1e-9  # a link pushing with less than this share of the largest tension or the weight: round-off


class SteadyStateError(SimulationError):
    """No equilibrium was found; the message says where the balance fails and what may cause it."""


@dataclass(frozen=True)
class SteadyState:
    """The equilibrium of a system in the steady frame.

    dataset: like a one-instant :func:`tocabs.simulate` result (time of length 1, the output names,
    attrs ``analysis = "steady_state"``, iteration counts and the largest residual).
    initial_state: the equilibrium as an :class:`InitialState` (directions in M, zero rates), to
    start :func:`tocabs.simulate` from. state: the full state vector in R (tocabs.core.layout).
    heading: psi of M, rad. speed: ship speed, m/s. sweeps, iterations: sweeps and Newton
    iterations used. residual: largest remaining tangential link or angular body acceleration, 1/s^2.
    """

    dataset: xr.Dataset
    initial_state: InitialState
    state: np.ndarray
    heading: float
    speed: float
    sweeps: int
    iterations: int
    residual: float
    topology: Topology = field(repr=False)

    def to_netcdf(self, path: str | Path, *, overwrite: bool = False) -> Path:
        """Write the dataset to a netCDF file (classic 64-bit offset format, created atomically); returns
        the path. An existing file is refused unless ``overwrite``; the folder must exist."""
        return write_netcdf(self.dataset, path, overwrite=overwrite)


def tangent_basis(y: np.ndarray, lay: StateLayout, psi: float) -> np.ndarray:
    """Orthonormal tangent bases (N, 2, 3) of the link directions in the state y (R axes).

    e2 is the lateral axis y of M made normal to the link (x of M for links within 30 deg of +-y),
    e1 = e2 x u: for a link in the x-z plane of M, a1 turns it in that plane (towards its lower end's
    forward-down normal), a2 turns it sideways (towards starboard).
    """
    u = directions(y, lay)
    lateral = np.array([-math.sin(psi), math.cos(psi), 0.0])
    forward = np.array([math.cos(psi), math.sin(psi), 0.0])
    e2 = lateral - (u @ lateral)[:, None] * u
    near = np.linalg.norm(e2, axis=1) < 0.5
    e2[near] = forward - (u[near] @ forward)[:, None] * u[near]
    e2 /= np.linalg.norm(e2, axis=1)[:, None]
    e1 = np.cross(e2, u)
    return np.ascontiguousarray(np.stack([e1, e2], axis=1))


def default_guess(n_links: int, n_rigid: int) -> InitialState:
    """Every link 45 deg down and aft in M, bodies aligned with M (the sweeps' starting point)."""
    d = np.tile([-math.sqrt(0.5), 0.0, math.sqrt(0.5)], (n_links, 1))
    att = np.tile([1.0, 0.0, 0.0, 0.0], (n_rigid, 1))
    return InitialState(d, np.zeros((n_links, 3)), att, np.zeros((n_rigid, 3)))


def anchored_guess(system: System, topo: Topology, start: InitialState) -> InitialState:
    """start with every cable from the tow point to an anchor laid out as the inextensible catenary
    of its mean wet weight touching down tangentially and lying straight to the anchor (REFERENCES
    V12: the shape of a grounded mooring line; a straight slope then a straight grounded part where
    that catenary does not fit); other cables from the tow point keep their start directions down to
    the seabed and trail aft along it from there. Other links keep their start directions (M axes).
    """
    anchors = {a.name: a for a in system.anchors}
    directions = start.directions.copy()
    env = system.environment
    psi = float(system.ship.heading(0.0))
    c, s = math.cos(psi), math.sin(psi)
    tow = system.ship.tow_point
    tow_r = np.array([c * tow[0] - s * tow[1], s * tow[0] + c * tow[1], tow[2]])
    props = topo.link_props
    for ci, cable in enumerate(system.cables):
        if cable.origin != "tow_point":
            continue
        links = topo.cable_links[ci]
        if cable.body not in anchors:
            if env.seabed_depth is not None:  # the start stops at the seabed and trails along it, aft in M
                drop = np.cumsum(directions[links, 2] * topo.length[links])
                below = tow[2] + drop - 0.5 * directions[links, 2] * topo.length[links] >= env.seabed_depth
                directions[links[below]] = [-1.0, 0.0, 0.0]
            continue
        length = float(cable.length)
        wet = float(np.mean(props[links, LP_MASS] - env.density * props[links, LP_AREA]) * env.gravity)
        delta = np.asarray(anchors[cable.body].position) - tow_r
        h, x = float(delta[2]), math.hypot(delta[0], delta[1])
        along = delta[:2] / x if x > 0 else np.array([1.0, 0.0])
        mids = topo.link_arc[links] - 0.5 * topo.length[links]  # link mid-points from the tow point
        slopes = None
        if env.seabed is not None and env.seabed.shaped:  # the mean slope from the anchor up to below the tow point
            rise = anchors[cable.body].position[2] - float(env.seabed_z(tow_r[0], tow_r[1]))
            slopes = _sloped_catenary(length, h, x, wet, math.atan2(rise, x), mids)
        if slopes is None:
            slopes = _grounded_catenary(length, h, x, wet, mids)
        for j, sl in zip(links, slopes, strict=True):
            d = np.array([*(along * math.cos(sl)), math.sin(sl)])
            directions[j] = [c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2]]  # R -> M
    return replace(start, directions=directions)


def _grounded_catenary(length: float, h: float, x: float, wet: float, mids: np.ndarray) -> np.ndarray:
    """Angles below the horizontal (rad) at arc lengths ``mids`` from the top of a line of ``length``
    m whose top is h m above and x m across from its anchor: the grounded catenary of wet weight
    ``wet`` N/m where one fits, else a straight slope and a straight grounded part (or one straight
    line where the line is too short to touch down)."""
    import scipy.optimize  # (0.4 s of imports: only for anchored lines)

    if wet > 0 and 0 < h < length and length - h < x:  # (a line no longer than h: a_max = 0, no catenary)
        a_max = 0.5 * (length**2 / h - h)  # a = H / w where the suspended length is the whole line

        def reach(a: float) -> float:
            ls = math.sqrt(h * (h + 2 * a))
            return length - ls + a * math.asinh(ls / a) - x

        if reach(a_max) > 0:
            a = scipy.optimize.brentq(reach, 1e-9 * a_max, a_max, xtol=1e-12 * a_max)
            suspended = math.sqrt(h * (h + 2 * a)) - mids
            return np.where(suspended > 0, np.arctan(np.maximum(suspended, 0.0) / a), 0.0)
    slack = length - math.hypot(h, x)
    if slack <= 0 or length <= x:
        return np.full(mids.shape, math.atan2(h, x))
    foot = min(x, max(0.0, (h * h - (length - x) ** 2) / (2 * (length - x))))  # hypot(h, foot) + x - foot = length
    return np.where(mids < math.hypot(h, foot), math.atan2(h, foot), 0.0)


def _sloped_catenary(length: float, h: float, x: float, wet: float, tilt: float, mids: np.ndarray) -> np.ndarray | None:
    """Angles below the horizontal (rad) at arc lengths ``mids`` from the top of a line of ``length`` m
    whose top is h m above and x m across from its anchor on a seabed rising at ``tilt`` rad towards
    the top: the grounded part straight up the slope, then the catenary of a = H / w leaving it
    tangentially (its slope tan(tilt) + (Ls - s) / a at arc length s from the top, Ls suspended);
    None where no such shape fits (or for no tilt)."""
    import scipy.optimize  # (0.4 s of imports: only for anchored lines)

    if wet <= 0 or h <= 0 or tilt == 0.0:
        return None
    tb, sb, cb = math.tan(tilt), math.sin(tilt), math.cos(tilt)

    def rise(a: float, ls: float) -> float:
        return a * (math.hypot(1.0, tb + ls / a) - math.hypot(1.0, tb)) + (length - ls) * sb - h

    def suspended(a: float) -> float:
        return scipy.optimize.brentq(lambda ls: rise(a, ls), 0.0, length, xtol=1e-12 * length)

    def miss(a: float) -> float:
        ls = suspended(a)
        return a * (math.asinh(tb + ls / a) - math.asinh(tb)) + (length - ls) * cb - x

    lo, hi = 1e-6 * length, 1e3 * length
    if rise(lo, 0.0) >= 0 or rise(lo, length) <= 0:
        return None
    try:  # a_max: the whole line suspended; below it a grounded part
        if rise(hi, length) < 0:
            hi = scipy.optimize.brentq(lambda a: rise(a, length), lo, hi, xtol=1e-12 * length) * (1 - 1e-9)
        if miss(lo) * miss(hi) > 0:
            return None
        a = scipy.optimize.brentq(miss, lo, hi, xtol=1e-12 * length)
    except ValueError:
        return None
    ls = suspended(a)
    return np.where(mids < ls, np.arctan(tb + np.maximum(ls - mids, 0.0) / a), tilt)


class Equilibrium(NamedTuple):
    """A solved equilibrium as arrays (what :func:`steady_state` builds its dataset from; sweeps of
    many steady states use it directly).

    topology; layout: the state layout; state: the state vector in R; outputs: the sampled outputs at
    it (tocabs.core.rhs.Outputs, one row); heading psi, rad; speed, m/s; sweeps and Newton iterations
    used; residual: largest remaining minimal acceleration, 1/s^2; wall_time, s.
    """

    topology: Topology
    layout: StateLayout
    state: np.ndarray
    outputs: Outputs
    heading: float
    speed: float
    sweeps: int
    iterations: int
    residual: float
    wall_time: float


def steady_state(
    system: System,
    *,
    guess: InitialState | None = None,
    tolerance: float = 1e-10,
    max_iterations: int = 30,
) -> SteadyState:
    """The equilibrium of ``system`` in the mean ship frame moving at its t = 0 speed and heading.

    guess: link directions (and rigid-body attitudes) to start the sweeps from (default: links 45 deg
    down and aft, bodies aligned with M); rates in it are ignored. tolerance: Newton stops when no
    coordinate moves by more than this (rad). Raises :class:`SteadyStateError` when no equilibrium
    is found within ``max_iterations`` Newton iterations, or when the only one found needs a link in
    compression (a cable cannot push: there is no steady state with the cable taut).
    """
    check_system("steady_state", system)
    check_instance("steady_state", "guess", guess, InitialState, "a tocabs.InitialState")
    check_number("steady_state", "tolerance", tolerance, "rad", positive=True)
    check_count("steady_state", "max_iterations", max_iterations, 1)
    check_model_memory(system, waves=False)
    return solve_steady(prepare(system, steady=True), guess=guess, tolerance=tolerance, max_iterations=max_iterations)


def solve_steady(
    pr: Prepared, *, guess: InitialState | None = None, tolerance: float = 1e-10, max_iterations: int = 30
) -> SteadyState:
    """:func:`steady_state` of a problem prepared in the steady frame (``prepare(system, steady=True)``)."""
    eq = equilibrium(pr, guess=guess, tolerance=tolerance, max_iterations=max_iterations)
    stats = {
        "analysis": "steady_state",
        "sweeps": eq.sweeps,
        "newton_iterations": eq.iterations,
        "max_residual": eq.residual,
        "wall_time": eq.wall_time,
    }
    status = str(Status.completed())
    ds = make_dataset(pr.system, Layout.of(eq.topology), Samples.single(0.0, eq.outputs), status, stats)
    warn_above_surface(pr.system, ds)
    initial = InitialState.from_state_vector(eq.state, eq.layout, eq.heading, 0.0)
    return SteadyState(
        ds, initial, eq.state.copy(), eq.heading, eq.speed, eq.sweeps, eq.iterations, eq.residual, eq.topology
    )


def solve_equilibrium(
    system: System, *, guess: InitialState | None = None, tolerance: float = 1e-10, max_iterations: int = 30
) -> Equilibrium:
    """The equilibrium of :func:`steady_state` as arrays, without its dataset; same arguments and errors."""
    return equilibrium(prepare(system, steady=True), guess=guess, tolerance=tolerance, max_iterations=max_iterations)


def equilibrium(
    pr: Prepared, *, guess: InitialState | None = None, tolerance: float = 1e-10, max_iterations: int = 30
) -> Equilibrium:
    """:func:`solve_equilibrium` of a problem prepared in the steady frame (``prepare(system, steady=True)``)."""
    if not pr.steady:
        raise ValueError("the equilibrium needs a problem prepared with prepare(system, steady=True)")
    wall0 = wallclock.perf_counter()
    system = pr.system
    topo, arrays, lay = pr.topology, pr.arrays, pr.layout
    psi, speed = float(system.ship.heading(0.0)), float(system.ship.speed(0.0))
    n, nr = lay.n_links, lay.n_rigid
    start = guess if guess is not None else anchored_guess(system, topo, default_guess(n, nr))
    floating = floating_bodies(system)  # tocabs.analysis.floating: their sweeps never settle
    if floating and guess is None:
        start = floating_guess(system, topo, start)
    y = start.state_vector(lay, psi, 0.0, topo.length[arrays.pay_idx])
    stages = _stiffening(pr)
    sweeps, turn = 0, math.inf
    if len(stages) == 1 and not floating:  # a sweep's fixed point diverges on a stiff pin or seabed: Newton alone
        sweeps, turn = sweep(0.0, y, stages[0].arrays, pr.drive, pr.work, MAX_SWEEPS, SWEEP_TOLERANCE)
    pb = make_probe(arrays)
    iterations = 0
    sweeps_only = lay.nq > MAX_DENSE_UNKNOWNS and turn <= SWEEP_TOLERANCE  # too large for Newton's dense Jacobian
    for attempt in range(RELAX_TRIES + 1 if floating and guess is None else 1):
        try:
            for stage in [] if sweeps_only else stages:
                done, residual = _newton(y, psi, stage, pb, tolerance, max_iterations)
                iterations += done
            break
        except SteadyStateError:  # floating bodies: relax dynamically, then Newton again
            if attempt == RELAX_TRIES or not floating or guess is not None:
                raise
            start = relax(system, start)
            y = start.state_vector(lay, psi, 0.0, topo.length[arrays.pay_idx])
            stages = stages[-1:]  # the run settled on the seabed and pins as they are: no softening
    f = np.empty(lay.nq + response_layout(n, nr).size)
    respond(0.0, y, tangent_basis(y, lay, psi), np.zeros(2 * lay.nq), arrays, pr.drive, pr.work, pb, f)
    if sweeps_only:
        residual = float(np.max(np.abs(f[: lay.nq]), initial=0.0))
    ten = pb.out.ten[0]
    if ten.min(initial=0.0) < -COMPRESSION_ROUNDOFF * max(np.abs(ten).max(initial=0.0), _weight(system, topo)):
        j = int(np.argmin(ten))
        raise SteadyStateError(
            f"no steady state with a taut cable: the only balance found pushes {_link(topo, j)} with "
            f"{-ten[j]:.4g} N of compression, which a cable cannot carry. " + _causes(system)
        )
    wall = wallclock.perf_counter() - wall0
    return Equilibrium(topo, lay, y, pb.out, psi, speed, sweeps, iterations, residual, wall)


def _stiffening(pr: Prepared) -> list[Prepared]:
    """The problem with its seabed and anchor stiffnesses scaled by STIFFENING, softest first (the
    problem itself last); just the problem when it has neither.

    Newton on the link angles converges from a rough start only while contact and pins are soft:
    with the stiff ones the first steps lift the grounded part off or drive it in, and the contact
    set changes every step. Each stage starts from the one before, where the contact set has settled.
    """
    a = pr.arrays
    if a.seabed[SB_ON] == 0.0 and a.anchor.shape[0] == 0:
        return [pr]
    stages = []
    for scale in STIFFENING[:-1]:
        sb_link = a.sb_link.copy()
        sb_link[:, SBL_K] *= scale
        anchor = a.anchor.copy()
        anchor[:, ANC_K] *= scale
        sb_body = a.sb_body.copy()
        sb_body[:, SBB_K] *= scale
        sb_rigid = a.sb_rigid.copy()
        sb_rigid[:, SBR_K] *= scale
        for value in (sb_link, anchor, sb_body, sb_rigid):
            value.flags.writeable = False  # read-only like the model's own arrays (the same compiled types)
        stages.append(
            replace(pr, arrays=a._replace(sb_link=sb_link, anchor=anchor, sb_body=sb_body, sb_rigid=sb_rigid))
        )
    return [*stages, pr]


def _newton(
    y: np.ndarray, psi: float, pr: Prepared, pb: Probe, tolerance: float, max_iterations: int
) -> tuple[int, float]:
    """:func:`_newton_steps`, its arithmetic failures (a division by zero in the kernels, a factorisation
    of non-finite numbers) reported as a SteadyStateError."""
    try:
        return _newton_steps(y, psi, pr, pb, tolerance, max_iterations)
    except (ZeroDivisionError, FloatingPointError, np.linalg.LinAlgError) as error:
        raise SteadyStateError(
            f"the balance cannot be computed ({type(error).__name__}: {error}): the loads or masses are out of "
            "range (check extreme masses, lengths, diameters and coefficients)"
        ) from None


def _newton_steps(
    y: np.ndarray, psi: float, pr: Prepared, pb: Probe, tolerance: float, max_iterations: int
) -> tuple[int, float]:
    """Newton iterations on the minimal coordinates, y updated in place; (iterations, max residual).

    The Jacobian is kept while the steps shrink at least tenfold per iteration (chord steps), and
    recomputed at the current state otherwise.
    """
    arrays, drive, work, lay = pr.arrays, pr.drive, pr.work, pr.layout
    n, nq = lay.n_links, lay.nq
    z = np.zeros(2 * nq)
    f = np.empty(nq)
    trial = np.empty(nq)
    check_dense_jacobian(nq, n)
    jac = np.empty((nq, nq))
    steps = np.full(nq, FD_STEP)
    wrap = np.zeros(nq, dtype=np.bool_)
    ynew = np.empty_like(y)
    solve = None
    previous = math.inf
    for it in range(1, max_iterations + 1):
        raise_if_interrupted()
        basis = tangent_basis(y, lay, psi)
        z[:] = 0.0
        respond(0.0, y, basis, z, arrays, drive, work, pb, f)
        if solve is None:
            jacobian(0.0, y, basis, arrays, drive, work, pb, steps, False, wrap, f, jac)
            solve = _factor(jac)
        dz = solve(-f)
        biggest = np.max(np.abs(dz), initial=0.0)
        if biggest > MAX_STEP:
            dz *= MAX_STEP / biggest
            biggest = MAX_STEP
        norm0 = np.linalg.norm(f)
        lam = 1.0
        while True:  # backtracking: accept the first step that lowers the residual
            z[:nq] = lam * dz
            respond(0.0, y, basis, z, arrays, drive, work, pb, trial)
            if np.linalg.norm(trial) < norm0 or lam * biggest < tolerance or lam < 1.0 / 64:
                break
            lam *= 0.5
        embed(y, basis, z, lay, ynew)
        y[:] = ynew
        moved = lam * biggest
        if moved < tolerance:
            return it, float(np.max(np.abs(trial), initial=0.0))
        if moved > 0.1 * previous or lam < 1.0:
            solve = None
        previous = moved
    z[:] = 0.0
    respond(0.0, y, tangent_basis(y, lay, psi), z, arrays, drive, work, pb, f)
    raise SteadyStateError(_failure_message(f, n, max_iterations, pr.system, pr.topology))


def _factor(jac: np.ndarray):
    """Solver of jac x = b: LU, or least squares (minimum norm) where jac is (nearly) singular."""
    with warnings.catch_warnings():  # a singular jac is expected (free directions) and handled below
        warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)
        lu, piv = scipy.linalg.lu_factor(jac, check_finite=False)
    d = np.abs(np.diag(lu))
    if d.size and np.all(np.isfinite(d)) and d.min() > 1e-11 * d.max():
        return lambda b: scipy.linalg.lu_solve((lu, piv), b, check_finite=False)
    pinv = np.linalg.pinv(jac, rcond=1e-10)
    return lambda b: pinv @ b


def _failure_message(f: np.ndarray, n: int, iterations: int, system: System, topo: Topology) -> str:
    """Where the balance fails most (f: minimal accelerations) and what may cause it."""
    k = int(np.argmax(np.abs(f)))
    if k < 2 * n:
        where = _link(topo, k // 2)
    else:
        rigid = [b.name for b in system.bodies if isinstance(b, RigidBody)]
        where = f"rigid body {rigid[(k - 2 * n) // 3]!r} (moment balance)"
    return (
        f"no steady state found after {iterations} Newton iterations: the largest residual acceleration, "
        f"{abs(f[k]):.3g} 1/s^2, is at {where}. " + _causes(system)
    )


def _link(topo: Topology, j: int) -> str:
    return f"link {j} (cable {topo.cable_names[topo.link_cable[j]]!r}, {topo.link_arc[j]:.4g} m from its start)"


def _weight(system: System, topo: Topology) -> float:
    """The system's weight in air (cable and bodies), N: the scale below which a tension is round-off."""
    cable = float(np.sum(topo.link_props[:, LP_MASS] * topo.length))
    return system.environment.gravity * (cable + sum(b.mass for b in system.bodies))


def _causes(system: System) -> str:
    """What commonly leaves a system without a steady state, naming the bodies concerned."""
    env = system.environment
    hints = []
    if env.free_surface is not None:
        buoyant = [b for b in system.bodies if env.density * b.volume > b.mass]
        hulled = [b for b in buoyant if isinstance(b, RigidBody) and b.hull_diameter > 0.0]
        hulls = [b.name for b in hulled if floats(system, b)]
        unstarted = [b.name for b in hulled if b.name not in hulls]
        points = [b.name for b in buoyant if b not in hulled and getattr(b, "shape", None) is None]
        if points:  # no shape and no hull: they change medium at once (docs/floating.md)
            hints.append(
                f"a body buoyant in water but heavy in air with no shape or hull ({', '.join(map(repr, points))}) "
                f"at the free surface z = {env.free_surface:g} m rises while submerged and falls once out: it "
                "settles nowhere (give it a shape or a hull diameter to float it)"
            )
        if hulls:
            hints.append(
                f"a floating rigid body ({', '.join(map(repr, hulls))}): the steady solver starts it at its draft "
                "with its centre of buoyancy above its mass centre (docs/floating.md); one that floats in another "
                "attitude needs a guess with that attitude, or a dynamic run settles it"
            )
        if unstarted:
            hints.append(
                f"a buoyant rigid body with a hull ({', '.join(map(repr, unstarted))}) that the steady solver does "
                "not start at its draft (only a body on a cable from the tow point that reaches the surface; "
                "docs/floating.md): give a guess near its floating attitude, or a dynamic run settles it"
            )
    hints += [
        "a rigid body whose moments cannot balance at any attitude (e.g. stalled or over-deflected surfaces)",
        "no net load to set a direction (neutrally buoyant cable and bodies in still fluid)",
    ]
    return (
        "Possible causes: " + "; ".join(hints) + '. A dynamic run (tocabs.simulate, start "straight") shows what '
        "the system does instead."
    )
