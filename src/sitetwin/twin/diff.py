"""What changed between two plan versions: tasks whose times or robots moved."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict

from sitetwin.domain.models import Assignment, Plan

__all__ = ["PlanDiff", "TaskMove", "Window", "diff_plans"]

EPS = 1e-6


class Window(BaseModel):
    """When a task runs and with whom (in a plan, or as reported)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    start_hours: float
    end_hours: float
    robots: tuple[str, ...]

    @classmethod
    def of(cls, a: Assignment) -> Window:
        return cls(start_hours=a.start_hours, end_hours=a.end_hours, robots=tuple(a.robots))


class TaskMove(BaseModel):
    """One task that differs; ``before`` is None for a task the old plan did not have."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    task: str
    before: Window | None
    after: Window | None

    @property
    def robots_changed(self) -> bool:
        old = set(self.before.robots) if self.before else set()
        new = set(self.after.robots) if self.after else set()
        return old != new


class PlanDiff(BaseModel):
    """The tasks that moved, in the new plan's order, and both makespans."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    moved: tuple[TaskMove, ...] = ()
    makespan_before_hours: float | None = None
    makespan_after_hours: float

    @property
    def tasks(self) -> list[str]:
        return [m.task for m in self.moved]


def _same(a: Assignment, b: Assignment) -> bool:
    return (
        abs(a.start_hours - b.start_hours) <= EPS
        and abs(a.end_hours - b.end_hours) <= EPS
        and set(a.robots) == set(b.robots)
    )


def diff_plans(old: Plan | None, new: Plan) -> PlanDiff:
    """Every task of ``new`` whose window or team differs from ``old`` (all of them if none)."""
    before = old.by_id if old is not None else {}
    moved = []
    for a in new.tasks:
        b = before.get(a.id)
        if b is None or not _same(a, b):
            moved.append(
                TaskMove(task=a.id, before=Window.of(b) if b else None, after=Window.of(a))
            )
    gone = [t for t in before if t not in new.by_id]
    moved += [TaskMove(task=t, before=Window.of(before[t]), after=None) for t in gone]
    return PlanDiff(
        moved=tuple(moved),
        makespan_before_hours=old.makespan_hours if old is not None else None,
        makespan_after_hours=new.makespan_hours,
    )
