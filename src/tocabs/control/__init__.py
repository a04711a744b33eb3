"""Closed-loop control of lifting surfaces: controller interface, sensors, PID autopilots."""

from tocabs.control.base import BodySensors, Controller, ControllerError, Sensors
from tocabs.control.pid import PID, DepthAutopilot, DepthPitchAutopilot, PitchAutopilot

__all__ = [
    "PID",
    "BodySensors",
    "Controller",
    "ControllerError",
    "DepthAutopilot",
    "DepthPitchAutopilot",
    "PitchAutopilot",
    "Sensors",
]
