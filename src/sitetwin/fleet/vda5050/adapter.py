"""``VdaAdapter``: the twin's ``RobotAdapter`` for vehicles that speak VDA 5050 2.x over MQTT.

Out: each ``TaskOrder`` becomes one VDA 5050 order per team member (``orders`` explains the
gather/release updates that make a team start together); ``cancel`` is a ``cancelOrder``, except
for a member that holds the order unstarted (gathered, work not released): the adapter *holds*
that order for ``hold_s``, and new work for the vehicle in that time (a replan gives the task
to it again, or another one) goes out as the held order's next update (``orders.Held``) — no
cancel, no stop; a hold that runs out is cancelled then. Otherwise
``pause``/``resume`` are ``startPause``/``stopPause`` instant actions. A delivery cancelled
after its start puts its material down (reported on site, as when the task fails), so that
the delivery sent again can go. An order goes to a vehicle
once it has reported a state with no order under way (its first node is where it stands); until
the vehicle's state shows an update it is resent — after ``resend_after_s``, when we reconnect
to the broker, and when the vehicle comes back ONLINE. A dispatch gives the loop a turn when
states wait to be handled (``Link.waiting``): in a burst, the answers to its first orders are
handled before its last are built, not after all of them.

In: ``state``, ``connection`` and ``factsheet`` of every vehicle in the fleet file. Each
message is parsed, checked against the VDA 5050 schema of its version, matched to its topic's
vehicle and dropped if we saw its (headerId, timestamp) already (a ``connection`` message:
if it repeats the one before it); anything wrong is logged and
counted in ``stats.rejected``, never raised. States become reports (``team`` for the task
reports, a ``RobotStateReport`` when status, pause or task change, or position/battery after
``robot_report_interval_s``); connection OFFLINE / CONNECTIONBROKEN (the last will) or no
message for ``silence_timeout_s`` mark the robot offline, and fail the task it was running
(after ``offline_grace_s`` for a broken connection: a broker restart breaks them all).

Each order update a vehicle's state confirms is counted (``stats.orders_acked``) and, when
``on_order_ack`` is set, passed to it as an ``OrderAck``: from the update's first send to the end
of handling the confirming state — what ``sitetwin bench mqtt`` measures.

Report keys are derived from what they say (``vda:T7#1:finished``), so the same fact seen
again after a reconnect or a restart is one report to the twin.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import logging
import time
from collections import deque
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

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
from sitetwin.fleet.sim import STORAGE
from sitetwin.fleet.vda5050.actions import task_stops
from sitetwin.fleet.vda5050.clock import SiteClock
from sitetwin.fleet.vda5050.fleetfile import ActionRule, robot_type_of
from sitetwin.fleet.vda5050.link import Link
from sitetwin.fleet.vda5050.messages import (
    Headers,
    StateView,
    encode,
    instant_action,
    instant_actions_body,
    parse_state,
)
from sitetwin.fleet.vda5050.orders import Held, StartNode, build_route, order_body
from sitetwin.fleet.vda5050.schema import check_message, message_errors, prepare
from sitetwin.fleet.vda5050.settings import VdaSettings
from sitetwin.fleet.vda5050.team import Member, Team, TeamEvent
from sitetwin.fleet.vda5050.topics import Topic, VehicleId, parse_topic, subscription, topic_name

__all__ = ["AdapterStats", "OrderAck", "VdaAdapter"]

log = logging.getLogger(__name__)

_WATCH_S = 0.25
MAX_PAYLOAD = 1 << 20
"""Bytes; a bigger message is refused unread (a state of a real vehicle is a few kB)."""


@dataclass
class AdapterStats:
    """Counters of what went over the bus (for tests, logs and benchmarks)."""

    received: int = 0
    rejected: int = 0
    duplicates: int = 0
    orders_sent: int = 0
    orders_resent: int = 0
    orders_acked: int = 0
    """Order updates a state of their vehicle confirmed (orderId and orderUpdateId)."""
    instant_actions_sent: int = 0
    orders_continued: int = 0
    """New work sent as the next update of an order a vehicle held (instead of a cancel)."""
    reconnects: int = 0
    reasons: deque[str] = field(default_factory=lambda: deque(maxlen=50))


@dataclass(frozen=True)
class OrderAck:
    """An order update confirmed by its vehicle's state (``time.perf_counter()`` seconds)."""

    robot: str
    order_id: str
    """The VDA 5050 orderId."""
    update: int
    sent: float
    """When the adapter began sending the update (first send; resends do not move it)."""
    acked: float
    """When the adapter had handled the first state showing it."""
    stamped: float
    """That state's own timestamp (Unix seconds, the vehicle's clock, to the millisecond)."""

    @property
    def latency_s(self) -> float:
        return self.acked - self.sent


@dataclass
class _Vehicle:
    robot: str
    id: VehicleId
    version: str
    legacy: bool
    rules: list[ActionRule]
    online: bool | None = None
    """None until we hear of it."""
    last_heard: float = 0.0
    state: StateView | None = None
    supported: frozenset[str] | None = None
    team: str | None = None
    fatal: frozenset[str] = frozenset()
    reported: tuple[RobotStatus, bool, str | None] | None = None
    reported_at: float = 0.0
    reported_where: tuple[float, float, float] = (0.0, 0.0, 1.0)
    cleanup_at: float = 0.0
    lost_at: float | None = None
    """When its connection broke (monotonic), while the grace to come back runs."""
    lost_why: str = ""
    report_due: bool = False
    """A position/battery change held back by ``robot_report_interval_s``."""
    held: Held | None = None
    """An order of a withdrawn task it holds unstarted, kept for new work until ``held_until``."""
    held_until: float = 0.0
    seen: deque[tuple[Topic, int, str]] = field(default_factory=lambda: deque(maxlen=64))
    connection: tuple[int, str] | None = None
    """(headerId, timestamp) of the last ``connection`` message (see ``_duplicate``)."""
    topics: dict[tuple[Topic, str], str] = field(default_factory=dict)
    """Topic names by (subtopic, version), made once."""


class VdaAdapter:
    """A fleet of VDA 5050 vehicles behind the ``RobotAdapter`` protocol."""

    def __init__(
        self,
        settings: VdaSettings,
        *,
        project: Project | None = None,
        materials: Iterable[str] = (),
        running: Iterable[TaskOrder] = (),
    ) -> None:
        self.settings = settings
        self.fleet = settings.fleet.for_project(project)  # the project's identities too
        self.clock = SiteClock(settings.speed, settings.epoch)
        self.stats = AdapterStats()
        self._vehicles: dict[str, _Vehicle] = {}
        self._by_id: dict[VehicleId, _Vehicle] = {}
        self._where: dict[str, tuple[_Vehicle, Topic]] = {}
        """Topic names of known vehicles, parsed once (a few per vehicle: 2 µs a message)."""
        for v in self.fleet.vehicles(project):
            self._vehicle(v.robot)
        self._teams: dict[str, Team] = {}
        self._by_vda: dict[str, str] = {}
        self._queue: deque[RobotReport] = deque()
        self._inflight: dict[str, RobotReport] = {}
        self._arrived = asyncio.Event()
        self._headers = Headers()
        self._materials = list(materials)
        self._running = list(running)
        self._seq = 0
        self._link: Link | None = None
        self._watch: asyncio.Task[None] | None = None
        self._began = 0.0
        self._closed = False
        self.on_order_ack: Callable[[OrderAck], None] | None = None
        """Called with every order update a vehicle confirms (benchmarks, diagnostics)."""

    # -- RobotAdapter --------------------------------------------------------------------------

    def now_hours(self) -> float:
        return self.clock.now_hours()

    async def dispatch(self, order: TaskOrder) -> None:
        self._start()
        if order.order_id in self._teams:
            return
        team = Team(order, self.settings.order_namespace + order.order_id)
        self._teams[order.order_id] = team
        self._by_vda[team.vda_order_id] = order.order_id
        for rid in order.robots:
            self._vehicle(rid).team = order.order_id
        self._send_pending(team)
        if self._link is not None and self._link.waiting:
            await asyncio.sleep(0)  # states came in: handle them before the next order

    async def cancel(self, order_id: str) -> None:
        self._start()
        team = self._teams.get(order_id)
        if team is None or not team.active:
            return
        team.ended = "cancelled"
        order = team.order
        if team.started and order.material:
            # what the team carried is put down where it stands (as on a failure): the twin
            # has it on site again, and the delivery that is sent next can go
            self._emit(
                MaterialReport,
                key=f"vda:{order_id}:dropped",
                material=order.material,
                status=MaterialStatus.DELIVERED,
                location=f"dropped during {order.task}",
            )
        for m in team.members.values():
            v = self._vehicle(m.robot)
            if v.team == order_id:
                v.team = None
            if m.route is None:
                pass
            elif (
                self.settings.hold_s > 0
                and not team.released
                and m.acked >= m.route.first_update
                and v.online
            ):
                v.held = m.route.held()  # new work for it soon continues this order
                v.held_until = time.monotonic() + self.settings.hold_s
            else:
                self._cancel_on(v)
            self._report_robot(v)

    async def pause(self, robot: str) -> None:
        self._start()
        self._instant(self._known(robot), [instant_action("startPause")])

    async def resume(self, robot: str) -> None:
        self._start()
        self._instant(self._known(robot), [instant_action("stopPause")])

    async def next_report(self, until_hours: float | None = None) -> RobotReport | None:
        self._start()
        while not self._queue:
            if self._closed:
                return None
            timeout = None
            if until_hours is not None:
                timeout = (until_hours - self.now_hours()) * 3600.0 / self.clock.speed
                if timeout <= 0:
                    return None
            self._arrived.clear()
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(self._arrived.wait(), timeout)
        report = self._queue.popleft()
        self._inflight[report.key] = report
        return report

    async def ack(self, key: str) -> None:
        self._inflight.pop(key, None)

    async def close(self) -> None:
        self._closed = True
        self._arrived.set()
        if self._watch is not None:
            self._watch.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await self._watch
            self._watch = None
        if self._link is not None:
            link, self._link = self._link, None
            await link.close()

    # -- extras --------------------------------------------------------------------------------

    async def connect(self, timeout_s: float | None = None) -> None:
        """Connect now (every other call connects lazily); ``BrokerError`` if we cannot."""
        self._start()
        assert self._link is not None
        await self._link.wait_connected(timeout_s or self.settings.connect_timeout_s)

    def track(self, order: TaskOrder) -> None:
        """Follow an order that is already running (sent before a restart) without resending."""
        if order.order_id in self._teams:
            return
        team = Team.tracked(order, self.settings.order_namespace + order.order_id)
        team.started = True
        self._teams[order.order_id] = team
        self._by_vda[team.vda_order_id] = order.order_id
        for rid in order.robots:
            self._vehicle(rid).team = order.order_id

    def online(self, robot: str) -> bool:
        v = self._vehicles.get(robot)
        return bool(v is not None and v.online)

    def vehicle_state(self, robot: str) -> StateView | None:
        """The last state a robot's vehicle reported (None if none yet)."""
        v = self._vehicles.get(robot)
        return v.state if v is not None else None

    @property
    def connected(self) -> bool:
        return self._link is not None and self._link.connected

    # -- setup ---------------------------------------------------------------------------------

    def _start(self) -> None:
        if self._link is not None or self._closed:
            return
        fleet = self.fleet
        for version in {fleet.protocol_version, *(v.version for v in self._vehicles.values())}:
            prepare(version)
        self._link = Link(
            self.settings.broker,
            on_message=self._on_message,
            on_connect=self._on_connect,
            subscriptions=[
                subscription(fleet.interface_name, fleet.protocol_version, t)
                for t in (Topic.CONNECTION, Topic.STATE, Topic.FACTSHEET)
            ],
        )
        self._link.start()
        self._began = time.monotonic()
        self._watch = asyncio.get_running_loop().create_task(self._watchdog())
        for m in self._materials:
            self._emit(
                MaterialReport,
                key=f"vda:material:{m}:on-site",
                material=m,
                status=MaterialStatus.DELIVERED,
                location=STORAGE,
            )
        for order in self._running:
            self.track(order)

    def _vehicle(self, robot: str) -> _Vehicle:
        v = self._vehicles.get(robot)
        if v is None:
            spec = self.fleet.type_spec(robot_type_of(robot))
            v = _Vehicle(
                robot=robot,
                id=self.fleet.vehicle_id(robot),
                version=self.fleet.version_for(robot),
                legacy=spec.legacy_instant_actions,
                rules=list(spec.actions),
            )
            self._vehicles[robot] = v
            self._by_id[v.id] = v
        return v

    def _known(self, robot: str) -> _Vehicle:
        if robot not in self._vehicles:
            raise UnknownIdError(f"unknown robot {robot!r}", field="robot")
        return self._vehicles[robot]

    # -- reports -------------------------------------------------------------------------------

    def _next_seq(self) -> int:
        self._seq = max(self._seq + 1, time.time_ns() // 1000)
        return self._seq

    def _hours(self, unix: float | None) -> float:
        now = self.now_hours()
        return now if unix is None else min(now, self.clock.hours_at(unix))

    def _emit(self, make: Any, *, key: str, at_unix: float | None = None, **fields: Any) -> None:
        report: RobotReport = make(
            key=key, seq=self._next_seq(), at_hours=self._hours(at_unix), **fields
        )
        self._queue.append(report)
        self._arrived.set()

    def _status(self, v: _Vehicle) -> RobotStatus:
        if not v.online or v.state is None:
            return RobotStatus.OFFLINE
        s = v.state
        team = self._teams.get(v.team) if v.team else None
        if s.fatal:
            return RobotStatus.ERROR
        if s.working or (team is not None and team.started and team.active):
            return RobotStatus.WORKING
        if s.charging:
            return RobotStatus.CHARGING
        return RobotStatus.IDLE

    def _report_robot(self, v: _Vehicle, *, at_unix: float | None = None) -> None:
        if v.online is None or (v.online and v.state is None):
            return  # nothing known yet (an ONLINE vehicle reports its state next)
        team = self._teams.get(v.team) if v.team else None
        task = team.order.task if team is not None and team.started and team.active else None
        status = self._status(v)
        s = v.state
        paused = bool(s and s.paused and v.online)
        what = (status, paused, task)
        x = s.x if s and s.x is not None else v.reported_where[0]
        y = s.y if s and s.y is not None else v.reported_where[1]
        battery = s.battery if s and s.battery is not None else v.reported_where[2]
        now = time.monotonic()
        if what == v.reported:
            px, py, pb = v.reported_where
            moved = abs(x - px) + abs(y - py) >= 1.0 or abs(battery - pb) >= 0.02
            if not moved:
                return
            if now - v.reported_at < self.settings.robot_report_interval_s:
                v.report_due = True  # the watchdog sends it when the interval is over
                return
        v.report_due = False
        seq = self._next_seq()
        v.reported, v.reported_at, v.reported_where = what, now, (x, y, battery)
        self._queue.append(
            RobotStateReport(
                key=f"vda:{v.robot}:state:{seq}",
                seq=seq,
                at_hours=self._hours(at_unix),
                robot=v.robot,
                status=status,
                x=x,
                y=y,
                battery=battery,
                task=task,
                paused=paused,
            )
        )
        self._arrived.set()

    # -- sending -------------------------------------------------------------------------------

    def _publish(
        self, v: _Vehicle, topic: Topic, body: dict[str, Any], *, check: bool = True
    ) -> None:
        """Send ``body`` with its header. ``check=False`` is for orders: ``orders`` builds them
        from typed parts whose every shape the tests check against both schema versions;
        checking each again cost 10-15 µs an order, a tenth of a burst's dispatch."""
        message = self._headers.wrap(v.id, topic, v.version, body)
        if check:
            check_message(topic, message)  # we never send what the schema refuses
        if self._link is None:
            log.warning("vda5050: closed; not sending %s to %s", topic, v.robot)
            return
        self._link.publish(self._topic(v, topic), encode(message))

    def _topic(self, v: _Vehicle, topic: Topic) -> str:
        key = (topic, v.version)
        name = v.topics.get(key)
        if name is None:
            name = v.topics[key] = topic_name(self.fleet.interface_name, v.version, v.id, topic)
        return name

    def _instant(self, v: _Vehicle, actions: list[dict[str, Any]]) -> None:
        self._publish(v, Topic.INSTANT_ACTIONS, instant_actions_body(actions, legacy=v.legacy))
        self.stats.instant_actions_sent += 1

    def _send_order(self, v: _Vehicle, m: Member, update: int, *, resend: bool = False) -> None:
        assert m.route is not None
        m.first_sent.setdefault(update, time.perf_counter())
        self._publish(v, Topic.ORDER, order_body(m.route, update), check=False)
        m.sent = max(m.sent, update)
        m.sent_at = time.monotonic()
        if resend:
            self.stats.orders_resent += 1
        else:
            self.stats.orders_sent += 1

    def _send_pending(self, team: Team) -> None:
        """Send update 0 to every member that has none yet and whose vehicle is free."""
        if not team.active or team.released:
            return
        for m in team.members.values():
            v = self._vehicle(m.robot)
            s = v.state
            if m.route is not None or not v.online or s is None:
                continue
            held = v.held if v.held is not None and s.order_id == v.held.order_id else None
            if held is None and s.busy_with_order():
                continue
            v.held = None
            stops = task_stops(team.order, m.robot, team.vda_order_id, v.rules, v.supported)
            start = StartNode(s.last_node_id or f"start:{v.robot}", s.x, s.y, s.map_id)
            m.route = build_route(team.vda_order_id, start, stops, self.fleet, held=held)
            if held is not None:
                self._by_vda[held.order_id] = team.order.order_id
                self.stats.orders_continued += 1
            self._send_order(v, m, m.route.first_update)

    def _resend(self, v: _Vehicle | None = None, *, due_only: bool) -> None:
        """Send again each order update not yet confirmed (of one vehicle, or all)."""
        now = time.monotonic()
        for team in self._teams.values():
            if not team.active:
                continue
            for m in team.members.values():
                if m.route is None or m.acked >= m.sent or m.tracked:
                    continue
                if v is not None and m.robot != v.robot:
                    continue
                if due_only and now - m.sent_at < self.settings.resend_after_s:
                    continue
                mv = self._vehicle(m.robot)
                if mv.online:
                    self._send_order(mv, m, m.sent, resend=True)

    # -- receiving -----------------------------------------------------------------------------

    def _reject(self, what: str, why: str) -> None:
        self.stats.rejected += 1
        self.stats.reasons.append(f"{what}: {why}")
        log.warning("vda5050: rejected %s: %s", what, why)

    def _on_message(self, topic: str, payload: bytes) -> None:
        self.stats.received += 1
        try:
            self._handle(topic, payload)
        except Exception as e:  # a message must never take the adapter down
            log.exception("vda5050: error handling %s", topic)
            self._reject(topic, f"internal error: {e}")

    def _handle(self, topic: str, payload: bytes) -> None:
        known = self._where.get(topic)
        if known is None:
            fleet = self.fleet
            where = parse_topic(topic, fleet.interface_name, fleet.protocol_version)
            if where is None:
                self._reject(topic, "not a VDA 5050 topic of this interface")
                return
            vid, sub = where
            found = self._by_id.get(vid)
            if found is None:
                self._reject(topic, f"unknown vehicle {vid}")
                return
            known = self._where[topic] = (found, sub)
        v, sub = known
        vid = v.id
        if not payload and sub is Topic.CONNECTION:
            return  # a retained message being cleared
        if len(payload) > MAX_PAYLOAD:
            self._reject(topic, f"{len(payload)} bytes, more than {MAX_PAYLOAD}")
            return
        try:
            message = json.loads(payload)
        except (UnicodeDecodeError, json.JSONDecodeError) as e:
            self._reject(topic, f"not JSON: {e}")
            return
        errors = message_errors(sub, message)
        if errors:
            self._reject(topic, "; ".join(errors))
            return
        if (message["manufacturer"], message["serialNumber"]) != vid:
            self._reject(topic, "manufacturer/serialNumber differ from the topic")
            return
        if self._duplicate(v, sub, message):
            self.stats.duplicates += 1
            return
        if message["version"] != v.version and sub is not Topic.FACTSHEET:
            v.version = str(message["version"])  # answer in the version the vehicle speaks
        if sub is Topic.CONNECTION:
            self._on_connection(v, message)
        elif sub is Topic.STATE:
            self._on_state(v, parse_state(message))
        elif sub is Topic.FACTSHEET:
            self._on_factsheet(v, message)

    @staticmethod
    def _duplicate(v: _Vehicle, sub: Topic, message: dict[str, Any]) -> bool:
        """Seen already (a QoS 1 redelivery, a retained message again), by (headerId,
        timestamp). A ``connection`` message only repeats the one just before it: a vehicle
        whose will was made once (at its first connect) leaves the same will at every break,
        and a will again after an ONLINE is a new break, not a duplicate."""
        header, stamp = int(message["headerId"]), str(message["timestamp"])
        if sub is Topic.CONNECTION:
            again = v.connection == (header, stamp)
            v.connection = (header, stamp)
            return again
        mark = (sub, header, stamp)
        if mark in v.seen:
            return True
        v.seen.append(mark)
        return False

    def _on_connect(self) -> None:
        assert self._link is not None
        if self._link.connects > 1:
            self.stats.reconnects += 1
            log.info("vda5050: reconnected to %s; resending", self.settings.broker.url)
            now = time.monotonic()
            for v in self._vehicles.values():
                v.last_heard = max(v.last_heard, now)  # we were deaf, not they silent
            self._resend(due_only=False)
            # what the twin took but did not acknowledge comes again (its key makes it one)
            self._queue.extendleft(reversed(list(self._inflight.values())))
            self._inflight.clear()
            if self._queue:
                self._arrived.set()

    def _on_connection(self, v: _Vehicle, message: dict[str, Any]) -> None:
        state = message["connectionState"]
        if state == "ONLINE":
            was = v.online
            v.online = True
            v.last_heard = time.monotonic()
            v.lost_at = None
            if v.supported is None:
                self._instant(v, [instant_action("factsheetRequest")])
            if was is not True:
                self._resend(v, due_only=False)
                self._report_robot(v)
            return
        why = "offline" if state == "OFFLINE" else "disconnected (connection broken)"
        if v.online is None or self.settings.offline_grace_s <= 0:
            self._lose(v, why)
        elif v.online and v.lost_at is None:
            v.lost_at, v.lost_why = time.monotonic(), why

    def _lose(self, v: _Vehicle, why: str) -> None:
        v.lost_at = None
        if v.online is False:
            return
        v.online = False
        v.held = None  # if it comes back with the order, ``_clean_up`` cancels it
        log.warning("vda5050: robot %s is %s", v.robot, why)
        team = self._teams.get(v.team) if v.team else None
        if team is not None:
            team.lose(v.robot, f"robot {v.robot} is {why}", time.time())
            self._after(team)
        self._report_robot(v)

    def _on_factsheet(self, v: _Vehicle, message: dict[str, Any]) -> None:
        actions = message.get("protocolFeatures", {}).get("agvActions", [])
        v.supported = frozenset(str(a.get("actionType")) for a in actions)
        log.info("vda5050: %s supports %s", v.robot, ", ".join(sorted(v.supported)))

    def _on_state(self, v: _Vehicle, s: StateView) -> None:
        if v.state is not None and s.at_unix < v.state.at_unix - 1e-3:
            self.stats.duplicates += 1  # older than what we know: arrived late
            return
        v.state = s
        v.last_heard = time.monotonic()
        v.lost_at = None
        if v.online is not True:
            v.online = True
            self._resend(v, due_only=False)
        fatal = frozenset(e.type for e in s.fatal)
        if fatal and not v.fatal:
            self._emit(
                DisruptionNotice,
                key=f"vda:{v.robot}:breakdown:{s.header_id}:{s.at_unix}",
                at_unix=s.at_unix,
                disruption=DisruptionKind.ROBOT_BREAKDOWN,
                robot=v.robot,
                detail="; ".join(f"{e.type}: {e.description}" for e in s.fatal),
            )
        elif v.fatal and not fatal:
            self._emit(
                DisruptionNotice,
                key=f"vda:{v.robot}:repaired:{s.header_id}:{s.at_unix}",
                at_unix=s.at_unix,
                disruption=DisruptionKind.ROBOT_REPAIRED,
                robot=v.robot,
                detail=f"robot {v.robot} has no fatal error any more",
            )
        v.fatal = fatal
        team = self._teams.get(v.team) if v.team else None
        member = team.members.get(v.robot) if team is not None else None
        acked = member.acked if member is not None else 0
        if team is not None:
            team.observe(v.robot, s)
            if fatal:
                team.lose(v.robot, f"robot {v.robot} broke down", s.at_unix)
            self._after(team)
        self._clean_up(v, s)
        self._report_robot(v, at_unix=s.at_unix)
        pending = self._teams.get(v.team) if v.team else None
        if pending is not None:
            self._send_pending(pending)
        if member is not None and member.acked > acked and team is not None:
            self._confirmed(v, team, member, acked)

    def _confirmed(self, v: _Vehicle, team: Team, m: Member, before: int) -> None:
        """Count (and pass on) the updates a state just confirmed."""
        now = time.perf_counter()
        stamped = v.state.at_unix if v.state is not None else 0.0
        for update in range(before + 1, m.acked + 1):
            sent = m.first_sent.get(update)
            if sent is None:
                continue  # tracked after a restart: we did not send it
            self.stats.orders_acked += 1
            if self.on_order_ack is not None:
                ack = OrderAck(v.robot, team.order_of(m), update, sent, now, stamped)
                self.on_order_ack(ack)

    def _clean_up(self, v: _Vehicle, s: StateView) -> None:
        """Cancel an order of ours the vehicle still works on though we gave it up."""
        oid = self._by_vda.get(s.order_id)
        team = self._teams.get(oid) if oid else None
        if team is None or team.ended in (None, "finished") or not s.busy_with_order():
            return
        if v.held is not None and v.held.order_id == s.order_id:
            return  # held for new work (until ``held_until``)
        if time.monotonic() - v.cleanup_at >= self.settings.resend_after_s and v.online:
            self._cancel_on(v)

    def _cancel_on(self, v: _Vehicle) -> None:
        v.cleanup_at = time.monotonic()
        self._instant(v, [instant_action("cancelOrder")])

    def _after(self, team: Team) -> None:
        """Act on what a team's members just reported."""
        for e in team.events():
            self._team_event(team, e)

    def _team_event(self, team: Team, e: TeamEvent) -> None:
        order = team.order
        oid = order.order_id
        if e.kind == "release":
            for m in team.members.values():
                assert m.route is not None  # every member is ready
                self._send_order(self._vehicle(m.robot), m, m.route.release_update)
            return
        if e.kind == "started":
            self._emit(
                TaskStartedReport,
                key=f"vda:{oid}:started",
                at_unix=e.at_unix,
                order_id=oid,
                task=order.task,
                robots=order.robots,
            )
            if order.material:
                self._emit(
                    MaterialReport,
                    key=f"vda:{oid}:carried",
                    at_unix=e.at_unix,
                    material=order.material,
                    status=MaterialStatus.CARRIED,
                    robots=order.robots,
                )
            for rid in order.robots:
                self._report_robot(self._vehicle(rid), at_unix=e.at_unix)
            return
        if e.kind == "progress":
            self._emit(
                TaskProgressReport,
                key=f"vda:{oid}:progress:{round(e.fraction * 1000)}",
                at_unix=e.at_unix,
                order_id=oid,
                task=order.task,
                fraction=e.fraction,
            )
            return
        if e.kind == "finished":
            self._emit(
                TaskFinishedReport,
                key=f"vda:{oid}:finished",
                at_unix=e.at_unix,
                order_id=oid,
                task=order.task,
                robots=order.robots,
            )
            if order.material:
                self._emit(
                    MaterialReport,
                    key=f"vda:{oid}:delivered",
                    at_unix=e.at_unix,
                    material=order.material,
                    status=MaterialStatus.DELIVERED,
                    location=order.destination or f"{order.task} drop-off",
                )
        else:
            log.warning("vda5050: task %s (%s) failed: %s", order.task, oid, e.reason)
            self._emit(
                TaskFailedReport,
                key=f"vda:{oid}:failed",
                at_unix=e.at_unix,
                order_id=oid,
                task=order.task,
                robots=order.robots,
                reason=e.reason,
            )
            if order.material and team.started:
                self._emit(
                    MaterialReport,
                    key=f"vda:{oid}:dropped",
                    at_unix=e.at_unix,
                    material=order.material,
                    status=MaterialStatus.DELIVERED,
                    location=f"dropped during {order.task}",
                )
        for rid in order.robots:
            v = self._vehicle(rid)
            if v.team == oid:
                v.team = None
            if v.state is not None:
                self._clean_up(v, v.state)
            self._report_robot(v, at_unix=e.at_unix)

    # -- time-driven ---------------------------------------------------------------------------

    async def _watchdog(self) -> None:
        """Silence, resends and vehicles never heard of, a few times a second."""
        while True:
            await asyncio.sleep(_WATCH_S)
            try:
                self._watch_once()
            except Exception:
                log.exception("vda5050: watchdog")

    def _watch_once(self) -> None:
        if not self.connected:
            return  # we hear nothing: that says nothing about the vehicles
        now = time.monotonic()
        timeout = self.settings.silence_timeout_s
        for v in self._vehicles.values():
            if v.held is not None and now >= v.held_until:
                v.held = None  # no new work came: withdraw the order after all
                if v.state is not None:
                    self._clean_up(v, v.state)
            if v.lost_at is not None and now - v.lost_at >= self.settings.offline_grace_s:
                self._lose(v, v.lost_why)
            elif v.online and now - v.last_heard > timeout:
                self._lose(v, f"silent for {now - v.last_heard:.0f} s")
            elif v.online is None and now - self._began > timeout:
                v.online = True  # so that _lose reports it
                self._lose(v, "not heard of since the start")
            elif v.report_due and now - v.reported_at >= self.settings.robot_report_interval_s:
                self._report_robot(v)
        self._resend(due_only=True)
