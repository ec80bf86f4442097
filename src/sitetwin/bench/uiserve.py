"""A real twin server in a background thread and the system Chromium, for the UI bench
and the browser tests (never imported by the product).

``LiveServer(runtime)`` serves ``create_app(runtime)`` with uvicorn on a free local port
until the ``with`` block ends. ``chromium(playwright)`` launches Debian's Chromium (never a
downloaded browser) headless with a fresh profile.
"""

from __future__ import annotations

import os
import shutil
import socket
import tempfile
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from types import TracebackType
from typing import TYPE_CHECKING

import uvicorn

from sitetwin.api.app import create_app
from sitetwin.api.runtime import Runtime
from sitetwin.api.serve import Server
from sitetwin.domain import paper_case_study
from sitetwin.domain.models import Project

if TYPE_CHECKING:
    from playwright.sync_api import BrowserContext, Playwright

__all__ = [
    "CHROMIUM_ARGS",
    "LiveServer",
    "chromium",
    "find_chromium",
    "free_port",
    "two_sprayer_case_study",
]

CHROMIUM_ARGS = (
    "--no-sandbox",
    "--headless",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
)
_CANDIDATES = ("/usr/lib/chromium/chromium", "/usr/bin/chromium", "/usr/bin/chromium-browser")


def find_chromium() -> str | None:
    """``$SITETWIN_CHROMIUM``, else Debian's Chromium; None when there is none."""
    env = os.environ.get("SITETWIN_CHROMIUM")
    if env:
        return env if Path(env).is_file() else None
    for path in _CANDIDATES:
        if Path(path).is_file() and os.access(path, os.X_OK):
            return path
    return shutil.which("chromium")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def two_sprayer_case_study() -> Project:
    """The paper's case study with two sprayer robots (the table allows 1-2), so "one of
    the spray robots is down" leaves a plan."""
    p = paper_case_study()
    fleet = {t: p.count(t) for t in p.robot_types}
    fleet["R6"] = 2
    return p.with_fleet(fleet)


class LiveServer:
    """uvicorn serving the runtime in a thread; ``url`` once the sites are open."""

    def __init__(self, runtime: Runtime, *, startup_timeout_s: float = 120.0) -> None:
        self.runtime = runtime
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.startup_timeout_s = startup_timeout_s
        config = uvicorn.Config(
            create_app(runtime),
            host="127.0.0.1",
            port=self.port,
            log_level="warning",
            access_log=False,
            timeout_graceful_shutdown=2,
            lifespan="on",
        )
        self.server = Server(config)
        self.thread = threading.Thread(target=self.server.run, name="sitetwin-ui-server")

    def __enter__(self) -> LiveServer:
        self.thread.start()
        deadline = time.monotonic() + self.startup_timeout_s
        while not self.server.started:
            if not self.thread.is_alive():
                raise RuntimeError("the server stopped while starting")
            if time.monotonic() > deadline:
                self.stop()
                raise TimeoutError(f"the server did not start in {self.startup_timeout_s:g} s")
            time.sleep(0.05)
        return self

    def stop(self) -> None:
        self.server.should_exit = True
        self.thread.join(timeout=30)

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.stop()


@contextmanager
def chromium(
    playwright: Playwright,
    executable: str | None = None,
    extra_args: tuple[str, ...] = (),
    **context: object,
) -> Iterator[BrowserContext]:
    """Headless system Chromium with a fresh profile (removed afterwards); ``extra_args``
    add to ``CHROMIUM_ARGS`` (a fake microphone, for instance)."""
    path = executable or find_chromium()
    if path is None:
        raise FileNotFoundError("no Chromium: apt-get install chromium (or set SITETWIN_CHROMIUM)")
    profile = tempfile.mkdtemp(prefix="sitetwin-chromium-")
    try:
        ctx = playwright.chromium.launch_persistent_context(
            profile,
            executable_path=path,
            headless=True,
            args=[*CHROMIUM_ARGS, *extra_args],
            **context,  # type: ignore[arg-type]
        )
        try:
            yield ctx
        finally:
            ctx.close()
    finally:
        shutil.rmtree(profile, ignore_errors=True)
