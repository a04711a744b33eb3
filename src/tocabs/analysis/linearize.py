"""Linear model about the steady state: state space (A, B, C, D), modes, frequency responses.

States (minimal coordinates, :mod:`tocabs.core.equilibrium`): per link two angles a1, a2 (rad) of its
direction along the tangent basis of :func:`tocabs.analysis.steady.tangent_basis`, per rigid body a
rotation vector rx, ry, rz (rad, body axes), then all their rates (rad/s), then seven frame states:
the tow-point displacement tow_x, tow_y, tow_z (m, axes of M) and its rates (m/s), and the ship
speed change ``speed`` (m/s). The constraint directions (along each link, quaternion norm) do not
appear.

Inputs are acceleration-consistent: the tow-point motion acts on the cable through its depth
(current, free surface), velocity (drag) and acceleration (inertia, the tension solve), so the
tow-point displacements enter as states driven by their second derivatives, and the speed change
as a state driven by its first derivative. Column k of B and D multiplies the
``input_derivative[k]``-th time derivative of input k: tow_x, tow_y, tow_z (2: m/s^2), speed (1:
m/s^2), each lifting surface ``body.surface`` (0: its commanded deflection, rad, added to the
scheduled one). :meth:`LinearModel.frequency_response` takes care of this and returns the response
per unit amplitude of the input itself (m, m/s, rad).

Outputs (SI, angles in rad): tow_tension (N, magnitude of the force on the tow point), tow_force.x/y/z
(N, in M), per body ``name.x``, ``name.y``, ``name.depth`` (m, mass centre in M) and for rigid bodies
``name.yaw``, ``name.pitch``, ``name.roll`` (rad, z-y-x relative to M), ``link_tension.j`` (N) and
``node_position.k.x/y/z`` (m, in M).

A, B, C, D are central finite differences (step ``step``) of the compiled right-hand side and output
sampling; the kinematic rows (a' = rate, tow-point integrators) are exact. Quadratic drag in still
fluid has no linear part, so such a model has no linear damping there.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import scipy.linalg
import xarray as xr

from tocabs.analysis.arguments import check_count, check_instance, check_number, check_system
from tocabs.analysis.modal import TowResponse
from tocabs.analysis.resources import check_linear_memory, check_model_memory
from tocabs.analysis.steady import SteadyState, solve_steady, tangent_basis
from tocabs.core.equilibrium import jacobian, make_probe, respond
from tocabs.core.layout import (
    BODY_COORDS,
    CMD_FROM,
    CMD_TO,
    LINK_COORDS,
    RB_ATTACH,
    RB_OUT,
    RB_OUT_EULER,
    RB_OUT_POS,
    SPEED_RATE,
    SPEED_VALUE,
    TOW_ACC,
    TOW_POS,
    TOW_VEL,
    response_layout,
)
from tocabs.core.prepared import prepare
from tocabs.model import RigidBody, System
from tocabs.model.ship import AXES

FRAME_STATES = ("tow_x", "tow_y", "tow_z", "tow_x_rate", "tow_y_rate", "tow_z_rate", "speed")
CLUSTER = 1e-6  # relative distance of eigenvalues treated as one (degenerate) eigenvalue
REAL_MODE = 1e-6  # relative size of an imaginary part below which a cluster's shapes are taken real
DEGENERATE = 1e-20  # relative Gram eigenvalue below which a cluster's shapes are taken as (nearly) parallel


@dataclass(frozen=True)
class LinearModel:
    """x' = A x + B v, y = C x + D v about a steady state (module docstring for x, v and y).

    A (nx, nx), B (nx, ni), C (no, nx), D (no, ni); nx = 2 nq + 7 with nq = 2N + 3R minimal
    coordinates. mass_matrix (nq, nq): kinetic-energy matrix in the minimal coordinates (node masses
    with point-body and cable added mass, rigid bodies with their added mass). node_jacobian (N + 1, 3, nq):
    node displacement in M per unit minimal coordinate. operating_point (no,): the outputs at the
    steady state.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    input_derivative: tuple[int, ...]
    input_units: tuple[str, ...]
    output_names: tuple[str, ...]
    output_units: tuple[str, ...]
    mass_matrix: np.ndarray
    node_jacobian: np.ndarray
    operating_point: np.ndarray
    steady: SteadyState = field(repr=False)

    @property
    def n_coordinates(self) -> int:
        """nq: minimal coordinates (2 per link, 3 per rigid body)."""
        return self.mass_matrix.shape[0]

    @cached_property
    def tow_response(self) -> TowResponse:
        """The cable block's eigen-decomposition for tow-point inputs (tocabs.analysis.modal), made once per
        model: tocabs.spectral_response reuses it for every sea state."""
        return TowResponse(self.A, self.B, self.C, self.D, 2 * self.n_coordinates)

    def modes(self, count: int | None = None) -> xr.Dataset:
        """Eigen-modes of the cable and bodies (the frame states' zero eigenvalues left out).

        One entry per complex-conjugate pair (and per real eigenvalue, as MATLAB's ``damp``), in
        ascending natural frequency; ``count`` (an integer >= 1, or None: all) keeps the lowest ones.
        Variables: eigenvalue (mode) 1/s; natural_frequency |lambda| rad/s; damping_ratio
        -Re(lambda)/|lambda|; shape (mode, coordinate) complex shape in the minimal coordinates;
        node_shape (mode, node, axis) the node displacements in M; modal_mass (mode) shape^H M shape,
        kg m^2 per unit shape. Shapes are scaled so their largest node displacement is 1 and real
        positive; they are orthogonal in the mass matrix (for coinciding eigenvalues, made so; real
        where the modes are undamped).
        """
        if count is not None:
            check_count("LinearModel.modes", "count", count, 1)
        nq = self.n_coordinates
        lam, vec = scipy.linalg.eig(self.A[: 2 * nq, : 2 * nq])
        keep = np.flatnonzero(lam.imag >= 0.0)
        order = keep[np.lexsort((lam[keep].imag, np.abs(lam[keep])))]
        if count is not None:
            order = order[:count]
        lam = lam[order]
        shapes = _orthogonal_shapes(vec[:nq, order], lam, self.mass_matrix)
        nodes = np.einsum("kaq,qm->mka", self.node_jacobian, shapes)
        big = np.abs(nodes.reshape(len(lam), -1))
        scale = big.max(axis=1, initial=0.0)
        by_nodes = scale > 1e-9 * np.abs(shapes).max(axis=0, initial=0.0)
        ref = np.where(
            by_nodes,
            nodes.reshape(len(lam), -1)[np.arange(len(lam)), np.argmax(big, axis=1)],
            shapes[np.argmax(np.abs(shapes), axis=0), np.arange(len(lam))],
        )
        ref = np.where(ref == 0, 1.0, ref)
        shapes = shapes / ref
        nodes = nodes / ref[:, None, None]
        mag = np.abs(lam)
        with np.errstate(invalid="ignore", divide="ignore"):
            zeta = np.where(mag > 0, -lam.real / mag, np.nan)
        modal_mass = np.einsum("qm,qp,pm->m", shapes.conj(), self.mass_matrix, shapes).real
        names = self.state_names[:nq]
        return xr.Dataset(
            {
                "eigenvalue": ("mode", lam, {"units": "1/s", "long_name": "eigenvalue of A"}),
                "natural_frequency": ("mode", mag, {"units": "rad/s", "long_name": "undamped natural frequency"}),
                "damping_ratio": ("mode", zeta, {"units": "1", "long_name": "damping ratio -Re/|eigenvalue|"}),
                "shape": (("mode", "coordinate"), shapes.T, {"long_name": "mode shape, minimal coordinates"}),
                "node_shape": (("mode", "node", "axis"), nodes, {"long_name": "node displacement in M"}),
                "modal_mass": ("mode", modal_mass, {"long_name": "shape^H M shape (M: mass_matrix)"}),
            },
            coords={
                "mode": np.arange(len(lam)),
                "coordinate": list(names),
                "node": np.arange(self.node_jacobian.shape[0]),
                "axis": list(AXES),
            },
        )

    def frequency_response(
        self,
        inputs: str | Sequence[str] | None = None,
        outputs: str | Sequence[str] | None = None,
        frequencies: Sequence[float] | np.ndarray = (1.0,),
    ) -> xr.DataArray:
        """Complex response (frequency, output, input) per unit amplitude of each input.

        For an input v(t) = Re(V exp(i w t)) the output's steady oscillation is Re(H V exp(i w t)).
        Inputs are the tow-point displacements (m), the speed change (m/s) and surface deflections
        (rad), whatever derivative B multiplies; frequencies w in rad/s (0 gives the static gain).
        None selects every input or output.
        """
        ins = _indices("input", inputs, self.input_names)
        outs = _indices("output", outputs, self.output_names)
        omega = np.atleast_1d(np.asarray(frequencies, dtype=np.float64))
        nx = 2 * self.n_coordinates
        # (s I - A) x = f at every frequency, on the Hessenberg form A = Q H Q^T (one O(nx^3) reduction,
        # then an O(nx^2) banded solve per frequency)
        hess, q = scipy.linalg.hessenberg(self.A[:nx, :nx], calc_q=True)
        rows, cols = np.nonzero(np.triu(np.ones((nx, nx), dtype=bool), -1))
        band = np.zeros((nx + 1, nx))
        band[nx - 1 + rows - cols, cols] = hess[rows, cols]  # LAPACK band storage, 1 sub-, nx - 1 superdiagonals
        f_ext, f_in = q.T @ self.A[:nx, nx:], q.T @ self.B[:nx]
        c_c, c_e, d = self.C[outs, :nx] @ q, self.C[outs, nx:], self.D[outs]
        order = np.asarray(self.input_derivative)[ins]
        out = np.empty((len(omega), len(outs), len(ins)), dtype=np.complex128)
        for f, w in enumerate(omega):
            s = 1j * w
            ext = np.zeros((len(FRAME_STATES), len(ins)), dtype=np.complex128)
            drive = np.zeros((self.B.shape[1], len(ins)), dtype=np.complex128)
            for c, k in enumerate(ins):
                if k < 3:  # tow-point displacement: the state and its rate follow the input
                    ext[k, c], ext[3 + k, c] = 1.0, s
                elif k == 3:
                    ext[6, c] = 1.0
                drive[k, c] = s ** order[c]
            shifted = -band.astype(np.complex128)
            shifted[nx - 1] += s
            x = scipy.linalg.solve_banded((1, nx - 1), shifted, f_ext @ ext + f_in @ drive, check_finite=False)
            out[f] = c_c @ x + c_e @ ext + d @ drive
        return xr.DataArray(
            out,
            dims=("frequency", "output", "input"),
            coords={
                "frequency": ("frequency", omega, {"units": "rad/s"}),
                "output": [self.output_names[k] for k in outs],
                "input": [self.input_names[k] for k in ins],
                "output_units": ("output", [self.output_units[k] for k in outs]),
                "input_units": ("input", [self.input_units[k] for k in ins]),
            },
            name="frequency_response",
            attrs={"long_name": "output amplitude per unit input amplitude (complex)"},
        )

    def to_control(self):
        """The model as a python-control ``StateSpace`` (inputs named after the derivative B takes).

        python-control reserves "." in signal names for subsystems, so each "." of an input or output
        name becomes "_" (``fish.depth`` -> ``fish_depth``, ``fish.wing`` -> ``fish_wing``).
        """
        try:
            import control
        except ImportError:
            raise ImportError("to_control() needs python-control: pip install control") from None
        suffix = {0: "", 1: "_dot", 2: "_ddot"}
        names = zip(self.input_names, self.input_derivative, strict=True)
        inputs = [f"{n}{suffix[k]}".replace(".", "_") for n, k in names]
        return control.ss(
            self.A,
            self.B,
            self.C,
            self.D,
            inputs=inputs,
            outputs=[n.replace(".", "_") for n in self.output_names],
            states=list(self.state_names),
        )


def linearize(system: System, *, steady: SteadyState | None = None, step: float = 1e-6) -> LinearModel:
    """The linear model of ``system`` about its steady state (computed unless ``steady`` is given).

    step: finite-difference step in every coordinate and input (rad, rad/s, m, m/s, m/s^2).
    """
    check_system("linearize", system)
    check_instance("linearize", "steady", steady, SteadyState, "a tocabs.SteadyState (tocabs.steady_state(system))")
    check_number("linearize", "step", step, "", positive=True)
    check_model_memory(system, waves=False)
    pr = prepare(system, steady=True)
    check_linear_memory(system, pr.layout.nq + response_layout(pr.layout.n_links, pr.layout.n_rigid).size,
                        2 * pr.layout.nq)  # fmt: skip
    st = steady if steady is not None else solve_steady(pr)
    topo, arrays, drive, work, lay = pr.topology, pr.arrays, pr.drive, pr.work, pr.layout
    psi = float(system.ship.heading(0.0))
    n, nr, ns = lay.n_links, lay.n_rigid, pr.n_surfaces
    y0 = np.asarray(st.state, dtype=np.float64)
    if st.topology.n_links != n or st.topology.n_rigid != nr or abs(st.heading - psi) > 1e-12:
        raise ValueError(
            f"linearize(): steady: got a steady state of {st.topology.n_links} links at heading {st.heading:g} rad, "
            f"expected the steady state of this system ({n} links, heading {psi:g} rad)"
        )
    nq = lay.nq
    basis = tangent_basis(y0, lay, psi)
    pb = make_probe(arrays)
    rl = response_layout(n, nr)
    nf = nq + rl.size
    wrap = np.zeros(nf, dtype=np.bool_)
    for r in range(nr):
        k = nq + rl.body + RB_OUT * r + RB_OUT_EULER
        wrap[k : k + 3] = True
    zero = np.zeros(2 * nq)
    f0 = np.empty(nf)
    respond(0.0, y0, basis, zero, arrays, drive, work, pb, f0)
    mass, rot, body_minv = work.mass.copy(), work.rb_rot.copy(), work.rb_mi.copy()
    madd = work.madd.copy() if arrays.am_node.shape[0] > 0 else None
    jac = np.empty((nf, 2 * nq))
    jacobian(0.0, y0, basis, arrays, drive, work, pb, np.full(2 * nq, step), True, wrap, f0, jac)

    def probe(arr: np.ndarray, idx: tuple[int, ...]) -> np.ndarray:
        """Central difference of the response to moving the drive entries arr[idx] (all together) by h."""
        fp, fm = np.empty(nf), np.empty(nf)
        for h, f in ((step, fp), (-step, fm)):
            arr[idx] = h
            respond(0.0, y0, basis, zero, arrays, drive, work, pb, f)
        arr[idx] = 0.0
        df = fp - fm
        df[wrap] = (df[wrap] + math.pi) % (2 * math.pi) - math.pi
        return df / (2 * step)

    # frame states: extra tow-point displacement and velocity in M, extra ship speed; inputs: extra
    # tow-point acceleration, speed rate, commanded surface deflections (both ends of the actuator
    # ramp move together: a constant offset)
    tow, speed, cmd = drive.tow, drive.speed, drive.srf_cmd
    ext = np.stack(
        [probe(tow, (TOW_POS + i,)) for i in range(3)]
        + [probe(tow, (TOW_VEL + i,)) for i in range(3)]
        + [probe(speed, (SPEED_VALUE,))],
        axis=1,
    )
    inp = np.stack(
        [probe(tow, (TOW_ACC + i,)) for i in range(3)]
        + [probe(speed, (SPEED_RATE,))]
        + [probe(cmd, (k, [CMD_FROM, CMD_TO])) for k in range(ns)],
        axis=1,
    )
    nx = 2 * nq + len(FRAME_STATES)
    a = np.zeros((nx, nx))
    a[:nq, nq : 2 * nq] = np.eye(nq)
    a[nq : 2 * nq, : 2 * nq] = jac[:nq]
    a[nq : 2 * nq, 2 * nq :] = ext[:nq]
    for i in range(3):
        a[2 * nq + i, 2 * nq + 3 + i] = 1.0
    b = np.zeros((nx, 4 + ns))
    b[nq : 2 * nq] = inp[:nq]
    for i in range(3):
        b[2 * nq + 3 + i, i] = 1.0
    b[2 * nq + 6, 3] = 1.0
    rows, out_names, out_units = _output_rows(system, topo, nq, rl)
    c = np.hstack([jac[rows], ext[rows]])
    d = inp[rows]
    node_jac = _node_jacobian(topo, basis, psi)
    m_q = _mass_matrix(arrays, topo, node_jac, psi, mass, rot, body_minv)
    if madd is not None:
        m_q += _added_mass_matrix(node_jac, psi, madd)
    surfaces = [f"{bd.name}.{sf.name}" for bd in system.bodies if isinstance(bd, RigidBody) for sf in bd.surfaces]
    coords = [f"link{j}.a{k}" for j in range(n) for k in (1, 2)]
    rigid = [bd.name for bd in system.bodies if isinstance(bd, RigidBody)]
    coords += [f"{name}.r{ax}" for name in rigid for ax in AXES]
    return LinearModel(
        A=a,
        B=b,
        C=c,
        D=d,
        state_names=(*coords, *(f"{s}_rate" for s in coords), *FRAME_STATES),
        input_names=("tow_x", "tow_y", "tow_z", "speed", *surfaces),
        input_derivative=(2, 2, 2, 1, *([0] * ns)),
        input_units=("m", "m", "m", "m/s", *(["rad"] * ns)),
        output_names=out_names,
        output_units=out_units,
        mass_matrix=m_q,
        node_jacobian=node_jac,
        operating_point=f0[rows],
        steady=st,
    )


def _output_rows(system: System, topo, nq: int, rl) -> tuple[np.ndarray, tuple[str, ...], tuple[str, ...]]:
    """Rows of the response vector (:func:`tocabs.core.equilibrium.respond`, offsets rl) for each named output."""
    n = topo.n_links
    pos0 = nq + rl.position
    body0 = nq + rl.body
    tow0 = nq + rl.tow_force
    rows = [nq + rl.tow_tension, tow0, tow0 + 1, tow0 + 2]
    names = ["tow_tension", "tow_force.x", "tow_force.y", "tow_force.z"]
    units = ["N"] * 4
    for b, body in enumerate(system.bodies):
        r = int(topo.body_rigid[b])
        if r >= 0:
            rows += [body0 + RB_OUT * r + RB_OUT_POS + k for k in range(3)]
            rows += [body0 + RB_OUT * r + RB_OUT_EULER + k for k in range(3)]
            names += [f"{body.name}.{q}" for q in ("x", "y", "depth", "yaw", "pitch", "roll")]
            units += ["m"] * 3 + ["rad"] * 3
        else:
            rows += [pos0 + 3 * int(topo.body_node[b]) + k for k in range(3)]
            names += [f"{body.name}.{q}" for q in ("x", "y", "depth")]
            units += ["m"] * 3
    rows += [nq + rl.tension + j for j in range(n)]
    names += [f"link_tension.{j}" for j in range(n)]
    units += ["N"] * n
    rows += [pos0 + k for k in range(3 * (n + 1))]
    names += [f"node_position.{k}.{ax}" for k in range(n + 1) for ax in AXES]
    units += ["m"] * (3 * (n + 1))
    return np.asarray(rows), tuple(names), tuple(units)


def _node_jacobian(topo, basis: np.ndarray, psi: float) -> np.ndarray:
    """Node displacements in M per unit minimal coordinate, (N + 1, 3, nq)."""
    n, nr = topo.n_links, topo.n_rigid
    c, s = math.cos(psi), math.sin(psi)
    to_m = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
    jac = np.zeros((n + 1, 3, LINK_COORDS * n + BODY_COORDS * nr))
    for j in range(n):
        jac[j + 1] = jac[topo.up[j]]
        k = LINK_COORDS * j
        jac[j + 1, :, k : k + LINK_COORDS] += topo.length[j] * (to_m @ basis[j].T)
    return jac


def _mass_matrix(arrays, topo, node_jac: np.ndarray, psi: float, mass, rot, body_minv) -> np.ndarray:
    """Kinetic-energy matrix (nq, nq) of the minimal coordinates: sum of m_b J_b^T J_b over nodes,
    plus nu^T M6 nu of each rigid body, nu = (mass-centre velocity, angular velocity) in body axes."""
    n = topo.n_links
    m_q = np.einsum("b,bip,biq->pq", mass[1:], node_jac[1:], node_jac[1:])
    c, s = math.cos(psi), math.sin(psi)
    to_r = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    for r in range(topo.n_rigid):
        ax, ay, az = arrays.rb_vec[r, RB_ATTACH]
        jv = np.zeros((6, m_q.shape[0]))
        jv[:3] = rot[r].T @ to_r @ node_jac[topo.rb_node[r]]
        k = LINK_COORDS * n + BODY_COORDS * r
        jv[:3, k : k + 3] += np.array([[0.0, -az, ay], [az, 0.0, -ax], [-ay, ax, 0.0]])  # r x omega
        jv[3:, k : k + 3] = np.eye(3)
        m6 = np.linalg.inv(body_minv[r])
        m_q += jv.T @ m6 @ jv
    return 0.5 * (m_q + m_q.T)


def _added_mass_matrix(node_jac: np.ndarray, psi: float, madd: np.ndarray) -> np.ndarray:
    """The cable's added mass in the kinetic-energy matrix (nq, nq): sum of J_b^T A_b J_b over the free nodes,
    A_b the node's added-mass tensor (R axes, packed xx yy zz xy xz yz: tocabs.core.added_mass)."""
    c, s = math.cos(psi), math.sin(psi)
    to_r = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    a = madd[1:]
    full = np.stack([a[:, [0, 3, 4]], a[:, [3, 1, 5]], a[:, [4, 5, 2]]], axis=1)  # (N, 3, 3)
    jr = np.einsum("ij,bjq->biq", to_r, node_jac[1:])
    m_q = np.einsum("bip,bik,bkq->pq", jr, full, jr)
    return 0.5 * (m_q + m_q.T)


def _orthogonal_shapes(phi: np.ndarray, lam: np.ndarray, mass: np.ndarray) -> np.ndarray:
    """Mode shapes (nq, k) made orthonormal in ``mass`` within clusters of coinciding eigenvalues.

    A cluster whose shapes span a real space of its own dimension (undamped modes) gets a real basis
    of it (the leading eigenvectors of the Gram matrix of their real and imaginary parts); otherwise
    the shapes are orthonormalised as complex vectors (Cholesky factor of their Gram matrix).
    """
    m_phi = mass @ phi
    out = np.empty_like(phi)
    top = np.abs(lam).max(initial=0.0)
    i = 0
    while i < len(lam):
        j = i + 1
        while j < len(lam) and abs(lam[j] - lam[i]) <= CLUSTER * max(abs(lam[i]), 1e-9 * top):
            j += 1
        k = j - i
        p, mp = phi[:, i:j], m_phi[:, i:j]
        x, mx = np.hstack([p.real, p.imag]), np.hstack([mp.real, mp.imag])
        mu, v = np.linalg.eigh(x.T @ mx)
        mu, v = mu[::-1], v[:, ::-1]
        if mu[k] <= REAL_MODE**2 * mu[0] and mu[k - 1] > DEGENERATE * mu[0]:
            out[:, i:j] = x @ (v[:, :k] / np.sqrt(mu[:k]))
        else:
            gram = p.conj().T @ mp
            try:
                chol = scipy.linalg.cholesky(gram, lower=False)
            except np.linalg.LinAlgError:  # (nearly) parallel shapes, e.g. a defective neutral mode
                out[:, i:j] = p / np.sqrt(np.abs(np.diag(gram)))
            else:
                out[:, i:j] = scipy.linalg.solve_triangular(chol.T, p.T, lower=True).T
        i = j
    return out


def _indices(kind: str, which: str | Sequence[str] | None, names: tuple[str, ...]) -> list[int]:
    if which is None:
        return list(range(len(names)))
    wanted = [which] if isinstance(which, str) else list(which)
    lookup = {nm: k for k, nm in enumerate(names)}
    missing = [w for w in wanted if w not in lookup]
    if missing:
        shown = ", ".join(names[:12]) + (", ..." if len(names) > 12 else "")
        raise ValueError(f"{kind}s: got {missing!r}, expected names of the model's {kind}s: {shown}")
    return [lookup[w] for w in wanted]
