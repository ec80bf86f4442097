"""The event stream of one client: catch up from the log, then follow the feed live.

One SSE message per stored event: ``id`` is the revision, ``event`` the event type
(``task_started``, ``plan_adopted``, …), ``data`` the event as JSON (as ``GET events``
returns it). A reconnecting ``EventSource`` sends ``Last-Event-ID`` and gets every event
after it, once each, in order.
"""

from __future__ import annotations

import typing
from collections.abc import AsyncIterator

from sse_starlette.event import ServerSentEvent

from sitetwin.api.feed import LAGGING, Outgoing, outgoing
from sitetwin.api.runtime import SiteHandle
from sitetwin.errors import InvalidValueError
from sitetwin.twin.events import EventData

__all__ = ["EVENT_TYPES", "event_stream", "parse_types"]

PAGE = 500


def _types() -> frozenset[str]:
    union = typing.get_args(EventData)[0]
    return frozenset(cls.model_fields["type"].default for cls in typing.get_args(union))


EVENT_TYPES = _types()


def parse_types(text: str | None) -> frozenset[str] | None:
    """``task_started,task_finished`` → a set (None: every type); unknown names refused."""
    if text is None or not text.strip():
        return None
    wanted = frozenset(t.strip() for t in text.split(",") if t.strip())
    unknown = sorted(wanted - EVENT_TYPES)
    if unknown:
        raise InvalidValueError(
            f"unknown event type {unknown[0]!r} (known: {', '.join(sorted(EVENT_TYPES))})",
            field="types",
        )
    return wanted


async def event_stream(
    handle: SiteHandle, since: int, types: frozenset[str] | None, retry_ms: int
) -> AsyncIterator[ServerSentEvent | bytes]:
    """Every event after ``since``, then each new one as it is stored.

    Events waiting together go out in one write (a burst of reports costs one send per
    client, not one per event)."""
    queue = handle.feed.subscribe()

    def wanted(item: Outgoing) -> bool:
        return types is None or item.type in types

    try:
        yield ServerSentEvent(comment=f"site {handle.config.id} after {since}", retry=retry_ms)
        last = since
        while True:
            while True:  # catch up from the log, a page at a time
                page = [outgoing(e) for e in handle.site.events(since=last, limit=PAGE)]
                if page:
                    last = page[-1].revision
                    caught_up = b"".join(item.frame for item in page if wanted(item))
                    if caught_up:
                        yield caught_up
                if len(page) < PAGE:
                    break
            behind = False
            while not behind:  # live, until something is missing
                batch = [await queue.get()]
                while not queue.empty() and len(batch) < PAGE:
                    batch.append(queue.get_nowait())
                frames: list[bytes] = []
                for item in batch:
                    if item is LAGGING or item.revision > last + 1:
                        handle.feed.ensure_running()
                        behind = True
                        break
                    if item.revision <= last:
                        continue
                    last = item.revision
                    if wanted(item):
                        frames.append(item.frame)
                if frames:
                    yield b"".join(frames)
    finally:
        handle.feed.unsubscribe(queue)
