"""The plan a replan starts from: what really happened, on the solver's time grid.

The solver freezes every task of ``previous`` that starts at or before T_R. So the twin
hands it an *as-run* plan instead of the old desired one: finished tasks with their reported
times, running tasks with their reported start and an estimated end (after T_R), and only
those not-yet-started tasks that the old plan still puts after T_R (for the deviation
penalty). Times are snapped to the solver's unit, which it also uses for frozen work, so the
checker sees the frozen tasks kept exactly.
"""

from __future__ import annotations

import math

from sitetwin.domain.models import Assignment, Plan, Project
from sitetwin.plan.frozen import EPS
from sitetwin.twin.state import TaskState, TaskStatus, TwinState

__all__ = ["as_run_plan", "estimated_end", "grid_round", "grid_up", "planned_hours"]

MIN_PROGRESS = 0.1
"""Below this reported fraction, progress is too little to extrapolate from."""


def grid_up(hours: float, unit: float) -> float:
    """The first grid time at or after ``hours``."""
    return math.ceil(hours / unit - 1e-9) * unit


def grid_round(hours: float, unit: float) -> float:
    """The nearest grid time."""
    return round(hours / unit) * unit


def estimated_end(task: TaskState, planned_hours: float) -> float:
    """When a running task should finish: from its progress if enough is reported, else
    its start plus the planned duration."""
    start = task.started_hours or 0.0
    if (
        task.progress >= MIN_PROGRESS
        and task.progress_hours is not None
        and task.progress_hours > start
    ):
        return start + (task.progress_hours - start) / task.progress
    return start + planned_hours


def planned_hours(state: TwinState, tid: str) -> float:
    """The task's duration in the plan in force (or in the project, if it is not planned)."""
    plan = state.plan
    if plan is not None and tid in plan.by_id:
        a = plan.by_id[tid]
        return a.end_hours - a.start_hours
    assert state.project is not None
    return state.project.tasks[tid].duration_hours


def _expected_hours(state: TwinState, project: Project, tid: str, robots: tuple[str, ...]) -> float:
    """How long a running task takes with its team, by the project as it is now (a changed
    duration counts), or by the plan if the team is no longer in the fleet."""
    types = {project.robot_by_id[r].type for r in robots if r in project.robot_by_id}
    if len(types) == 0 or any(r not in project.robot_by_id for r in robots):
        return planned_hours(state, tid)
    return project.tasks[tid].duration_for(types)


def as_run_plan(
    state: TwinState, at_hours: float, unit: float, project: Project | None = None
) -> Plan:
    """The plan to replan ``project`` (the state's by default) from at ``at_hours``, a grid
    time at or after the site clock."""
    project = project or state.project
    assert project is not None
    rows: list[Assignment] = []
    old = state.plan.by_id if state.plan is not None else {}
    for tid, t in state.tasks.items():
        if t.status is TaskStatus.COMPLETED and t.started_hours is not None:
            end = t.finished_hours if t.finished_hours is not None else t.started_hours
            rows.append(
                Assignment(
                    id=tid,
                    start_hours=grid_round(t.started_hours, unit),
                    end_hours=grid_round(end, unit),
                    robots=list(t.robots),
                )
            )
        elif t.status is TaskStatus.ONGOING and t.started_hours is not None:
            end = estimated_end(t, _expected_hours(state, project, tid, t.robots))
            rows.append(
                Assignment(
                    id=tid,
                    start_hours=grid_round(t.started_hours, unit),
                    end_hours=max(grid_up(end, unit), grid_up(at_hours, unit) + unit),
                    robots=list(t.robots),
                )
            )
        elif (a := old.get(tid)) is not None and a.start_hours > at_hours + EPS:
            rows.append(a)
    return Plan(tasks=rows)
