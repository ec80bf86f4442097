"""Live updates: Server-Sent Events of every state change of a site."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Header, Query, Request
from sse_starlette.sse import EventSourceResponse

from sitetwin.api.config import ApiSettings
from sitetwin.api.deps import StreamSiteDep
from sitetwin.api.errors import ApiError
from sitetwin.api.schemas.common import ERRORS, ErrorPublic
from sitetwin.api.streaming import event_stream, parse_types

__all__ = ["router"]

router = APIRouter(prefix="/api/sites/{site}", tags=["events"], responses=ERRORS)

DESCRIPTION = """\
One SSE message per stored event: `id` = revision, `event` = the event type, `data` = the
event as JSON. Without `since` or `Last-Event-ID` only new events are sent; a reconnecting
`EventSource` sends `Last-Event-ID` and resumes with no gap and no repeat.

A browser's `EventSource` cannot set an `Authorization` header: pass the token as
`?access_token=stk_…` instead (this route only). With htmx:
`<div hx-ext="sse" sse-connect="/api/sites/S/stream?access_token=…">` and
`hx-trigger="sse:task_started, sse:task_finished"` on what to refresh."""


def _resume_point(last_event_id: str | None, since: int | None, current: int) -> int:
    if last_event_id is not None and last_event_id.strip():
        try:
            value = int(last_event_id)
        except ValueError:
            raise ApiError(
                422, "Last-Event-ID must be a revision number", field="Last-Event-ID"
            ) from None
        field = "Last-Event-ID"
    elif since is not None:
        value, field = since, "since"
    else:
        return current
    if not 0 <= value <= current:
        raise ApiError(
            422, f"{field} {value} is not a revision of this site (0-{current})", field=field
        )
    return value


@router.get(
    "/stream",
    summary="Server-Sent Events of every state change",
    description=DESCRIPTION,
    response_class=EventSourceResponse,
    responses={
        200: {"content": {"text/event-stream": {}}, "description": "The event stream"},
        422: {"model": ErrorPublic},
    },
)
async def stream(
    request: Request,
    handle: StreamSiteDep,
    since: Annotated[
        int | None, Query(ge=0, description="Replay events after this revision")
    ] = None,
    types: Annotated[str | None, Query(max_length=1000, description="Only these types")] = None,
    last_event_id: Annotated[str | None, Header(max_length=20)] = None,
) -> EventSourceResponse:
    settings: ApiSettings = request.app.state.settings
    start = _resume_point(last_event_id, since, handle.site.state.revision)
    wanted = parse_types(types)
    return EventSourceResponse(
        event_stream(handle, start, wanted, settings.stream_retry_ms),
        ping=settings.stream_ping_s,
        headers={"Cache-Control": "no-store"},
    )
