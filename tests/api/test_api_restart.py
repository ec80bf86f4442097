"""``kill -9`` of a ``sitetwin serve`` process in the middle of a run, restart on the same
database: the state over the API is the replayed log, the run completes, no acknowledged
robot report is lost and duplicated reports are stored once."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
from pathlib import Path
from typing import Any

import httpx

from api.support import free_port, messages, wait_for
from sitetwin.api.auth import Role, TokenStore
from sitetwin.twin.orchestrator import state_digest
from sitetwin.twin.state import fold
from sitetwin.twin.store import EventStore
from twin.twin_support import DISRUPTIONS, audit_plans

SITE = "k9"


def serve_command(db_url: str, port: int, scenario: Path) -> list[str]:
    script = Path(sys.executable).with_name("sitetwin")
    return [
        str(script),
        "serve",
        "--project",
        "paper",
        "--site",
        SITE,
        "--speed",
        "1800",
        "--db",
        db_url,
        "--port",
        str(port),
        "--scenario",
        str(scenario),
        "--duplicate-rate",
        "0.2",
        "--time-limit",
        "20",
        "--workers",
        "1",
    ]


class Served:
    """One server process and a stream client recording what it was sent."""

    def __init__(self, cmd: list[str], port: int, token: str, log: Path) -> None:
        self.url = f"http://127.0.0.1:{port}"
        self.token = token
        with log.open("a") as err:
            self.proc = subprocess.Popen(cmd, stdout=err, stderr=err)
        self.client = httpx.Client(
            base_url=self.url, headers={"Authorization": f"Bearer {token}"}, timeout=30
        )

        def ready() -> bool | None:
            assert self.proc.poll() is None, f"the server exited: see {log}"
            try:
                return True if self.client.get("/readyz").status_code == 200 else None
            except httpx.TransportError:
                return None

        wait_for(ready, 120, every=0.1, what="the server to be ready")

    def watch_and_kill(self, since: int, after: int) -> list[dict[str, Any]]:
        """Stream events after ``since``; SIGKILL the server once ``after`` arrived."""
        seen: list[dict[str, Any]] = []

        def read() -> None:
            try:
                with self.client.stream(
                    "GET", f"/api/sites/{SITE}/stream", params={"since": since}
                ) as s:
                    for m in messages(s):
                        seen.append(httpx.Response(200, content=m.data).json())
                        if len(seen) >= after:
                            os.kill(self.proc.pid, signal.SIGKILL)
                            return
            except httpx.HTTPError:
                pass

        reader = threading.Thread(target=read)
        reader.start()
        reader.join(120)
        assert not reader.is_alive()
        assert self.proc.wait(timeout=30) == -signal.SIGKILL
        self.client.close()
        return seen

    def stop(self) -> int:
        self.client.close()
        self.proc.send_signal(signal.SIGTERM)
        return self.proc.wait(timeout=30)


def stored(db_url: str) -> list[Any]:
    with EventStore(db_url) as store:
        return store.events(SITE)


def test_kill_9_mid_run_and_restart(db_url: str, tmp_path: Path) -> None:
    scenario = tmp_path / "scenario.yaml"
    scenario.write_text(DISRUPTIONS)
    with EventStore(db_url) as store:
        token = TokenStore(store.engine).create(Role.VIEWER, "restart test").token
    port = free_port()
    cmd = serve_command(db_url, port, scenario)
    log = tmp_path / "server.log"

    seen = Served(cmd, port, token, log).watch_and_kill(0, 70)
    seen += Served(cmd, port, token, log).watch_and_kill(seen[-1]["revision"], 60)
    events = stored(db_url)
    assert [e.revision for e in events] == list(range(1, len(events) + 1))
    assert not fold(events).complete, "the kills came too late to test anything"
    by_revision = {e.revision: e.model_dump(mode="json") for e in events}
    assert [e["revision"] for e in seen] == list(range(1, len(seen) + 1))
    assert all(by_revision[e["revision"]] == e for e in seen), "an acknowledged event changed"
    acked = {e["key"] for e in seen if (e["key"] or "").startswith("report:")}
    assert len(acked) > 50

    server = Served(cmd, port, token, log)
    try:
        api = server.client
        mid = api.get(f"/api/sites/{SITE}/state").json()
        replayed = fold(e for e in stored(db_url) if e.revision <= mid["revision"])
        assert mid["digest"] == state_digest(replayed), "the state is not the replayed log"

        def finished() -> dict[str, Any] | None:
            site: dict[str, Any] = api.get(f"/api/sites/{SITE}").json()
            return site if site["complete"] and not site["running"] else None

        site = wait_for(finished, 120, every=0.2, what="the run to complete")
        final = api.get(f"/api/sites/{SITE}/state").json()
        events = stored(db_url)
        assert final["revision"] == len(events) == site["revision"]
        assert final["digest"] == state_digest(fold(events))
        assert site["duplicates_ignored"] > 0
    finally:
        assert server.stop() in (0, -signal.SIGTERM)  # uvicorn re-raises the signal
    keys = [e.key for e in events if e.key]
    assert len(keys) == len(set(keys)), "a report was stored twice"
    assert acked <= set(keys), "an acknowledged report was lost"
    assert all(not found for _, found in audit_plans(events))
