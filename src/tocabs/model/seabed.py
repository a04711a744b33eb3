"""The sea floor: a flat seabed at the water depth with a spring-damper contact law and regularised
Coulomb friction, and anchors (fixed points a cable may end at). docs/seabed.md gives the physics."""

from __future__ import annotations

import math
from dataclasses import dataclass

from tocabs.model.body import PointBody
from tocabs.model.errors import ModelError, check_finite, check_nonnegative, check_positive

# MoorDyn's default seabed stiffness and damping per unit contact area (kBot Pa/m, cBot Pa s/m); per
# unit length of cable of diameter d they are kBot d and cBot d (tocabs' defaults when none is given)
STIFFNESS_PER_AREA = 3.0e6
DAMPING_PER_AREA = 3.0e5
REGULARISATION_SPEED = 0.01  # m/s: friction grows linearly with sliding speed up to this speed
ANCHOR_STIFFNESS = 1.0e7  # N/m: default stiffness of the elastic pin holding an anchored end


@dataclass(frozen=True)
class Seabed:
    """Contact law of the seabed ([environment.seabed]).

    stiffness: vertical stiffness per unit length of cable in contact, N/m per m (default
    STIFFNESS_PER_AREA d, d the cable diameter); damping: N s/m per m (default DAMPING_PER_AREA d).
    contact: False switches the contact off (the seabed is then only a depth, for warnings).
    friction_axial, friction_lateral: Coulomb coefficients along and across the cable;
    regularisation_speed: m/s, the sliding speed below which friction is proportional to speed.
    """

    stiffness: float | None = None
    damping: float | None = None
    friction_axial: float = 0.0
    friction_lateral: float = 0.0
    regularisation_speed: float = REGULARISATION_SPEED
    contact: bool = True

    def __post_init__(self) -> None:
        p = ("environment", "seabed")
        if self.stiffness is not None:
            object.__setattr__(self, "stiffness", check_positive((*p, "stiffness"), self.stiffness, "N/m^2"))
        if self.damping is not None:
            object.__setattr__(self, "damping", check_nonnegative((*p, "damping"), self.damping, "N s/m^2"))
        for key in ("friction_axial", "friction_lateral"):
            v = getattr(self, key)
            object.__setattr__(self, key, check_nonnegative((*p, key), v, "(dimensionless, >= 0)"))
        object.__setattr__(
            self,
            "regularisation_speed",
            check_positive((*p, "regularisation_speed"), self.regularisation_speed, "m/s"),
        )
        if not isinstance(self.contact, bool):
            raise ModelError((*p, "contact"), self.contact, "true or false")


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
