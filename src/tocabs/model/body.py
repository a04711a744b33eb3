"""Bodies at cable ends."""

from __future__ import annotations

from dataclasses import dataclass

from tocabs.model.errors import check_nonnegative, check_positive


@dataclass(frozen=True)
class PointBody:
    """A body treated as a point mass at the cable end (clump weight, sphere, simple fish).

    mass kg; volume m^3 (buoyancy rho g V); drag_area Cd*A in m^2 (drag 0.5 rho CdA |v| v, isotropic);
    added_mass_coefficient Ca (isotropic added mass Ca rho V, kg).
    """

    name: str
    mass: float
    volume: float = 0.0
    drag_area: float = 0.0
    added_mass_coefficient: float = 0.0

    def __post_init__(self) -> None:
        p = ("bodies", self.name)
        object.__setattr__(self, "mass", check_positive((*p, "mass"), self.mass, "kg"))
        object.__setattr__(self, "volume", check_nonnegative((*p, "volume"), self.volume, "m^3"))
        object.__setattr__(self, "drag_area", check_nonnegative((*p, "drag_area"), self.drag_area, "m^2"))
        object.__setattr__(
            self,
            "added_mass_coefficient",
            check_nonnegative((*p, "added_mass_coefficient"), self.added_mass_coefficient, "(dimensionless)"),
        )
