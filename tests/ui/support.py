"""Helpers of the UI tests: a served twin with tokens, a browser page that records console
errors, waiting, and where screenshots go (``artifacts/ui/``, git-ignored)."""

from __future__ import annotations

import json
import shutil
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from types import TracebackType
from typing import TypeVar

from playwright.sync_api import ConsoleMessage, Error, Page

from sitetwin.api.auth import Role
from sitetwin.api.registry import BimConfig, FleetConfig, SiteConfig
from sitetwin.api.runtime import Runtime
from sitetwin.bench.uiserve import LiveServer
from sitetwin.domain.models import Project
from sitetwin.solver import SolveOptions
from sitetwin.twin.orchestrator import TwinOptions

__all__ = [
    "ARTIFACTS",
    "OPTIONS",
    "FakeTranscriber",
    "Watched",
    "bim_site",
    "serve",
    "sign_in",
    "site",
    "wait_for",
]

ARTIFACTS = Path(__file__).resolve().parents[2] / "artifacts" / "ui"
OPTIONS = TwinOptions(solve=SolveOptions(workers=1, seed=0, time_limit_s=20))
T = TypeVar("T")


EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def site(site_id: str, speed: float | None, bim: BimConfig | None = None) -> SiteConfig:
    return SiteConfig(id=site_id, fleet=FleetConfig(speed=speed, duration_noise=0.05), bim=bim)


def bim_site(site_id: str, speed: float | None, folder: Path) -> tuple[SiteConfig, Project]:
    """The demo building (examples/demo-building.ifc) as a site: its project from the
    mapping, the model copied to ``folder`` (the twin writes as-built state into it)."""
    from sitetwin.bim.importer import import_model
    from sitetwin.bim.links import dump_links

    model = folder / "demo-building.ifc"
    shutil.copyfile(EXAMPLES / "demo-building.ifc", model)
    imported = import_model(model, EXAMPLES / "demo-mapping.yaml")
    links = folder / "demo.bim.json"
    links.write_bytes(dump_links(imported.link))
    bim = BimConfig(model=str(model), links=str(links))
    return site(site_id, speed, bim), imported.project


def serve(db: Path, sites: list[tuple[SiteConfig, Project]]) -> tuple[LiveServer, dict[Role, str]]:
    runtime = Runtime(f"sqlite:///{db}", options=OPTIONS, boot=list(sites))
    tokens = {role: runtime.tokens.create(role, f"test {role.value}").token for role in Role}
    return LiveServer(runtime), tokens


def wait_for(probe: Callable[[], T | None], timeout: float = 30.0, what: str = "") -> T:
    deadline = time.monotonic() + timeout
    while True:
        value = probe()
        if value is not None:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout:g} s waiting for {what or probe}")
        time.sleep(0.05)


@dataclass
class Watched:
    """A page whose console errors and uncaught exceptions are kept to be checked."""

    page: Page
    errors: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.page.on("console", self._console)
        self.page.on("pageerror", self._page_error)

    def _console(self, message: ConsoleMessage) -> None:
        if message.type in ("error", "warning") and "[Intervention]" not in message.text:
            where = message.location
            at = f" at {where.get('url', '')}:{where.get('lineNumber', '')}" if where else ""
            self.errors.append(f"console {message.type}: {message.text}{at}")

    def _page_error(self, error: Error) -> None:
        self.errors.append(f"page error: {error}")

    def assert_clean(self) -> None:
        assert not self.errors, "\n".join(self.errors)

    def shot(self, name: str, *, full_page: bool = False) -> Path:
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        path = ARTIFACTS / f"{name}.png"
        self.page.screenshot(path=str(path), full_page=full_page)
        return path


def sign_in(w: Watched, base: str, token: str, site_id: str) -> None:
    """Through the sign-in page, as a person does; waits for the live dashboard."""
    page = w.page
    page.goto(f"{base}/ui/?next=/ui/sites/{site_id}")
    page.fill("#token", token)
    page.press("#token", "Enter")
    page.wait_for_selector("#dashboard", timeout=20_000)
    page.wait_for_selector('#conn[data-state="live"]', timeout=20_000)


@dataclass(frozen=True)
class Upload:
    path: str
    authorization: str | None
    body: bytes


class FakeTranscriber:
    """An OpenAI-compatible ``POST /v1/audio/transcriptions`` on a free port that keeps
    every upload and answers ``{"text": TEXT}``."""

    def __init__(self, text: str) -> None:
        self.uploads: list[Upload] = []
        uploads, answer = self.uploads, json.dumps({"text": text}).encode()

        class Handler(BaseHTTPRequestHandler):
            def do_POST(self) -> None:
                body = self.rfile.read(int(self.headers["Content-Length"]))
                uploads.append(Upload(self.path, self.headers.get("Authorization"), body))
                self.send_response(200)
                self.send_header("Content-Type", "application/json")
                self.send_header("Content-Length", str(len(answer)))
                self.end_headers()
                self.wfile.write(answer)

            def log_message(self, format: str, *args: object) -> None:
                pass

        self.server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.server.server_port}/v1"
        self.thread = threading.Thread(target=self.server.serve_forever)

    def __enter__(self) -> FakeTranscriber:
        self.thread.start()
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.server.shutdown()
        self.server.server_close()
        self.thread.join()
