"""Operator-reported disruptions: into the simulation when the fleet is simulated (the world
changes and the twin learns it from the robots, as it would on a real site), otherwise
straight to the twin, which records it, changes the project and replans."""

from __future__ import annotations

from sitetwin.api.runtime import SiteHandle
from sitetwin.errors import InvalidValueError, UnknownIdError
from sitetwin.fleet.adapter import DisruptionKind
from sitetwin.fleet.scenario import (
    Disruption,
    MaterialDelay,
    RobotBreakdown,
    RobotRepair,
    TaskSlow,
)
from sitetwin.plan.frozen import EPS
from sitetwin.twin.state import PlanVersion

__all__ = ["disrupt"]


def _need(value: str | float | None, field: str, what: str) -> None:
    if value is None:
        raise InvalidValueError(f"{what} is required for this kind", field=field)


def _simulated(
    at: float,
    kind: DisruptionKind,
    robot: str | None,
    task: str | None,
    material: str | None,
    factor: float | None,
    until_hours: float | None,
) -> Disruption:
    """The disruption as the simulation models it (the ids were checked already)."""
    if kind is DisruptionKind.ROBOT_BREAKDOWN and robot is not None:
        return RobotBreakdown(at=at, robot=robot)
    if kind is DisruptionKind.ROBOT_REPAIRED and robot is not None:
        return RobotRepair(at=at, robot=robot)
    if kind is DisruptionKind.TASK_SLOW and task is not None and factor is not None:
        return TaskSlow(at=at, task=task, factor=factor)
    if material is not None and until_hours is not None:
        return MaterialDelay(at=at, material=material, until=until_hours)
    raise InvalidValueError(f"cannot simulate {kind.value!r}", field="kind")


async def disrupt(
    handle: SiteHandle,
    kind: DisruptionKind,
    *,
    robot: str | None = None,
    task: str | None = None,
    material: str | None = None,
    factor: float | None = None,
    until_hours: float | None = None,
    detail: str = "",
) -> PlanVersion | None:
    """Check the ids, then inject or report; the plan adopted for it (None: not yet)."""
    site = handle.site
    project = site.project
    if kind in (DisruptionKind.ROBOT_BREAKDOWN, DisruptionKind.ROBOT_REPAIRED):
        _need(robot, "robot", "robot")
        if robot not in project.robot_by_id:
            raise UnknownIdError(f"unknown robot {robot!r}", field="robot")
    elif kind is DisruptionKind.TASK_SLOW:
        _need(task, "task", "task")
        _need(factor, "factor", "factor")
        if task not in project.tasks:
            raise UnknownIdError(f"unknown task {task!r}", field="task")
    elif kind is DisruptionKind.MATERIAL_DELAYED:
        _need(material, "material", "material")
        _need(until_hours, "until_hours", "until_hours")
        if material not in site.state.materials:
            raise UnknownIdError(f"unknown material {material!r}", field="material")
        assert until_hours is not None
        if until_hours < site.now() - EPS:
            raise InvalidValueError(
                f"{until_hours:g} h is in the past (the site clock is at {site.now():.2f} h)",
                field="until_hours",
            )
    else:
        raise InvalidValueError(f"cannot report {kind.value!r}", field="kind")
    if handle.sim is not None:
        handle.sim.inject(_simulated(site.now(), kind, robot, task, material, factor, until_hours))
        return None
    if kind is DisruptionKind.TASK_SLOW:
        raise InvalidValueError(
            "a real fleet cannot be slowed down from here: submit the task's new duration "
            "as a change",
            field="kind",
        )
    return await site.report_disruption(
        kind, robot=robot, material=material, until_hours=until_hours, detail=detail
    )
