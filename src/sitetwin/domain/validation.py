"""Semantic checks of a project: ids, cycles, coverage, windows. Each raises a typed error."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING

from sitetwin.domain.coverage import covered_units, team_covers
from sitetwin.errors import (
    DependencyCycleError,
    InvalidValueError,
    UncoverableTaskError,
    UnknownIdError,
    WindowError,
)

if TYPE_CHECKING:
    from sitetwin.domain.models import Project

__all__ = ["find_cycle", "topological_order", "validate_project"]

EPS = 1e-9


def validate_project(project: Project) -> None:
    """Raise the first problem found, or return if the project can be planned."""
    _check_ids(project)
    order = topological_order({t: task.after for t, task in project.tasks.items()})
    _check_coverage(project)
    _check_windows(project, order)


def _require(known: Iterable[str], value: str, field: str, what: str) -> None:
    if value not in known:
        raise UnknownIdError(f"unknown {what} {value!r}", field=field)


def _check_ids(project: Project) -> None:
    types = project.robot_types
    for tid, task in project.tasks.items():
        for i, pred in enumerate(task.after):
            _require(project.tasks, pred, f"tasks.{tid}.after[{i}]", "task")
            if pred == tid:
                raise DependencyCycleError([tid, tid])
        for rt in task.duration_hours_by_type:
            _require(types, rt, f"tasks.{tid}.duration_hours_by_type.{rt}", "robot type")
        if task.duration_hours_by_type and project.capability_mode == "one_per_robot":
            raise InvalidValueError(
                "per-type durations need capability_mode 'amounts'",
                field=f"tasks.{tid}.duration_hours_by_type",
            )
    for i, pair in enumerate(project.conflicts):
        for j, tid in enumerate(pair):
            _require(project.tasks, tid, f"conflicts[{i}][{j}]", "task")
        if pair[0] == pair[1]:
            raise InvalidValueError(
                f"task {pair[0]!r} conflicts with itself", field=f"conflicts[{i}]"
            )
    for rt in project.fleet or {}:
        _require(types, rt, f"fleet.{rt}", "robot type")
    robots = project.robot_by_id
    for i, rid in enumerate(project.robots_down):
        _require(robots, rid, f"robots_down[{i}]", "robot")


def find_cycle(after: Mapping[str, Iterable[str]]) -> list[str] | None:
    """A dependency cycle as a list of ids (first repeated last), or None."""
    state: dict[str, int] = {}  # 1 = on the stack, 2 = done
    stack: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        stack.append(node)
        for pred in after.get(node, ()):
            if state.get(pred) == 1:
                return [*stack[stack.index(pred) :], pred][::-1]
            if pred not in state and (cycle := visit(pred)):
                return cycle
        stack.pop()
        state[node] = 2
        return None

    for node in after:
        if node not in state and (cycle := visit(node)):
            return cycle
    return None


def topological_order(after: Mapping[str, Iterable[str]]) -> list[str]:
    """Ids with every predecessor before its successors; raises on a cycle."""
    cycle = find_cycle(after)
    if cycle:
        raise DependencyCycleError(cycle)
    order: list[str] = []
    seen: set[str] = set()

    def visit(node: str) -> None:
        seen.add(node)
        for pred in after.get(node, ()):
            if pred not in seen:
                visit(pred)
        order.append(node)

    for node in after:
        if node not in seen:
            visit(node)
    return order


def _check_coverage(project: Project) -> None:
    """Every task must be coverable by the whole fleet (or, without one, by the catalogue)."""
    has_fleet = project.has_fleet
    # Without a fleet, any number of robots of each type could be brought in.
    team = {t: project.count(t) if has_fleet else 10**6 for t in project.robot_types}
    caps = {t: rt.capabilities for t, rt in project.robot_types.items()}
    where = "the fleet" if has_fleet else "any robot type"
    for tid, task in project.tasks.items():
        for cap, amount in task.requires.items():
            have = covered_units({cap: amount}, team, caps, project.capability_mode)
            if have < amount:
                raise UncoverableTaskError(
                    f"requires {amount} x {cap!r} but {where} provides {have}",
                    field=f"tasks.{tid}.requires.{cap}",
                )
        if not team_covers(task.requires, team, caps, project.capability_mode):
            raise UncoverableTaskError(
                f"{where} cannot provide {dict(task.requires)} at once, one unit per robot",
                field=f"tasks.{tid}.requires",
            )


def _check_windows(project: Project, order: list[str]) -> None:
    """Earliest finishes along precedence chains must meet every deadline."""
    earliest_finish: dict[str, float] = {}
    chain_from: dict[str, str | None] = {}
    for tid in order:
        task = project.tasks[tid]
        start, via = task.release_hours, None
        for pred in task.after:
            if earliest_finish[pred] > start:
                start, via = earliest_finish[pred], pred
        fastest = min([task.duration_hours, *task.duration_hours_by_type.values()])
        earliest_finish[tid] = start + fastest
        chain_from[tid] = via
        if task.deadline_hours is not None and earliest_finish[tid] > task.deadline_hours + EPS:
            chain = [tid]
            while (prev := chain_from[chain[-1]]) is not None:
                chain.append(prev)
            path = " -> ".join(reversed(chain))
            raise WindowError(
                f"cannot finish by {task.deadline_hours:g} h: the earliest finish is "
                f"{earliest_finish[tid]:g} h (via {path})",
                field=f"tasks.{tid}.deadline_hours",
            )
