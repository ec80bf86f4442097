"""The site's project as it is now (the initial one with every change applied)."""

from __future__ import annotations

from fastapi import APIRouter

from sitetwin.api.deps import SiteDep
from sitetwin.api.schemas.common import ERRORS
from sitetwin.domain.models import Project

__all__ = ["router"]

router = APIRouter(prefix="/api/sites/{site}", tags=["project"], responses=ERRORS)


@router.get("/project", summary="The project now: tasks, robot types, fleet, robots down")
def get_project(handle: SiteDep, initial: bool = False) -> Project:
    """``?initial=true``: the project as it was loaded, before any change."""
    state = handle.site.state
    project = state.initial_project if initial else state.project
    return project if project is not None else handle.site.project
