"""When the site has drifted from the plan far enough to replan: a pure function of the state.

Triggers: a robot went down (error/offline) or came back (if the fleet took it down), a
running task overran its planned duration by more than the tolerance, or a material's new
arrival time is after its delivery task's release. Each comes with the changes that make the
project say so (the overrun needs none: the running task is frozen with a new estimated end).
"""

from __future__ import annotations

from collections.abc import Iterable

from pydantic import BaseModel, ConfigDict

from sitetwin.changes import Change, RobotDown, RobotUp, SetEarliestStart
from sitetwin.fleet.adapter import UP_STATUSES, MaterialStatus
from sitetwin.plan.frozen import EPS
from sitetwin.twin.asrun import planned_hours
from sitetwin.twin.state import TaskStatus, TwinState

__all__ = ["Tolerance", "Trigger", "next_overrun", "overrun_at", "replan_triggers"]


class Tolerance(BaseModel):
    """A task overruns when it runs longer than planned by more than both bounds' maximum."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    fraction: float = 0.10
    min_hours: float = 5 / 60

    def of(self, planned_hours: float) -> float:
        return max(self.fraction * planned_hours, self.min_hours)


class Trigger(BaseModel):
    """One reason to replan and the project changes it implies."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    reason: str
    changes: tuple[Change, ...] = ()
    overrun: str | None = None
    """The task that overran, for a ``task_overrun`` disruption record."""


def overrun_at(state: TwinState, tid: str, tolerance: Tolerance) -> float | None:
    """The site time at which a running task counts as overrunning (None if not running).

    Once an overrun was recorded at or after that time, None: the same overrun does not
    trigger twice (its replan gave the task a new estimate, or failed).
    """
    t = state.tasks[tid]
    if t.status is not TaskStatus.ONGOING or t.started_hours is None:
        return None
    planned = planned_hours(state, tid)
    at = t.started_hours + planned + tolerance.of(planned)
    if t.overrun_hours is not None and t.overrun_hours >= at - EPS:
        return None
    return at


def next_overrun(state: TwinState, tolerance: Tolerance) -> float | None:
    """The earliest time at which a running task overruns (it may be past: then it is due)."""
    times = [
        at
        for tid, t in state.tasks.items()
        if t.status is TaskStatus.ONGOING and (at := overrun_at(state, tid, tolerance)) is not None
    ]
    return min(times, default=None)


def _robots(state: TwinState) -> Iterable[Trigger]:
    for rid, r in state.robots.items():
        if not r.in_fleet:
            continue
        up = r.status in UP_STATUSES
        if not up and not r.down:
            yield Trigger(
                reason=f"robot {rid} is down ({r.status.value})", changes=(RobotDown(robot=rid),)
            )
        elif up and r.down and r.down_source == "fleet":
            yield Trigger(reason=f"robot {rid} is back", changes=(RobotUp(robot=rid),))


def _overruns(state: TwinState, now: float, tolerance: Tolerance) -> Iterable[Trigger]:
    for tid, t in state.tasks.items():
        if t.status is not TaskStatus.ONGOING:
            continue
        at = overrun_at(state, tid, tolerance)
        if at is not None and now >= at - EPS:
            planned = planned_hours(state, tid)
            yield Trigger(
                reason=f"{tid} overran: planned {planned:.2f} h, running for "
                f"{now - (state.tasks[tid].started_hours or 0):.2f} h",
                overrun=tid,
            )


def _materials(state: TwinState) -> Iterable[Trigger]:
    project = state.project
    assert project is not None
    for m in state.materials.values():
        if m.status is not MaterialStatus.ON_ORDER or m.eta_hours is None:
            continue
        t = state.tasks.get(m.delivered_by)
        if t is None or t.status in (TaskStatus.ONGOING, TaskStatus.COMPLETED) or t.dispatched:
            continue
        if m.eta_hours > project.tasks[m.delivered_by].release_hours + EPS:
            yield Trigger(
                reason=f"material {m.id} is late: due {m.eta_hours:g} h",
                changes=(SetEarliestStart(task=m.delivered_by, hours=m.eta_hours),),
            )


def replan_triggers(state: TwinState, now: float, tolerance: Tolerance) -> list[Trigger]:
    """Every reason to replan at ``now``, robots first."""
    if state.project is None or state.plan is None:
        return []
    return [*_robots(state), *_overruns(state, now, tolerance), *_materials(state)]
