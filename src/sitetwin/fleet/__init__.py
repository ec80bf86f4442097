"""Robot fleets behind one protocol: the twin sends orders and receives reports.

``adapter`` holds the protocol and its messages, ``sim`` the default SimPy fleet, ``scenario``
scripted disruptions, ``snapshot`` where a resumed simulation starts from.
"""

from sitetwin.fleet.adapter import (
    UP_STATUSES,
    DisruptionKind,
    DisruptionNotice,
    MaterialReport,
    MaterialStatus,
    RobotAdapter,
    RobotReport,
    RobotStateReport,
    RobotStatus,
    TaskFailedReport,
    TaskFinishedReport,
    TaskOrder,
    TaskProgressReport,
    TaskStartedReport,
)
from sitetwin.fleet.scenario import (
    Disruption,
    MaterialDelay,
    OperatorAction,
    RobotBreakdown,
    RobotRepair,
    Scenario,
    TaskSlow,
    check_scenario,
    load_scenario,
    parse_scenario,
)
from sitetwin.fleet.sim import SimConfig, SimFleet
from sitetwin.fleet.snapshot import FleetSnapshot, MaterialSnapshot, RobotSnapshot, RunningSnapshot

__all__ = [
    "UP_STATUSES",
    "Disruption",
    "DisruptionKind",
    "DisruptionNotice",
    "FleetSnapshot",
    "MaterialDelay",
    "MaterialReport",
    "MaterialSnapshot",
    "MaterialStatus",
    "OperatorAction",
    "RobotAdapter",
    "RobotBreakdown",
    "RobotRepair",
    "RobotReport",
    "RobotSnapshot",
    "RobotStateReport",
    "RobotStatus",
    "RunningSnapshot",
    "Scenario",
    "SimConfig",
    "SimFleet",
    "TaskFailedReport",
    "TaskFinishedReport",
    "TaskOrder",
    "TaskProgressReport",
    "TaskSlow",
    "TaskStartedReport",
    "check_scenario",
    "load_scenario",
    "parse_scenario",
]
