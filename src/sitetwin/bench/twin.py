"""``sitetwin bench twin``: the served twin under load, measured from outside the server.

A large site (300 tasks, 50 simulated robots by default) with disruptions runs in a real
``sitetwin serve`` process; the bench talks to it over HTTP like any client:

* **run** — maximum speed (virtual time): the site must complete and every adopted plan
  must pass ``plan.check`` (re-checked from the stored log). Ingest = events stored per
  second of the run; the solver's time is also taken out, since at maximum speed the
  simulation waits while the twin replans. A poller reads the API all along; the requests
  that overlap a replan give the *API latency while a replan runs*.
* **stream** — the same site paced (3600x), ``clients`` Server-Sent Events clients from
  the start: delay from an event's commit (its ``wall_time``) to its arrival at a client,
  and every client must get every revision once, in order.
* **ingest** — the twin taking in robot reports that queue up faster than it reacts (a
  busy second on MQTT, a reconnect): a site with the same project is fed N robot-state
  reports at once, stored in batches as they wait (and, for comparison, one at a time).
* **store** — appends to the event store alone (one transaction per event), for context.

Client and server share the machine, so the figures include the clients' own work.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import logging
import re
import shlex
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path
from typing import Annotated, Any

import httpx
import typer
import yaml
from pydantic import BaseModel, ConfigDict
from rich.console import Console

from sitetwin.bench.stats import percentile
from sitetwin.bench.svg import Target, target_plot
from sitetwin.domain.catalogue import PAPER_GROUPS, copy_groups, paper_catalogue
from sitetwin.domain.io import dump_project
from sitetwin.domain.models import Project
from sitetwin.errors import InvalidValueError
from sitetwin.fleet.adapter import RobotReport, RobotStateReport, RobotStatus, TaskOrder
from sitetwin.fleet.scenario import (
    MaterialDelay,
    OperatorAction,
    RobotBreakdown,
    RobotRepair,
    Scenario,
    TaskSlow,
)
from sitetwin.plan.check import check
from sitetwin.solver import SolveOptions
from sitetwin.twin.events import Event, PlanAdopted, RobotStatusChanged
from sitetwin.twin.materials import materials_of
from sitetwin.twin.orchestrator import Site, TwinOptions
from sitetwin.twin.state import TwinState, apply
from sitetwin.twin.store import EventStore

__all__ = [
    "TARGETS",
    "TwinBenchConfig",
    "TwinBenchResult",
    "bench_project",
    "bench_scenario",
    "markdown",
    "run_twin_bench",
    "targets_plot",
    "twin_cmd",
    "write_twin_reports",
]

SITE = "bench"
FLEET_SHARES = {"R1": 12, "R2": 10, "R3": 6, "R4": 6, "R5": 6, "R6": 5, "R7": 5}
"""The 50-robot fleet; smaller or larger fleets keep these proportions."""
TARGETS = {"ingest_events_per_s": 2000.0, "sse_p95_ms": 50.0, "api_p95_ms": 100.0}
"""The issue's targets: ingest on SQLite, event -> SSE delivery, API while replanning."""
POLLED = ("", "/tasks", "/robots", "/materials")
_WALL = re.compile(rb'"wall_time":"([^"]+)"')


class TwinBenchConfig(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    tasks: int = 300
    robots: int = 50
    clients: int = 20
    stream_speeds: tuple[float, ...] = (600.0, 3600.0)
    """Site hours per real hour of each stream phase: busy, and far beyond any real site."""
    stream_seconds: float = 60.0
    """At most this long per stream phase (it also ends when the site completes)."""
    time_limit_s: float = 5.0
    """Solver time limit per plan: the served twin's ``--time-limit``, for its first plan and
    every replan alike. 300 tasks rarely prove optimal, so a limit bounds a replan; one
    change replans in 2 s (``sitetwin bench replan``), but the first plan of this site needs
    more: at 2 s the served twin found none on the loaded 2-core machine, and a 2 s solve
    in-process scores 20 954 against 18 974 at 5 s."""
    workers: int = 2
    store_events: int = 5000
    burst_reports: int = 20000
    seed: int = 0


# -- the site -----------------------------------------------------------------------------


def _fleet(robots: int) -> dict[str, int]:
    total = sum(FLEET_SHARES.values())
    counts = {t: max(1, round(n * robots / total)) for t, n in FLEET_SHARES.items()}
    counts["R1"] += robots - sum(counts.values())
    if counts["R1"] < 1:
        raise InvalidValueError(f"at least {len(FLEET_SHARES)} robots", field="robots")
    return counts


def bench_project(tasks: int = 300, robots: int = 50) -> Project:
    """The paper's task groups copied to about ``tasks`` tasks (13 per copy, plus T14)."""
    per_copy = sum(len(g) for g in PAPER_GROUPS[:3])
    copies = max(1, round((tasks - 1) / per_copy))
    return copy_groups(
        paper_catalogue(),
        PAPER_GROUPS,
        (copies, copies, copies, 1),
        _fleet(robots),
        name=f"twin bench: {copies * per_copy + 1} tasks, {robots} robots",
    )


def _nth(ids: Sequence[str], k: int) -> str:
    return ids[min(k, len(ids) - 1)]


def bench_scenario(project: Project, seed: int = 0) -> Scenario:
    """Two late materials, a slow task, two breakdowns (one repaired), two operator changes."""
    materials = [m.id for m in materials_of(project)]
    r1 = [r.id for r in project.robots if r.type == "R1"]
    r2 = [r.id for r in project.robots if r.type == "R2"]
    framing = [t for t in project.tasks if t.split(".")[0] == "T10"]
    wiring = [t for t in project.tasks if t.split(".")[0] == "T12"]
    return Scenario(
        seed=seed,
        disruptions=[
            MaterialDelay(at=0.0, material=_nth(materials, 2), until=2.0),
            MaterialDelay(at=0.0, material=_nth(materials, len(materials) // 2), until=3.0),
            TaskSlow(at=0.5, task=_nth(framing, 3), factor=1.8),
            RobotBreakdown(at=2.0, robot=_nth(r2, 2)),
            RobotRepair(at=5.0, robot=_nth(r2, 2)),
            RobotBreakdown(at=4.0, robot=_nth(r1, 4)),
        ],
        operator=[
            OperatorAction(
                at=3.0, changes=[{"kind": "duration", "task": _nth(wiring, 5), "hours": 3.0}]
            ),
            OperatorAction(at=6.0, text="Installing the window frame will take 2 hours."),
        ],
    )


# -- a served site ------------------------------------------------------------------------


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class Served:
    """``sitetwin serve`` in its own process, on a free port, with a viewer token."""

    def __init__(
        self, folder: Path, name: str, speed: str, config: TwinBenchConfig, token: str
    ) -> None:
        self.port = _free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.headers = {"Authorization": f"Bearer {token}"}
        self.log = folder / f"server-{name}.log"
        cmd = [sys.executable, "-c", "from sitetwin.cli import main; main()", "serve"]
        cmd += [
            "--project",
            str(folder / "project.yaml"),
            "--scenario",
            str(folder / "scenario.yaml"),
        ]
        cmd += ["--site", SITE, "--speed", speed, "--db", f"sqlite:///{folder / f'{name}.db'}"]
        cmd += ["--port", str(self.port), "--time-limit", f"{config.time_limit_s:g}"]
        cmd += ["--workers", str(config.workers), "--seed", str(config.seed)]
        with self.log.open("w") as out:
            self.proc = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT)
        self.client = httpx.Client(base_url=self.url, headers=self.headers, timeout=60)
        deadline = time.monotonic() + 600
        while True:
            if self.proc.poll() is not None:
                raise RuntimeError(f"the server exited: {self.log.read_text()[-2000:]}")
            with contextlib.suppress(httpx.TransportError):
                if self.client.get("/readyz").status_code == 200:
                    return
            if time.monotonic() > deadline:
                raise RuntimeError("the server did not get ready in 10 minutes")
            time.sleep(0.1)

    def site(self) -> dict[str, Any]:
        body: dict[str, Any] = self.client.get(f"/api/sites/{SITE}").json()
        return body

    def stop(self) -> None:
        self.client.close()
        self.proc.send_signal(signal.SIGTERM)
        try:
            self.proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait(timeout=30)


def _prepare(folder: Path, name: str, project: Project, scenario: Scenario) -> str:
    """Project and scenario files, and a viewer token in the site's database."""
    from sitetwin.api.auth import Role, TokenStore

    (folder / "project.yaml").write_text(dump_project(project), encoding="utf-8")
    (folder / "scenario.yaml").write_text(
        yaml.safe_dump(scenario.model_dump(mode="json")), encoding="utf-8"
    )
    with EventStore(f"sqlite:///{folder / f'{name}.db'}") as store:
        return TokenStore(store.engine).create(Role.VIEWER, "bench").token


def _events(folder: Path, name: str) -> list[Event]:
    with EventStore(f"sqlite:///{folder / f'{name}.db'}") as store:
        return store.events(SITE)


# -- run: completion, plans, ingest, API latency during replans -----------------------------


@dataclass
class _Poll:
    began: float
    ended: float
    status: int


def _poll(served: Served, stop: threading.Event, out: list[_Poll]) -> None:
    with httpx.Client(base_url=served.url, headers=served.headers, timeout=60) as client:
        k = 0
        while not stop.is_set():
            path = f"/api/sites/{SITE}{POLLED[k % len(POLLED)]}"
            k += 1
            began = time.time()
            try:
                status = client.get(path).status_code
            except httpx.HTTPError:
                status = 0
            out.append(_Poll(began, time.time(), status))
            stop.wait(0.02)


def _audit(events: Sequence[Event]) -> list[str]:
    """Every adopted plan re-checked against the project of its time, from the log alone."""
    state = TwinState()
    problems = []
    for e in events:
        if isinstance(e.data, PlanAdopted) and state.project is not None:
            d = e.data
            found = check(state.project, d.plan, previous=d.baseline, at_hours=d.at_hours)
            problems += [f"plan v{d.version}: {v}" for v in found]
        state = apply(state, e)
    return problems


def _ms(values: Sequence[float]) -> dict[str, float | int]:
    if not values:
        return {"n": 0}
    ms = [v * 1000 for v in values]
    return {
        "n": len(ms),
        "median": round(percentile(ms, 50), 2),
        "p95": round(percentile(ms, 95), 2),
        "max": round(max(ms), 2),
    }


def _run_phase(folder: Path, project: Project, config: TwinBenchConfig) -> dict[str, Any]:
    token = _prepare(folder, "run", project, bench_scenario(project, config.seed))
    served = Served(folder, "run", "max", config, token)
    polls: list[_Poll] = []
    stop = threading.Event()
    poller = threading.Thread(target=_poll, args=(served, stop, polls))
    poller.start()
    try:
        deadline = time.monotonic() + 3600
        while True:
            site = served.site()
            if site["complete"] and not site["running"]:
                break
            if site["error"] or time.monotonic() > deadline:
                break
            time.sleep(0.5)
    finally:
        stop.set()
        poller.join(60)
        served.stop()
    events = _events(folder, "run")
    adopted = [e for e in events if isinstance(e.data, PlanAdopted)]
    first, last = events[0].wall_time.timestamp(), events[-1].wall_time.timestamp()
    wall = max(last - first, 1e-9)
    solving = sum(e.data.solve_s for e in adopted if isinstance(e.data, PlanAdopted))
    replans = [
        (e.wall_time.timestamp() - e.data.solve_s, e.wall_time.timestamp())
        for e in adopted
        if isinstance(e.data, PlanAdopted) and e.data.version > 1
    ]
    during = [
        p.ended - p.began
        for p in polls
        if p.status == 200 and any(p.began < b and p.ended > a for a, b in replans)
    ]
    problems = _audit(events)
    reports = sum(1 for e in events if (e.key or "").startswith("report:"))
    return {
        "complete": bool(site["complete"]),
        "error": site["error"],
        "tasks": len(project.tasks),
        "robots": len(project.robots),
        "plan_versions": len(adopted),
        "replan_reasons": [e.data.reason for e in adopted[1:] if isinstance(e.data, PlanAdopted)],
        "plan_statuses": [e.data.status for e in adopted if isinstance(e.data, PlanAdopted)],
        "plans_checked": len(adopted),
        "plan_violations": problems[:20],
        "planned_makespan_hours": site["planned_makespan_hours"],
        "actual_makespan_hours": site["actual_makespan_hours"],
        "events": len(events),
        "robot_reports": reports,
        "robot_states": sum(1 for e in events if isinstance(e.data, RobotStatusChanged)),
        "wall_s": round(wall, 3),
        "solve_s": round(solving, 3),
        "ingest_events_per_s": round(len(events) / wall, 1),
        "ingest_events_per_s_outside_solves": round(len(events) / max(wall - solving, 1e-9), 1),
        "api_requests": len(polls),
        "api_errors": sum(1 for p in polls if p.status != 200),
        "api_ms_all": _ms([p.ended - p.began for p in polls if p.status == 200]),
        "api_ms_during_replans": _ms(during),
        "replan_windows_s": [round(b - a, 3) for a, b in replans],
    }


# -- stream: event -> SSE delivery with many clients ----------------------------------------


@dataclass
class _Client:
    received: list[tuple[int, float, float]] = field(default_factory=list)
    """(revision, arrival, commit) per message."""
    error: str | None = None


async def _follow(client: httpx.AsyncClient, out: _Client, stop: asyncio.Event) -> None:
    buffer = b""
    try:
        async with client.stream("GET", f"/api/sites/{SITE}/stream", params={"since": 0}) as r:
            async for chunk in r.aiter_raw():
                now = time.time()
                buffer += chunk
                *messages, buffer = buffer.split(b"\r\n\r\n")
                for m in messages:
                    if not m.startswith(b"id: "):
                        continue
                    rev = int(m[4 : m.index(b"\r\n")])
                    wall = _WALL.search(m)
                    committed = (
                        datetime.fromisoformat(wall.group(1).decode()).timestamp() if wall else now
                    )
                    out.received.append((rev, now, committed))
                if stop.is_set():
                    return
    except httpx.HTTPError as e:
        out.error = f"{type(e).__name__}: {e}"


async def _stream_clients(served: Served, config: TwinBenchConfig) -> tuple[list[_Client], float]:
    stop = asyncio.Event()
    limits = httpx.Limits(max_connections=config.clients + 4)
    clients = [_Client() for _ in range(config.clients)]
    async with httpx.AsyncClient(
        base_url=served.url, headers=served.headers, timeout=None, limits=limits
    ) as http:
        tasks = [asyncio.create_task(_follow(http, c, stop)) for c in clients]
        connected = time.time()
        deadline = time.monotonic() + config.stream_seconds
        while time.monotonic() < deadline:
            await asyncio.sleep(0.5)
            site = (await http.get(f"/api/sites/{SITE}")).json()
            if site["complete"] and not site["running"]:
                break
        await asyncio.sleep(0.5)
        stop.set()
        for t in tasks:
            t.cancel()
        await asyncio.gather(*tasks, return_exceptions=True)
    return clients, connected


def _stream_phase(
    folder: Path, project: Project, config: TwinBenchConfig, speed: float
) -> dict[str, Any]:
    name = f"stream-{speed:g}"
    token = _prepare(folder, name, project, bench_scenario(project, config.seed))
    served = Served(folder, name, f"{speed:g}", config, token)
    try:
        clients, connected = asyncio.run(_stream_clients(served, config))
        site = served.site()
    finally:
        served.stop()
    live_from = connected + 1.0  # after every client has caught up with the log
    delays = [arr - com for c in clients for rev, arr, com in c.received if com >= live_from]
    in_order = all(
        [rev for rev, _, _ in c.received] == list(range(1, len(c.received) + 1)) for c in clients
    )
    per_client = [len(c.received) for c in clients]
    return {
        "clients": config.clients,
        "speed": speed,
        "events": site["revision"],
        "messages": sum(per_client),
        "live_messages": len(delays),
        "every_client_in_order": in_order,
        "client_errors": [c.error for c in clients if c.error],
        "complete": bool(site["complete"]),
        "delivery_ms": _ms(delays),
    }


# -- ingest: a burst of robot reports --------------------------------------------------------


class _BurstFleet:
    """A ``RobotAdapter`` whose robots have ``n`` state reports waiting at once; its clock
    stands still, so nothing but the reports happens."""

    def __init__(self, robots: Sequence[str], n: int) -> None:
        self.robots = list(robots)
        self.n = n
        self.sent = 0

    def now_hours(self) -> float:
        return 0.0

    async def dispatch(self, order: TaskOrder) -> None:  # noqa: ARG002
        return None

    async def cancel(self, order_id: str) -> None:  # noqa: ARG002
        return None

    async def pause(self, robot: str) -> None:  # noqa: ARG002
        return None

    async def resume(self, robot: str) -> None:  # noqa: ARG002
        return None

    async def next_report(self, until_hours: float | None = None) -> RobotReport | None:  # noqa: ARG002
        if self.sent >= self.n:
            return None
        i = self.sent
        self.sent += 1
        status = RobotStatus.CHARGING if (i // len(self.robots)) % 2 else RobotStatus.IDLE
        return RobotStateReport(
            key=f"burst-{i}",
            seq=i + 1,
            at_hours=0.0,
            robot=self.robots[i % len(self.robots)],
            status=status,
            battery=round(1.0 - (i % 50) / 100, 2),
        )

    async def ack(self, key: str) -> None:  # noqa: ARG002
        return None

    async def close(self) -> None:
        return None


async def _burst(url: str, project: Project, config: TwinBenchConfig, batch: int, n: int) -> float:
    options = TwinOptions(
        solve=SolveOptions(time_limit_s=config.time_limit_s, workers=config.workers),
        batch_max=batch,
    )
    fleet = _BurstFleet([r.id for r in project.robots], n)
    quiet = logging.getLogger("sitetwin.twin.orchestrator")
    level = quiet.level
    quiet.setLevel(logging.ERROR)  # "nothing more will happen" is the point here
    try:
        return await _burst_site(url, project, options, fleet, n)
    finally:
        quiet.setLevel(level)


async def _burst_site(
    url: str, project: Project, options: TwinOptions, fleet: _BurstFleet, n: int
) -> float:
    with EventStore(url) as store:
        site = Site(f"burst-{options.batch_max}", store, fleet, options)
        await site.start(project)
        began = time.perf_counter()
        summary = await site.run(stop_when_stalled=True)
        took = time.perf_counter() - began
    if summary.event_counts.get("robot_status", 0) < n:
        raise RuntimeError(f"the burst site stored {summary.event_counts} of {n} reports")
    return n / took


def _ingest_phase(folder: Path, project: Project, config: TwinBenchConfig) -> dict[str, Any]:
    url = f"sqlite:///{folder / 'ingest.db'}"
    single_n = max(config.burst_reports // 5, 10)
    batched = asyncio.run(_burst(url, project, config, 500, config.burst_reports))
    single = asyncio.run(_burst(url, project, config, 1, single_n))
    return {
        "reports": config.burst_reports,
        "batched_events_per_s": round(batched, 1),
        "single_reports": single_n,
        "single_events_per_s": round(single, 1),
    }


# -- store: appends alone ---------------------------------------------------------------------


def _store_phase(folder: Path, n: int) -> dict[str, Any]:
    data = RobotStatusChanged(robot="R1-1", status=RobotStatus.WORKING, battery=0.5)
    with EventStore(f"sqlite:///{folder / 'store.db'}") as store:
        began = time.perf_counter()
        for i in range(n):
            store.append(
                SITE, data.model_copy(update={"seq": i + 1}), at_hours=i / 1000, key=f"r{i}"
            )
        took = time.perf_counter() - began
    return {"events": n, "seconds": round(took, 3), "events_per_s": round(n / took, 1)}


# -- the bench and its reports ----------------------------------------------------------------


class TwinBenchResult(BaseModel):
    model_config = ConfigDict(frozen=True)

    config: TwinBenchConfig
    run: dict[str, Any]
    stream: list[dict[str, Any]]
    """One entry per pace."""
    ingest: dict[str, Any]
    store: dict[str, Any]
    wall_s: float

    @property
    def ok(self) -> bool:
        """The run completed, every plan passed ``plan.check``, every client got everything."""
        return (
            bool(self.run["complete"])
            and not self.run["plan_violations"]
            and all(s["every_client_in_order"] and not s["client_errors"] for s in self.stream)
        )

    def measured(self) -> dict[str, float | None]:
        api = self.run["api_ms_during_replans"]
        return {
            "ingest_events_per_s": self.ingest["batched_events_per_s"],
            "sse_p95_ms": max(
                (s["delivery_ms"].get("p95") or 0.0 for s in self.stream), default=None
            ),
            "api_p95_ms": api.get("p95"),
        }


@contextlib.contextmanager
def _workdir() -> Iterator[Path]:
    with tempfile.TemporaryDirectory(prefix="sitetwin-bench-twin-") as folder:
        yield Path(folder)


def run_twin_bench(config: TwinBenchConfig, say: Any = print) -> TwinBenchResult:
    """Every phase; ``say`` gets a line as each one ends."""
    project = bench_project(config.tasks, config.robots)
    began = time.monotonic()
    with _workdir() as folder:
        say(f"run: {len(project.tasks)} tasks, {len(project.robots)} robots, maximum speed")
        run = _run_phase(folder, project, config)
        say(f"  {run['events']} events in {run['wall_s']} s, {run['plan_versions']} plans")
        stream = []
        for speed in config.stream_speeds:
            say(f"stream: {config.clients} clients at {speed:g}x")
            stream.append(_stream_phase(folder, project, config, speed))
            say(f"  p95 delivery {stream[-1]['delivery_ms'].get('p95')} ms")
        say(f"ingest: {config.burst_reports} robot reports at once")
        ingest = _ingest_phase(folder, project, config)
        say(f"  {ingest['batched_events_per_s']} events/s batched")
        store = _store_phase(folder, config.store_events)
    return TwinBenchResult(
        config=config,
        run=run,
        stream=stream,
        ingest=ingest,
        store=store,
        wall_s=round(time.monotonic() - began, 1),
    )


def _verdict(value: float | None, target: float, higher_is_better: bool) -> str:
    if value is None:
        return "not measured"
    met = value >= target if higher_is_better else value <= target
    return "met" if met else "missed"


def _row(name: str, value: float | None, target: str, verdict: str) -> str:
    return f"| {name} | {value if value is not None else 'not measured'} | {target} | {verdict} |"


def _stream_lines(s: dict[str, Any]) -> list[str]:
    d = s["delivery_ms"]
    return [
        f"## Stream ({s['speed']:g}x, {s['clients']} clients)",
        "",
        f"{s['events']} events, {s['messages']} messages delivered, {s['live_messages']} "
        "measured live (committed after every client had caught up with the log); delay from "
        f"commit to arrival: median {d.get('median')} ms, p95 {d.get('p95')} ms, max "
        f"{d.get('max')} ms. Every client got every revision once, in order: "
        f"{s['every_client_in_order']}. Client errors: {s['client_errors'] or 'none'}.",
        "",
    ]


def markdown(result: TwinBenchResult, command: str, machine: dict[str, Any]) -> str:
    r, st, ing = result.run, result.store, result.ingest
    m = result.measured()
    api_all, api = r["api_ms_all"], r["api_ms_during_replans"]
    ingest = m["ingest_events_per_s"]
    rows = [
        _row(
            "event ingest on SQLite, reports batched as they queue (events/s)",
            ingest,
            "≥ 2000",
            _verdict(ingest, TARGETS["ingest_events_per_s"], True),
        ),
        *(
            _row(
                f"p95 event → SSE delivery, {s['clients']} clients, {s['speed']:g}x (ms)",
                s["delivery_ms"].get("p95"),
                "≤ 50",
                _verdict(s["delivery_ms"].get("p95"), TARGETS["sse_p95_ms"], False),
            )
            for s in result.stream
        ),
        _row(
            "API p95 while a replan runs (ms)",
            m["api_p95_ms"],
            "≤ 100",
            _verdict(m["api_p95_ms"], TARGETS["api_p95_ms"], False),
        ),
    ]
    lines = [
        "# The twin under load (`sitetwin bench twin`)",
        "",
        f"Command: `{command}`",
        "",
        f"Machine: {machine.get('cpu_count')} CPUs, {machine.get('platform')}, Python "
        f"{machine.get('python')}, sitetwin {machine.get('sitetwin')} ({machine.get('git')}), "
        f"{machine.get('date')}, load average at start {machine.get('load_average')}. The "
        "server and the bench's clients share these CPUs.",
        "",
        f"Result: **{'ok' if result.ok else 'FAILED'}**: the run "
        f"{'completed' if r['complete'] else 'did NOT complete'}, {r['plans_checked']} adopted "
        f"plans re-checked with `plan.check` from the log, {len(r['plan_violations'])} "
        "violations; every stream client got every revision once and in order: "
        f"{all(s['every_client_in_order'] for s in result.stream)}. Bench wall time "
        f"{result.wall_s} s.",
        "",
        "| figure | measured | target | |",
        "|---|---|---|---|",
        *rows,
        "",
        "## Run (maximum speed)",
        "",
        f"{r['tasks']} tasks, {r['robots']} robots; {r['events']} events ({r['robot_reports']} "
        f"robot reports) in {r['wall_s']} s, of which the solver took {r['solve_s']} s over "
        f"{r['plan_versions']} plans, at most {result.config.time_limit_s:g} s each "
        f"(statuses: {', '.join(r['plan_statuses'])}). "
        f"{r['ingest_events_per_s']} events/s over the whole run, "
        f"{r['ingest_events_per_s_outside_solves']} events/s outside the solver's time (at "
        "maximum speed the simulation waits while the twin replans). Plan v1 makespan "
        f"{r['planned_makespan_hours']:.2f} h, actual {r['actual_makespan_hours']:.2f} h.",
        "",
        "Replans: " + ("; ".join(r["replan_reasons"]) or "none") + ".",
        "",
        f"API: {r['api_requests']} GETs (site, tasks, robots, materials in turn, one client, "
        f"20 ms apart), {r['api_errors']} errors; all: median {api_all.get('median')} ms, p95 "
        f"{api_all.get('p95')} ms, max {api_all.get('max')} ms; the {api.get('n')} that "
        f"overlapped a replan: median {api.get('median')} ms, p95 {api.get('p95')} ms, max "
        f"{api.get('max')} ms.",
        "",
        *(line for s in result.stream for line in _stream_lines(s)),
        "## Ingest (robot reports queued at once)",
        "",
        f"{ing['reports']} robot-state reports waiting for a site with the same project: "
        f"{ing['batched_events_per_s']} events/s stored in batches as they wait (up to 500 per "
        f"transaction, one reaction per batch); {ing['single_reports']} one at a time: "
        f"{ing['single_events_per_s']} events/s. The closed loop above stores "
        f"{r['ingest_events_per_s_outside_solves']} events/s outside the solver's time: at "
        "maximum speed the simulation hands out one report per step of its clock, so there "
        "is little to batch, and the site reacts to each report.",
        "",
        "## Store alone",
        "",
        f"{st['events']} appends, one transaction each, on SQLite (WAL): {st['events_per_s']} "
        "events/s.",
    ]
    if r["plan_violations"]:
        lines += ["", "## Plan violations", "", *(f"- {v}" for v in r["plan_violations"])]
    return "\n".join(lines) + "\n"


def write_twin_reports(
    out: Path, result: TwinBenchResult, command: str, machine: dict[str, Any]
) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    report = {
        "title": "The twin under load",
        "command": command,
        "machine": machine,
        "settings": result.config.model_dump(),
        "ok": result.ok,
        "targets": TARGETS,
        "measured": result.measured(),
        "run": result.run,
        "stream": result.stream,
        "ingest": result.ingest,
        "store": result.store,
        "wall_s": result.wall_s,
    }
    written = [out / "report.json", out / "report.md", out / "targets.svg"]
    written[0].write_text(json.dumps(report, indent=1) + "\n", encoding="utf-8")
    written[1].write_text(markdown(result, command, machine), encoding="utf-8")
    written[2].write_text(targets_plot(result.measured()), encoding="utf-8")
    return written


def targets_plot(measured: dict[str, float | None]) -> str:
    """``targets.svg``: the three headline figures against the issue's targets."""
    labels = {
        "ingest_events_per_s": ("event ingest", "events/s", True),
        "sse_p95_ms": ("p95 event → SSE", "ms", False),
        "api_p95_ms": ("API p95 during replans", "ms", False),
    }
    figures = [
        Target(label, measured.get(key), TARGETS[key], unit, higher)
        for key, (label, unit, higher) in labels.items()
    ]
    return target_plot("The twin under load: figures against targets", figures)


# -- the command --------------------------------------------------------------------------


def twin_cmd(
    out_dir: Annotated[Path, typer.Option("--out", help="Folder for report.json and report.md.")],
    tasks: Annotated[
        int, typer.Option(min=14, help="Tasks (13 per copy of the groups + T14).")
    ] = 300,
    robots: Annotated[int, typer.Option(min=7, help="Simulated robots.")] = 50,
    clients: Annotated[int, typer.Option(min=1, help="Event-stream clients.")] = 20,
    stream_speed: Annotated[
        list[float] | None,
        typer.Option(min=1, help="Pace of a stream phase (x); repeatable. Default 600 and 3600."),
    ] = None,
    stream_seconds: Annotated[float, typer.Option(min=1, help="Longest stream phase (s).")] = 60.0,
    time_limit: Annotated[
        float, typer.Option(min=0.01, help="Solver seconds per plan (the first and replans).")
    ] = 5.0,
    workers: Annotated[int, typer.Option(min=1, help="CP-SAT workers.")] = 2,
    store_events: Annotated[int, typer.Option(min=10, help="Appends in the store phase.")] = 5000,
    burst_reports: Annotated[
        int, typer.Option(min=10, help="Robot reports in the ingest phase.")
    ] = 20000,
    seed: Annotated[int, typer.Option(min=0, help="Seed of the simulation.")] = 0,
) -> None:
    """The served twin under load: a large site at maximum speed with disruptions (every plan
    checked), event ingest, SSE delivery to many clients, API latency during replans."""
    from sitetwin.bench.machine import machine_info

    defaults = TwinBenchConfig()
    config = TwinBenchConfig(
        tasks=tasks,
        robots=robots,
        clients=clients,
        stream_speeds=tuple(stream_speed) if stream_speed else defaults.stream_speeds,
        stream_seconds=stream_seconds,
        time_limit_s=time_limit,
        workers=workers,
        store_events=store_events,
        burst_reports=burst_reports,
        seed=seed,
    )
    argv = ["sitetwin", "bench", "twin", "--out", str(out_dir)]
    if config.stream_speeds != defaults.stream_speeds:
        argv += [a for speed in config.stream_speeds for a in ("--stream-speed", f"{speed:g}")]
    for name, flag in (
        ("tasks", "--tasks"),
        ("robots", "--robots"),
        ("clients", "--clients"),
        ("stream_seconds", "--stream-seconds"),
        ("time_limit_s", "--time-limit"),
        ("workers", "--workers"),
        ("store_events", "--store-events"),
        ("burst_reports", "--burst-reports"),
        ("seed", "--seed"),
    ):
        if getattr(config, name) != getattr(defaults, name):
            argv += [flag, f"{getattr(config, name):g}"]
    machine = machine_info()
    err = Console(stderr=True, highlight=False)
    result = run_twin_bench(config, say=lambda line: err.print(line, markup=False))
    written = write_twin_reports(out_dir, result, shlex.join(argv), machine)
    Console(highlight=False).print(
        json.dumps({"ok": result.ok, **result.measured()}), markup=False, soft_wrap=True
    )
    err.print("wrote " + ", ".join(str(p) for p in written), markup=False, soft_wrap=True)
    if not result.ok:
        raise typer.Exit(1)
