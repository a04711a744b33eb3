"""Bad rigid-body data is rejected with a ModelError naming the body and the field.

Body data as in REFERENCES V6 (REMUS 100). Every case checks the exception's ``path`` (the key path
a case file would use, ``bodies.<name>.<field>...``) and that the message starts with it. The mass
matrix M_RB + M_A needs the fluid density (Lamb's spheroid added mass), so it is checked when the
body joins a System.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tocabs import Cable, CableType, LiftingSurface, ModelError, RigidBody, Section, System
from tocabs.model import BranchPoint

NAME = "towfish"
WIRE = CableType("wire", diameter=0.01, mass_per_length=0.2)
REMUS = dict(name=NAME, mass=30.51, inertia=(0.177, 3.45, 3.45), length=1.33, volume=0.0299)


def body(**changes) -> RigidBody:
    return RigidBody(**(REMUS | changes))


def on_cable(b: RigidBody) -> System:
    return System((Cable("tow", (Section("wire", 4.0, 2),), body=b.name),), (WIRE,), (b,))


def expect(path: str, build) -> ModelError:
    with pytest.raises(ModelError) as info:
        build()
    err = info.value
    assert err.path == path
    assert str(err).startswith(f"{path}: got ")
    assert NAME in str(err)
    return err


def surface(**changes) -> LiftingSurface:
    return LiftingSurface(**({"name": "wing", "area": 0.05, "location": ("bodies", NAME, "surfaces")} | changes))


def test_good_body_accepted():
    """REMUS data (V6 added mass and drag; illustrative lift and damping terms) with a wing is valid."""
    b = body(
        added_mass_coefficients=(("X_udot", -0.93), ("Z_wdot", -35.5), ("M_qdot", -4.88), ("Z_qdot", -1.93)),
        hydrodynamics=(("X_uu", -1.62), ("Z_ww", -131.0), ("M_ww", 3.18), ("Z_uw", -28.6), ("M_q", -1.0)),
        attachment=(0.2, 0.0, -0.1),
        surfaces=(surface(position=(-0.5, 0.0, 0.0)),),
    )
    system = on_cable(b)
    a = system.bodies[0].added_mass_matrix(1025.0)
    assert a[4, 2] == a[2, 4] == pytest.approx(1.93)  # Z_qdot fills its partner M_wdot


# ------------------------------------------------------------------ mass and inertia
@pytest.mark.parametrize(
    ("inertia", "why"),
    [
        ((1.0, -2.0, 3.0), "positive-definite"),
        ((0.0, 1.0, 1.0), "positive-definite"),
        ([[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]], "positive-definite"),  # eigenvalue -1
        ([[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], "symmetric"),
        ((1.0, 1.0, 5.0), "triangle inequality"),  # Izz > Ixx + Iyy: no real body
        ((1.0, 2.0), "3x3"),
        ((1.0, math.nan, 1.0), "3x3"),
        ("heavy", "3x3"),
    ],
)
def test_bad_inertia(inertia, why):
    err = expect(f"bodies.{NAME}.inertia", lambda: body(inertia=inertia))
    assert why in err.expected


@pytest.mark.parametrize("mass", [0.0, -30.0, math.inf])
def test_bad_mass(mass):
    expect(f"bodies.{NAME}.mass", lambda: body(mass=mass))


def test_added_mass_making_mass_matrix_indefinite():
    """X_udot = +40 kg (wrong sign) makes m - X_udot < 0: the 6x6 mass matrix is not positive definite."""
    b = body(added_mass_coefficients=(("X_udot", 40.0),))
    err = expect(f"bodies.{NAME}.added_mass", lambda: on_cable(b))
    assert "positive definite" in err.expected
    full = np.diag([-50.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    expect(f"bodies.{NAME}.added_mass", lambda: on_cable(body(added_mass=full)))


def test_bad_added_mass_matrix():
    asym = np.eye(6)
    asym[0, 4] = 0.5
    err = expect(f"bodies.{NAME}.added_mass", lambda: body(added_mass=asym))
    assert "symmetric" in err.expected
    expect(f"bodies.{NAME}.added_mass", lambda: body(added_mass=np.eye(3)))


def test_added_mass_partners_must_agree():
    """Ideal-fluid added mass is symmetric: Z_qdot and M_wdot given with different values is an error."""
    err = expect(
        f"bodies.{NAME}.added_mass_coefficients.M_wdot",
        lambda: body(added_mass_coefficients=(("Z_qdot", -1.93), ("M_wdot", -2.5))),
    )
    assert "Z_qdot" in err.expected


def test_spheroid_diameter_below_length():
    expect(f"bodies.{NAME}.spheroid_diameter", lambda: body(spheroid_diameter=1.5))
    expect(f"bodies.{NAME}.spheroid_diameter", lambda: body(spheroid_diameter=-0.2))


# ------------------------------------------------------------------ geometry
@pytest.mark.parametrize("field", ["attachment", "centre_of_buoyancy"])
@pytest.mark.parametrize("point", [(0.0, 0.0, 3.0), (-2.0, 0.5, 0.0), (1.0, 1.0, 1.0)])
def test_point_far_outside_body(field, point):
    err = expect(f"bodies.{NAME}.{field}", lambda: body(**{field: point}))
    assert "1.33 m" in err.expected


@pytest.mark.parametrize("field", ["attachment", "centre_of_buoyancy"])
def test_point_not_three_numbers(field):
    expect(f"bodies.{NAME}.{field}", lambda: body(**{field: (0.1, 0.2)}))


def test_no_branch_from_rigid_body_node():
    """A branch cable may not start at the node a rigid body hangs from (no branch points at a towed body)."""
    b = body()
    main = Cable("tow", (Section("wire", 4.0, 2),), body=NAME)
    branch = Cable("side", (Section("wire", 2.0, 1),), origin=BranchPoint("tow", 4.0))
    with pytest.raises(ModelError) as info:
        System((main, branch), (WIRE,), (b,))
    assert info.value.path == "cables.side.origin" and NAME in str(info.value)


# ------------------------------------------------------------------ coefficient names
@pytest.mark.parametrize("name", ["X_uuu", "Q_uu", "X_ux", "X_", "X_udot", "x_uu", "Z_w w"])
def test_unknown_hydrodynamic_derivative(name):
    err = expect(f"bodies.{NAME}.hydrodynamics.{name}", lambda: body(hydrodynamics=((name, -1.0),)))
    assert "F_a, F_aa or F_ab" in err.expected


def test_names_without_underscore_mean_the_same():
    """docs/case-file.md lets derivatives be spelled Xuu, Zuw, Muq: accepted and stored as X_uu, Z_uw, M_uq."""
    b = body(hydrodynamics=(("Xuu", -1.0), ("Muq", 2.0)), added_mass_coefficients=(("Zwdot", -3.0),))
    assert dict(b.hydrodynamics) == {"X_uu": -1.0, "M_uq": 2.0}
    assert b.added_mass_matrix(1025.0)[2, 2] == 3.0


def test_non_finite_hydrodynamic_derivative():
    expect(f"bodies.{NAME}.hydrodynamics.X_uu", lambda: body(hydrodynamics=(("X_uu", math.inf),)))


@pytest.mark.parametrize("name", ["X_uu", "X_adot", "X_udotdot", "X__udot", "M_qdt"])
def test_unknown_added_mass_coefficient(name):
    err = expect(
        f"bodies.{NAME}.added_mass_coefficients.{name}",
        lambda: body(added_mass_coefficients=((name, -1.0),)),
    )
    assert "F_adot" in err.expected


# ------------------------------------------------------------------ lifting surfaces
def test_surface_far_outside_body():
    expect(f"bodies.{NAME}.surfaces.wing.position", lambda: body(surfaces=(surface(position=(0.0, 5.0, 0.0)),)))


def test_surface_names_unique():
    expect(f"bodies.{NAME}.surfaces", lambda: body(surfaces=(surface(), surface(area=0.1))))


@pytest.mark.parametrize(
    ("field", "changes"),
    [
        ("area", {"area": 0.0}),
        ("chord_axis", {"chord_axis": (0.0, 1.0, 1.0)}),  # not perpendicular to the span
        ("span_axis", {"span_axis": (0.0, 0.0, 0.0)}),
        ("stall_angle", {"stall_angle": 2.0}),
        ("lift_slope", {"lift_slope": -1.0}),
        ("deflection", {"deflection": math.nan}),
    ],
)
def test_bad_surface(field, changes):
    expect(f"bodies.{NAME}.surfaces.wing.{field}", lambda: surface(**changes))
