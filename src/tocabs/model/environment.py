"""The medium the cable moves through: fluid, gravity, current profile, optional free surface."""

from __future__ import annotations

from dataclasses import dataclass

from tocabs.model.errors import ModelError, check_finite, check_nonnegative

AIR_DENSITY = 1.225  # kg/m^3
FLUID_DENSITY = {"water": 1025.0, "air": AIR_DENSITY, "vacuum": 0.0}


@dataclass(frozen=True)
class Environment:
    """Fluid properties.

    fluid: "water", "air" or "vacuum". density: kg/m^3, defaults from the fluid (1025, 1.225, 0).
    gravity: m/s^2. current: rows (depth z in m, vx, vy, vz in m/s, components in the inertial frame R),
    depth increasing; linear in between, constant beyond the ends. Depth z is positive down.
    free_surface: z of a free surface in m (fluid below, air of ``air_density`` above), or None.
    """

    fluid: str = "water"
    density: float | None = None
    gravity: float = 9.81
    current: tuple[tuple[float, float, float, float], ...] = ()
    free_surface: float | None = None
    air_density: float = AIR_DENSITY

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
