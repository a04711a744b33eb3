"""tocabs: towed and tethered cable systems by the finite-segment method of Kamman & Huston."""

from tocabs._version import __version__
from tocabs.analysis.initial import InitialState
from tocabs.analysis.linearize import LinearModel, linearize
from tocabs.analysis.simulate import Result, simulate
from tocabs.analysis.status import Failure, Outcome, SimulationError, Status
from tocabs.analysis.steady import SteadyState, SteadyStateError, steady_state
from tocabs.case import load_case
from tocabs.model import (
    Anchor,
    BranchPoint,
    Cable,
    CableType,
    Environment,
    Harmonic,
    LiftingSurface,
    ModelError,
    Payout,
    PointBody,
    RigidBody,
    Schedule,
    Seabed,
    Section,
    Ship,
    SimulationSettings,
    System,
    Waves,
)
from tocabs.sweeps import sweep

__all__ = [
    "Anchor",
    "BranchPoint",
    "Cable",
    "CableType",
    "Environment",
    "Failure",
    "Harmonic",
    "InitialState",
    "LiftingSurface",
    "LinearModel",
    "ModelError",
    "Outcome",
    "Payout",
    "PointBody",
    "Result",
    "RigidBody",
    "Schedule",
    "Seabed",
    "Section",
    "Ship",
    "SimulationError",
    "SimulationSettings",
    "Status",
    "SteadyState",
    "SteadyStateError",
    "System",
    "Waves",
    "__version__",
    "linearize",
    "load_case",
    "simulate",
    "steady_state",
    "sweep",
]
