"""Robot reports → events, checked against the site: unknown ids are refused, not stored."""

from __future__ import annotations

from collections.abc import Iterable

from sitetwin.fleet.adapter import (
    DisruptionNotice,
    MaterialReport,
    RobotReport,
    RobotStateReport,
    TaskFailedReport,
    TaskFinishedReport,
    TaskProgressReport,
    TaskStartedReport,
)
from sitetwin.twin.errors import ReportError
from sitetwin.twin.events import (
    DisruptionReported,
    EventData,
    MaterialStatusChanged,
    RobotStatusChanged,
    TaskFailed,
    TaskFinished,
    TaskProgress,
    TaskStarted,
)
from sitetwin.twin.state import TwinState

__all__ = ["report_event", "report_key"]


def report_key(key: str) -> str:
    """The store key of a fleet report (its own namespace next to the twin's keys)."""
    return f"report:{key}"


def _known(ids: Iterable[str], value: str | None, field: str, what: str) -> None:
    if value is not None and value not in ids:
        raise ReportError(f"unknown {what} {value!r}", field=f"report.{field}")


def _team(state: TwinState, robots: Iterable[str]) -> None:
    for i, rid in enumerate(robots):
        _known(state.robots, rid, f"robots[{i}]", "robot")


def report_event(state: TwinState, report: RobotReport) -> EventData:
    """The event a report becomes; ``ReportError`` names the field with an unknown id."""
    match report:
        case TaskStartedReport() | TaskFinishedReport() | TaskFailedReport():
            _known(state.tasks, report.task, "task", "task")
            _team(state, report.robots)
            if isinstance(report, TaskStartedReport):
                return TaskStarted(
                    task=report.task, order_id=report.order_id, robots=report.robots, seq=report.seq
                )
            if isinstance(report, TaskFinishedReport):
                return TaskFinished(
                    task=report.task, order_id=report.order_id, robots=report.robots, seq=report.seq
                )
            return TaskFailed(
                task=report.task,
                order_id=report.order_id,
                robots=report.robots,
                reason=report.reason,
                seq=report.seq,
            )
        case TaskProgressReport():
            _known(state.tasks, report.task, "task", "task")
            return TaskProgress(
                task=report.task, order_id=report.order_id, fraction=report.fraction, seq=report.seq
            )
        case RobotStateReport():
            _known(state.robots, report.robot, "robot", "robot")
            _known(state.tasks, report.task, "task", "task")
            return RobotStatusChanged(
                robot=report.robot,
                status=report.status,
                x=report.x,
                y=report.y,
                battery=report.battery,
                task=report.task,
                paused=report.paused,
                seq=report.seq,
            )
        case MaterialReport():
            _known(state.materials, report.material, "material", "material")
            _team(state, report.robots)
            return MaterialStatusChanged(
                material=report.material,
                status=report.status,
                location=report.location,
                robots=report.robots,
                eta_hours=report.eta_hours,
                seq=report.seq,
            )
        case DisruptionNotice():
            _known(state.robots, report.robot, "robot", "robot")
            _known(state.tasks, report.task, "task", "task")
            _known(state.materials, report.material, "material", "material")
            return DisruptionReported(
                disruption=report.disruption,
                source="fleet",
                robot=report.robot,
                task=report.task,
                material=report.material,
                detail=report.detail,
            )
    raise ReportError(f"unknown report kind {report!r}", field="report.kind")
