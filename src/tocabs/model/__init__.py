"""Frozen, validated descriptions of the physical system (no numerics, no units)."""

from tocabs.model.body import PointBody
from tocabs.model.cable import BranchPoint, Cable, CableType, Section
from tocabs.model.environment import Environment
from tocabs.model.errors import Location, ModelError
from tocabs.model.payout import Payout
from tocabs.model.rigid import LiftingSurface, RigidBody
from tocabs.model.schedule import Schedule
from tocabs.model.seabed import Anchor, Seabed
from tocabs.model.settings import SimulationSettings
from tocabs.model.ship import Harmonic, Ship
from tocabs.model.system import System
from tocabs.model.waves import Waves

__all__ = [
    "Anchor",
    "BranchPoint",
    "Cable",
    "CableType",
    "Environment",
    "Harmonic",
    "LiftingSurface",
    "Location",
    "ModelError",
    "Payout",
    "PointBody",
    "RigidBody",
    "Schedule",
    "Seabed",
    "Section",
    "Ship",
    "SimulationSettings",
    "System",
    "Waves",
]
