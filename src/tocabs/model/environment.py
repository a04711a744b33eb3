"""The medium the cable moves through: fluid, gravity, current profile, optional free surface."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tocabs.model.errors import ModelError, check_finite, check_nonnegative, check_positive
from tocabs.model.seabed import Seabed

AIR_DENSITY = 1.225  # kg/m^3
FLUID_DENSITY = {"water": 1025.0, "air": AIR_DENSITY, "vacuum": 0.0}


@dataclass(frozen=True)
class Environment:
    """Fluid properties.

    fluid: "water", "air" or "vacuum". density: kg/m^3, defaults from the fluid (1025, 1.225, 0).
    gravity: m/s^2. current: rows (depth z in m, vx, vy, vz in m/s, components in the inertial frame R),
    depth increasing; linear in between, constant beyond the ends. Depth z is positive down.
    free_surface: z of a free surface in m (fluid below, air of ``air_density`` above), or None.
    water_depth: depth of a flat seabed below the mean surface (z = 0, or free_surface), m, or None
    (no seabed); with a slope the depth below the origin of R, with a bathymetry grid the greatest
    depth it may have (the grid replaces it); seabed: its contact law and shape
    (:class:`tocabs.model.seabed.Seabed`, default contact, no friction) where water_depth is given.
    """

    fluid: str = "water"
    density: float | None = None
    gravity: float = 9.81
    current: tuple[tuple[float, float, float, float], ...] = ()
    free_surface: float | None = None
    air_density: float = AIR_DENSITY
    water_depth: float | None = None
    seabed: Seabed | None = None

    def __post_init__(self) -> None:
        if self.fluid not in FLUID_DENSITY:
            raise ModelError(("environment", "fluid"), self.fluid, 'one of "water", "air", "vacuum"')
        if self.density is None:
            object.__setattr__(self, "density", FLUID_DENSITY[self.fluid])
        rho = check_nonnegative(("environment", "density"), self.density, "kg/m^3")
        if self.fluid == "vacuum" and rho != 0.0:
            raise ModelError(("environment", "density"), self.density, "0 kg/m^3 (or no density) for vacuum")
        object.__setattr__(self, "density", rho)
        object.__setattr__(self, "gravity", check_nonnegative(("environment", "gravity"), self.gravity, "m/s^2"))
        object.__setattr__(
            self, "air_density", check_nonnegative(("environment", "air_density"), self.air_density, "kg/m^3")
        )
        rows = []
        for i, row in enumerate(self.current):
            if len(row) != 4:
                raise ModelError(("environment", "current", i), row, "[depth, vx, vy, vz]")
            vals = tuple(
                check_finite(("environment", "current", i, k), v, "a number (m or m/s)") for k, v in enumerate(row)
            )
            if rows and vals[0] <= rows[-1][0]:
                raise ModelError(("environment", "current", i, 0), row[0], f"a depth greater than {rows[-1][0]} m")
            rows.append(vals)
        object.__setattr__(self, "current", tuple(rows))
        if self.free_surface is not None:
            if self.fluid != "water":
                raise ModelError(
                    ("environment", "free_surface"), self.free_surface, 'no free surface unless fluid = "water"'
                )
            object.__setattr__(
                self, "free_surface", check_finite(("environment", "free_surface"), self.free_surface, "a depth in m")
            )
        if self.water_depth is not None:
            if self.fluid != "water":
                raise ModelError(("environment", "water_depth"), self.water_depth, 'no seabed unless fluid = "water"')
            object.__setattr__(
                self, "water_depth", check_positive(("environment", "water_depth"), self.water_depth, "m")
            )
            if self.seabed is None:
                object.__setattr__(self, "seabed", Seabed())
            if self.seabed.bathymetry is not None:
                deepest = max(self.seabed.bathymetry, key=lambda r: r[2])
                if deepest[2] > self.water_depth:
                    raise ModelError(
                        ("environment", "seabed", "bathymetry", self.seabed.bathymetry.index(deepest), 2),
                        deepest[2], f"a depth of at most water_depth = {self.water_depth:g} m (the deepest water)",
                    )  # fmt: skip
        elif self.seabed is not None:
            raise ModelError(("environment", "seabed"), "a table", "water_depth given with [environment.seabed]")

    @property
    def seabed_depth(self) -> float | None:
        """z of the seabed in R, m (water_depth below the mean surface), or None."""
        if self.water_depth is None:
            return None
        return self.water_depth + (self.free_surface or 0.0)

    def seabed_z(self, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
        """z of the seabed in R at (x, y) in R, m (flat, sloped or from the bathymetry grid); needs water_depth."""
        return self.seabed.depth_at(x, y, self.water_depth) + (self.free_surface or 0.0)
