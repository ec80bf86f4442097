"""``sitetwin serve --fleet vda5050``: the case study over a real mosquitto with emulated
vehicles, through the API; a restart keeps the site's clock and order ids, and the broker
password is never stored."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from collections.abc import Iterator
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import httpx
import pytest
import sqlalchemy as sa

from api.support import free_port, wait_for
from sitetwin.api import tables
from sitetwin.api.auth import Role, TokenStore
from sitetwin.api.fleets import vda5050_identity
from sitetwin.api.registry import FleetConfig, SiteConfig, without_secrets
from sitetwin.twin.events import event_adapter
from sitetwin.twin.store import EventStore
from twin.twin_support import audit_plans
from vda5050.bus import Broker, new_interface, password, start_emulator, write_fleet

SITE = "bus"
SPEED = 1800.0
FLEET = {"R1": {"count": 2}, "R2": {"count": 2}, "R3": {"count": 1}}
FLEET |= {"R6": {"count": 1}, "R7": {"count": 1}}


def test_identity_is_fixed_once() -> None:
    new = SiteConfig(id="s", fleet=FleetConfig(kind="vda5050", broker="mqtt://h"))
    first = vda5050_identity(new, None, None)
    assert first.fleet.epoch is not None and abs(first.fleet.epoch - time.time()) < 5
    assert first.fleet.order_namespace and first.fleet.order_namespace.startswith("s.")
    again = vda5050_identity(new, first, None)
    assert again.fleet.order_namespace != first.fleet.order_namespace  # a new log: new ids
    resumed = vda5050_identity(new, first, datetime.now(UTC))
    assert (resumed.fleet.epoch, resumed.fleet.order_namespace) == (
        first.fleet.epoch,
        first.fleet.order_namespace,
    )
    secret = SiteConfig(id="s", fleet=FleetConfig(broker="mqtt://u:pw@host:1883"))
    assert without_secrets(secret).fleet.broker == "mqtt://u@host:1883"


@pytest.fixture
def bus(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Broker]:
    broker = Broker(tmp_path_factory.mktemp("mosquitto"))
    broker.start()
    try:
        yield broker
    finally:
        broker.stop()


def serve(db: str, broker: Broker, fleet: Path, epoch: float, port: int, log: Path) -> Any:
    # the twin over TLS (the broker's mqtts listener, our test CA), the vehicles in plain
    url = f"mqtts://sitetwin:{password('sitetwin')}@127.0.0.1:{broker.tls_port}"
    cmd = [sys.executable, "-c", "from sitetwin.cli import main; main()", "serve"]
    cmd += ["--project", "paper", "--site", SITE, "--fleet", "vda5050", "--broker", url]
    cmd += ["--ca-file", str(broker.dir / "ca.crt")]
    cmd += ["--fleet-file", str(fleet), "--speed", f"{SPEED:g}", "--epoch", f"{epoch}"]
    cmd += ["--db", db, "--port", str(port), "--workers", "1", "--time-limit", "20"]
    with log.open("a") as out:
        return subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT)


def test_case_study_over_vda5050(bus: Broker, tmp_path: Path, sqlite_url: str) -> None:
    fleet = tmp_path / "fleet.yaml"
    write_fleet(fleet, new_interface(), FLEET)
    epoch = time.time()
    with EventStore(sqlite_url) as store:
        token = TokenStore(store.engine).create(Role.VIEWER, "vda").token
    port = free_port()
    log = tmp_path / "server.log"
    vehicles = start_emulator(bus, fleet, speed=SPEED, epoch=epoch)
    server = serve(sqlite_url, bus, fleet, epoch, port, log)
    api = httpx.Client(
        base_url=f"http://127.0.0.1:{port}", headers={"Authorization": f"Bearer {token}"}
    )
    try:

        def site() -> dict[str, Any] | None:
            assert server.poll() is None, log.read_text()[-3000:]
            try:
                body: dict[str, Any] = api.get(f"/api/sites/{SITE}").json()
            except httpx.TransportError:
                return None
            return body

        first = wait_for(site, 60, what="the server")
        assert first["fleet"] == {"kind": "vda5050", "speed": SPEED}
        done = wait_for(
            lambda: s if (s := site()) and s["complete"] else None, 240, 0.5, "completion"
        )
        assert done["tasks"] == {"completed": 18}
        robots = api.get(f"/api/sites/{SITE}/robots").json()
        assert {r["id"] for r in robots} >= {"R1-1", "R2-2", "R7-1"}
        events = api.get(f"/api/sites/{SITE}/events", params={"limit": 10000}).json()
        audits = audit_plans([event_adapter.validate_python(e) for e in events["events"]])
        assert audits and all(not found for _, found in audits)
    finally:
        api.close()
        server.terminate()
        server.wait(30)
        vehicles.stop()
    with EventStore(sqlite_url) as store, store.engine.connect() as conn:
        saved = conn.execute(sa.select(tables.sites.c.config)).scalar_one()
    stored = json.loads(saved)["fleet"]
    assert stored["epoch"] == epoch
    assert stored["order_namespace"].startswith(f"{SITE}.")
    assert password("sitetwin") not in saved
    assert stored["broker"].startswith(f"mqtts://sitetwin@127.0.0.1:{bus.tls_port}?ca_file=")
