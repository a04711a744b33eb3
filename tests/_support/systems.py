"""Model builders shared by the tests: one cable towing one body, chains and pendulums in vacuum,
the helicopter tow in air and a winged rigid towed body.

Each builder states its physics in its docstring; tests that need other data build their own System.
"""

from __future__ import annotations

import math

import numpy as np

from tocabs import (
    BranchPoint,
    Cable,
    CableType,
    Environment,
    Harmonic,
    LiftingSurface,
    PointBody,
    RigidBody,
    Section,
    Ship,
    SimulationSettings,
    System,
)

RHO, RHO_AIR, G = 1025.0, 1.225, 9.81  # kg/m^3 (water, air), m/s^2: tocabs' defaults
MASSLESS = 1e-9  # kg/m: the engine needs mass_per_length > 0; 1e-9 kg/m shifts frequencies by ~1e-10


def one_cable_tow(
    cable_type: CableType,
    body: PointBody | RigidBody,
    length: float,
    links: int,
    *,
    ship: Ship | None = None,
    cable: str = "main",
    **fields: object,
) -> System:
    """One cable of ``links`` equal links and ``length`` m from the tow point to ``body``; ``fields`` go to System."""
    return System(
        cables=(Cable(cable, (Section(cable_type.name, length, links),), body=body.name),),
        cable_types=(cable_type,),
        bodies=(body,),
        ship=ship or Ship(),
        **fields,
    )


def towed_by_weights(
    n: int,
    *,
    length: float,
    d: float,
    cn: float,
    ct: float,
    wet_weight: float,
    speed: float,
    body_weight: float,
    body_drag: float,
    **fields: object,
) -> System:
    """REFERENCES V3 data: a point body on one cable of ``n`` links, sized from wet weights (N/m, N)
    and the body drag (N) at ``speed`` (m/s), in water of density RHO."""
    mass_per_length = (wet_weight + RHO * G * np.pi * d**2 / 4) / G
    body = PointBody("fish", mass=body_weight / G, drag_area=2 * body_drag / (RHO * speed**2))
    cable_type = CableType("c", d, mass_per_length, normal_drag=cn, tangential_drag=ct)
    return one_cable_tow(cable_type, body, length, n, ship=Ship(speed=speed), **fields)


# REFERENCES V3 T2: weightless cable, closed form
T2 = dict(length=300.0, d=0.02, cn=1.5, ct=0.0, wet_weight=0.0, speed=1.5, body_weight=2000.0, body_drag=500.0)
T2_DEPTH, T2_LAYBACK, T2_TENSION = 126.29139, 259.06031, 2061.5528  # m, m, N


def t1_case() -> tuple[dict[str, float], float]:
    """REFERENCES V3 T1 (Ct chosen so that F_t = 0.02 R on the straight cable) and its critical angle, rad."""
    d, speed, cn, w = 0.02, 2.0, 1.2, 20.0
    r = 0.5 * RHO * cn * d * speed**2
    k = w / r
    phi_c = math.acos((math.sqrt(k * k + 4) - k) / 2)
    ct = 0.02 * cn / (math.pi * math.cos(phi_c) ** 2)
    case = dict(length=500.0, d=d, cn=cn, ct=ct, wet_weight=w, speed=speed, body_weight=1000.0 * math.tan(phi_c),
                body_drag=1000.0)  # fmt: skip
    return case, phi_c


# The helicopter tow: a 100 kg, 0.05 m^3 body with 1 m^2 drag area on 30 m of 0.2 kg/m line (10 links),
# 50 m below a tow point flying at 30 m/s in air.
HELI_LINE = CableType("line", diameter=0.01, mass_per_length=0.2, normal_drag=1.2, tangential_drag=0.01)
HELI_BIRD = PointBody("bird", mass=100.0, volume=0.05, drag_area=1.0)
HELI_SPEED, HELI_HEIGHT = 30.0, 50.0  # m/s, m


def helicopter_tow(motion: tuple[Harmonic, ...] = (), **fields: object) -> System:
    """The helicopter tow (see HELI_*), the tow point moving by the harmonics ``motion``."""
    ship = Ship(speed=HELI_SPEED, tow_point=(0.0, 0.0, -HELI_HEIGHT), tow_point_motion=motion)
    return one_cable_tow(HELI_LINE, HELI_BIRD, 30.0, 10, ship=ship, cable="tow", environment=Environment(fluid="air"),
                         **fields)  # fmt: skip


def helicopter_statics_data() -> dict[str, float]:
    """The helicopter tow as arguments of ``towed_chain_statics``."""
    return chain_statics_data(HELI_LINE, HELI_BIRD, 30.0, 10, HELI_SPEED, RHO_AIR)


def chain_statics_data(
    cable_type: CableType, body: PointBody, length: float, n: int, speed: float, rho: float, *, mirrored: bool = False
) -> dict[str, float]:
    """Arguments of ``towed_chain_statics`` for ``body`` on one cable of ``n`` links and ``length`` m,
    towed at ``speed`` m/s (or held in a current of that speed) in a fluid of density ``rho``.

    mirrored: a tether (x and z reversed) whose body and cable are lighter than the fluid, so that
    their net buoyancy plays the part of the weight.
    """
    sign = -1.0 if mirrored else 1.0
    d = cable_type.diameter
    return dict(
        n=n,
        length=length,
        d=d,
        cn=cable_type.normal_drag,
        ct=cable_type.tangential_drag,
        wet_weight=sign * (cable_type.mass_per_length - rho * np.pi * d**2 / 4) * G,
        speed=speed,
        rho=rho,
        body_weight=sign * (body.mass - rho * body.volume) * G,
        body_drag=0.5 * rho * body.drag_area * speed**2,
    )


def point_mass_chain(masses: list[float], a: float, ml: float = MASSLESS) -> System:
    """REFERENCES V1 exact discrete chain: point masses ``masses`` (top first) at the lower ends of
    one-link cables of length ``a`` (m) and ``ml`` kg/m, each starting at the end of the one above, in vacuum."""
    wire = CableType("wire", diameter=1e-3, mass_per_length=ml, normal_drag=0.0, tangential_drag=0.0)
    cables, bodies = [], []
    for i, m in enumerate(masses):
        origin = "tow_point" if i == 0 else BranchPoint(f"link{i - 1}", a)
        cables.append(Cable(f"link{i}", (Section("wire", a, 1),), origin=origin, body=f"mass{i}"))
        bodies.append(PointBody(f"mass{i}", m))
    return System(tuple(cables), (wire,), tuple(bodies), environment=Environment(fluid="vacuum"))


def half_lumped_chain(n: int, length: float, ml: float, end_mass: float | None = None) -> System:
    """REFERENCES V1 half-lumped chain: one cable of ``n`` equal links and ``ml`` kg/m in vacuum,
    optionally with a point body of ``end_mass`` kg at its end."""
    chain = CableType("chain", diameter=0.01, mass_per_length=ml, normal_drag=0.0, tangential_drag=0.0)
    body = None if end_mass is None else "weight"
    bodies = () if end_mass is None else (PointBody("weight", end_mass),)
    cable = Cable("chain", (Section("chain", length, n),), body=body)
    return System((cable,), (chain,), bodies, environment=Environment(fluid="vacuum"))


ROD = CableType("rod", diameter=1e-3, mass_per_length=MASSLESS, normal_drag=0.0, tangential_drag=0.0)


def pendulum(length: float, mass: float, **fields: object) -> System:
    """REFERENCES V2 pendulum: one (nearly massless) link of ``length`` m with a point body of ``mass`` kg,
    in vacuum; ``fields`` (ship, simulation) go to System."""
    return one_cable_tow(ROD, PointBody("bob", mass), length, 1, cable="rod", environment=Environment(fluid="vacuum"),
                         **fields)  # fmt: skip


def winged_fish() -> RigidBody:
    """A rigid towed body with a depressor wing, a tailplane and a fin: trimmed by lift and moments."""
    return RigidBody(
        "fish",
        mass=300.0,
        inertia=(20.0, 80.0, 80.0),
        length=2.5,
        volume=0.15,
        centre_of_buoyancy=(0.0, 0.0, -0.05),
        attachment=(0.3, 0.0, -0.4),
        added_mass_coefficients=(("X_udot", -15.0), ("Z_wdot", -150.0), ("M_qdot", -40.0), ("Y_vdot", -150.0)),
        hydrodynamics=(("X_uu", -25.0), ("Z_ww", -300.0), ("Y_vv", -300.0), ("M_q", -200.0), ("N_r", -200.0)),
        surfaces=(
            LiftingSurface("wing", area=0.4, position=(0.1, 0.0, 0.0), span_axis=(0.0, -1.0, 0.0), lift_slope=4.0,
                           deflection=math.radians(4.0)),
            LiftingSurface("tail", area=0.2, position=(-1.0, 0.0, 0.0), lift_slope=4.0),
            LiftingSurface("fin", area=0.15, position=(-1.0, 0.0, -0.2), span_axis=(0.0, 0.0, 1.0), lift_slope=4.0),
        ),
    )  # fmt: skip


def heave_tow(
    n_links: int,
    *,
    length: float = 200.0,
    speed: float = 3.0,
    body: tuple[float, float, float] = (500.0, 0.1, 0.5),
    period: float = 6.0,
    duration: float = 30.0,
) -> System:
    """Issue 17's towed body in heave: ``length`` m (200) of 17.3 mm, 1 kg/m cable (Cn 1.5, Ct 0.01) at ``speed``
    m/s (3) with a point body of ``body`` = (mass kg, volume m^3, CdA m^2) (500 kg, 0.1 m^3, 0.5 m^2), the tow
    point heaving 1 m at ``period`` s (6; ramped in over one period), ``duration`` s (30) sampled every 0.1 s."""
    mass, volume, drag_area = body
    return System(
        cables=[Cable("main", [Section("armored", length, n_links)], body="fish")],
        cable_types=[CableType("armored", 0.0173, 1.0, normal_drag=1.5, tangential_drag=0.01)],
        bodies=[PointBody("fish", mass, volume=volume, drag_area=drag_area)],
        ship=Ship(speed=speed, tow_point_motion=(Harmonic("z", 1.0, period),)),
        simulation=SimulationSettings(duration=duration, output_interval=0.1),
    )
