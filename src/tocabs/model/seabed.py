"""The sea floor: a flat seabed at the water depth with a spring-damper contact law and regularised
Coulomb friction, and anchors (fixed points a cable may end at). docs/seabed.md gives the physics."""

from __future__ import annotations

from dataclasses import dataclass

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
