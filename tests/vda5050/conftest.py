"""The VDA 5050 tests' real parts: one mosquitto per session (installed by bootstrap when
missing) and the npm package of the third-party virtual AGVs, installed from the lock."""

from __future__ import annotations

import shutil
import subprocess
from collections.abc import Iterator
from pathlib import Path

import pytest

from sitetwin.bench.mqtt_procs import mosquitto_binary
from vda5050.bus import NPM_DIR, ROOT, Broker


@pytest.fixture(scope="session")
def broker(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Broker]:
    """A mosquitto on free loopback ports, with users, an ACL and a TLS listener."""
    if mosquitto_binary() is None:
        subprocess.run([str(ROOT / "scripts" / "bootstrap.sh")], check=False)
    if mosquitto_binary() is None:
        pytest.fail("mosquitto is not installed: run scripts/bootstrap.sh as root")
    b = Broker(tmp_path_factory.mktemp("mosquitto"))
    b.start()
    try:
        yield b
    finally:
        b.stop()


@pytest.fixture
def bus(broker: Broker) -> Broker:
    """The session's broker, running (a test may have stopped it to restart it)."""
    if not broker.running:
        broker.start()
    return broker


@pytest.fixture(scope="session")
def npm_lib() -> Path:
    """vda-5050-lib 1.4.0 installed with ``npm ci`` from the committed lock."""
    if shutil.which("node") is None or shutil.which("npm") is None:
        pytest.fail("node and npm are needed for the interoperability test")
    subprocess.run(
        ["npm", "ci", "--no-audit", "--no-fund", "--prefer-offline", "--loglevel=error"],
        cwd=NPM_DIR,
        check=True,
        timeout=300,
    )
    return NPM_DIR
