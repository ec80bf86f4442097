"""Which tasks to send to their teams now: a pure function of the state and the clock.

A task goes out when its predecessors are completed, its release time has come, its material
(for a delivery) is on site, every task the plan puts earlier on any of its robots is done,
no conflicting task runs or comes first in the plan, and its whole team is free. The plan's
order per robot is kept; its clock times are not waited for (work starts as soon as it can).
"""

from __future__ import annotations

from typing import NamedTuple

from sitetwin.domain.models import Assignment
from sitetwin.fleet.adapter import MaterialStatus
from sitetwin.plan.frozen import EPS
from sitetwin.twin.state import TaskStatus, TwinState

__all__ = ["PlanOrder", "Ready", "ready_to_dispatch", "waits_for"]


class Ready(NamedTuple):
    task: str
    robots: tuple[str, ...]
    duration_hours: float


class PlanOrder:
    """The plan in force, indexed: rank of each task, and each robot's task sequence."""

    def __init__(self, state: TwinState) -> None:
        assert state.plan is not None
        self.version = state.version
        self.entries = sorted(state.plan.tasks, key=lambda a: (a.start_hours, a.end_hours, a.id))
        self.rank = {a.id: i for i, a in enumerate(self.entries)}
        self.on_robot: dict[str, list[str]] = {}
        for a in self.entries:
            for rid in a.robots:
                self.on_robot.setdefault(rid, []).append(a.id)


def waits_for(state: TwinState, a: Assignment, now: float, order: PlanOrder | None = None) -> str:
    """Why the planned task ``a`` may not start now ('' if it may, robots' freedom aside)."""
    project = state.project
    assert project is not None
    order = order or PlanOrder(state)
    tasks = state.tasks
    task = project.tasks[a.id]
    for pred in task.after:
        if tasks[pred].status is not TaskStatus.COMPLETED:
            return f"predecessor {pred}"
    if task.release_hours > now + EPS:
        return f"release at {task.release_hours:g} h"
    t = tasks[a.id]
    if t.material is not None:
        m = state.materials.get(t.material)
        if m is not None and m.status is not MaterialStatus.DELIVERED:
            return f"material {m.id} ({m.status.value})"
    for rid in a.robots:
        seq = order.on_robot.get(rid, [])
        for earlier in seq[: seq.index(a.id)]:
            if tasks[earlier].status is not TaskStatus.COMPLETED:
                return f"{earlier} first on {rid}"
    for x, y in project.conflicts:
        if a.id not in (x, y):
            continue
        other = y if x == a.id else x
        o = tasks[other]
        if o.status is TaskStatus.ONGOING or o.dispatched:
            return f"conflicting {other} is under way"
        if o.status is not TaskStatus.COMPLETED and order.rank.get(other, -1) < order.rank[a.id]:
            return f"conflicting {other} comes first"
    return ""


def ready_to_dispatch(state: TwinState, now: float, order: PlanOrder | None = None) -> list[Ready]:
    """Tasks whose team can be sent now, in plan order (teams never overlap).

    ``order`` is ``PlanOrder(state)``, which callers may keep while the plan stays the same.
    """
    if state.project is None or state.plan is None:
        return []
    order = order or PlanOrder(state)
    reserved: set[str] = set()
    out: list[Ready] = []
    for a in order.entries:
        t = state.tasks.get(a.id)
        if t is None or t.status in (TaskStatus.ONGOING, TaskStatus.COMPLETED) or t.dispatched:
            continue
        team = tuple(a.robots)
        if any(rid in reserved or not _free(state, rid) for rid in team):
            continue
        if waits_for(state, a, now, order):
            continue
        reserved.update(team)
        out.append(Ready(task=a.id, robots=team, duration_hours=a.end_hours - a.start_hours))
    return out


def _free(state: TwinState, rid: str) -> bool:
    r = state.robots.get(rid)
    return r is not None and r.free
