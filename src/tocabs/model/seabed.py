"""The sea floor: a seabed at the water depth (flat, a plane slope, or a bathymetry grid) with a
spring-damper contact law and regularised Coulomb friction, and anchors (fixed points a cable may end
at). docs/seabed.md gives the physics."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tocabs.model.body import PointBody
from tocabs.model.errors import ModelError, check_coefficient, check_finite, check_nonnegative, check_positive
from tocabs.model.rigid import RigidBody

# MoorDyn's default seabed stiffness and damping per unit contact area (kBot Pa/m, cBot Pa s/m); per
# unit length of cable of diameter d they are kBot d and cBot d (tocabs' defaults when none is given)
STIFFNESS_PER_AREA = 3.0e6
DAMPING_PER_AREA = 3.0e5
REGULARISATION_SPEED = 0.01  # m/s: friction grows linearly with sliding speed up to this speed
STEEPEST = math.radians(60.0)  # rad: the steepest slope accepted
ANCHOR_STIFFNESS = 1.0e7  # N/m: default stiffness of the elastic pin holding an anchored end
RIGID_STRIPS = 20  # strips along a rigid body's hull (seabed contact)


@dataclass(frozen=True)
class Seabed:
    """Contact law of the seabed ([environment.seabed]).

    stiffness: vertical stiffness per unit length of cable in contact, N/m per m (default
    STIFFNESS_PER_AREA d, d the cable diameter); damping: N s/m per m (default DAMPING_PER_AREA d).
    contact: False switches the contact off (the seabed is then only a depth, for warnings).
    friction_axial, friction_lateral: Coulomb coefficients along and across the cable;
    regularisation_speed: m/s, the sliding speed below which friction is proportional to speed.
    slope: rad (0 to 60 deg), the angle of a plane seabed through the water depth below the origin of R;
    slope_direction: rad, the horizontal direction in R it descends towards (0 along X, 90 deg along Y).
    bathymetry: rows (x, y, depth) in m, x and y in R, depth below the mean surface, on a full grid in
    grid order (x increasing, and y increasing within each x); bilinear in between, the edge values
    beyond. Where given it replaces the flat depth (and a slope is refused).
    """

    stiffness: float | None = None
    damping: float | None = None
    friction_axial: float = 0.0
    friction_lateral: float = 0.0
    regularisation_speed: float = REGULARISATION_SPEED
    contact: bool = True
    slope: float = 0.0
    slope_direction: float = 0.0
    bathymetry: tuple[tuple[float, float, float], ...] | None = None

    def __post_init__(self) -> None:
        p = ("environment", "seabed")
        if self.stiffness is not None:
            object.__setattr__(self, "stiffness", check_positive((*p, "stiffness"), self.stiffness, "N/m^2"))
        if self.damping is not None:
            object.__setattr__(self, "damping", check_nonnegative((*p, "damping"), self.damping, "N s/m^2"))
        for key in ("friction_axial", "friction_lateral"):
            v = getattr(self, key)
            object.__setattr__(self, key, check_coefficient((*p, key), v))
        object.__setattr__(
            self,
            "regularisation_speed",
            check_positive((*p, "regularisation_speed"), self.regularisation_speed, "m/s"),
        )
        if not isinstance(self.contact, bool):
            raise ModelError((*p, "contact"), self.contact, "true or false")
        slope = check_nonnegative((*p, "slope"), self.slope, "rad")
        if slope > STEEPEST:
            raise ModelError((*p, "slope"), self.slope, f"an angle from 0 to {math.degrees(STEEPEST):g} deg")
        object.__setattr__(self, "slope", slope)
        object.__setattr__(
            self, "slope_direction", check_finite((*p, "slope_direction"), self.slope_direction, "an angle")
        )
        if self.bathymetry is not None:
            if slope > 0.0:
                raise ModelError((*p, "slope"), self.slope, "no slope with a bathymetry grid (it gives the shape)")
            object.__setattr__(self, "bathymetry", _grid_rows(self.bathymetry))

    @property
    def shaped(self) -> bool:
        """True where the seabed is not flat (a slope or a bathymetry grid)."""
        return self.slope > 0.0 or self.bathymetry is not None

    def gradient(self) -> tuple[float, float]:
        """(dz/dx, dz/dy) of the plane seabed in R (z down): tan(slope) along slope_direction."""
        t = math.tan(self.slope)
        return t * math.cos(self.slope_direction), t * math.sin(self.slope_direction)

    def grid(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The bathymetry grid: x (nx,), y (ny,) in R, m, increasing, and depths (nx, ny), m."""
        rows = np.asarray(self.bathymetry, dtype=np.float64)
        xs, ys = np.unique(rows[:, 0]), np.unique(rows[:, 1])
        return xs, ys, rows[:, 2].reshape(len(xs), len(ys))

    def depth_at(self, x: np.ndarray | float, y: np.ndarray | float, water_depth: float) -> np.ndarray:
        """Seabed depth below the mean surface at (x, y) in R, m (the kernel's law, tocabs.core.contact)."""
        x, y = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
        if self.bathymetry is None:
            gx, gy = self.gradient()
            return water_depth + gx * x + gy * y
        xs, ys, d = self.grid()
        i = np.clip(np.searchsorted(xs, x) - 1, 0, len(xs) - 2)
        j = np.clip(np.searchsorted(ys, y) - 1, 0, len(ys) - 2)
        tx = np.clip((x - xs[i]) / (xs[i + 1] - xs[i]), 0.0, 1.0)
        ty = np.clip((y - ys[j]) / (ys[j + 1] - ys[j]), 0.0, 1.0)
        return ((1 - tx) * (1 - ty) * d[i, j] + tx * (1 - ty) * d[i + 1, j] + (1 - tx) * ty * d[i, j + 1]
                + tx * ty * d[i + 1, j + 1])  # fmt: skip


def _grid_rows(rows: object) -> tuple[tuple[float, float, float], ...]:
    """Bathymetry rows (x, y, depth) checked: numbers, depths positive, a full grid in grid order."""
    p = ("environment", "seabed", "bathymetry")
    out: list[tuple[float, float, float]] = []
    for i, row in enumerate(rows):  # type: ignore[attr-defined]
        if len(row) != 3:
            raise ModelError((*p, i), list(row), "[x, y, depth] in m")
        x, y = (check_finite((*p, i), v, "[x, y, depth]: numbers in m") for v in row[:2])
        d = check_positive((*p, i, 2), row[2], "m (a depth below the mean surface)")
        if out:
            px, py, _ = out[-1]
            if x < px or (x == px and y <= py):
                raise ModelError(
                    (*p, i), list(row), f"grid order: x increasing, y increasing within each x (after {[px, py]})"
                )
        out.append((x, y, d))
    xs = sorted({r[0] for r in out})
    ys = [r[1] for r in out if r[0] == out[0][0]] if out else []
    if len(xs) < 2 or len(ys) < 2:
        raise ModelError(p, f"{len(out)} rows", "a grid of at least 2 x 2 points")
    for x in xs:
        have = [r[1] for r in out if r[0] == x]
        if have != ys:
            raise ModelError(p, f"x = {x:g}: y = {have}", f"a full grid: every x with the same y values {ys}")
    return tuple(out)


@dataclass(frozen=True)
class Anchor:
    """A fixed point in R a cable may end at ([anchors.NAME]).

    position: (x, y, z) in R, m (z down). The end node is held there by an elastic pin of
    ``stiffness`` N/m and ``damping`` N s/m (default: critical damping of the end node's mass).
    """

    name: str
    position: tuple[float, float, float]
    stiffness: float = ANCHOR_STIFFNESS
    damping: float | None = None

    def __post_init__(self) -> None:
        p = ("anchors", self.name)
        if len(self.position) != 3:
            raise ModelError((*p, "position"), self.position, "[x, y, z] in m")
        pos = tuple(check_finite((*p, "position", i), v, "a number (m)") for i, v in enumerate(self.position))
        object.__setattr__(self, "position", pos)
        object.__setattr__(self, "stiffness", check_positive((*p, "stiffness"), self.stiffness, "N/m"))
        if self.damping is not None:
            object.__setattr__(self, "damping", check_nonnegative((*p, "damping"), self.damping, "N s/m"))


def body_contact_law(law: Seabed, body: PointBody) -> tuple[float, float, float]:
    """(extent m, stiffness N/m, damping N s/m) of a point body on the seabed (docs/seabed.md).

    The body touches where its lowest point, ``extent`` below its node, is below the seabed: a shape's
    half height (tocabs.model.body.PointBody.extent), else the radius of the sphere of its volume. It
    presses like a piece of cable of its diameter d and length d: stiffness k(d) d, damping c(d) d with
    the law's per-length values (default STIFFNESS_PER_AREA d, DAMPING_PER_AREA d). A body without
    shape or volume is a point and does not touch (its node's cable contact still acts).
    """
    if body.shape is not None:
        d, extent = float(body.diameter), body.extent
    else:
        d = (6.0 * body.volume / math.pi) ** (1.0 / 3.0)
        extent = 0.5 * d
    if d == 0.0:
        return 0.0, 0.0, 0.0
    k = law.stiffness if law.stiffness is not None else STIFFNESS_PER_AREA * d
    c = law.damping if law.damping is not None else DAMPING_PER_AREA * d
    return extent, k * d, c * d


def rigid_contact_law(law: Seabed | None, body: RigidBody) -> tuple[float, ...]:
    """The sb_rigid row (tocabs.core.layout SBR_*) of a rigid body: its hull, and its law on the seabed
    (docs/seabed.md; stiffness and damping 0 without a seabed or with its contact off). The hull also
    floats (tocabs.core.floating.hull_submergence).

    The hull is a cylinder of the body's ``length`` and hull diameter d (RigidBody.hull_diameter) along
    body x, centred at the centre of buoyancy, cut into RIGID_STRIPS strips of length L / RIGID_STRIPS.
    Each strip presses like that length of cable of diameter d: stiffness k(d) L / RIGID_STRIPS and
    damping c(d) L / RIGID_STRIPS with the law's per-length values (default STIFFNESS_PER_AREA d,
    DAMPING_PER_AREA d), times its footprint's share where it tilts, and the end faces over their area
    (tocabs.core.contact.rigid_contact). A body of no diameter (no volume given) does not touch: zeros.
    """
    d = body.hull_diameter
    if d == 0.0:
        return (0.0,) * 8
    step = body.length / RIGID_STRIPS
    k = c = 0.0
    if law is not None and law.contact:
        k = law.stiffness if law.stiffness is not None else STIFFNESS_PER_AREA * d
        c = law.damping if law.damping is not None else DAMPING_PER_AREA * d
    cx, cy, cz = body.centre_of_buoyancy
    return 0.5 * d, cx - 0.5 * body.length, cy, cz, step, k * step, c * step, float(RIGID_STRIPS)
