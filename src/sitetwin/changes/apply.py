"""``apply(project, changes)``: a new validated project, or a typed error and nothing changed."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from sitetwin.changes.vocabulary import (
    AddConflict,
    AddDependency,
    Change,
    RemoveConflict,
    RemoveDependency,
    RobotCount,
    RobotDown,
    RobotUp,
    SetDeadline,
    SetDuration,
    SetEarliestStart,
    ShiftStart,
)
from sitetwin.domain.models import Project, Task, robot_id
from sitetwin.errors import ChangeError, InputError, UnknownIdError

__all__ = ["apply", "apply_one", "describe"]


def apply(project: Project, changes: Iterable[Change]) -> Project:
    """Apply changes in order; the input project is never modified."""
    for i, change in enumerate(changes):
        project = apply_one(project, change, field=f"changes[{i}]")
    return project


def apply_one(project: Project, change: Change, *, field: str = "change") -> Project:
    """Apply one change; errors name the change and the culprit."""
    data = _edit(project.model_dump(), project, change, field)
    try:
        return Project.model_validate(data)
    except InputError as e:
        raise ChangeError(f"{describe(change, project)}: {e}", field=field) from None


def _task(project: Project, tid: str, field: str) -> Task:
    if tid not in project.tasks:
        raise UnknownIdError(f"unknown task {tid!r}", field=field)
    return project.tasks[tid]


def _robot_type(project: Project, rt: str, field: str) -> None:
    if rt not in project.robot_types:
        raise UnknownIdError(f"unknown robot type {rt!r}", field=field)


def _robot(project: Project, rid: str, field: str) -> None:
    if rid not in project.robot_by_id:
        raise UnknownIdError(f"unknown robot {rid!r}", field=field)


def _same_pair(a: tuple[str, str], b: Iterable[str]) -> bool:
    return set(a) == set(b)


def _edit(data: dict[str, Any], project: Project, change: Change, field: str) -> dict[str, Any]:
    """Return ``data`` (a dump of ``project``) with ``change`` made."""
    tasks: dict[str, dict[str, Any]] = data["tasks"]
    match change:
        case AddDependency(task=pred, successor=succ) | RemoveDependency(task=pred, successor=succ):
            _task(project, pred, f"{field}.task")
            after = list(_task(project, succ, f"{field}.successor").after)
            if isinstance(change, AddDependency):
                after += [] if pred in after else [pred]
            elif pred in after:
                after.remove(pred)
            else:
                raise ChangeError(f"{succ} does not depend on {pred}", field=field)
            tasks[succ]["after"] = after
        case SetDuration(task=tid, hours=hours):
            _task(project, tid, f"{field}.task")
            tasks[tid]["duration_hours"] = hours
            tasks[tid]["duration_hours_by_type"] = {}
        case ShiftStart(task=tid, hours=hours):
            task = _task(project, tid, f"{field}.task")
            tasks[tid]["release_hours"] = max(0.0, task.release_hours + hours)
        case SetEarliestStart(task=tid, hours=hours):
            _task(project, tid, f"{field}.task")
            tasks[tid]["release_hours"] = hours
        case SetDeadline(task=tid, hours=hours):
            _task(project, tid, f"{field}.task")
            tasks[tid]["deadline_hours"] = hours
        case RobotCount(robot_type=rt, delta=delta):
            _robot_type(project, rt, f"{field}.robot_type")
            new = project.count(rt) + delta
            if new < 0:
                raise ChangeError(
                    f"{rt} has {project.count(rt)} robots, cannot remove {-delta}", field=field
                )
            fleet = {t: project.count(t) for t in project.robot_types}
            fleet[rt] = new
            data["fleet"] = fleet
            gone = {robot_id(rt, k) for k in range(new + 1, project.count(rt) + 1)}
            data["robots_down"] = [r for r in project.robots_down if r not in gone]
        case AddConflict(tasks=pair) | RemoveConflict(tasks=pair):
            for j, tid in enumerate(pair):
                _task(project, tid, f"{field}.tasks[{j}]")
            kept = [c for c in project.conflicts if not _same_pair(pair, c)]
            if isinstance(change, AddConflict):
                kept.append(pair)
            elif len(kept) == len(project.conflicts):
                raise ChangeError(f"{pair[0]} and {pair[1]} are not in conflict", field=field)
            data["conflicts"] = kept
        case RobotDown(robot=rid):
            _robot(project, rid, f"{field}.robot")
            if rid not in project.robots_down:
                data["robots_down"] = [*project.robots_down, rid]
        case RobotUp(robot=rid):
            _robot(project, rid, f"{field}.robot")
            data["robots_down"] = [r for r in project.robots_down if r != rid]
    return data


def _task_label(project: Project, tid: str) -> str:
    task = project.tasks.get(tid)
    return f"{task.label} ({tid})" if task and task.label else tid


def _hours(h: float) -> str:
    return f"{h:+g} h"


def describe(change: Change, project: Project | None = None) -> str:
    """A line a site manager can read: ``Install Window Frame (T8): earliest start +1 h``."""

    def t(tid: str) -> str:
        return _task_label(project, tid) if project else tid

    match change:
        case AddDependency(task=pred, successor=succ):
            return f"{t(succ)} now waits for {t(pred)}"
        case RemoveDependency(task=pred, successor=succ):
            return f"{t(succ)} no longer waits for {t(pred)}"
        case SetDuration(task=tid, hours=hours):
            old = (
                f"{project.tasks[tid].duration_hours:g} -> "
                if project and tid in project.tasks
                else ""
            )
            return f"{t(tid)}: duration {old}{hours:g} h"
        case ShiftStart(task=tid, hours=hours):
            return f"{t(tid)}: earliest start {_hours(hours)}"
        case SetEarliestStart(task=tid, hours=hours):
            return f"{t(tid)}: not before {hours:g} h"
        case SetDeadline(task=tid, hours=hours):
            return f"{t(tid)}: " + ("no deadline" if hours is None else f"finish by {hours:g} h")
        case RobotCount(robot_type=rt, delta=delta):
            if project and rt in project.robot_types:
                name = project.robot_types[rt].name or "robot"
                plural = f"{name}s" if name.lower().endswith("robot") else f"{name} robots"
                return f"{rt} {plural}: {project.count(rt)} -> {project.count(rt) + delta}"
            return f"{rt} robots: {delta:+d}"
        case AddConflict(tasks=(a, b)):
            return f"{t(a)} and {t(b)} may not run at the same time"
        case RemoveConflict(tasks=(a, b)):
            return f"{t(a)} and {t(b)} may run at the same time again"
        case RobotDown(robot=rid):
            return f"robot {rid} is down"
        case RobotUp(robot=rid):
            return f"robot {rid} is back"
