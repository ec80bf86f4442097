"""The site's event log, read in pages (``?since=REV``)."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Query

from sitetwin.api.deps import SiteDep
from sitetwin.api.schemas.common import ERRORS, Public
from sitetwin.api.streaming import parse_types
from sitetwin.twin.events import Event

__all__ = ["router"]

router = APIRouter(prefix="/api/sites/{site}", tags=["events"], responses=ERRORS)


class EventPage(Public):
    events: list[Event]
    last_revision: int
    """The site's newest revision."""
    next_since: int
    """Pass as ``since`` to read on (the revision of the last event here)."""


@router.get("/events", summary="Events after revision SINCE, oldest first")
def list_events(
    handle: SiteDep,
    since: Annotated[int, Query(ge=0, description="Revision to read after")] = 0,
    limit: Annotated[int, Query(ge=1, le=10_000)] = 1000,
    types: Annotated[
        str | None, Query(max_length=1000, description="Comma-separated event types")
    ] = None,
) -> EventPage:
    wanted = parse_types(types)
    events = handle.site.events(since=since, limit=limit)
    last = events[-1].revision if events else since
    return EventPage(
        events=[e for e in events if wanted is None or e.type in wanted],
        last_revision=handle.site.state.revision,
        next_since=last,
    )
