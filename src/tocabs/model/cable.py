"""Cable types, sections and cables: the branches of the cable tree."""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

from tocabs.model.errors import (
    Location,
    ModelError,
    check_coefficient,
    check_finite,
    check_location,
    check_nonnegative,
    check_positive,
)

MAX_D = math.sqrt(sys.float_info.max)  # m: a larger diameter overflows its section area


@dataclass(frozen=True)
class CableType:
    """Physical properties of a cable.

    diameter: hydrodynamic (and buoyancy) diameter d, m. mass_per_length: mass in air, kg/m.
    normal_drag: Cn, referenced to d*l (normal force 0.5 rho Cn d l |v_n| v_n).
    tangential_drag: Ct, referenced to pi*d*l (tangential force 0.5 rho Ct pi d l |v_t| v_t).
    lift_coefficient: CL for faired cable, referenced to d*l and the normal velocity: a force
    0.5 rho CL d l |v_n|^2 perpendicular to the relative flow, in the plane of link and flow, towards the
    link's lower end (positive CL deepens a towed cable). 0 for bare cable.
    axial_stiffness: EA, N, or None (default): None keeps every link rigid (it may carry compression);
    a value makes the links tension-only: a link goes slack when its tension would turn negative and
    snaps tight elastically through EA (docs/slack.md). axial_damping: BA, N s, the internal damping
    of the stretch rate (tension EA e/l + BA e'/l, e the stretch of a link of length l); needs EA.
    normal_added_mass, tangential_added_mass: Can and Cat, added-mass coefficients on the displaced mass
    per length rho pi d^2 / 4 for the link's acceleration normal to and along it (defaults 1 and 0, a
    circular cylinder; docs/added-mass.md).
    """

    name: str
    diameter: float
    mass_per_length: float
    normal_drag: float = 1.2
    tangential_drag: float = 0.01
    lift_coefficient: float = 0.0
    axial_stiffness: float | None = None
    axial_damping: float = 0.0
    normal_added_mass: float = 1.0
    tangential_added_mass: float = 0.0

    def __post_init__(self) -> None:
        p = ("cable_types", self.name)
        object.__setattr__(self, "diameter", check_positive((*p, "diameter"), self.diameter, "m"))
        if not math.isfinite(self.diameter * self.diameter):  # the section area, buoyancy and added mass need d^2
            raise ModelError((*p, "diameter"), self.diameter, f"a diameter in m whose square is finite (<= {MAX_D:g})")
        object.__setattr__(
            self, "mass_per_length", check_positive((*p, "mass_per_length"), self.mass_per_length, "kg/m")
        )
        object.__setattr__(
            self, "normal_drag", check_coefficient((*p, "normal_drag"), self.normal_drag)
        )
        object.__setattr__(
            self, "tangential_drag", check_coefficient((*p, "tangential_drag"), self.tangential_drag)
        )
        object.__setattr__(
            self, "lift_coefficient", check_finite((*p, "lift_coefficient"), self.lift_coefficient, "a number")
        )
        if self.axial_stiffness is not None:
            ea = check_positive((*p, "axial_stiffness"), self.axial_stiffness, "N")
            object.__setattr__(self, "axial_stiffness", ea)
        damping = check_nonnegative((*p, "axial_damping"), self.axial_damping, "N s")
        if damping > 0.0 and self.axial_stiffness is None:
            raise ModelError((*p, "axial_damping"), self.axial_damping, "0 unless axial_stiffness (EA) is given")
        object.__setattr__(self, "axial_damping", damping)
        for key in ("normal_added_mass", "tangential_added_mass"):
            object.__setattr__(self, key, check_coefficient((*p, key), getattr(self, key)))

    @property
    def tension_only(self) -> bool:
        """Whether the links of this type can go slack (an axial stiffness is given)."""
        return self.axial_stiffness is not None


@dataclass(frozen=True)
class Section:
    """A run of cable of one type: ``length`` m divided into ``links`` equal rigid links."""

    type: str
    length: float
    links: int
    location: Location = ("section",)  # where the section is, for messages, e.g. ("cables", "main", "sections", 0)

    def __post_init__(self) -> None:
        check_location(self.location)
        object.__setattr__(self, "length", check_positive((*self.location, "length"), self.length, "m"))
        if isinstance(self.links, bool) or not isinstance(self.links, int) or self.links < 1:
            raise ModelError((*self.location, "links"), self.links, "an integer >= 1")


@dataclass(frozen=True)
class BranchPoint:
    """Where a branch cable starts: the node of ``cable`` at ``arc_length`` m from that cable's start."""

    cable: str
    arc_length: float
    location: Location = ("origin",)  # where the branch point is, for messages, e.g. ("cables", "side", "origin")

    def __post_init__(self) -> None:
        check_location(self.location)
        object.__setattr__(self, "arc_length", check_nonnegative((*self.location, "arc_length"), self.arc_length, "m"))

    def __str__(self) -> str:
        return f"{self.cable}@{self.arc_length:g} m"


@dataclass(frozen=True)
class Cable:
    """One branch of the tree, from its origin (the tow point or a branch point) down to its end.

    sections: listed from the origin down. body: name of the body at the lower end, or None (free end).
    """

    name: str
    sections: tuple[Section, ...]
    origin: str | BranchPoint = "tow_point"
    body: str | None = None

    def __post_init__(self) -> None:
        p = ("cables", self.name)
        if not self.name:
            raise ModelError(("cable", "name"), self.name, "a non-empty name")
        if len(self.sections) == 0:
            raise ModelError((*p, "sections"), self.sections, "at least one section")
        object.__setattr__(self, "sections", tuple(self.sections))
        if not isinstance(self.origin, BranchPoint) and self.origin != "tow_point":
            raise ModelError((*p, "origin"), self.origin, '"tow_point" or a BranchPoint "<cable>@<arc length>"')

    @property
    def length(self) -> float:
        """Total length, m."""
        return sum(s.length for s in self.sections)

    @property
    def n_links(self) -> int:
        return sum(s.links for s in self.sections)
