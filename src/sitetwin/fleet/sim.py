"""The default fleet: SimPy robots that carry out orders, drain and charge, and break down.

``SimFleet`` implements ``RobotAdapter``. It executes what it is told and reports what
happens; it never looks at a plan. Two clocks:

* ``speed=None`` — virtual time, as fast as possible, in lock-step with the twin: the
  simulation only advances when the twin asks for the next report and none is waiting, so
  the twin always reacts before the world moves on (deterministic for a seed).
* ``speed=60`` — paced: one real second is 60 site seconds (``speed`` site hours per real
  hour); orders and injected disruptions take effect at the current paced time.

Robots stand where they work: at the spot of their task while working and back at their
parking spot once idle, both from ``SitePlaces`` (the BIM model's footprints on a site with a
model, a fixed 40 m x 20 m frame otherwise), so reported positions and the site plan agree.

Durations get seeded noise per order (``planned * U(1-n, 1+n)``), ``TaskSlow`` stretches the
remaining work, batteries drain while working and charge while idle (a team waits for a
member too low to finish), and reports can be duplicated or delayed on purpose to exercise
the twin's idempotency.
"""

from __future__ import annotations

import asyncio
import contextlib
import hashlib
import math
import random
import time
import uuid
from collections import deque
from collections.abc import Generator, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Annotated, Any, cast

import simpy
from pydantic import BaseModel, ConfigDict, Field

from sitetwin.domain.models import Project
from sitetwin.errors import UnknownIdError
from sitetwin.fleet.adapter import (
    DisruptionKind,
    DisruptionNotice,
    MaterialReport,
    MaterialStatus,
    RobotReport,
    RobotStateReport,
    RobotStatus,
    TaskFailedReport,
    TaskFinishedReport,
    TaskOrder,
    TaskProgressReport,
    TaskStartedReport,
)
from sitetwin.fleet.scenario import Disruption, MaterialDelay, RobotBreakdown, RobotRepair, TaskSlow
from sitetwin.fleet.snapshot import FleetSnapshot

__all__ = ["STORAGE", "SimConfig", "SimFleet", "SitePlaces", "task_location"]

STORAGE = "storage"
"""Where delivered materials wait until a delivery task picks them up."""

_EPS = 1e-9
TEAM_SPACING = 0.4
"""Metres between the members of a team at one work spot (so each marker shows)."""
Proc = Generator[Any, Any, None]
Point = tuple[float, float]


class SimConfig(BaseModel):
    """How the simulated world behaves."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    seed: int = 0
    speed: Annotated[float, Field(gt=0)] | None = None
    """Site hours per real hour (60 for the demo); None runs virtual time as fast as possible."""
    duration_noise: Annotated[float, Field(ge=0, lt=1)] = 0.1
    progress_every_hours: Annotated[float, Field(gt=0)] = 0.1
    drain_per_hour: Annotated[float, Field(ge=0)] = 0.12
    """Battery used per hour of work."""
    charge_per_hour: Annotated[float, Field(gt=0)] = 0.6
    """Battery gained per hour idle."""
    reserve: Annotated[float, Field(ge=0, lt=1)] = 0.1
    """Battery a robot keeps after a task; it charges first if it would drop below."""
    duplicate_rate: Annotated[float, Field(ge=0, le=1)] = 0.0
    """Chance that an acknowledged report is delivered once more (same key)."""
    late_rate: Annotated[float, Field(ge=0, le=1)] = 0.0
    """Chance that a report is held back behind the next few."""


def task_location(task: str) -> tuple[float, float]:
    """A fixed spot on a 40 m x 20 m site for a task (stable across runs)."""
    h = hashlib.sha256(task.encode()).digest()
    return 5.0 + h[0] % 40, 5.0 + h[1] % 20


class SitePlaces(BaseModel):
    """Where the simulated fleet works, in the site's frame (the BIM model's metres).

    Without it the fleet uses the 40 m x 20 m frame of ``task_location``; with it every
    reported position lies where the site plan draws the work, and materials it drops or
    delivers are reported with their coordinates.
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    tasks: dict[str, Point] = Field(default_factory=dict)
    """The work spot of a task: the centre of the element(s) it builds."""
    centre: Point | None = None
    """Where tasks without an element are done (the middle of the site); None: the
    ``task_location`` frame."""
    parking: tuple[Point, ...] = ()
    """Where idle robots wait, robot i at spot i (modulo); empty: a row along y = 0."""
    storage: Point | None = None
    """Where delivered materials wait."""

    def task(self, task: str) -> Point:
        spot = self.tasks.get(task) or self.centre
        return spot if spot is not None else task_location(task)

    def park(self, index: int) -> Point:
        return self.parking[index % len(self.parking)] if self.parking else (2.0 * index, 0.0)

    def at(self, name: str, spot: Point | None) -> str:
        """``name`` with its coordinates, when the site has a frame of its own."""
        if spot is None or not (self.tasks or self.centre is not None):
            return name
        return f"{name} ({spot[0]:g}, {spot[1]:g})"


@dataclass
class _Robot:
    id: str
    status: RobotStatus
    battery: float
    x: float
    y: float
    index: int = 0
    """Its place in the fleet: which parking spot is its own."""
    battery_at: float = 0.0
    order: str | None = None
    broken: bool = False
    paused: bool = False
    charge_gen: int = 0


@dataclass
class _Order:
    order: TaskOrder
    total: float
    """Work in hours at normal pace (planned duration with noise)."""
    remaining: float
    started: bool = False
    process: Any = None
    paused: set[str] = field(default_factory=set)
    resumed: Any = None
    done: bool = False


class SimFleet:
    """A simulated robot fleet behind the ``RobotAdapter`` protocol."""

    def __init__(
        self,
        project: Project,
        *,
        materials: Iterable[str] = (),
        config: SimConfig | None = None,
        disruptions: Sequence[Disruption] = (),
        snapshot: FleetSnapshot | None = None,
        places: SitePlaces | None = None,
    ) -> None:
        self.config = config or SimConfig()
        self.places = places or SitePlaces()
        start = snapshot.at_hours if snapshot else 0.0
        self.env = simpy.Environment(initial_time=start)
        self._nonce = uuid.uuid4().hex[:8]
        self._seq = snapshot.last_seq if snapshot else 0
        self._rng = random.Random(f"{self.config.seed}:delivery")
        self._outbox: deque[RobotReport] = deque()
        self._held: list[tuple[int, RobotReport]] = []
        self._inflight: dict[str, RobotReport] = {}
        self._duplicated: set[str] = set()
        self._orders: dict[str, _Order] = {}
        self._slow: dict[str, float] = {}
        self._arrival: dict[str, float] = {}
        self._supply: dict[str, Any] = {}
        self._waiting: set[str] = set()
        self._delivered: set[str] = set()
        self._changed = self.env.event()
        self._wake = asyncio.Event()
        self._m0 = time.monotonic()
        self._t0 = start
        self._robots: dict[str, _Robot] = {}
        for i, robot in enumerate(project.robots):
            self._robots[robot.id] = self._new_robot(robot.id, i)
        if snapshot:
            self._restore(snapshot, disruptions)
        else:
            for r in self._robots.values():
                self._report_robot(r)
            for m in materials:
                self._arrival[m] = 0.0
                self._supply[m] = self.env.process(self._deliver(m))
            for d in disruptions:
                self._schedule(d)

    # -- RobotAdapter ------------------------------------------------------------------

    def now_hours(self) -> float:
        if self.config.speed is None:
            return float(self.env.now)
        return max(float(self.env.now), self._paced_now())

    async def dispatch(self, order: TaskOrder) -> None:
        self._catch_up()
        if order.order_id in self._orders:
            return
        for rid in order.robots:
            if rid not in self._robots:
                # A robot added to the project (more robots of a type) arrives at its dock.
                self._robots[rid] = self._new_robot(rid, len(self._robots))
                self._report_robot(self._robots[rid])
        total = order.duration_hours * self._noise(order.order_id)
        o = _Order(order=order, total=total, remaining=total)
        self._orders[order.order_id] = o
        o.process = self.env.process(self._run(o))
        self._wake.set()

    async def cancel(self, order_id: str) -> None:
        self._catch_up()
        o = self._orders.get(order_id)
        if o is not None and not o.done and o.process.is_alive:
            o.process.interrupt(("cancel", None))
        self._wake.set()

    async def pause(self, robot: str) -> None:
        self._catch_up()
        r = self._robot(robot)
        if r.paused:
            return
        r.paused = True
        o = self._orders.get(r.order) if r.order else None
        if o is not None and o.started and o.process.is_alive:
            o.process.interrupt(("pause", robot))
        self._report_robot(r)
        self._wake.set()

    async def resume(self, robot: str) -> None:
        self._catch_up()
        r = self._robot(robot)
        if not r.paused:
            return
        r.paused = False
        o = self._orders.get(r.order) if r.order else None
        if o is not None:
            o.paused.discard(robot)
            if not o.paused and o.resumed is not None and not o.resumed.triggered:
                o.resumed.succeed()
        self._report_robot(r)
        self._notify()
        self._wake.set()

    async def next_report(self, until_hours: float | None = None) -> RobotReport | None:
        if self.config.speed is None:
            return self._next_virtual(until_hours)
        return await self._next_paced(until_hours)

    async def ack(self, key: str) -> None:
        report = self._inflight.pop(key, None)
        if (
            report is not None
            and key not in self._duplicated
            and self.config.duplicate_rate > 0
            and self._rng.random() < self.config.duplicate_rate
        ):
            self._duplicated.add(key)
            self._outbox.appendleft(report)

    async def close(self) -> None:
        self._outbox.clear()
        self._held.clear()
        self._inflight.clear()

    # -- disruptions from code ------------------------------------------------------------

    def inject(self, disruption: Disruption) -> None:
        """Make a disruption happen at its ``at`` (or now, if that has passed)."""
        self._catch_up()
        self._schedule(disruption)
        self._wake.set()

    @property
    def pending_reports(self) -> int:
        """Reports produced but not yet handed out (held-back ones included)."""
        return len(self._outbox) + len(self._held)

    # -- clocks -----------------------------------------------------------------------------

    def _paced_now(self) -> float:
        speed = self.config.speed or 1.0
        return self._t0 + (time.monotonic() - self._m0) * speed / 3600.0

    def _catch_up(self) -> None:
        """In paced mode, bring the simulation up to the wall clock before acting."""
        if self.config.speed is not None:
            self._advance(self._paced_now())

    def _advance(self, t: float) -> None:
        """Process every event up to ``t``; the clock then reads ``t``.

        (Not ``env.run(until=t)``: that leaves a marker event at ``t`` in the queue.)
        """
        if t <= self.env.now + _EPS:
            return
        mark = self.env.timeout(t - self.env.now)
        while not mark.processed:
            self.env.step()

    def _next_virtual(self, until: float | None) -> RobotReport | None:
        while True:
            if self._outbox:
                return self._hand_out()
            nxt = self.env.peek()
            if nxt == math.inf:
                if self._held:
                    self._release_held(all_=True)
                    continue
                if until is not None:
                    self._advance(until)
                return None
            if until is not None and nxt > until + _EPS:
                if self._held:
                    self._release_held(all_=True)
                    continue
                self._advance(until)
                return None
            self.env.step()

    async def _next_paced(self, until: float | None) -> RobotReport | None:
        speed = self.config.speed or 1.0
        while True:
            self._catch_up()
            if self._outbox:
                return self._hand_out()
            now = self.now_hours()
            if until is not None and now >= until - _EPS:
                return None
            nxt = self.env.peek()
            if nxt <= now + _EPS:
                self.env.step()
                continue
            target = min(nxt, until if until is not None else math.inf)
            if target == math.inf:
                if self._held:
                    self._release_held(all_=True)
                    continue
                return None
            self._wake.clear()
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(self._wake.wait(), timeout=(target - now) * 3600 / speed)

    # -- reports --------------------------------------------------------------------------

    def _next_seq(self) -> int:
        self._seq += 1
        return self._seq

    def _key(self, seq: int) -> str:
        return f"sim-{self._nonce}-{seq}"

    def _emit(self, make: Any, **fields: Any) -> None:
        seq = self._next_seq()
        report: RobotReport = make(key=self._key(seq), seq=seq, at_hours=self.env.now, **fields)
        self._held = [(n - 1, r) for n, r in self._held]
        self._release_held(all_=False)
        if self.config.late_rate > 0 and self._rng.random() < self.config.late_rate:
            self._held.append((self._rng.randint(1, 3), report))
        else:
            self._outbox.append(report)

    def _release_held(self, *, all_: bool) -> None:
        keep: list[tuple[int, RobotReport]] = []
        for n, r in self._held:
            if all_ or n <= 0:
                self._outbox.append(r)
            else:
                keep.append((n, r))
        self._held = keep

    def _hand_out(self) -> RobotReport:
        report = self._outbox.popleft()
        self._inflight[report.key] = report
        return report

    def _report_robot(self, r: _Robot) -> None:
        self._settle(r)
        o = self._orders.get(r.order) if r.order else None
        self._emit(
            RobotStateReport,
            robot=r.id,
            status=r.status,
            x=r.x,
            y=r.y,
            battery=round(r.battery, 4),
            task=o.order.task if o is not None and o.started else None,
            paused=r.paused,
        )

    # -- robots -----------------------------------------------------------------------------

    def _new_robot(self, rid: str, index: int) -> _Robot:
        x, y = self.places.park(index)
        return _Robot(
            id=rid,
            status=RobotStatus.IDLE,
            battery=1.0,
            x=x,
            y=y,
            index=index,
            battery_at=float(self.env.now),
        )

    def _park(self, r: _Robot) -> None:
        """Back to its parking spot (reported with the next status change)."""
        r.x, r.y = self.places.park(r.index)

    def _robot(self, rid: str) -> _Robot:
        try:
            return self._robots[rid]
        except KeyError:
            raise UnknownIdError(f"unknown robot {rid!r}", field="robot") from None

    def _settle(self, r: _Robot) -> None:
        """Bring the battery level up to now."""
        dt = self.env.now - r.battery_at
        rate = 0.0
        if r.status is RobotStatus.WORKING and not r.paused:
            rate = -self.config.drain_per_hour
        elif r.status in (RobotStatus.IDLE, RobotStatus.CHARGING):
            rate = self.config.charge_per_hour
        r.battery = min(1.0, max(0.0, r.battery + rate * dt))
        r.battery_at = float(self.env.now)

    def _battery(self, r: _Robot) -> float:
        self._settle(r)
        return r.battery

    def _set(self, r: _Robot, status: RobotStatus, *, report: bool = True) -> None:
        """Change a robot's status; an idle robot below full charge is charging."""
        self._settle(r)
        if status in (RobotStatus.IDLE, RobotStatus.CHARGING):
            status = RobotStatus.CHARGING if r.battery < 1.0 - 1e-6 else RobotStatus.IDLE
        r.status = status
        r.charge_gen += 1
        if status is RobotStatus.CHARGING:
            self.env.process(self._charge(r, r.charge_gen))
        if report:
            self._report_robot(r)

    def _charge(self, r: _Robot, gen: int) -> Proc:
        yield self.env.timeout((1.0 - r.battery) / self.config.charge_per_hour)
        if r.charge_gen == gen and r.status is RobotStatus.CHARGING:
            self._set(r, RobotStatus.IDLE)

    def _notify(self) -> None:
        """Wake every team waiting for robots."""
        ev, self._changed = self._changed, self.env.event()
        ev.succeed()

    def _free(self, o: _Order, robots: Iterable[str]) -> None:
        for rid in robots:
            r = self._robots[rid]
            if r.order == o.order.order_id:
                r.order = None
                if not r.broken:
                    self._park(r)
                    self._set(r, RobotStatus.IDLE)
        self._notify()

    # -- orders -----------------------------------------------------------------------------

    def _noise(self, order_id: str) -> float:
        n = self.config.duration_noise
        rng = random.Random(f"{self.config.seed}:{order_id}")
        return rng.uniform(1.0 - n, 1.0 + n)

    def _team_wait(self, o: _Order) -> float | None:
        """0 if the team can start now, hours to wait for charge, or None if not free."""
        need = self.config.drain_per_hour * o.remaining * 1.5 + self.config.reserve
        wait = 0.0
        for rid in o.order.robots:
            r = self._robots[rid]
            if r.broken or r.paused or r.order not in (None, o.order.order_id):
                return None
            level = self._battery(r)
            if level < need:
                wait = max(wait, (min(need, 1.0) - level) / self.config.charge_per_hour)
        return wait

    def _run(self, o: _Order) -> Proc:
        while not o.started:
            wait = self._team_wait(o)
            if wait is not None and wait <= _EPS:
                self._start(o)
                break
            events = [self._changed]
            if wait is not None:
                events.append(self.env.timeout(wait))
            try:
                yield self.env.any_of(events)
            except simpy.Interrupt:
                o.done = True  # cancelled before the team started
                return
        yield from self._work(o)

    def _start(self, o: _Order) -> None:
        order = o.order
        o.started = True
        x, y = self.places.task(order.task)
        middle = (len(order.robots) - 1) / 2
        for k, rid in enumerate(order.robots):
            r = self._robots[rid]
            r.order = order.order_id
            r.x, r.y = round(x + (k - middle) * TEAM_SPACING, 3), y
            self._set(r, RobotStatus.WORKING)
        self._emit(TaskStartedReport, order_id=order.order_id, task=order.task, robots=order.robots)
        if order.material:
            self._emit(
                MaterialReport,
                material=order.material,
                status=MaterialStatus.CARRIED,
                location=None,
                robots=order.robots,
            )

    def _work(self, o: _Order) -> Proc:
        order = o.order
        tick = self.config.progress_every_hours
        while o.remaining > _EPS:
            if o.paused:
                o.resumed = self.env.event()
                try:
                    yield o.resumed
                except simpy.Interrupt as stop:
                    if self._stopped(o, stop):
                        return
                continue
            factor = self._slow.get(order.task, 1.0)
            dt = min(tick, o.remaining * factor)
            began = self.env.now
            try:
                yield self.env.timeout(dt)
            except simpy.Interrupt as stop:
                o.remaining -= (self.env.now - began) / factor
                if self._stopped(o, stop):
                    return
                continue
            o.remaining -= dt / factor
            if o.remaining > _EPS:
                self._emit(
                    TaskProgressReport,
                    order_id=order.order_id,
                    task=order.task,
                    fraction=round(min(1.0, max(0.0, 1 - o.remaining / o.total)), 4),
                )
        o.done = True
        self._emit(
            TaskFinishedReport, order_id=order.order_id, task=order.task, robots=order.robots
        )
        if order.material:
            self._emit(
                MaterialReport,
                material=order.material,
                status=MaterialStatus.DELIVERED,
                location=self.places.at(
                    order.destination or f"{order.task} drop-off", self.places.task(order.task)
                ),
            )
        self._free(o, order.robots)

    def _stopped(self, o: _Order, stop: simpy.Interrupt) -> bool:
        """Handle an interrupt of running work; True if the order is over."""
        what, robot = cast(tuple[str, str], stop.cause)
        order = o.order
        if what == "pause":
            o.paused.add(robot)
            return False
        o.done = True
        if what == "breakdown":
            self._emit(
                TaskFailedReport,
                order_id=order.order_id,
                task=order.task,
                robots=order.robots,
                reason=f"robot {robot} broke down",
            )
        if order.material:
            x, y = self.places.task(order.task)
            self._emit(
                MaterialReport,
                material=order.material,
                status=MaterialStatus.DELIVERED,
                location=f"dropped at ({x:g}, {y:g})",
            )
        self._free(o, order.robots)
        return True

    # -- materials and disruptions ----------------------------------------------------------

    def _deliver(self, material: str) -> Proc:
        while True:
            due = self._arrival[material]
            if due <= self.env.now + _EPS:
                self._emit(
                    MaterialReport,
                    material=material,
                    status=MaterialStatus.DELIVERED,
                    location=self.places.at(STORAGE, self.places.storage),
                )
                self._delivered.add(material)
                return
            self._waiting.add(material)
            try:
                yield self.env.timeout(due - self.env.now)
            except simpy.Interrupt:
                pass  # the arrival time changed
            finally:
                self._waiting.discard(material)

    def _schedule(self, d: Disruption) -> None:
        if d.at <= self.env.now + _EPS:
            self._disrupt(d)
        else:
            self.env.process(self._later(d))

    def _later(self, d: Disruption) -> Proc:
        yield self.env.timeout(d.at - self.env.now)
        self._disrupt(d)

    def _disrupt(self, d: Disruption) -> None:
        match d:
            case RobotBreakdown(robot=rid):
                r = self._robot(rid)
                if r.broken:
                    return
                r.broken = True
                self._set(r, RobotStatus.ERROR)
                self._emit(
                    DisruptionNotice,
                    disruption=DisruptionKind.ROBOT_BREAKDOWN,
                    robot=rid,
                    detail=f"robot {rid} broke down",
                )
                o = self._orders.get(r.order) if r.order else None
                if o is not None and o.process.is_alive:
                    o.process.interrupt(("breakdown", rid))
            case RobotRepair(robot=rid):
                r = self._robot(rid)
                if not r.broken:
                    return
                r.broken = False
                if r.order is None:
                    self._park(r)
                self._set(r, RobotStatus.IDLE)
                self._emit(
                    DisruptionNotice,
                    disruption=DisruptionKind.ROBOT_REPAIRED,
                    robot=rid,
                    detail=f"robot {rid} is repaired",
                )
                self._notify()
            case TaskSlow(task=tid, factor=factor):
                self._slow[tid] = self._slow.get(tid, 1.0) * factor
            case MaterialDelay(material=mid, until=until):
                if mid in self._delivered or mid not in self._arrival:
                    return  # already on site (or not ours): too late to delay
                self._arrival[mid] = until
                self._emit(
                    MaterialReport,
                    material=mid,
                    status=MaterialStatus.ON_ORDER,
                    eta_hours=until,
                )
                self._emit(
                    DisruptionNotice,
                    disruption=DisruptionKind.MATERIAL_DELAYED,
                    material=mid,
                    detail=f"material {mid} arrives at {until:g} h",
                )
                if mid in self._waiting:
                    self._supply[mid].interrupt()

    # -- restore ----------------------------------------------------------------------------

    def _restore(self, snap: FleetSnapshot, disruptions: Sequence[Disruption]) -> None:
        """Continue from a snapshot: robots, running work and materials as last reported."""
        now = snap.at_hours
        for rs in snap.robots:
            r = self._robots.get(rs.id) or self._new_robot(rs.id, len(self._robots))
            self._robots[rs.id] = r
            r.battery, r.x, r.y = rs.battery, rs.x, rs.y
            r.broken = rs.status in (RobotStatus.ERROR, RobotStatus.OFFLINE)
            r.status = rs.status
        for d in disruptions:
            if isinstance(d, TaskSlow) and d.at < now:
                self._disrupt(d)  # slowness lasts: it still applies to work after now
        for run in snap.running:
            order = run.order
            total = order.duration_hours * self._noise(order.order_id)
            factor = self._slow.get(order.task, 1.0)
            done = max(run.fraction * total, (now - run.started_hours) / factor)
            o = _Order(order=order, total=total, remaining=max(total - done, 0.0), started=True)
            self._orders[order.order_id] = o
            for rid in order.robots:
                r = self._robots[rid]
                r.order = order.order_id
                r.status = RobotStatus.WORKING
            o.process = self.env.process(self._work(o))
        for r in self._robots.values():
            if r.status in (RobotStatus.IDLE, RobotStatus.CHARGING):
                self._set(r, r.status, report=False)
        for m in snap.materials:
            if m.status is MaterialStatus.ON_ORDER:
                self._arrival[m.id] = m.eta_hours if m.eta_hours is not None else now
                self._supply[m.id] = self.env.process(self._deliver(m.id))
            else:
                self._delivered.add(m.id)
        for d in disruptions:
            if d.at >= now:
                self._schedule(d)
