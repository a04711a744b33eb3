"""The case file as pydantic models: spelling, types, units and ranges of every key (docs/case-file.md).

Quantities are converted to SI here; cross-references (cable types, bodies, branch points) and
physical consistency are checked by the model dataclasses the case is converted to. Unknown keys
are errors, so a misspelt key never silently falls back to a default.
"""

import dataclasses
import inspect
import math
import re
from collections.abc import Callable
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    PlainValidator,
    StringConstraints,
    TypeAdapter,
    ValidationError,
    WithJsonSchema,
)
from pydantic_core import PydanticCustomError

from tocabs.case.units import (
    Acceleration,
    Angle,
    Density,
    Length,
    NonNegativeAngle,
    NonNegativeArea,
    NonNegativeDamping,
    NonNegativeDampingPerLength,
    NonNegativeForce,
    NonNegativeLength,
    NonNegativeNumber,
    NonNegativeSpringDamping,
    NonNegativeTime,
    NonNegativeVolume,
    Number,
    PositiveAngle,
    PositiveAngularRate,
    PositiveArea,
    PositiveForce,
    PositiveLength,
    PositiveMass,
    PositiveMassPerLength,
    PositiveNumber,
    PositiveSpeed,
    PositiveStiffness,
    PositiveStiffnessPerLength,
    PositiveTime,
    Speed,
    Time,
    json_schema,
    out_of_bounds,
    quantity,
    to_si,
    validator,
)
from tocabs.control import DepthAutopilot, DepthPitchAutopilot, PitchAutopilot
from tocabs.model import (
    BranchPoint,
    CableType,
    Environment,
    LiftingSurface,
    Payout,
    PointBody,
    RigidBody,
    Ship,
    SimulationSettings,
)
from tocabs.model.environment import FLUID_DENSITY
from tocabs.model.payout import MODES
from tocabs.model.seabed import Anchor, Seabed
from tocabs.model.settings import METHODS, STARTS
from tocabs.model.ship import AXES
from tocabs.model.waves import COMPONENTS, SPECTRA, Waves

NAME_PATTERN = r"^[A-Za-z][A-Za-z0-9_-]*$"
Name = Annotated[str, StringConstraints(pattern=NAME_PATTERN)]
Vector = tuple[Length, Length, Length]
Direction = tuple[Number, Number, Number]


def _default(cls: type, name: str) -> Any:
    return next(f.default for f in dataclasses.fields(cls) if f.name == name)


def _parameter(function: Callable[..., Any], name: str) -> Any:
    """The default of a keyword parameter of ``function`` (a controller factory)."""
    return inspect.signature(function).parameters[name].default


def _schedule(unit: str, what: str) -> Any:
    """A constant (one quantity of ``unit``) or a piecewise-linear schedule [[time, value], ...]."""
    value_type = quantity(unit)
    read = validator(unit)

    def as_pairs(value: object) -> object:
        return [(0.0, read(value))] if isinstance(value, (int, float, str, bool)) else value

    pairs = list[tuple[Time, value_type]]
    return Annotated[
        pairs,
        Field(min_length=1),
        BeforeValidator(as_pairs, json_schema_input_type=value_type | pairs),
        Field(description=f"{what}: one value, or a schedule [[time, value], ...] with increasing times"),
    ]


def _arc_length(text: str) -> float:
    try:
        return float(text)  # a plain number: m
    except ValueError:
        return to_si(text, "m")


def _origin(value: object) -> str | BranchPoint:
    if value == "tow_point":
        return "tow_point"
    if isinstance(value, str) and "@" in value:
        cable, _, arc = (part.strip() for part in value.partition("@"))
        try:
            length = _arc_length(arc)
        except ValueError:
            length = math.nan
        if re.fullmatch(NAME_PATTERN, cable) and math.isfinite(length) and length >= 0:
            return BranchPoint(cable, length)
    raise PydanticCustomError("origin", '"tow_point" or "<cable>@<arc length>", e.g. "main@100 m" (arc length >= 0)')


Origin = Annotated[
    str | BranchPoint,
    PlainValidator(_origin),
    WithJsonSchema({"type": "string", "description": '"tow_point" or "<cable>@<arc length>", e.g. "main@100 m"'}),
]


def _inertia(value: object) -> tuple[float, ...] | tuple[tuple[float, ...], ...]:
    """3 principal moments or a 3x3 matrix, each element a moment of inertia (SI kg m^2)."""
    read = validator("kg m^2")

    def element(x: object, where: str) -> float:
        try:
            return read(x)
        except PydanticCustomError as e:
            raise PydanticCustomError("inertia", "in {where} {reason}", {"where": where, "reason": str(e)}) from None

    if isinstance(value, list) and len(value) == 3:
        if all(isinstance(row, list) and len(row) == 3 for row in value):
            return tuple(tuple(element(x, f"[{i}][{j}]") for j, x in enumerate(row)) for i, row in enumerate(value))
        if not any(isinstance(x, (list, dict)) for x in value):
            return tuple(element(x, f"[{i}]") for i, x in enumerate(value))
    raise PydanticCustomError(
        "inertia",
        "3 principal moments [Ixx, Iyy, Izz] or a 3x3 matrix [[Ixx, Ixy, Ixz], [...], [...]] in kg m^2 (numbers, or "
        'strings with a unit, e.g. "250 lb ft^2")',
    )


_MOMENT = json_schema("kg m^2")
Inertia = Annotated[
    tuple,
    PlainValidator(_inertia),
    WithJsonSchema(
        {
            "anyOf": [
                {"type": "array", "items": _MOMENT, "minItems": 3, "maxItems": 3},
                {
                    "type": "array",
                    "items": {"type": "array", "items": _MOMENT, "minItems": 3, "maxItems": 3},
                    "minItems": 3,
                    "maxItems": 3,
                },
            ],
            "description": "3 principal moments or a 3x3 matrix, kg m^2",
        }
    ),
]
AddedMass = Annotated[
    list[Annotated[list[Number], Field(min_length=6, max_length=6)]], Field(min_length=6, max_length=6)
]


class _Table(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class SimulationCase(_Table):
    """[simulation]: how the dynamic run is integrated and sampled."""

    duration: PositiveTime = Field(_default(SimulationSettings, "duration"), description="simulated time")
    output_interval: PositiveTime = Field(
        _default(SimulationSettings, "output_interval"), description="time between output samples"
    )
    start: Literal[STARTS] = Field(
        _default(SimulationSettings, "start"),
        description='initial condition: "steady" (the equilibrium in M at the t = 0 speed and heading) or '
        '"straight" (links along -x of M, at rest)',
    )
    method: Literal[METHODS] = Field(
        _default(SimulationSettings, "method"),
        description="integrator: dopri5, bs32 (adaptive), rk4 (fixed step) or ros34pw2 (linearly implicit, adaptive)",
    )
    rtol: PositiveNumber = Field(_default(SimulationSettings, "rtol"), description="relative error tolerance")
    atol: PositiveNumber = Field(_default(SimulationSettings, "atol"), description="absolute error tolerance")
    step: PositiveTime = Field(
        _default(SimulationSettings, "step"), description="fixed step of rk4; first trial step of adaptive methods"
    )
    max_step: PositiveTime | None = Field(None, description="largest adaptive step (default: no limit)")


_ROWS = TypeAdapter(list[list[float]])


def _table(value: object) -> str | list[list[float]]:
    """A table of numbers: the name of a CSV file, or its rows written in the case."""
    if isinstance(value, str):
        return value
    try:
        return _ROWS.validate_python(value)
    except ValidationError as e:
        loc = e.errors()[0]["loc"]
        where = {0: "", 1: " (row [{i}] is not a list)", 2: " ([{i}][{j}] is not a number)"}[len(loc)]
        raise PydanticCustomError(
            "table", "the name of a CSV file or a list of rows of numbers" + where, dict(zip("ij", loc, strict=False))
        ) from None


NumberTable = Annotated[
    str | list[list[float]],
    PlainValidator(_table),
    WithJsonSchema(
        {"anyOf": [{"type": "string"}, {"type": "array", "items": {"type": "array", "items": {"type": "number"}}}]}
    ),
]


class SeabedCase(_Table):
    """[environment.seabed]: the contact law and shape of the seabed at water_depth (docs/seabed.md)."""

    stiffness: PositiveStiffnessPerLength | None = Field(
        None, description="vertical stiffness per unit length of cable in contact (default 3e6 Pa/m times d)"
    )
    damping: NonNegativeDampingPerLength | None = Field(
        None, description="vertical damping per unit length of cable in contact (default 3e5 Pa s/m times d)"
    )
    friction_axial: NonNegativeNumber = Field(
        _default(Seabed, "friction_axial"), description="Coulomb coefficient along the cable"
    )
    friction_lateral: NonNegativeNumber = Field(
        _default(Seabed, "friction_lateral"), description="Coulomb coefficient across the cable"
    )
    regularisation_speed: PositiveSpeed = Field(
        _default(Seabed, "regularisation_speed"), description="sliding speed below which friction grows linearly"
    )
    contact: bool = Field(True, description="false: the seabed is only a depth (warnings), no contact force")
    slope: NonNegativeAngle = Field(
        _default(Seabed, "slope"), description="angle of a plane seabed through water_depth below the origin of R"
    )
    slope_direction: Angle = Field(
        _default(Seabed, "slope_direction"),
        description="horizontal direction in R the sloped seabed descends towards (0: along x, 90 deg: along y)",
    )
    bathymetry: NumberTable | None = Field(
        None,
        description="a CSV file (relative to the case file) or rows [x, y, depth] of numbers in m: depths below the "
        "mean surface on a full grid in R, x increasing and y increasing within each x; bilinear; replaces water_depth",
    )


class AnchorCase(_Table):
    """[anchors.NAME]: a fixed point in R a cable may end at (``to = "NAME"``)."""

    position: Vector = Field(description="[x, y, z] in R (z down), on the seabed where water_depth is given")
    stiffness: PositiveStiffness = Field(_default(Anchor, "stiffness"), description="stiffness of the elastic pin")
    damping: NonNegativeSpringDamping | None = Field(
        None, description="damping of the pin (default: critical for the end node's mass)"
    )


class EnvironmentCase(_Table):
    """[environment]: the fluid, gravity and current."""

    fluid: Literal[tuple(FLUID_DENSITY)] = Field(_default(Environment, "fluid"), description="water, air or vacuum")
    density: Density | None = Field(None, description="fluid density (default from the fluid: 1025, 1.225 or 0)")
    gravity: Acceleration = Field(_default(Environment, "gravity"), description="acceleration of gravity")
    current: list[tuple[Length, Speed, Speed, Speed]] = Field(
        [], description="current profile: rows [depth, vx, vy, vz] in R, depths increasing, linear in between"
    )
    free_surface: Length | None = Field(None, description="depth z of a free surface (water below, air above)")
    air_density: Density = Field(_default(Environment, "air_density"), description="air density above the free surface")
    water_depth: PositiveLength | None = Field(
        None, description="depth of a flat seabed below the mean surface (z = 0, or free_surface)"
    )
    seabed: SeabedCase | None = Field(None, description="the seabed's contact law (needs water_depth)")


class HarmonicCase(_Table):
    """[[ship.tow_point_motion]]: ramp * amplitude * sin(2 pi (t - start) / period + phase) along one axis of M."""

    axis: Literal[AXES] = Field(description="axis of M: x, y or z")
    amplitude: Length = Field(description="displacement amplitude")
    period: PositiveTime = Field(description="period")
    phase: Angle = Field(0.0, description="phase angle")
    start: NonNegativeTime = Field(0.0, description="time the motion starts (no motion before)")
    ramp: NonNegativeTime | None = Field(
        None,
        description="build-up time from start to full amplitude (default: one period); 0: full amplitude at once, "
        "a velocity jump taken by impulse",
    )


class ShipMotionCase(_Table):
    """[ship.motion]: the vessel's motion in the sea from RAOs (docs/sea.md gives the conventions)."""

    rao: NumberTable = Field(
        description="a CSV file (relative to the case file) or rows [frequency rad/s, heading deg, then amplitude and "
        "phase deg of surge, sway, heave (m/m), roll, pitch, yaw (deg/m)]"
    )
    reference_point: Vector = Field((0.0, 0.0, 0.0), description="the motion reference point [x, y, z] in M")


class ShipCase(_Table):
    """[ship]: motion of the mean ship frame M and the tow point in it."""

    speed: _schedule("m/s", "ship speed U_M") = [(0.0, 0.0)]
    heading: _schedule("rad", "heading psi_M (0 along X of R, positive to starboard)") = [(0.0, 0.0)]
    tow_point: tuple[Length, Length, Length] = Field((0.0, 0.0, 0.0), description="tow point [x, y, z] in M")
    tow_point_motion: list[HarmonicCase] = Field([], description="harmonics of tow-point displacement")
    blend: PositiveTime = Field(
        _default(Ship, "blend"),
        description="width of the window around each speed and heading breakpoint over which the slope changes",
    )
    motion: ShipMotionCase | None = Field(None, description="the vessel's motion in the sea from RAOs (needs [waves])")


def _spectrum(value: object) -> str | tuple[tuple[float, float], ...]:
    """A spectrum name, or rows [frequency, density] read in rad/s and m^2 s/rad (never Hz)."""
    if isinstance(value, str) and value in SPECTRA:
        return value
    expected = 'one of "jonswap", "pierson_moskowitz", "regular", or a table of [frequency, density] rows'
    if not isinstance(value, list):
        raise PydanticCustomError("spectrum", expected)
    rows = []
    for i, row in enumerate(value):
        if not isinstance(row, list) or len(row) != 2:
            raise PydanticCustomError("spectrum", "{e}: row [{i}] is not [frequency, density]", {"e": expected, "i": i})
        read = []
        for j, (x, unit) in enumerate(zip(row, ("rad/s", "m^2*s/rad"), strict=True)):
            if isinstance(x, str) and "hz" in x.lower():
                reason = "rad/s, not Hz (1 Hz is 2 pi rad/s; a density per Hz is 2 pi times one per rad/s)"
                raise PydanticCustomError("spectrum", "[{i}][{j}]: {r}", {"i": i, "j": j, "r": reason})
            try:
                read.append(to_si(x, unit))
            except ValueError as e:
                raise PydanticCustomError("spectrum", "[{i}][{j}]: {r}", {"i": i, "j": j, "r": str(e)}) from None
            reason = out_of_bounds(read[-1], unit)
            if reason:
                raise PydanticCustomError("spectrum", "[{i}][{j}]: {r}", {"i": i, "j": j, "r": reason})
        rows.append(tuple(read))
    return tuple(rows)


Spectrum = Annotated[
    str | tuple,
    PlainValidator(_spectrum),
    WithJsonSchema(
        {
            "anyOf": [
                {"enum": list(SPECTRA)},
                {"type": "array", "items": {"type": "array", "minItems": 2, "maxItems": 2}, "minItems": 2},
            ],
            "description": "a spectrum name or rows [frequency rad/s, density m^2 s/rad]",
        }
    ),
]


class WavesCase(_Table):
    """[waves]: the sea state (linear waves on the mean free surface; docs/sea.md)."""

    spectrum: Spectrum = Field(
        _default(Waves, "spectrum"),
        description='"jonswap", "pierson_moskowitz", "regular", or rows [frequency, density] (rad/s, m^2 s/rad)',
    )
    significant_height: PositiveLength | None = Field(None, description="significant wave height Hs (named spectra)")
    peak_period: PositiveTime | None = Field(None, description="peak period Tp (named spectra)")
    gamma: Number = Field(_default(Waves, "gamma"), description="JONSWAP peak enhancement factor (>= 1)")
    height: PositiveLength | None = Field(None, description="regular wave: height, crest to trough")
    period: PositiveTime | None = Field(None, description="regular wave: period")
    direction: Angle = Field(
        _default(Waves, "direction"), description="where the waves travel to, from X towards Y of R"
    )
    spreading: PositiveNumber | None = Field(
        None, description="exponent n of cos^n directional spreading (omit: long-crested)"
    )
    components: Annotated[int, Field(strict=True, ge=1)] = Field(COMPONENTS, description="number of wave components")
    seed: Annotated[int, Field(strict=True, ge=0)] = Field(0, description="seed of the random frequencies and phases")
    ramp: NonNegativeTime | None = Field(
        None, description="build-up time of the sea from t = 0 (default 2 peak periods)"
    )
    kinematics_interval: NonNegativeTime | None = Field(
        None, description="time grid of the wave kinematics and the vessel's RAO motion (default: interpolation "
        "error 1e-3; 0: every evaluation)"
    )


class CableTypeCase(_Table):
    """[cable_types.NAME]: properties of one kind of cable."""

    diameter: PositiveLength = Field(description="hydrodynamic diameter d")
    mass_per_length: PositiveMassPerLength = Field(description="mass per length in air")
    normal_drag: NonNegativeNumber = Field(
        _default(CableType, "normal_drag"), description="normal drag coefficient Cn, on d*l"
    )
    tangential_drag: NonNegativeNumber = Field(
        _default(CableType, "tangential_drag"), description="tangential drag coefficient Ct, on pi*d*l"
    )
    lift_coefficient: Number = Field(
        _default(CableType, "lift_coefficient"), description="lift coefficient CL of faired cable, on d*l"
    )
    axial_stiffness: PositiveForce | None = Field(
        None, description="axial stiffness EA: makes the links tension-only (slack and snap); omit for rigid links"
    )
    axial_damping: NonNegativeDamping = Field(
        _default(CableType, "axial_damping"), description="axial damping BA of the stretch rate (needs EA)"
    )
    normal_added_mass: NonNegativeNumber = Field(
        _default(CableType, "normal_added_mass"),
        description="added-mass coefficient Can normal to the cable, on the displaced mass rho pi d^2 / 4 per length",
    )
    tangential_added_mass: NonNegativeNumber = Field(
        _default(CableType, "tangential_added_mass"),
        description="added-mass coefficient Cat along the cable, on the displaced mass rho pi d^2 / 4 per length",
    )


class SectionCase(_Table):
    """One run of cable of a single type, divided into equal links."""

    type: Name = Field(description="name of a [cable_types] table")
    length: PositiveLength = Field(description="length of the section")
    links: Annotated[int, Field(strict=True, ge=1)] = Field(description="number of equal rigid links")


class CableCase(_Table):
    """[[cables]]: one branch of the cable tree."""

    name: Name = Field(description="name of the cable")
    from_: Origin = Field("tow_point", alias="from", description='"tow_point" or "<cable>@<arc length>"')
    sections: list[SectionCase] = Field(min_length=1, description="sections from the origin down")
    to: Name | None = Field(None, description="name of the body or anchor at the lower end (omit for a free end)")


class PointBodyCase(_Table):
    """[bodies.NAME] with kind = "point": a point mass at a cable end (3 DOF)."""

    kind: Literal["point"] = Field(description='"point": a point mass (3 DOF)')
    mass: PositiveMass = Field(description="mass in air")
    volume: NonNegativeVolume = Field(_default(PointBody, "volume"), description="displaced volume (buoyancy)")
    drag_area: NonNegativeArea = Field(_default(PointBody, "drag_area"), description="drag area Cd*A")
    added_mass_coefficient: NonNegativeNumber = Field(
        _default(PointBody, "added_mass_coefficient"), description="added mass = coefficient * density * volume"
    )
    shape: Literal["sphere", "vertical_cylinder"] | None = Field(
        None, description="geometry centred on the node: buoyancy, added mass and drag of the part below the surface"
    )
    diameter: PositiveLength | None = Field(None, description="diameter of the sphere or cylinder (with shape)")
    height: PositiveLength | None = Field(None, description="height of the vertical cylinder (with shape)")


class SurfaceCase(_Table):
    """[[bodies.NAME.surfaces]]: a wing, fin or depressor plane of a rigid body."""

    name: Name = Field(description="name of the surface (unique on its body)")
    area: PositiveArea = Field(description="planform area S")
    position: Vector = Field(
        _default(LiftingSurface, "position"), description="centre of pressure [x, y, z], body axes from the mass centre"
    )
    span_axis: Direction = Field(_default(LiftingSurface, "span_axis"), description="span direction, body axes")
    chord_axis: Direction = Field(
        _default(LiftingSurface, "chord_axis"), description="zero-lift flow direction, body axes, normal to the span"
    )
    lift_slope: NonNegativeNumber = Field(_default(LiftingSurface, "lift_slope"), description="dCL/dalpha, per rad")
    zero_lift_drag: NonNegativeNumber = Field(
        _default(LiftingSurface, "zero_lift_drag"), description="drag coefficient at zero lift"
    )
    induced_drag: NonNegativeNumber = Field(
        _default(LiftingSurface, "induced_drag"), description="induced-drag factor k: CD = CD0 + k CL^2"
    )
    stall_angle: Angle = Field(
        _default(LiftingSurface, "stall_angle"), description="angle of attack beyond which CL stays constant"
    )
    deflection: _schedule("rad", "deflection added to the angle of attack") = [(0.0, 0.0)]
    controlled: bool = Field(
        _default(LiftingSurface, "controlled"), description="add the command of a controller ([[controllers]])"
    )
    max_deflection: PositiveAngle = Field(
        _default(LiftingSurface, "max_deflection"),
        description="actuator stop of a controlled surface: largest |deflection| (trim plus command)",
    )
    max_rate: PositiveAngularRate = Field(
        _default(LiftingSurface, "max_rate"), description="actuator rate limit of a controlled surface"
    )


class RigidBodyCase(_Table):
    """[bodies.NAME] with kind = "rigid": a 6-DOF towed body (SI coefficients, body axes at the mass centre)."""

    kind: Literal["rigid"] = Field(description='"rigid": a 6-DOF rigid body')
    mass: PositiveMass = Field(description="mass in air")
    inertia: Inertia = Field(description="central inertia: 3 principal moments or a 3x3 matrix, body axes")
    length: PositiveLength = Field(description="overall length")
    volume: NonNegativeVolume = Field(_default(RigidBody, "volume"), description="displaced volume (buoyancy)")
    centre_of_buoyancy: Vector = Field(
        _default(RigidBody, "centre_of_buoyancy"), description="[x, y, z] body axes from the mass centre"
    )
    attachment: Vector = Field(
        _default(RigidBody, "attachment"), description="cable joint [x, y, z], body axes from the mass centre"
    )
    added_mass: AddedMass | None = Field(None, description="6x6 added-mass matrix A about the mass centre, SI")
    added_mass_coefficients: dict[str, Number] = Field(
        {}, description="SNAME added-mass coefficients {X_udot = ..., M_qdot = ...}, SI (A = -coefficients)"
    )
    spheroid_diameter: PositiveLength | None = Field(
        None, description="add Lamb's added mass of a prolate spheroid of this diameter and the body's length"
    )
    hydrodynamics: dict[str, Number] = Field(
        {}, description="SNAME hydrodynamic derivatives {X_uu = ..., Z_ww = ..., M_q = ...}, SI"
    )
    surfaces: list[SurfaceCase] = Field([], description="lifting surfaces")
    diameter: PositiveLength | None = Field(
        None, description="hull diameter: seabed contact, floating (default: spheroid_diameter, else from volume)"
    )


BodyCase = Annotated[PointBodyCase | RigidBodyCase, Field(discriminator="kind")]


class PayoutCase(_Table):
    """[payout]: pay-out and reel-in of a cable at the tow point."""

    cable: Name = Field(description="the cable paid out (it starts at the tow point)")
    mode: Literal[MODES] = Field(
        _default(Payout, "mode"), description='"paper" (fixed number of links) or "feed" (links added and removed)'
    )
    rate: _schedule("m/s", "pay-out speed at the tow point (negative: reel-in)")
    min_length: PositiveLength = Field(description="shortest variable link")
    max_length: PositiveLength = Field(description="longest variable link")
    variable_links: Annotated[int, Field(strict=True, ge=1)] = Field(
        _default(Payout, "variable_links"), description="number of variable links at the tow end (paper mode)"
    )
    smoothing: PositiveNumber = Field(
        _default(Payout, "smoothing"), description="hand-over between links, fraction of (max - min) length"
    )


class NoiseCase(_Table):
    """noise = { ... } of a controller: standard deviations of Gaussian noise on what its sensors read."""

    depth: NonNegativeLength = Field(0.0, description="depth noise")
    pitch: NonNegativeAngle = Field(0.0, description="pitch noise")
    roll: NonNegativeAngle = Field(0.0, description="roll noise")
    yaw: NonNegativeAngle = Field(0.0, description="yaw noise")
    tension: NonNegativeForce = Field(0.0, description="noise on the tension of the link the body hangs from")


class _ControllerCase(_Table):
    """The keys every [[controllers]] table has: what it commands, how often, limits, sensor imperfections."""

    kind: str = Field(description="the control law")  # each kind narrows it to its Literal; first in the key lists
    name: Name = Field(description="name of the controller (unique; names it in messages)")
    body: Name = Field(description="the rigid body whose sensors the controller reads")
    surface: Name = Field(description="the surface of that body it commands (controlled = true)")
    period: PositiveTime = Field(_parameter(DepthAutopilot, "period"), description="time between calls")
    limit: PositiveAngle | None = Field(
        None, description="clamp of the command (anti-windup); default the surface's max_deflection"
    )
    delay: Annotated[int, Field(strict=True, ge=0)] = Field(
        0, description="the controller sees the sensors of this many periods earlier"
    )
    noise: NoiseCase = Field(NoiseCase(), description="standard deviations of sensor noise")


class DepthControllerCase(_ControllerCase):
    """[[controllers]] with kind = "depth": PID from the body's depth error to the surface."""

    kind: Literal["depth"] = Field(description='"depth": PID depth autopilot')
    setpoint: _schedule("m", "depth to hold")
    kp: Number = Field(description="proportional gain, rad/m")
    ki: Number = Field(_parameter(DepthAutopilot, "ki"), description="integral gain, rad/(m s)")
    kd: Number = Field(_parameter(DepthAutopilot, "kd"), description="derivative gain, rad s/m")


class PitchControllerCase(_ControllerCase):
    """[[controllers]] with kind = "pitch": PID from the body's pitch error to the surface."""

    kind: Literal["pitch"] = Field(description='"pitch": PID pitch autopilot')
    setpoint: _schedule("rad", "pitch to hold (nose up positive)")
    kp: Number = Field(description="proportional gain, rad/rad")
    ki: Number = Field(_parameter(PitchAutopilot, "ki"), description="integral gain, 1/s")
    kd: Number = Field(_parameter(PitchAutopilot, "kd"), description="derivative gain on the pitch rate, s")


class DepthPitchControllerCase(_ControllerCase):
    """[[controllers]] with kind = "depth_pitch": outer depth loop commanding pitch, inner pitch loop."""

    kind: Literal["depth_pitch"] = Field(description='"depth_pitch": depth loop over a pitch loop')
    setpoint: _schedule("m", "depth to hold")
    depth_gains: tuple[Number, Number, Number] = Field(
        description="[kp, ki, kd] of the depth loop: rad/m, rad/(m s), rad s/m (pitch command per depth error)"
    )
    pitch_gains: tuple[Number, Number, Number] = Field(
        description="[kp, ki, kd] of the pitch loop: 1, 1/s, s (deflection per pitch error)"
    )
    max_pitch: PositiveAngle = Field(
        _parameter(DepthPitchAutopilot, "max_pitch"), description="clamp of the pitch the depth loop commands"
    )


ControllerCase = Annotated[
    DepthControllerCase | PitchControllerCase | DepthPitchControllerCase, Field(discriminator="kind")
]


class SweepCase(_Table):
    """[sweep]: the grid of key values `tocabs sweep` evaluates the case over (docs/sweeps.md); the
    values are checked by the sweep, the other commands ignore the table."""

    set: dict[str, Any] = Field(
        {}, description='key path -> values: "2,5,8 kn", a range "500:2000:4 m", or a list of case values'
    )
    zip: list[list[str]] = Field([], description="groups of swept keys that share one dimension")
    draw: dict[str, Any] = Field(
        {}, description='key path -> distribution: "uniform(A,B)UNIT", "normal(MEAN,SD)UNIT", "integers(A,B)", "seeds"'
    )
    draws: Annotated[int, Field(strict=True, ge=0)] = Field(0, description="number of Monte Carlo draws")
    seed: Annotated[int, Field(strict=True, ge=0)] = Field(0, description="seed of the generator of the draws")


class CaseModel(_Table):
    """A tocabs case file."""

    title: str = Field("", description="title of the case, copied into the results")
    simulation: SimulationCase = Field(SimulationCase(), description="run settings")
    environment: EnvironmentCase = Field(EnvironmentCase(), description="fluid and current")
    ship: ShipCase = Field(ShipCase(), description="ship motion and tow point")
    cable_types: dict[Name, CableTypeCase] = Field(min_length=1, description="cable types by name")
    cables: list[CableCase] = Field(min_length=1, description="the cables of the tree")
    bodies: dict[Name, BodyCase] = Field({}, description="bodies by name")
    anchors: dict[Name, AnchorCase] = Field({}, description="anchors (fixed cable ends) by name")
    payout: PayoutCase | None = Field(None, description="pay-out and reel-in at the tow point")
    controllers: list[ControllerCase] = Field([], description="autopilots commanding controlled surfaces")
    sweep: SweepCase | None = Field(None, description="grid of key values for tocabs sweep")
    waves: WavesCase | None = Field(None, description="the sea state: waves acting on the cable and bodies")
