"""Plan versions (kept forever), what moved between two, and Gantt lanes."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Path, Query

from sitetwin.api.deps import SiteDep
from sitetwin.api.errors import ApiError
from sitetwin.api.runtime import SiteHandle
from sitetwin.api.schemas.common import ERRORS, ErrorPublic
from sitetwin.api.schemas.plans import GanttPublic, PlanSummary, PlanVersionPublic
from sitetwin.api.views import gantt_public, plan_public, plan_summary
from sitetwin.twin.diff import PlanDiff, diff_plans
from sitetwin.twin.state import PlanVersion

__all__ = ["router"]

router = APIRouter(
    prefix="/api/sites/{site}",
    tags=["plans"],
    responses={**ERRORS, 404: {"model": ErrorPublic, "description": "No such site or version"}},
)
Version = Annotated[int, Path(ge=1, description="Plan version (1 = the first plan)")]


def _version(handle: SiteHandle, version: int | None, field: str = "version") -> PlanVersion:
    plans = handle.site.state.plans
    if version is None:
        if not plans:
            raise ApiError(404, f"site {handle.config.id!r} has no plan yet", field=field)
        return plans[-1]
    if not 1 <= version <= len(plans):
        raise ApiError(404, f"no plan version {version} (the site has 1-{len(plans)})", field=field)
    return plans[version - 1]


@router.get("/plan", summary="The plan in force")
def current_plan(handle: SiteDep) -> PlanVersionPublic:
    return plan_public(_version(handle, None))


@router.get("/plans", summary="Every plan version, oldest first")
def list_plans(handle: SiteDep) -> list[PlanSummary]:
    return [plan_summary(p) for p in handle.site.state.plans]


@router.get("/plans/{version}", summary="One plan version")
def get_plan(handle: SiteDep, version: Version) -> PlanVersionPublic:
    return plan_public(_version(handle, version))


@router.get("/plans/{version}/diff", summary="What moved from another version to this one")
def plan_diff(
    handle: SiteDep,
    version: Version,
    against: Annotated[int | None, Query(ge=1, description="Default: the version before")] = None,
) -> PlanDiff:
    new = _version(handle, version)
    if against is None and version == 1:
        return new.diff
    old = _version(handle, against if against is not None else version - 1, field="against")
    return diff_plans(old.plan, new.plan)


@router.get("/plan/gantt", summary="Gantt lanes of the plan in force, with the actual runs")
def current_gantt(handle: SiteDep) -> GanttPublic:
    return gantt_public(handle.site.state, _version(handle, None), handle.site.now())


@router.get("/plans/{version}/gantt", summary="Gantt lanes of one plan version")
def gantt(handle: SiteDep, version: Version) -> GanttPublic:
    return gantt_public(handle.site.state, _version(handle, version), handle.site.now())
