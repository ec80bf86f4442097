"""The rounds of ``sitetwin bench mqtt``: sitetwin's VDA 5050 adapter against N emulated vehicles.

Setup: a broker (ours, or ``--broker``), a fleet file of N vehicles of the paper's robot types on
a fresh interface name (so a shared broker's other traffic is not ours), ``sitetwin
robot-emulator`` in its own process(es), and ``VdaAdapter`` in this process, its reports taken
and acknowledged as the twin would. Each round dispatches one single-robot task to *every*
vehicle at once (or spread evenly over ``spread_s``); the adapter sends update 0 (drive to the
staging node), then update 1 (do the work) when the vehicle stands there; the round ends when
every task's finished report is in.

Measured per round: every order update's latency from the adapter beginning to send it to the
adapter having handled the first state that shows it (``VdaAdapter.on_order_ack``) — and the
part of it until the vehicle stamped that state (one clock: same machine; to the ms) — the
messages the adapter received and sent per second of the round, and the CPU seconds of the
adapter's loop thread, this process, the emulator and the broker.
"""

from __future__ import annotations

import asyncio
import contextlib
import gc
import os
import statistics
import tempfile
import time
import uuid
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any

import yaml
from pydantic import BaseModel, ConfigDict, Field

from sitetwin.bench.mqtt_procs import BenchProcessError, Emulator, LocalBroker, cpu_seconds
from sitetwin.bench.stats import percentile
from sitetwin.fleet.adapter import RobotReport, TaskFailedReport, TaskFinishedReport, TaskOrder
from sitetwin.fleet.vda5050.adapter import OrderAck, VdaAdapter
from sitetwin.fleet.vda5050.broker import BrokerSettings, url_with_tls
from sitetwin.fleet.vda5050.fleetfile import FleetFile
from sitetwin.fleet.vda5050.settings import VdaSettings

__all__ = ["TYPES", "MqttBenchConfig", "MqttBenchResult", "bench_fleet", "latency_summary", "run"]

TYPES = ("R1", "R2", "R3", "R4", "R5", "R6", "R7")
"""The paper's robot types; the bench fleet has as many of each as N allows."""
READY_TIMEOUT_S = 60.0


class MqttBenchConfig(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    vehicles: Annotated[int, Field(ge=1, le=2000)] = 100
    rounds: Annotated[int, Field(ge=1, le=1000)] = 5
    broker: str | None = None
    """``mqtt://…`` of a broker to use; None starts a mosquitto on a free loopback port."""
    username: str | None = None
    password: str | None = Field(default=None, repr=False, exclude=True)
    emulators: Annotated[int, Field(ge=1, le=16)] = 1
    """Emulator processes the vehicles are split over."""
    speed: Annotated[float, Field(gt=0)] = 600.0
    """Site hours per real hour (driving and work go by this fast)."""
    work_s: Annotated[float, Field(gt=0)] = 120.0
    """Site seconds of work per task."""
    state_every_s: Annotated[float, Field(ge=0.05)] = 1.0
    """Real seconds between a vehicle's periodic states (on top of those on every change)."""
    spread_s: Annotated[float, Field(ge=0)] = 0.0
    """Real seconds the round's dispatches are spread over, evenly (0: all at once, a burst)."""
    pause_s: Annotated[float, Field(ge=0)] = 0.5
    """Real seconds between rounds, for the last states to settle."""
    round_timeout_s: Annotated[float, Field(gt=0)] = 120.0
    target_p95_ms: Annotated[float, Field(gt=0)] = 20.0


def bench_fleet(vehicles: int, interface: str) -> dict[str, Any]:
    """A fleet file (as data) of ``vehicles`` emulated vehicles spread over ``TYPES``."""
    counts = {t: vehicles // len(TYPES) + (i < vehicles % len(TYPES)) for i, t in enumerate(TYPES)}
    return {
        "interface_name": interface,
        "types": {t: {"count": c} for t, c in counts.items() if c},
    }


def latency_summary(ms: Sequence[float]) -> dict[str, float | int | None]:
    """n, p50, p95, max and mean of latencies in ms (nearest rank: values actually measured)."""
    if not ms:
        return {"n": 0, "p50": None, "p95": None, "max": None, "mean": None}
    return {
        "n": len(ms),
        "p50": round(percentile(ms, 50), 3),
        "p95": round(percentile(ms, 95), 3),
        "max": round(max(ms), 3),
        "mean": round(statistics.fmean(ms), 3),
    }


class MqttBenchResult(BaseModel):
    model_config = ConfigDict(frozen=True)

    config: MqttBenchConfig
    broker: str
    """Where the broker was (no credentials); ``started`` tells if the bench ran it."""
    broker_started: bool
    interface: str
    robots: list[str]
    rounds: list[dict[str, Any]]
    overall: dict[str, Any]
    adapter: dict[str, Any]
    """The adapter's counters at the end."""
    samples: list[dict[str, Any]]
    """Every order update: round, robot, update, latency_ms."""
    problems: list[str]
    load_average_end: list[float] | None
    wall_s: float

    @property
    def ok(self) -> bool:
        return not self.problems


@dataclass
class _Round:
    orders: dict[str, TaskOrder]
    finished: set[str] = field(default_factory=set)
    failed: dict[str, str] = field(default_factory=dict)
    done: asyncio.Event = field(default_factory=asyncio.Event)

    def take(self, report: RobotReport) -> None:
        if isinstance(report, TaskFinishedReport) and report.order_id in self.orders:
            self.finished.add(report.order_id)
        elif isinstance(report, TaskFailedReport) and report.order_id in self.orders:
            self.failed[report.order_id] = report.reason
        if len(self.finished) + len(self.failed) >= len(self.orders):
            self.done.set()


@dataclass
class _Bench:
    config: MqttBenchConfig
    adapter: VdaAdapter
    robots: list[str]
    pids: dict[str, int | None]
    acks: list[tuple[int, OrderAck]] = field(default_factory=list)
    to_vehicle_ms: list[float] = field(default_factory=list)
    """Per ack: order sent → the vehicle's timestamp on the state confirming it."""
    current: _Round | None = None
    round_no: int = 0
    reports: int = 0

    def on_ack(self, ack: OrderAck) -> None:
        self.acks.append((self.round_no, ack))
        # on this machine's one clock: how long until the vehicle stamped its state
        sent_unix = time.time() - (time.perf_counter() - ack.sent)
        self.to_vehicle_ms.append((ack.stamped - sent_unix) * 1000)

    def on_report(self, report: RobotReport) -> None:
        self.reports += 1
        if self.current is not None:
            self.current.take(report)

    def counters(self) -> dict[str, float | None]:
        s = self.adapter.stats
        snap: dict[str, float | None] = {
            "t": time.perf_counter(),
            "in": s.received,
            "out": s.orders_sent + s.orders_resent + s.instant_actions_sent,
            "sent": s.orders_sent,
            "resent": s.orders_resent,
            "acked": s.orders_acked,
            "rejected": s.rejected,
            "duplicates": s.duplicates,
            "adapter_loop": time.thread_time(),
            "bench_process": time.process_time(),
        }
        for name, pid in self.pids.items():
            snap[name] = cpu_seconds(pid)
        return snap


def _delta(a: dict[str, float | None], b: dict[str, float | None], key: str) -> float | None:
    x, y = a.get(key), b.get(key)
    return None if x is None or y is None else y - x


async def _consume(adapter: VdaAdapter, bench: _Bench) -> None:
    """Take and acknowledge every report, as the twin does."""
    while (report := await adapter.next_report()) is not None:
        bench.on_report(report)
        await adapter.ack(report.key)


async def _wait_heard(adapter: VdaAdapter, robots: Sequence[str]) -> None:
    deadline = time.monotonic() + READY_TIMEOUT_S
    while True:
        missing = [r for r in robots if not adapter.online(r) or adapter.vehicle_state(r) is None]
        if not missing:
            return
        if time.monotonic() > deadline:
            raise BenchProcessError(f"no state from {len(missing)} vehicles, e.g. {missing[0]}")
        await asyncio.sleep(0.05)


def _orders(round_no: int, robots: Sequence[str], work_s: float) -> dict[str, TaskOrder]:
    return {
        f"{round_no}:{r}": TaskOrder(
            order_id=f"{round_no}:{r}",
            task=f"B{round_no}.{i}",
            robots=(r,),
            description=f"bench round {round_no}, {r}",
            duration_hours=work_s / 3600.0,
        )
        for i, r in enumerate(robots)
    }


async def _round(bench: _Bench, round_no: int) -> dict[str, Any]:
    config = bench.config
    bench.round_no = round_no
    rnd = _Round(_orders(round_no, bench.robots, config.work_s))
    bench.current = rnd
    first = len(bench.acks)
    before = bench.counters()
    gap = config.spread_s / len(rnd.orders)
    for i, order in enumerate(rnd.orders.values()):
        if gap and i:
            await asyncio.sleep(gap)
        await bench.adapter.dispatch(order)
    dispatched = time.perf_counter()
    timed_out = False
    try:
        await asyncio.wait_for(rnd.done.wait(), config.round_timeout_s)
    except TimeoutError:
        timed_out = True
    after = bench.counters()
    acks = [a for _, a in bench.acks[first:]]
    wall = float(after["t"] or 0) - float(before["t"] or 0)
    moved = (_delta(before, after, "in") or 0) + (_delta(before, after, "out") or 0)
    update0 = [a.acked for a in acks if a.update == 0]
    burst = (max(update0) - float(before["t"] or 0)) * 1000 if update0 else None
    ms = [a.latency_s * 1000 for a in acks]
    return {
        "round": round_no,
        "orders": len(rnd.orders),
        "finished": len(rnd.finished),
        "failed": dict(rnd.failed),
        "timed_out": timed_out,
        "order_updates_sent": int(_delta(before, after, "sent") or 0),
        "order_updates_resent": int(_delta(before, after, "resent") or 0),
        "order_updates_acked": int(_delta(before, after, "acked") or 0),
        "rejected": int(_delta(before, after, "rejected") or 0),
        "duplicates": int(_delta(before, after, "duplicates") or 0),
        "wall_s": round(wall, 4),
        "messages_in": int(_delta(before, after, "in") or 0),
        "messages_out": int(_delta(before, after, "out") or 0),
        "messages_per_s": round(moved / wall, 1) if wall > 0 else None,
        "dispatch_ms": round((dispatched - float(before["t"] or 0)) * 1000, 3),
        "all_new_orders_acked_ms": round(burst, 3) if burst is not None else None,
        "latency_ms": latency_summary(ms),
        "until_vehicle_sent_state_ms": latency_summary(bench.to_vehicle_ms[first:]),
        "latency_ms_by_update": {
            str(u): latency_summary([a.latency_s * 1000 for a in acks if a.update == u])
            for u in sorted({a.update for a in acks})
        },
        "cpu_s": {
            k: round(d, 3)
            for k in ("adapter_loop", "bench_process", *bench.pids)
            if (d := _delta(before, after, k)) is not None
        },
    }


def _overall(
    rounds: Sequence[dict[str, Any]], samples: Sequence[float], to_vehicle: Sequence[float]
) -> dict[str, Any]:
    wall = sum(r["wall_s"] for r in rounds)
    moved = sum(r["messages_in"] + r["messages_out"] for r in rounds)
    cpu: dict[str, float] = {}
    for r in rounds:
        for k, v in r["cpu_s"].items():
            cpu[k] = round(cpu.get(k, 0.0) + v, 3)
    loop = cpu.get("adapter_loop") or 0.0
    proc = cpu.get("bench_process") or 0.0
    return {
        "orders": sum(r["orders"] for r in rounds),
        "finished": sum(r["finished"] for r in rounds),
        "order_updates_sent": sum(r["order_updates_sent"] for r in rounds),
        "order_updates_resent": sum(r["order_updates_resent"] for r in rounds),
        "order_updates_acked": sum(r["order_updates_acked"] for r in rounds),
        "rejected": sum(r["rejected"] for r in rounds),
        "messages_in": sum(r["messages_in"] for r in rounds),
        "messages_out": sum(r["messages_out"] for r in rounds),
        "wall_s": round(wall, 4),
        "messages_per_s": round(moved / wall, 1) if wall > 0 else None,
        "messages_per_adapter_cpu_s": round(moved / proc, 1) if proc > 0 else None,
        "messages_per_adapter_loop_cpu_s": round(moved / loop, 1) if loop > 0 else None,
        "latency_ms": latency_summary(samples),
        "until_vehicle_sent_state_ms": latency_summary(to_vehicle),
        "cpu_s": cpu,
    }


def _problems(config: MqttBenchConfig, rounds: Sequence[dict[str, Any]]) -> list[str]:
    out: list[str] = []
    for r in rounds:
        name = f"round {r['round']}"
        if r["timed_out"]:
            out.append(f"{name}: not finished within {config.round_timeout_s:g} s")
        if r["failed"]:
            first = next(iter(r["failed"].items()))
            out.append(f"{name}: {len(r['failed'])} tasks failed, e.g. {first[0]}: {first[1]}")
        if r["finished"] != r["orders"]:
            out.append(f"{name}: {r['finished']} of {r['orders']} tasks finished")
        if r["order_updates_acked"] != r["order_updates_sent"]:
            out.append(
                f"{name}: {r['order_updates_acked']} of {r['order_updates_sent']} order "
                "updates acknowledged"
            )
        if r["order_updates_sent"] != 2 * r["orders"]:
            out.append(f"{name}: {r['order_updates_sent']} order updates for {r['orders']} tasks")
        if r["rejected"]:
            out.append(f"{name}: the adapter rejected {r['rejected']} messages")
    return out


@contextlib.contextmanager
def _broker(config: MqttBenchConfig, folder: Path) -> Iterator[tuple[BrokerSettings, int | None]]:
    if config.broker is not None:
        yield (
            BrokerSettings.from_url(
                config.broker, username=config.username, password=config.password
            ),
            None,
        )
        return
    local = LocalBroker(folder)
    local.start()
    try:
        yield BrokerSettings.from_url(local.url), local.pid
    finally:
        local.stop()


def _emulators(
    config: MqttBenchConfig,
    broker: BrokerSettings,
    fleet_path: Path,
    robots: Sequence[str],
    epoch: float,
) -> list[Emulator]:
    url = url_with_tls(broker.url, broker.tls)  # TLS files as the URL's query
    args = ["--broker", url, "--fleet", str(fleet_path), "--speed", f"{config.speed:g}"]
    args += ["--epoch", repr(epoch), "--state-every", f"{config.state_every_s:g}"]
    args += ["--noise", "0", "--log-level", "warning"]
    env: dict[str, str] = {}
    if broker.username is not None:
        args += ["--username", broker.username]
    if broker.password is not None:
        env["SITETWIN_MQTT_PASSWORD"] = broker.password.get_secret_value()
    k = config.emulators
    parts = [robots[i::k] for i in range(k) if robots[i::k]]
    return [Emulator([*args, "--robots", ",".join(p)], env) for p in parts]


async def _bench(
    config: MqttBenchConfig, broker: BrokerSettings, broker_pid: int | None, folder: Path
) -> MqttBenchResult:
    began = time.monotonic()
    interface = f"bench{uuid.uuid4().hex[:8]}"
    fleet_data = bench_fleet(config.vehicles, interface)
    fleet_path = folder / "fleet.yaml"
    fleet_path.write_text(yaml.safe_dump(fleet_data, sort_keys=False), encoding="utf-8")
    fleet = FleetFile.model_validate(fleet_data)
    robots = [v.robot for v in fleet.vehicles()]
    epoch = time.time()
    settings = VdaSettings(
        broker=broker,
        fleet=fleet,
        speed=config.speed,
        epoch=epoch,
        order_namespace=f"{interface}:",
    )
    adapter = VdaAdapter(settings)
    await adapter.connect()
    emulators = _emulators(config, broker, fleet_path, robots, epoch)
    pids: dict[str, int | None] = {"broker": broker_pid} if broker_pid is not None else {}
    pids |= {
        f"emulator{i + 1}" if len(emulators) > 1 else "emulator": e.pid
        for i, e in enumerate(emulators)
    }
    bench = _Bench(config, adapter, robots, pids)
    adapter.on_order_ack = bench.on_ack
    consumer = asyncio.get_running_loop().create_task(_consume(adapter, bench))
    rounds: list[dict[str, Any]] = []
    try:
        await asyncio.gather(*(asyncio.to_thread(e.wait_ready, READY_TIMEOUT_S) for e in emulators))
        await _wait_heard(adapter, robots)
        await asyncio.sleep(config.pause_s)
        _freeze_heap()
        for k in range(1, config.rounds + 1):
            rounds.append(await _round(bench, k))
            if rounds[-1]["timed_out"]:
                break
            await asyncio.sleep(config.pause_s)
    finally:
        await adapter.close()
        await consumer
        await asyncio.gather(*(asyncio.to_thread(e.stop) for e in emulators))
    samples = [
        {
            "round": k,
            "robot": a.robot,
            "update": a.update,
            "latency_ms": round(a.latency_s * 1000, 3),
        }
        for k, a in bench.acks
        if k >= 1
    ]
    stats = adapter.stats
    return MqttBenchResult(
        config=config,
        broker=broker.url,
        broker_started=config.broker is None,
        interface=interface,
        robots=robots,
        rounds=rounds,
        overall=_overall(
            rounds,
            [a.latency_s * 1000 for k, a in bench.acks if k >= 1],
            [ms for (k, _), ms in zip(bench.acks, bench.to_vehicle_ms, strict=True) if k >= 1],
        ),
        adapter={
            "received": stats.received,
            "rejected": stats.rejected,
            "duplicates": stats.duplicates,
            "orders_sent": stats.orders_sent,
            "orders_resent": stats.orders_resent,
            "orders_acked": stats.orders_acked,
            "instant_actions_sent": stats.instant_actions_sent,
            "reconnects": stats.reconnects,
            "reports_taken": bench.reports,
            "rejected_reasons": list(stats.reasons),
        },
        samples=samples,
        problems=_problems(config, rounds),
        load_average_end=_load(),
        wall_s=round(time.monotonic() - began, 2),
    )


def _freeze_heap() -> None:
    """Leave what the setup made (schemas, models, the fleet) out of garbage collection from
    now on, as a long-running server does after its start: a full collection over it took
    30-60 ms in the middle of a burst."""
    gc.collect()
    gc.freeze()


def _load() -> list[float] | None:
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:
        return None


def run(config: MqttBenchConfig) -> MqttBenchResult:
    """The whole bench: broker, emulator, adapter, rounds (see the module docstring)."""
    with (
        tempfile.TemporaryDirectory(prefix="sitetwin-bench-mqtt-") as tmp,
        _broker(config, Path(tmp)) as (broker, pid),
    ):
        return asyncio.run(_bench(config, broker, pid, Path(tmp)))
