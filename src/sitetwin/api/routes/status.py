"""The trackers: tasks, robots, materials and disruptions, as the twin knows them now."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Query

from sitetwin.api.deps import SiteDep
from sitetwin.api.errors import ApiError
from sitetwin.api.schemas.common import ERRORS, ErrorPublic
from sitetwin.api.schemas.status import (
    DisruptionPublic,
    MaterialPublic,
    RobotPublic,
    TaskPublic,
)
from sitetwin.api.views import disruption_public, material_public, robot_public, task_public
from sitetwin.twin.state import TaskStatus

__all__ = ["router"]

router = APIRouter(
    prefix="/api/sites/{site}",
    tags=["status"],
    responses={**ERRORS, 404: {"model": ErrorPublic, "description": "No such site or id"}},
)


def _missing(what: str, value: str) -> ApiError:
    return ApiError(404, f"unknown {what} {value!r}", field=what)


@router.get("/tasks", summary="The task status tracker")
def list_tasks(
    handle: SiteDep,
    status: Annotated[TaskStatus | None, Query(description="Only tasks in this status")] = None,
    q: Annotated[str | None, Query(max_length=200, description="Id or name contains")] = None,
) -> list[TaskPublic]:
    s = handle.site.state
    project = handle.site.project
    needle = q.casefold() if q else None
    return [
        task_public(project, t)
        for t in s.tasks.values()
        if (status is None or t.status is status)
        and (needle is None or needle in t.id.casefold() or needle in t.description.casefold())
    ]


@router.get("/tasks/{task}", summary="One task")
def get_task(handle: SiteDep, task: str) -> TaskPublic:
    t = handle.site.state.tasks.get(task)
    if t is None:
        raise _missing("task", task)
    return task_public(handle.site.project, t)


@router.get("/robots", summary="The robot status tracker")
def list_robots(handle: SiteDep) -> list[RobotPublic]:
    project = handle.site.project
    return [robot_public(project, r) for r in handle.site.state.robots.values()]


@router.get("/robots/{robot}", summary="One robot")
def get_robot(handle: SiteDep, robot: str) -> RobotPublic:
    r = handle.site.state.robots.get(robot)
    if r is None:
        raise _missing("robot", robot)
    return robot_public(handle.site.project, r)


@router.get("/materials", summary="Material lots: on order, delivered, carried, installed")
def list_materials(handle: SiteDep) -> list[MaterialPublic]:
    return [material_public(m) for m in handle.site.state.materials.values()]


@router.get("/materials/{material}", summary="One material lot")
def get_material(handle: SiteDep, material: str) -> MaterialPublic:
    m = handle.site.state.materials.get(material)
    if m is None:
        raise _missing("material", material)
    return material_public(m)


@router.get("/disruptions", summary="Every disruption reported, oldest first")
def list_disruptions(handle: SiteDep) -> list[DisruptionPublic]:
    return [disruption_public(d) for d in handle.site.state.disruptions]
