"""Sites: the list, one site's summary, creating one (admin)."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from sitetwin.api.registry import FleetConfig
from sitetwin.api.schemas.common import Create, Public
from sitetwin.domain.models import Project

__all__ = ["FleetPublic", "SiteCreate", "SitePublic"]


class SiteCreate(Create):
    id: Annotated[str, Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9._-]{0,99}$")]
    project: Project
    fleet: FleetConfig = FleetConfig()


class FleetPublic(Public):
    kind: str
    speed: float | None
    """Site hours per real hour; None: as fast as possible."""


class SitePublic(Public):
    id: str
    name: str
    revision: int
    clock_hours: float
    complete: bool
    running: bool
    error: str | None
    fleet: FleetPublic
    has_bim: bool
    plan_version: int
    planned_makespan_hours: float | None
    """Of plan v1."""
    plan_makespan_hours: float | None
    """Of the plan in force."""
    actual_makespan_hours: float | None
    tasks: dict[str, int]
    """Tasks per status."""
    robots: dict[str, int]
    """Robots per status."""
    pending_interventions: int
    replans_failed: int
    last_replan_failure: str | None
    duplicates_ignored: int
    """Robot reports delivered twice since this server started (stored once)."""
    reports_rejected: int
