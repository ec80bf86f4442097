"""Real parts for the VDA 5050 tests: a mosquitto broker, vehicle processes, a bus observer.

``Broker`` runs ``scripts/test-broker.sh`` (password file, ACL, a TLS listener) on free
loopback ports; ``Proc`` is a child process whose stdout is read line by line (the emulator
and the Node virtual AGVs print one JSON "ready" line); ``Observer`` reads every message on
the bus as the ``observer`` user and checks it against the VDA 5050 schemas; ``FakeVehicle``
publishes hand-made messages as a vehicle would.
"""

from __future__ import annotations

import asyncio
import json
import os
import queue
import signal
import subprocess
import sys
import threading
import time
import uuid
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import IO, Any

import paho.mqtt.client as mqtt
import yaml
from paho.mqtt.enums import CallbackAPIVersion

from sitetwin.bench.mqtt_procs import free_port, mosquitto_binary, wait_port
from sitetwin.fleet.adapter import RobotReport
from sitetwin.fleet.vda5050.adapter import VdaAdapter
from sitetwin.fleet.vda5050.broker import BrokerSettings, TlsSettings
from sitetwin.fleet.vda5050.clock import utc_stamp
from sitetwin.fleet.vda5050.fleetfile import FleetFile
from sitetwin.fleet.vda5050.schema import message_errors
from sitetwin.fleet.vda5050.settings import VdaSettings
from sitetwin.fleet.vda5050.topics import Topic, VehicleId, topic_name

ROOT = Path(__file__).resolve().parents[2]
BROKER_SCRIPT = ROOT / "scripts" / "test-broker.sh"
NPM_DIR = Path(__file__).resolve().parent / "npm"


def mosquitto_path() -> str:
    """The mosquitto binary (the session's ``broker`` fixture installs it when missing)."""
    found = mosquitto_binary()
    if found is None:
        raise AssertionError("mosquitto is not installed: run scripts/bootstrap.sh as root")
    return found


def password(user: str) -> str:
    return f"{user}-secret"


def new_interface() -> str:
    """A fresh first topic level, so tests sharing the broker never see each other."""
    return f"t{uuid.uuid4().hex[:10]}"


class Broker:
    """A mosquitto on free loopback ports: ``port`` (plain) and ``tls_port``."""

    def __init__(self, workdir: Path) -> None:
        self.dir = workdir
        self.port = free_port()
        self.tls_port = free_port()
        self.process: subprocess.Popen[bytes] | None = None
        subprocess.run([str(BROKER_SCRIPT), "certs", str(workdir)], check=True)

    @property
    def running(self) -> bool:
        return self.process is not None and self.process.poll() is None

    def start(self) -> None:
        log = (self.dir / "mosquitto.log").open("ab")
        try:
            self.process = subprocess.Popen(
                [str(BROKER_SCRIPT), "run", str(self.dir), str(self.port), str(self.tls_port)],
                stdout=log,
                stderr=subprocess.STDOUT,
            )
        finally:
            log.close()
        wait_port(self.port)
        wait_port(self.tls_port)

    def stop(self) -> None:
        if self.process is not None:
            self.process.terminate()
            self.process.wait(10)
            self.process = None

    def settings(
        self, user: str = "sitetwin", *, tls: bool = False, **options: Any
    ) -> BrokerSettings:
        return BrokerSettings(
            host="127.0.0.1",
            port=self.tls_port if tls else self.port,
            username=user,
            password=password(user),
            tls=TlsSettings(ca_file=self.dir / "ca.crt") if tls else None,
            **options,
        )

    @property
    def url(self) -> str:
        return f"mqtt://127.0.0.1:{self.port}"


class Proc:
    """A child process; its stdout lines are collected by a thread."""

    def __init__(
        self, args: Sequence[str], *, cwd: Path | None = None, env: dict[str, str] | None = None
    ) -> None:
        self.args = list(args)
        self.lines: queue.Queue[str] = queue.Queue()
        self.output: list[str] = []
        self.process = subprocess.Popen(
            self.args,
            cwd=cwd,
            env={**os.environ, **(env or {})},
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        assert self.process.stdout is not None
        self._reader = threading.Thread(target=self._read, args=(self.process.stdout,), daemon=True)
        self._reader.start()

    def _read(self, stream: IO[str]) -> None:
        for line in stream:
            self.output.append(line.rstrip())
            self.lines.put(line)

    def wait_for_line(self, text: str, timeout_s: float = 30.0) -> str:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            try:
                line = self.lines.get(timeout=0.1)
            except queue.Empty:
                if self.process.poll() is not None:
                    break
                continue
            if text in line:
                return line
        raise AssertionError(
            f"{self.args[0]} did not print {text!r}:\n" + "\n".join(self.output[-40:])
        )

    def stop(self, sig: int = signal.SIGTERM, timeout_s: float = 15.0) -> int:
        if self.process.poll() is None:
            self.process.send_signal(sig)
            try:
                self.process.wait(timeout_s)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(5)
        self._reader.join(5)
        if self.process.stdout is not None:
            self.process.stdout.close()
        return int(self.process.returncode)


def write_fleet(path: Path, interface: str, types: dict[str, Any], **extra: Any) -> FleetFile:
    data = {"interface_name": interface, "types": types, **extra}
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return FleetFile.model_validate(data)


def start_emulator(
    broker: Broker,
    fleet: Path,
    *,
    speed: float,
    epoch: float,
    robots: Sequence[str] | None = None,
    scenario: Path | None = None,
    extra: Sequence[str] = (),
) -> Proc:
    args = [
        sys.executable,
        "-m",
        "sitetwin.fleet.vda5050.emulator",
        "--broker",
        broker.url,
        "--fleet",
        str(fleet),
        "--speed",
        str(speed),
        "--epoch",
        str(epoch),
        "--username",
        "vehicle",
        "--state-every",
        "1.0",
        "--noise",
        "0.05",
        *extra,
    ]
    if robots:
        args += ["--robots", ",".join(robots)]
    if scenario:
        args += ["--scenario", str(scenario)]
    proc = Proc(args, env={"SITETWIN_MQTT_PASSWORD": password("vehicle")})
    proc.wait_for_line('"emulator": "ready"')
    return proc


def start_virtual_agvs(
    broker: Broker,
    interface: str,
    manufacturer: str,
    serials: Sequence[str],
    *,
    time_lapse: float,
    docks: Sequence[tuple[float, float]] = (),
) -> Proc:
    args = [
        "node",
        str(NPM_DIR / "virtual-agvs.js"),
        "--broker",
        broker.url,
        "--username",
        "vehicle",
        "--password",
        password("vehicle"),
        "--interface",
        interface,
        "--manufacturer",
        manufacturer,
        "--serials",
        ",".join(serials),
        "--time-lapse",
        str(time_lapse),
    ]
    if docks:
        args += ["--docks", ";".join(f"{x},{y}" for x, y in docks)]
    proc = Proc(args, cwd=NPM_DIR)
    proc.wait_for_line('"agv":"ready"')
    return proc


class _Client:
    def __init__(self, broker: Broker, user: str) -> None:
        self.client = mqtt.Client(
            CallbackAPIVersion.VERSION2, client_id=f"test-{user}-{uuid.uuid4().hex[:8]}"
        )
        self.client.username_pw_set(user, password(user))
        self.connected = threading.Event()
        self.client.on_connect = lambda *_: self.connected.set()
        self.broker = broker

    def start(self) -> None:
        self.client.connect("127.0.0.1", self.broker.port, 10)
        self.client.loop_start()
        assert self.connected.wait(10), "test client could not connect"

    def stop(self) -> None:
        self.client.disconnect()
        self.client.loop_stop()


class Observer(_Client):
    """Everything on one interface of the bus, each message checked against its schema."""

    def __init__(self, broker: Broker, interface: str) -> None:
        super().__init__(broker, "observer")
        self.interface = interface
        self.messages: list[tuple[str, dict[str, Any]]] = []
        self.invalid: list[tuple[str, list[str]]] = []
        self._lock = threading.Lock()
        self.client.on_message = self._message
        self.client.on_connect = self._subscribe

    def _subscribe(self, client: mqtt.Client, *_: Any) -> None:
        client.subscribe(f"{self.interface}/#", 1)
        self.connected.set()

    def _message(self, _c: mqtt.Client, _u: Any, msg: mqtt.MQTTMessage) -> None:
        topic = Topic(msg.topic.rsplit("/", 1)[1])
        try:
            body = json.loads(msg.payload)
        except ValueError as e:
            with self._lock:
                self.invalid.append((msg.topic, [f"not JSON: {e}"]))
            return
        errors = message_errors(topic, body)
        with self._lock:
            self.messages.append((msg.topic, body))
            if errors:
                self.invalid.append((msg.topic, errors))

    def of(self, topic: Topic, serial: str | None = None) -> list[dict[str, Any]]:
        with self._lock:
            return [
                m
                for t, m in self.messages
                if t.endswith(f"/{topic}") and (serial is None or m.get("serialNumber") == serial)
            ]

    def start(self) -> None:
        super().start()
        time.sleep(0.1)  # let the subscription settle


class FakeVehicle(_Client):
    """Publishes hand-made messages as one vehicle (user ``vehicle`` unless told otherwise)."""

    def __init__(
        self, broker: Broker, interface: str, vehicle: VehicleId, user: str = "vehicle"
    ) -> None:
        super().__init__(broker, user)
        self.interface = interface
        self.vehicle = vehicle
        self.header = 0

    def topic(self, topic: Topic, vehicle: VehicleId | None = None) -> str:
        return topic_name(self.interface, "2.0.0", vehicle or self.vehicle, topic)

    def message(self, body: dict[str, Any]) -> dict[str, Any]:
        self.header += 1
        return {
            "headerId": self.header,
            "timestamp": utc_stamp(),
            "version": "2.0.0",
            "manufacturer": self.vehicle.manufacturer,
            "serialNumber": self.vehicle.serial_number,
            **body,
        }

    def state(self, **changes: Any) -> dict[str, Any]:
        body: dict[str, Any] = {
            "orderId": "",
            "orderUpdateId": 0,
            "lastNodeId": "dock",
            "lastNodeSequenceId": 0,
            "nodeStates": [],
            "edgeStates": [],
            "driving": False,
            "actionStates": [],
            "batteryState": {"batteryCharge": 80.0, "charging": False},
            "operatingMode": "AUTOMATIC",
            "errors": [],
            "safetyState": {"eStop": "NONE", "fieldViolation": False},
        }
        body.update(changes)
        return self.message(body)

    def send(
        self, topic: Topic, payload: bytes | dict[str, Any], vehicle: VehicleId | None = None
    ) -> None:
        data = payload if isinstance(payload, bytes) else json.dumps(payload).encode()
        self.client.publish(self.topic(topic, vehicle), data, qos=1).wait_for_publish(5)


def settings_for(
    broker: Broker, fleet: FleetFile, *, speed: float, epoch: float, **options: Any
) -> VdaSettings:
    return VdaSettings(broker=broker.settings(), fleet=fleet, speed=speed, epoch=epoch, **options)


async def collect(
    adapter: VdaAdapter,
    until: Callable[[RobotReport], bool],
    timeout_s: float,
    into: list[RobotReport] | None = None,
) -> list[RobotReport]:
    """Reports (acknowledged) until one satisfies ``until``; AssertionError after the timeout."""
    got = into if into is not None else []
    deadline = time.monotonic() + timeout_s
    while True:
        left = deadline - time.monotonic()
        if left <= 0:
            kinds = [(r.kind, getattr(r, "robot", getattr(r, "task", ""))) for r in got[-15:]]
            raise AssertionError(f"no matching report within {timeout_s} s; last: {kinds}")
        horizon = adapter.now_hours() + left * adapter.clock.speed / 3600.0
        report = await adapter.next_report(until_hours=horizon)
        if report is None:
            continue
        got.append(report)
        await adapter.ack(report.key)
        if until(report):
            return got


async def quiet(adapter: VdaAdapter, seconds: float, into: list[RobotReport]) -> None:
    """Collect (and acknowledge) reports for ``seconds`` of real time."""
    end = adapter.now_hours() + seconds * adapter.clock.speed / 3600.0
    while (report := await adapter.next_report(until_hours=end)) is not None:
        into.append(report)
        await adapter.ack(report.key)


async def settle(done: Callable[[], bool], timeout_s: float = 5.0) -> None:
    """Wait until ``done()`` (messages in flight have been handled)."""
    deadline = time.monotonic() + timeout_s
    while not done():
        if time.monotonic() > deadline:
            raise AssertionError("timed out waiting")
        await asyncio.sleep(0.02)


def run(coro: Any) -> Any:
    return asyncio.run(coro)
