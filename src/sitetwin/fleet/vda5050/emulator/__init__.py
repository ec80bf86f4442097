"""``sitetwin robot-emulator``: VDA 5050 vehicles of our robot types in a separate process.

``vehicle`` is one vehicle, ``run`` runs a fleet of them with scripted disruptions
(``scenario``), ``factsheet`` is what they say they can do.
"""

from sitetwin.fleet.vda5050.emulator.run import EmulatorOptions, run_emulator
from sitetwin.fleet.vda5050.emulator.scenario import (
    EmulatorScenario,
    RobotSilent,
    load_emulator_scenario,
)
from sitetwin.fleet.vda5050.emulator.vehicle import EmulatedVehicle, VehicleConfig

__all__ = [
    "EmulatedVehicle",
    "EmulatorOptions",
    "EmulatorScenario",
    "RobotSilent",
    "VehicleConfig",
    "load_emulator_scenario",
    "run_emulator",
]
