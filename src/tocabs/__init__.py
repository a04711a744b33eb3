"""tocabs: towed and tethered cable systems by the finite-segment method of Kamman & Huston.

The names below are imported on first use (PEP 562), so that ``import tocabs`` alone, and the
command line's start, do not load numba, scipy and xarray before they are needed (an interrupt
while they load is then caught by the command line, tocabs.cli.entry).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from tocabs._version import __version__

_HOMES = {
    "InitialState": "tocabs.analysis.initial",
    "LinearModel": "tocabs.analysis.linearize",
    "linearize": "tocabs.analysis.linearize",
    "Result": "tocabs.analysis.simulate",
    "simulate": "tocabs.analysis.simulate",
    "Failure": "tocabs.analysis.status",
    "Outcome": "tocabs.analysis.status",
    "SimulationError": "tocabs.analysis.status",
    "Status": "tocabs.analysis.status",
    "SteadyState": "tocabs.analysis.steady",
    "SteadyStateError": "tocabs.analysis.steady",
    "steady_state": "tocabs.analysis.steady",
    "load_case": "tocabs.case",
    "sweep": "tocabs.sweeps",
    "spectral_response": "tocabs.sea.spectral",
    **dict.fromkeys(
        ["Anchor", "BranchPoint", "Cable", "CableType", "Environment", "Harmonic", "LiftingSurface", "ModelError",
         "Payout", "PointBody", "RigidBody", "Schedule", "Seabed", "Section", "Ship", "ShipMotion",
         "SimulationSettings", "System", "Waves"],
        "tocabs.model",
    ),
}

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
    "ShipMotion",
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
    "spectral_response",
    "steady_state",
    "sweep",
]


def __getattr__(name: str) -> object:
    if name not in _HOMES:
        raise AttributeError(f"module 'tocabs' has no attribute {name!r}")
    value = getattr(importlib.import_module(_HOMES[name]), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return __all__


if TYPE_CHECKING:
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
        ShipMotion,
        SimulationSettings,
        System,
        Waves,
    )
    from tocabs.sea.spectral import spectral_response
    from tocabs.sweeps import sweep
