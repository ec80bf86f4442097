"""Plan versions, their diffs and their Gantt lanes."""

from __future__ import annotations

from sitetwin.api.schemas.common import Public
from sitetwin.domain.models import Assignment
from sitetwin.plan.gantt import Lane
from sitetwin.twin.diff import PlanDiff

__all__ = ["ActualBar", "GanttPublic", "PlanSummary", "PlanVersionPublic"]


class PlanSummary(Public):
    version: int
    reason: str
    at_hours: float | None
    """The replanning time T_R (None for the first plan)."""
    adopted_hours: float
    makespan_hours: float
    moved: int
    """Tasks whose window or team differs from the previous version."""
    status: str
    objective: float | None


class PlanVersionPublic(PlanSummary):
    revision: int
    tasks: list[Assignment]
    diff: PlanDiff


class ActualBar(Public):
    """A reported run on one robot's lane (end None while it runs)."""

    robot: str
    task: str
    start: float
    end: float | None


class GanttPublic(Public):
    version: int
    now_hours: float
    makespan_hours: float
    lanes: list[Lane]
    """One lane per robot, planned bars in time order."""
    actual: list[ActualBar]
    critical_path: list[str]
    """Task ids of a chain that explains the makespan."""
    after: dict[str, list[str]]
    """Each task's predecessors (dependency arrows on hover)."""
