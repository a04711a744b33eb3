"""REFERENCES V4: rigid body with added mass (Kirchhoff's equations), and Lamb's spheroid added mass.

tocabs has no free-floating body: every body hangs from the cable tree. The free-body checks
(conservation of kinetic energy, |P|^2 and P.Pi; the Munk pitch-heave instability) therefore drive
the compiled body kernel directly: :func:`tocabs.core.bodies.body_forces` gives the cable-free
generalized force f0 (body axes, about the mass centre) of a body hanging at its mass centre, and
the test integrates nu' = M^-1 f0, q' = q (0, omega) / 2, x' = R v with scipy. The body is neutrally
buoyant with its centre of buoyancy at the mass centre and has no drag, so f0 holds only the
Kirchhoff (ideal-fluid) terms. Constant thrust goes through the public API: an accelerating tow
point pulls a neutrally buoyant, drag-free body through a light neutrally buoyant link. Body data
follow REMUS 100 (REFERENCES V6).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

import tocabs
from tocabs import Cable, CableType, RigidBody, Schedule, Section, Ship, System
from tocabs.core.bodies import body_forces
from tocabs.core.layout import body_rates, quaternions
from tocabs.core.prepared import prepare
from tocabs.model.rigid import lamb_spheroid_coefficients

RHO = 1025.0
# REMUS 100 (REFERENCES V6)
REMUS_MASS = 30.51
REMUS_INERTIA = (0.177, 3.45, 3.45)
REMUS_LENGTH = 1.33
REMUS_ADDED = {
    "X_udot": -0.93,
    "Y_vdot": -35.5,
    "Z_wdot": -35.5,
    "M_qdot": -4.88,
    "N_rdot": -4.88,
    "Y_rdot": 1.93,
    "Z_qdot": -1.93,
}  # partners N_vdot = +1.93, M_wdot = -1.93 are filled by symmetry
REMUS_DIAGONAL = {"X_udot": -0.93, "Y_vdot": -35.5, "Z_wdot": -35.5, "M_qdot": -4.88, "N_rdot": -4.88}
# V4 has the body's added mass only: the (nearly massless) link takes none (normal_added_mass = 0; with the
# default 1 the link's 8e-4 kg/m of added mass moves the joint force by more than the 1.2e-11 held below)
LINK = CableType("link", diameter=1e-3, mass_per_length=RHO * math.pi * 1e-6 / 4, normal_drag=0.0, tangential_drag=0.0,
                 normal_added_mass=0.0)  # fmt: skip


def remus(added: dict[str, float], **changes) -> RigidBody:
    """REMUS 100 made neutrally buoyant, centre of buoyancy at the mass centre, hanging at its mass centre."""
    data = dict(
        name="remus",
        mass=REMUS_MASS,
        inertia=REMUS_INERTIA,
        length=REMUS_LENGTH,
        volume=REMUS_MASS / RHO,
        added_mass_coefficients=tuple(added.items()),
    )
    data.update(changes)
    return RigidBody(**data)


def general_body() -> RigidBody:
    """A body with a full symmetric positive-definite 6x6 added mass and an inertia dyadic with products."""
    rng = np.random.default_rng(20260101)
    b = rng.normal(size=(6, 6))
    added = b @ b.T + 0.5 * np.eye(6)
    added[:3, :3] *= 10.0
    inertia = np.array([[2.0, 0.3, -0.2], [0.3, 3.0, 0.4], [-0.2, 0.4, 3.5]])
    return RigidBody("general", mass=20.0, inertia=inertia, length=1.5, volume=20.0 / RHO, added_mass=added)


def one_link_system(body: RigidBody, ship: Ship | None = None) -> System:
    cable = Cable("link", (Section("link", 1.0, 1),), body=body.name)
    return System((cable,), (LINK,), (body,), ship=ship or Ship())


def rotation(q: np.ndarray) -> np.ndarray:
    """Rotation matrix body -> R of a unit quaternion (scalar first)."""
    q0, q1, q2, q3 = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (q2 * q2 + q3 * q3), 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)],
            [2 * (q1 * q2 + q0 * q3), 1 - 2 * (q1 * q1 + q3 * q3), 2 * (q2 * q3 - q0 * q1)],
            [2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), 1 - 2 * (q1 * q1 + q2 * q2)],
        ]
    )


class FreeBody:
    """The compiled Kirchhoff terms of one body, as a free body: state (x (3, R), q (4), nu = (v, omega) body axes)."""

    def __init__(self, body: RigidBody) -> None:
        assert body.attachment == (0.0, 0.0, 0.0) and body.centre_of_buoyancy == (0.0, 0.0, 0.0)
        pr = prepare(one_link_system(body))
        self.arrays, self.drive, self.work, self.lay = pr.arrays, pr.drive, pr.work, pr.layout
        self.node = int(pr.topology.rb_node[0])
        self.y = np.zeros(self.lay.size)
        self.y[self.lay.u] = -1.0  # the (unused) link direction
        self.mass_matrix = body.rigid_mass_matrix() + body.added_mass_matrix(RHO)
        self.minv = np.linalg.inv(self.mass_matrix)

    def f0(self, t: float, q: np.ndarray, nu: np.ndarray, x: np.ndarray | None = None) -> np.ndarray:
        wk = self.work
        wk.tp[:] = 0.0
        wk.pos[self.node] = 0.0 if x is None else x
        wk.vel[self.node] = rotation(q) @ nu[:3]  # attachment at the mass centre: node velocity = its velocity
        quaternions(self.y, self.lay)[0] = q
        body_rates(self.y, self.lay)[0] = nu[3:]
        body_forces(t, self.arrays, self.drive, wk, self.y)
        return wk.rb_f0[0].copy()

    def rhs(self, t: float, s: np.ndarray) -> np.ndarray:
        x, q, nu = s[0:3], s[3:7], s[7:13]
        w = nu[3:]
        q0, qv = q[0], q[1:]
        dq = 0.5 * np.concatenate([[-qv @ w], q0 * w + np.cross(qv, w)])
        return np.concatenate([rotation(q) @ nu[:3], dq, self.minv @ self.f0(t, q, nu, x)])

    def invariants(self, s: np.ndarray) -> dict[str, np.ndarray]:
        """Kinetic energy, |P|^2, P.Pi (body axes), and the impulse P and angular impulse about the origin in R."""
        x, q, nu = s[0:3], s[3:7], s[7:13]
        h = self.mass_matrix @ nu
        p, pi = h[:3], h[3:]
        rot = rotation(q)
        p_r = rot @ p
        return {
            "energy": np.array(0.5 * nu @ h),
            "p2": np.array(p @ p),
            "p_pi": np.array(p @ pi),
            "P_R": p_r,
            "Pi_R": rot @ pi + np.cross(x, p_r),
        }


@pytest.mark.parametrize("which", ["remus", "general"])
def test_kirchhoff_invariants_conserved(which):
    """V4: a free body with added mass and no drag conserves kinetic energy, |P|^2 and P.Pi (Kirchhoff's
    integrals); the impulse and angular impulse in R are conserved too. Largest drift measured at rtol 1e-12:
    5.3e-12 (energy of the general body), held to 1.5e-11.
    """
    body = remus(REMUS_ADDED) if which == "remus" else general_body()
    free = FreeBody(body)
    q0 = np.array([0.9, 0.2, -0.3, 0.25])
    s0 = np.concatenate([[0.1, -0.2, 0.3], q0 / np.linalg.norm(q0), [1.5, 0.4, -0.3, 0.8, -0.6, 0.7]])
    sol = solve_ivp(free.rhs, (0.0, 10.0), s0, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=False)
    assert sol.success
    start = free.invariants(s0)
    # the motion is far from trivial: the body tumbles (attitude and body-axes momentum change a lot)
    end_state = sol.y[:, -1]
    assert np.linalg.norm(end_state[7:] - s0[7:]) > 0.1 * np.linalg.norm(s0[7:])
    worst = {}
    for k in range(sol.y.shape[1]):
        inv = free.invariants(sol.y[:, k])
        for name, ref in start.items():
            scale = np.linalg.norm(start["P_R"]) * np.linalg.norm(start["Pi_R"]) if name == "p_pi" else None
            scale = scale or max(np.linalg.norm(ref), 1e-300)
            worst[name] = max(worst.get(name, 0.0), np.linalg.norm(inv[name] - ref) / scale)
    for name, err in worst.items():
        assert err < 1.5e-11, f"{name}: relative drift {err:.3g}"


def test_munk_pitch_heave_instability():
    """V4: at constant surge speed U the pitch-heave motion grows at sigma = U sqrt(m1 (m3 - m1) / (m3 J)),
    m1 = m - X_udot, m3 = m - Z_wdot, J = Iyy - M_qdot (REMUS 100, diagonal added mass).
    """
    free = FreeBody(remus(REMUS_DIAGONAL))
    u = 2.0
    m1, m3 = REMUS_MASS + 0.93, REMUS_MASS + 35.5
    j = REMUS_INERTIA[1] + 4.88
    sigma = u * math.sqrt(m1 * (m3 - m1) / (m3 * j))
    # start on the growing eigenvector: w' = m1 U q / m3 gives w = m1 U q / (m3 sigma)
    q_rate = 1e-9
    nu0 = np.array([u, 0.0, m1 * u * q_rate / (m3 * sigma), 0.0, q_rate, 0.0])
    s0 = np.concatenate([np.zeros(3), [1.0, 0.0, 0.0, 0.0], nu0])
    times = np.linspace(0.0, 3.0, 31)
    sol = solve_ivp(free.rhs, (0.0, 3.0), s0, method="DOP853", rtol=1e-12, atol=1e-20, t_eval=times)
    assert sol.success
    q = sol.y[11]
    w = sol.y[9]
    assert np.all(q > 0)
    rate = np.polyfit(times, np.log(q), 1)[0]
    # measured 1.6e-12 (rate), 1.6e-15 (ratio), 1.3e-12 (surge): held to 5e-12, 1e-14, 4e-12
    assert rate == pytest.approx(sigma, rel=5e-12), f"growth rate {rate:.8f} 1/s vs Munk {sigma:.8f} 1/s"
    # the heave-pitch ratio stays that of the eigenvector, and surge stays U (second order)
    assert np.allclose(w / q, m1 * u / (m3 * sigma), rtol=1e-14, atol=0)
    assert np.allclose(sol.y[7], u, rtol=4e-12, atol=0)
    # and the linearisation of the compiled f0 has eigenvalues +-sigma in the (w, q) plane
    eps = 1e-7
    jac = np.zeros((2, 2))
    for col, idx in enumerate((2, 4)):
        step = np.zeros(6)
        step[idx] = eps
        level = np.array([1.0, 0.0, 0.0, 0.0])
        steady = np.array([u, 0.0, 0.0, 0.0, 0.0, 0.0])
        d = free.minv @ (free.f0(0.0, level, steady + step) - free.f0(0.0, level, steady - step)) / (2 * eps)
        jac[:, col] = d[[2, 4]]
    eig = np.sort(np.linalg.eigvals(jac).real)
    # f0 is bilinear in (u; w, q), so the central difference is exact but for round-off ~1e-16 / eps
    # (measured 1.1e-16): held to 1e-8
    assert eig == pytest.approx([-sigma, sigma], rel=1e-8)


def test_constant_thrust_acceleration():
    """V4: constant thrust F along x from rest gives acceleration F/(m - X_udot).

    The tow point accelerates at a = 0.5 m/s^2 from rest (speed schedule ramp) in water, pulling REMUS
    (neutrally buoyant, no drag, attached at its mass centre) through a 1 m link of 1 mm diameter and
    neutral buoyancy. The cable force on the body is then (m - X_udot) a, the link tension adds the
    link's half mass lumped at the body end, and the force on the tow point the whole link mass.
    """
    a = 0.5
    body = remus(REMUS_ADDED)
    system = one_link_system(body, Ship(speed=Schedule((0.0, 8.0), (0.0, 8.0 * a))))
    result = tocabs.simulate(system, duration=4.0, output_interval=0.25, rtol=1e-10, atol=1e-10, start="straight")
    assert result.ok, result.status
    ds = result.dataset.isel(time=slice(1, None))
    m1 = REMUS_MASS + 0.93
    link_mass = LINK.mass_per_length * 1.0
    thrust = ds.joint_force.sel(body="remus").values
    # measured 4.1e-12 relative in every force (integration at rtol 1e-10): held to 1.2e-11
    assert thrust[:, 0] == pytest.approx(m1 * a, rel=1.2e-11)
    assert np.abs(thrust[:, 1:]).max() < 1e-9 * m1 * a
    assert ds.link_tension.values[:, 0] == pytest.approx((m1 + link_mass / 2) * a, rel=1.2e-11)
    assert ds.tow_tension.values == pytest.approx((m1 + link_mass) * a, rel=1.2e-11)
    # the body's speed through the water grows as (F / (m - X_udot)) t
    u = ds.body_velocity.sel(body="remus").values[:, 0]
    assert u == pytest.approx(thrust[:, 0] / m1 * ds.time.values, rel=1e-9)
    assert np.abs(ds.body_euler.values).max() < 1e-9


def _lamb_integrals(aspect: float) -> tuple[float, float]:
    """Lamb's alpha0, beta0 of a prolate spheroid with semi-axes a = aspect, b = 1 (direct quadrature)."""
    a, b = aspect, 1.0

    def integral(f) -> float:
        return quad(f, 0, np.inf, epsabs=0, epsrel=1e-13)[0]

    alpha0 = a * b * b * integral(lambda s: 1 / ((a * a + s) ** 1.5 * (b * b + s)))
    beta0 = a * b * b * integral(lambda s: 1 / ((a * a + s) ** 0.5 * (b * b + s) ** 2))
    return alpha0, beta0


@pytest.mark.parametrize(
    ("aspect", "expected"), [(2.0, (0.21002, 0.70421, 0.23942)), (10.0, (0.02071, 0.96023, 0.88354))]
)
def test_lamb_spheroid_coefficients(aspect, expected):
    """V4: Lamb's k1, k2, k' of a prolate spheroid (a/b = 2 and 10), and the added-mass matrix built from them."""
    length, diameter = 2.0 * aspect * 0.1, 2.0 * 0.1
    k = lamb_spheroid_coefficients(length, diameter)
    assert k == pytest.approx(expected, abs=1e-5)
    # against the defining integrals: k1 = alpha0/(2 - alpha0), k2 = beta0/(2 - beta0),
    # k' = (b^2 - a^2)^2 (alpha0 - beta0) / ((2 (b^2 - a^2) + (b^2 + a^2)(beta0 - alpha0)) (b^2 + a^2))
    alpha0, beta0 = _lamb_integrals(aspect)
    a2, b2 = aspect**2, 1.0
    kp = (b2 - a2) ** 2 * (alpha0 - beta0) / ((2 * (b2 - a2) + (b2 + a2) * (beta0 - alpha0)) * (b2 + a2))
    assert k == pytest.approx((alpha0 / (2 - alpha0), beta0 / (2 - beta0), kp), rel=1e-10)
    body = RigidBody("spheroid", mass=1.0, inertia=(1.0, 1.0, 1.0), length=length, spheroid_diameter=diameter)
    a, b = length / 2, diameter / 2
    mf = 4 / 3 * math.pi * RHO * a * b * b
    i_f = mf * (a * a + b * b) / 5
    expected_matrix = np.diag([k[0] * mf, k[1] * mf, k[1] * mf, 0.0, k[2] * i_f, k[2] * i_f])
    assert np.allclose(body.added_mass_matrix(RHO), expected_matrix, rtol=1e-12, atol=0)
    # SNAME signs: X_udot = -k1 m_f etc. are the negatives of the added-mass matrix entries
    sname = RigidBody(
        "sname",
        mass=1.0,
        inertia=(1.0, 1.0, 1.0),
        length=length,
        added_mass_coefficients=(("X_udot", -k[0] * mf), ("Z_wdot", -k[1] * mf), ("M_qdot", -k[2] * i_f)),
    )
    got = sname.added_mass_matrix(RHO)
    assert got[0, 0] == pytest.approx(k[0] * mf) and got[2, 2] == pytest.approx(k[1] * mf)
    assert got[4, 4] == pytest.approx(k[2] * i_f)
