"""Real servers for the API tests: uvicorn in a thread (or a ``sitetwin serve`` process) on a
free port, httpx clients with tokens, and waiting helpers."""

from __future__ import annotations

import socket
import threading
import time
from collections.abc import Callable, Iterator
from types import TracebackType
from typing import Any, TypeVar

import httpx
import uvicorn

from sitetwin.api import ApiSettings, Runtime, create_app
from sitetwin.api.auth import Role
from sitetwin.api.registry import FleetConfig, SiteConfig
from sitetwin.domain.models import Project
from sitetwin.fleet.scenario import Scenario
from sitetwin.solver import SolveOptions
from sitetwin.twin.events import Event, event_adapter
from sitetwin.twin.orchestrator import TwinOptions

__all__ = [
    "OPTIONS",
    "Message",
    "ServerThread",
    "all_events",
    "free_port",
    "messages",
    "site_config",
    "wait_for",
]

OPTIONS = TwinOptions(solve=SolveOptions(workers=1, seed=0, time_limit_s=20))
T = TypeVar("T")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def site_config(
    site: str, speed: float | None, scenario: Scenario | None = None, **fleet: Any
) -> SiteConfig:
    return SiteConfig(
        id=site, fleet=FleetConfig(speed=speed, scenario=scenario or Scenario(), **fleet)
    )


def wait_for(
    probe: Callable[[], T | None], timeout: float = 60.0, every: float = 0.05, what: str = ""
) -> T:
    """Call ``probe`` until it returns something other than None (or fail after timeout)."""
    deadline = time.monotonic() + timeout
    while True:
        value = probe()
        if value is not None:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout} s waiting for {what or probe}")
        time.sleep(every)


class ServerThread:
    """The real app on a real socket, served by uvicorn in a thread of this process."""

    def __init__(
        self,
        db_url: str,
        boot: list[tuple[SiteConfig, Project | None]] | None = None,
        *,
        settings: ApiSettings | None = None,
        options: TwinOptions = OPTIONS,
    ) -> None:
        self.runtime = Runtime(db_url, options=options, boot=boot or [])
        self.tokens = {
            role: self.runtime.tokens.create(role, f"test {role.value}").token for role in Role
        }
        self.app = create_app(self.runtime, settings or ApiSettings())
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        config = uvicorn.Config(
            self.app,
            host="127.0.0.1",
            port=self.port,
            log_level="warning",
            timeout_graceful_shutdown=1,
        )
        self.server = uvicorn.Server(config)
        self.thread = threading.Thread(target=self.server.run, name="uvicorn", daemon=True)
        self._clients: list[httpx.Client] = []

    def __enter__(self) -> ServerThread:
        self.thread.start()
        wait_for(lambda: True if self.server.started else None, 120, what="server start")
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        for c in self._clients:
            c.close()
        self.server.should_exit = True
        self.thread.join(60)
        assert not self.thread.is_alive(), "the server did not stop"

    def client(self, role: Role | None = Role.VIEWER, token: str | None = None) -> httpx.Client:
        """A client with the token of ``role`` (or the given token, or none); closed on exit."""
        secret = token if token is not None else (self.tokens[role] if role else None)
        headers = {"Authorization": f"Bearer {secret}"} if secret else {}
        c = httpx.Client(base_url=self.url, headers=headers, timeout=60)
        self._clients.append(c)
        return c


def all_events(client: httpx.Client, site: str) -> list[Event]:
    """The whole log of a site, read over the API page by page."""
    out: list[Event] = []
    since = 0
    while True:
        page = client.get(f"/api/sites/{site}/events", params={"since": since}).json()
        out += [event_adapter.validate_python(e) for e in page["events"]]
        if page["next_since"] == since:
            return out
        since = page["next_since"]


class Message:
    """One Server-Sent Events message as a client sees it, with the time it arrived."""

    def __init__(self, id: str | None, event: str | None, data: str, at: float) -> None:
        self.id = id
        self.event = event
        self.data = data
        self.at = at

    @property
    def revision(self) -> int:
        assert self.id is not None
        return int(self.id)


def messages(response: httpx.Response, pings: bool = False) -> Iterator[Message]:
    """Parse an event stream; comments (keep-alive pings) are skipped, or yielded as
    messages without an id when ``pings``."""
    fields: dict[str, list[str]] = {}
    for line in response.iter_lines():
        if not line:
            if "data" in fields:
                yield Message(
                    fields["id"][-1] if "id" in fields else None,
                    fields["event"][-1] if "event" in fields else None,
                    "\n".join(fields["data"]),
                    time.time(),
                )
            fields = {}
            continue
        if line.startswith(":"):
            if pings:
                yield Message(None, None, line, time.time())
            continue
        name, _, value = line.partition(":")
        fields.setdefault(name, []).append(value.removeprefix(" "))
