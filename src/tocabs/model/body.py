"""Bodies at cable ends."""

from __future__ import annotations

import math
from dataclasses import dataclass

from tocabs.model.errors import ModelError, check_coefficient, check_nonnegative, check_positive

SHAPES = ("sphere", "vertical_cylinder")  # point-body geometries (docs/floating.md)
VOLUME_TOLERANCE = 1e-6  # relative: a volume given with a shape must be the shape's


@dataclass(frozen=True)
class PointBody:
    """A body treated as a point mass at the cable end (clump weight, sphere, simple fish, buoy).

    mass kg; volume m^3 (buoyancy rho g V); drag_area Cd*A in m^2 (drag 0.5 rho CdA |v| v, isotropic);
    added_mass_coefficient Ca (isotropic added mass Ca rho V, kg).
    shape: None (a point: it changes medium all at once when its node crosses a free surface),
    "sphere" (diameter m) or "vertical_cylinder" (diameter, height m), centred on the node: buoyancy,
    added mass and drag then go with the part below the free surface (tocabs.core.floating), and the
    volume is the shape's (``volume`` may be omitted, or must equal it).
    """

    name: str
    mass: float
    volume: float = 0.0
    drag_area: float = 0.0
    added_mass_coefficient: float = 0.0
    shape: str | None = None
    diameter: float | None = None
    height: float | None = None

    def __post_init__(self) -> None:
        p = ("bodies", self.name)
        object.__setattr__(self, "mass", check_positive((*p, "mass"), self.mass, "kg"))
        object.__setattr__(self, "volume", check_nonnegative((*p, "volume"), self.volume, "m^3"))
        object.__setattr__(self, "drag_area", check_nonnegative((*p, "drag_area"), self.drag_area, "m^2"))
        object.__setattr__(
            self,
            "added_mass_coefficient",
            check_coefficient((*p, "added_mass_coefficient"), self.added_mass_coefficient),
        )
        self._check_shape(p)

    def _check_shape(self, p: tuple[str, str]) -> None:
        if self.shape is None:
            for key in ("diameter", "height"):
                if getattr(self, key) is not None:
                    expected = f'no {key} without shape ("sphere" or "vertical_cylinder")'
                    raise ModelError((*p, key), getattr(self, key), expected)
            return
        if self.shape not in SHAPES:
            raise ModelError((*p, "shape"), self.shape, '"sphere" or "vertical_cylinder"')
        if self.diameter is None:
            raise ModelError((*p, "diameter"), None, f'a diameter in m (shape = "{self.shape}")')
        object.__setattr__(self, "diameter", check_positive((*p, "diameter"), self.diameter, "m"))
        if self.shape == "sphere":
            if self.height is not None:
                raise ModelError((*p, "height"), self.height, 'no height for shape = "sphere" (its diameter sets it)')
            volume = math.pi / 6.0 * self.diameter * self.diameter * self.diameter  # inf, never OverflowError
        else:
            if self.height is None:
                raise ModelError((*p, "height"), None, 'a height in m (shape = "vertical_cylinder")')
            object.__setattr__(self, "height", check_positive((*p, "height"), self.height, "m"))
            volume = math.pi * self.diameter / 4.0 * self.diameter * self.height  # inf, never OverflowError
        if not math.isfinite(volume):
            raise ModelError((*p, "diameter"), self.diameter, f"a diameter in m whose {self.shape}'s volume is finite")
        if self.volume == 0.0:
            object.__setattr__(self, "volume", volume)
        elif abs(self.volume - volume) > VOLUME_TOLERANCE * volume:
            raise ModelError((*p, "volume"), self.volume, f"the {self.shape}'s volume {volume:.6g} m^3, or no volume")

    @property
    def extent(self) -> float:
        """Half the body's vertical extent, m (the sphere's radius, half the cylinder's height; 0 for a point)."""
        if self.shape == "sphere":
            return 0.5 * self.diameter
        if self.shape == "vertical_cylinder":
            return 0.5 * self.height
        return 0.0
