"""Rigid towed bodies (6 DOF): mass, inertia, added mass, hydrodynamic derivatives, lifting surfaces.

Body axes (paper Fig. 5): origin at the mass centre, x forward, y starboard, z down. Every position
on the body (attachment point, centre of buoyancy, surfaces) is given in body axes relative to the
mass centre, and the added mass and hydrodynamic derivatives are referred to the mass centre. Lamb's
spheroid added mass is the exception: the spheroid is centred at the centre of buoyancy, and its
matrix is transferred from there to the mass centre (:func:`transfer_added_mass`).

Hydrodynamic derivatives (SNAME notation) give the fluid force and moment in body axes from the
velocity of the mass centre relative to the fluid (u, v, w) and the angular velocity (p, q, r):
- ``F_a`` (one letter):            F += F_a * a                        (linear, e.g. Z_w, M_q)
- ``F_aa`` (a letter twice):       F += F_aa * a * |a|                 (quadratic drag, e.g. X_uu, Z_ww, K_pp)
- ``F_ab`` (two letters):          F += F_ab * a * b                   (cross terms, e.g. Z_uw, M_uw, M_uq, N_ur)
with F one of X, Y, Z (forces, N) or K, M, N (moments about x, y, z, N m); the underscore may be
left out (Xuu, Zuw, Muq). Added-mass coefficients
are named ``F_adot`` (e.g. X_udot, Z_wdot, M_qdot, Z_qdot): F += F_adot * da/dt, so the added-mass
matrix is A = -[F_adot]; a coefficient given once fills its symmetric partner (ideal-fluid added mass
is symmetric).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace

import numpy as np

from tocabs.model.errors import (
    Location,
    ModelError,
    check_coefficient,
    check_finite,
    check_location,
    check_nonnegative,
    check_positive,
)
from tocabs.model.schedule import Schedule

FORCES = "XYZKMN"
MOTIONS = "uvwpqr"
_DERIVATIVE = re.compile(r"^([XYZKMN])_?([uvwpqr])([uvwpqr]?)$")
_ADDED = re.compile(r"^([XYZKMN])_?([uvwpqr])dot$")


def _vector(location: Location, value: object) -> tuple[float, float, float]:
    try:
        items = list(value)  # type: ignore[call-overload]
    except TypeError:
        raise ModelError(location, value, "three numbers [x, y, z] in m") from None
    if len(items) != 3:
        raise ModelError(location, value, "three numbers [x, y, z] in m")
    return tuple(check_finite((*location, i), v, "a number") for i, v in enumerate(items))  # type: ignore[return-value]


def _unit(location: Location, value: object) -> tuple[float, float, float]:
    v = np.asarray(_vector(location, value))
    n = np.linalg.norm(v)
    if n < 1e-12:
        raise ModelError(location, value, "a non-zero direction [x, y, z]")
    return tuple(float(x) for x in v / n)  # type: ignore[return-value]


@dataclass(frozen=True)
class LiftingSurface:
    """A wing, fin or depressor plane on a rigid body.

    area m^2; position of its centre of pressure (body axes, m, from the mass centre); span_axis and
    chord_axis (body axes, unit vectors; chord_axis = the zero-lift flow direction seen by the surface,
    usually forward). Local flow: the surface's velocity relative to the fluid projected on the plane
    normal to the span, v_p. Angle of attack alpha = atan2(v_p . n, v_p . chord) + deflection with
    n = chord x span; lift 0.5 rho S |v_p|^2 CL along span x v_p/|v_p|, CL = lift_slope * alpha, held
    at lift_slope * stall_angle beyond the stall angle; drag 0.5 rho S |v_p|^2 (zero_lift_drag +
    induced_drag CL^2) against v_p. A horizontal wing (span +y, chord +x) lifts up for positive alpha;
    span -y makes it a depressor. deflection: rad, fixed or a schedule (the trim); controlled = True
    adds the command of a controller (tocabs.control) for the channel "body.surface", moved by an
    actuator within max_deflection (rad, on the total) and max_rate (rad/s).
    """

    name: str
    area: float
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    span_axis: tuple[float, float, float] = (0.0, 1.0, 0.0)
    chord_axis: tuple[float, float, float] = (1.0, 0.0, 0.0)
    lift_slope: float = 2 * math.pi
    zero_lift_drag: float = 0.01
    induced_drag: float = 0.0
    stall_angle: float = math.radians(15.0)
    deflection: float | Schedule = 0.0
    controlled: bool = False
    max_deflection: float = math.radians(30.0)
    max_rate: float = math.radians(60.0)
    location: Location = ("surfaces",)  # where the surface list is, e.g. ("bodies", "fish", "surfaces")

    def __post_init__(self) -> None:
        check_location(self.location)
        p = (*self.location, self.name)
        object.__setattr__(self, "area", check_positive((*p, "area"), self.area, "m^2"))
        object.__setattr__(self, "position", _vector((*p, "position"), self.position))
        span = _unit((*p, "span_axis"), self.span_axis)
        chord = _unit((*p, "chord_axis"), self.chord_axis)
        if abs(np.dot(span, chord)) > 1e-6:
            raise ModelError((*p, "chord_axis"), self.chord_axis, "a direction perpendicular to span_axis")
        object.__setattr__(self, "span_axis", span)
        object.__setattr__(self, "chord_axis", chord)
        object.__setattr__(self, "lift_slope", check_coefficient((*p, "lift_slope"), self.lift_slope, "per rad"))
        object.__setattr__(
            self, "zero_lift_drag", check_coefficient((*p, "zero_lift_drag"), self.zero_lift_drag)
        )
        object.__setattr__(self, "induced_drag", check_coefficient((*p, "induced_drag"), self.induced_drag))
        stall = check_positive((*p, "stall_angle"), self.stall_angle, "rad")
        if stall > math.pi / 2:
            raise ModelError((*p, "stall_angle"), self.stall_angle, "an angle in (0, pi/2] rad")
        object.__setattr__(self, "stall_angle", stall)
        object.__setattr__(self, "max_deflection", check_positive((*p, "max_deflection"), self.max_deflection, "rad"))
        object.__setattr__(self, "max_rate", check_positive((*p, "max_rate"), self.max_rate, "rad/s"))
        if not isinstance(self.deflection, Schedule):
            d = check_finite((*p, "deflection"), self.deflection, "an angle in rad or a schedule")
            object.__setattr__(self, "deflection", Schedule.constant(d, (*p, "deflection")))


def lamb_spheroid_coefficients(length: float, diameter: float) -> tuple[float, float, float]:
    """Added-mass coefficients (k1, k2, k') of a prolate spheroid (Lamb, *Hydrodynamics*, 6th ed., 1932)."""
    a, b = length / 2, diameter / 2
    if a <= b:
        raise ValueError("a prolate spheroid needs length > diameter")
    e = math.sqrt(1 - (b / a) ** 2)
    log = math.log((1 + e) / (1 - e))
    alpha0 = 2 * (1 - e * e) / e**3 * (0.5 * log - e)
    beta0 = 1 / e**2 - (1 - e * e) / (2 * e**3) * log
    k1 = alpha0 / (2 - alpha0)
    k2 = beta0 / (2 - beta0)
    kp = e**4 * (beta0 - alpha0) / ((2 - e * e) * (2 * e * e - (2 - e * e) * (beta0 - alpha0)))
    return k1, k2, kp


def spheroid_added_mass(length: float, diameter: float, rho: float) -> np.ndarray:
    """6x6 added-mass matrix A (kg, kg m, kg m^2) of a prolate spheroid along x, about its centre."""
    k1, k2, kp = lamb_spheroid_coefficients(length, diameter)
    a, b = length / 2, diameter / 2
    mf = 4 / 3 * math.pi * rho * a * b * b
    inertia = mf * (a * a + b * b) / 5
    return np.diag([k1 * mf, k2 * mf, k2 * mf, 0.0, kp * inertia, kp * inertia])


def transfer_added_mass(matrix: np.ndarray, offset: tuple[float, float, float]) -> np.ndarray:
    """A 6x6 added-mass matrix about a point C moved to the body-axes origin G: A_G = H^T A_C H.

    offset: C from G in body axes, m. The velocity of C is v_C = v_G + omega x r_C, so
    nu_C = H nu_G with H = [[I, -[r_C]x], [0, I]] and the fluid's kinetic energy
    1/2 nu_C^T A_C nu_C = 1/2 nu_G^T (H^T A_C H) nu_G (the system transformation matrix H(r) of
    Fossen, Handbook of Marine Craft Hydrodynamics and Motion Control, 2011).
    """
    rx, ry, rz = offset
    h = np.eye(6)
    h[:3, 3:] = -np.array([[0.0, -rz, ry], [rz, 0.0, -rx], [-ry, rx, 0.0]])
    return h.T @ np.asarray(matrix, dtype=float) @ h


@dataclass(frozen=True)
class RigidBody:
    """A 6-DOF towed body hanging by a spherical joint at ``attachment`` (paper Eqs. 7-9, 17-19, 22-23, 27-29).

    mass kg; inertia: central inertia dyadic in body axes, kg m^2 (3x3, or 3 principal moments);
    length: overall length, m (sanity checks, spheroid added mass); volume m^3 and
    centre_of_buoyancy (m); attachment: cable joint (m). Added mass about the mass centre:
    ``added_mass`` as a full 6x6 matrix A (kg...; A = -[F_adot]) or as SNAME coefficients
    ``added_mass_coefficients`` {"X_udot": -0.93, ...}, and/or ``spheroid_diameter`` for Lamb's
    prolate spheroid of this length along body x, centred at centre_of_buoyancy (its matrix is
    transferred to the mass centre; the terms given are summed). hydrodynamics: {"X_uu": ...,
    "Z_ww": ...} (see the module docstring for the force law each name means). surfaces: lifting
    surfaces. diameter: the hull's diameter, m (seabed contact and floating: model.seabed.rigid_contact_law;
    default :attr:`hull_diameter`).
    """

    name: str
    mass: float
    inertia: tuple
    length: float
    volume: float = 0.0
    centre_of_buoyancy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    attachment: tuple[float, float, float] = (0.0, 0.0, 0.0)
    added_mass: tuple | None = None
    added_mass_coefficients: tuple[tuple[str, float], ...] = ()
    spheroid_diameter: float | None = None
    hydrodynamics: tuple[tuple[str, float], ...] = ()
    surfaces: tuple[LiftingSurface, ...] = ()
    diameter: float | None = None

    def __post_init__(self) -> None:
        p = ("bodies", self.name)
        object.__setattr__(self, "mass", check_positive((*p, "mass"), self.mass, "kg"))
        object.__setattr__(self, "length", check_positive((*p, "length"), self.length, "m"))
        object.__setattr__(self, "volume", check_nonnegative((*p, "volume"), self.volume, "m^3"))
        inertia = np.asarray(self.inertia, dtype=float) if _numeric(self.inertia) else None
        if inertia is not None and inertia.shape == (3,):
            inertia = np.diag(inertia)
        if inertia is None or inertia.shape != (3, 3) or not np.all(np.isfinite(inertia)):
            raise ModelError((*p, "inertia"), self.inertia, "3 principal moments or a 3x3 matrix in kg m^2")
        if not np.allclose(inertia, inertia.T) or np.linalg.eigvalsh(inertia).min() <= 0:
            raise ModelError((*p, "inertia"), inertia.tolist(), "a symmetric positive-definite inertia matrix")
        if np.any(np.linalg.eigvalsh(inertia).sum() < 2 * np.linalg.eigvalsh(inertia) - 1e-9 * np.trace(inertia)):
            raise ModelError(
                (*p, "inertia"), inertia.tolist(), "moments obeying the triangle inequality of a real body"
            )
        object.__setattr__(self, "inertia", tuple(map(tuple, inertia.tolist())))
        for key in ("centre_of_buoyancy", "attachment"):
            v = _vector((*p, key), getattr(self, key))
            if np.linalg.norm(v) > self.length:
                raise ModelError(
                    (*p, key), list(v), f"a point within the body length ({self.length:g} m) of the mass centre"
                )
            object.__setattr__(self, key, v)
        if self.added_mass is not None:
            am = np.asarray(self.added_mass, dtype=float) if _numeric(self.added_mass) else None
            if am is None or am.shape != (6, 6) or not np.all(np.isfinite(am)):
                raise ModelError((*p, "added_mass"), self.added_mass, "a 6x6 matrix (kg, kg m, kg m^2)")
            if not np.allclose(am, am.T, rtol=1e-9, atol=1e-12 * max(1.0, np.abs(am).max())):
                raise ModelError((*p, "added_mass"), am.tolist(), "a symmetric 6x6 added-mass matrix")
            object.__setattr__(self, "added_mass", tuple(map(tuple, am.tolist())))
        coeffs = tuple(dict(self.added_mass_coefficients).items())
        self._coefficient_matrix(coeffs)
        object.__setattr__(self, "added_mass_coefficients", coeffs)
        if self.spheroid_diameter is not None:
            d = check_positive((*p, "spheroid_diameter"), self.spheroid_diameter, "m")
            if d >= self.length:
                raise ModelError((*p, "spheroid_diameter"), d, f"a diameter below the length ({self.length:g} m)")
            object.__setattr__(self, "spheroid_diameter", d)
        if self.diameter is not None:
            d = check_positive((*p, "diameter"), self.diameter, "m")
            if d > self.length:
                raise ModelError((*p, "diameter"), d, f"a hull diameter at most the length ({self.length:g} m)")
            object.__setattr__(self, "diameter", d)
        hydro = tuple(dict(self.hydrodynamics).items())
        for name, value in hydro:
            if not _DERIVATIVE.match(name):
                raise ModelError(
                    (*p, "hydrodynamics", name),
                    value,
                    "a derivative named F_a, F_aa or F_ab with F in X Y Z K M N and a, b in u v w p q r",
                )
            check_finite((*p, "hydrodynamics", name), value, "a number (SI)")
        object.__setattr__(self, "hydrodynamics", tuple((_DERIVATIVE.sub(r"\1_\2\3", n), float(v)) for n, v in hydro))
        surfaces = tuple(
            replace(s, location=(*p, "surfaces")) if s.location == LiftingSurface.location else s for s in self.surfaces
        )
        names = [s.name for s in surfaces]
        if len(set(names)) != len(names):
            raise ModelError((*p, "surfaces"), names, "surface names used once each")
        for s in surfaces:
            if np.linalg.norm(s.position) > self.length:
                raise ModelError(
                    (*p, "surfaces", s.name, "position"),
                    list(s.position),
                    f"a point within {self.length:g} m of the mass centre",
                )
        object.__setattr__(self, "surfaces", surfaces)

    def _coefficient_matrix(self, coeffs: tuple[tuple[str, float], ...]) -> np.ndarray:
        p = ("bodies", self.name, "added_mass_coefficients")
        a = np.zeros((6, 6))
        given = np.zeros((6, 6), dtype=bool)
        for name, value in coeffs:
            m = _ADDED.match(name)
            if not m:
                raise ModelError((*p, name), value, "an added-mass coefficient named F_adot (e.g. X_udot, M_qdot)")
            i, j = FORCES.index(m.group(1)), MOTIONS.index(m.group(2))
            name = f"{m.group(1)}_{m.group(2)}dot"
            a[i, j] = -check_finite((*p, name), value, "a number (kg, kg m or kg m^2)")
            given[i, j] = True
        for i in range(6):
            for j in range(i):
                if given[i, j] and given[j, i] and not math.isclose(a[i, j], a[j, i], rel_tol=1e-9, abs_tol=1e-12):
                    raise ModelError(
                        (*p, f"{FORCES[i]}_{MOTIONS[j]}dot"),
                        -a[i, j],
                        f"equal to its symmetric partner {FORCES[j]}_{MOTIONS[i]}dot = {-a[j, i]:g}",
                    )
                if given[j, i] and not given[i, j]:
                    a[i, j] = a[j, i]
                if given[i, j] and not given[j, i]:
                    a[j, i] = a[i, j]
        return a

    def added_mass_matrix(self, rho: float) -> np.ndarray:
        """Added-mass matrix A (6, 6) about the mass centre in fluid of density ``rho`` kg/m^3."""
        a = self._coefficient_matrix(self.added_mass_coefficients)
        if self.added_mass is not None:
            a = a + np.asarray(self.added_mass)
        if self.spheroid_diameter is not None:
            spheroid = spheroid_added_mass(self.length, self.spheroid_diameter, rho)
            a = a + transfer_added_mass(spheroid, self.centre_of_buoyancy)
        return a

    @property
    def hull_diameter(self) -> float:
        """Diameter of the hull cylinder (seabed contact), m: ``diameter``, else ``spheroid_diameter``, else
        the cylinder of the body's volume and length sqrt(4 V / (pi L)) (0 without a volume)."""
        if self.diameter is not None:
            return self.diameter
        if self.spheroid_diameter is not None:
            return self.spheroid_diameter
        return math.sqrt(4.0 * self.volume / (math.pi * self.length))

    def rigid_mass_matrix(self) -> np.ndarray:
        """diag(m I, I_G): the body's own 6x6 mass matrix about its mass centre."""
        m = np.zeros((6, 6))
        m[:3, :3] = self.mass * np.eye(3)
        m[3:, 3:] = np.asarray(self.inertia)
        return m


def _numeric(value: object) -> bool:
    try:
        np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return False
    return True
