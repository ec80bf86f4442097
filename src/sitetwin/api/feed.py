"""One reader of a site's log that fans every new event out to the connected streams.

Each stream subscribes first, then catches up from the database, then takes live events
from its queue, skipping what it has sent: so it misses nothing and repeats nothing. A
stream that falls too far behind is told to catch up from the database again. The reader
only runs while someone listens: without streams a site pays nothing for it.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
from dataclasses import dataclass

from sitetwin.twin.events import Event
from sitetwin.twin.orchestrator import Site

__all__ = ["Feed", "Outgoing", "outgoing"]

log = logging.getLogger(__name__)


@dataclass(frozen=True, slots=True)
class Outgoing:
    """An event as a stream sends it: one SSE message, encoded once, shared by every client."""

    revision: int
    type: str
    frame: bytes
    """``id: REV``, ``event: TYPE``, ``data: JSON`` (one line: the JSON is compact)."""


LAGGING = Outgoing(revision=-1, type="", frame=b"")
"""Put in a queue that overflowed: the stream reads the log again."""


def outgoing(event: Event) -> Outgoing:
    data = event.model_dump_json()
    frame = f"id: {event.revision}\r\nevent: {event.type}\r\ndata: {data}\r\n\r\n".encode()
    return Outgoing(revision=event.revision, type=event.type, frame=frame)


class Feed:
    def __init__(self, site: Site, queue_size: int = 10_000) -> None:
        self.site = site
        self.queue_size = queue_size
        self._queues: set[asyncio.Queue[Outgoing]] = set()
        self._task: asyncio.Task[None] | None = None

    async def _pump(self, since: int) -> None:
        try:
            async for event in self.site.follow(since=since):
                item = outgoing(event)
                for q in list(self._queues):
                    try:
                        q.put_nowait(item)
                    except asyncio.QueueFull:
                        while not q.empty():
                            q.get_nowait()
                        q.put_nowait(LAGGING)
        except Exception:
            log.exception("site %s: the event feed stopped", self.site.id)
            for q in list(self._queues):
                with contextlib.suppress(asyncio.QueueFull):
                    q.put_nowait(LAGGING)
            raise

    def subscribe(self) -> asyncio.Queue[Outgoing]:
        """A queue of the events stored from now on (start the reader if it sleeps)."""
        q: asyncio.Queue[Outgoing] = asyncio.Queue(self.queue_size)
        self._queues.add(q)
        self.ensure_running()
        return q

    def ensure_running(self) -> None:
        """Start the reader if it is not running (first stream, or after a failure)."""
        if self._queues and (self._task is None or self._task.done()):
            self._task = asyncio.create_task(self._pump(self.site.state.revision))

    def unsubscribe(self, q: asyncio.Queue[Outgoing]) -> None:
        self._queues.discard(q)
        if not self._queues and self._task is not None:
            self._task.cancel()
            self._task = None

    @property
    def clients(self) -> int:
        return len(self._queues)

    async def close(self) -> None:
        if self._task is not None:
            self._task.cancel()
            with contextlib.suppress(BaseException):
                await self._task
            self._task = None
