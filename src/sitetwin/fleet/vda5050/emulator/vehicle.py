"""One emulated VDA 5050 vehicle: takes orders and instant actions, drives, works, reports.

It follows the protocol as a vehicle must: a new order starts where the vehicle is, an update
with the same orderId must continue from the end of the released base (stitching), an update
it has already (same orderId and orderUpdateId) is ignored, a lower one is rejected with an
error; it drives released edges only and stops before the horizon; actions run one after the
other (WAITING → RUNNING → FINISHED) for their ``duration`` parameter in site seconds, stretched
by the seeded noise and by ``slow``. State goes out on every change (the changes of one instant
in one state) and every ``state_every_s`` (each vehicle at a phase of its own); ``connection``
is ONLINE (retained) on connect, OFFLINE on a clean stop, and the broker's last will says
CONNECTIONBROKEN otherwise (a will made afresh for every connect).

Disruptions: ``break_down`` (a FATAL error; running work fails), ``repair``, ``slow`` (a task
takes longer from now on) and ``go_silent`` (drop the connection without a goodbye, or stay
connected but stop talking), as the simulated fleet's scenario offers.

Each vehicle is its own MQTT connection (client id, last will, QoS 1), driven by the asyncio
loop it runs on (``Link(driver="loop")``): a fleet in one process shares one network loop.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import logging
import math
import random
from collections import deque
from dataclasses import dataclass
from typing import Any, Literal

from sitetwin.fleet.vda5050.broker import BrokerSettings
from sitetwin.fleet.vda5050.clock import SiteClock
from sitetwin.fleet.vda5050.emulator.factsheet import INSTANT_ACTIONS, NODE_ACTIONS, factsheet_body
from sitetwin.fleet.vda5050.link import Link, Will
from sitetwin.fleet.vda5050.messages import Headers, encode
from sitetwin.fleet.vda5050.schema import message_errors, prepare
from sitetwin.fleet.vda5050.topics import Topic, VehicleId, topic_name

__all__ = ["EmulatedVehicle", "VehicleConfig"]

log = logging.getLogger(__name__)

_WAITING, _RUNNING, _PAUSED, _FINISHED, _FAILED = (
    "WAITING",
    "RUNNING",
    "PAUSED",
    "FINISHED",
    "FAILED",
)


@dataclass(frozen=True)
class VehicleConfig:
    robot: str
    id: VehicleId
    robot_type: str
    interface: str = "uagv"
    version: str = "2.0.0"
    map_id: str = "site"
    dock: tuple[float, float] = (0.0, 0.0)
    drive_mps: float = 1.0
    """Driving speed in site metres per site second."""
    noise: float = 0.1
    seed: int = 0
    state_every_s: float = 2.0
    """Real seconds between periodic state messages."""
    drain_per_hour: float = 0.12
    charge_per_hour: float = 0.6


class EmulatedVehicle:
    """A VDA 5050 vehicle in this process. See the module docstring."""

    def __init__(self, config: VehicleConfig, broker: BrokerSettings, clock: SiteClock) -> None:
        self.config = config
        self.broker = broker
        self.clock = clock
        c = config
        self._headers = Headers()
        self.order_id = ""
        self.update_id = 0
        self.nodes: list[dict[str, Any]] = []
        self.edges: list[dict[str, Any]] = []
        self.last_node_id = f"dock:{c.robot}"
        self.last_seq = 0
        self.x, self.y, self.theta = c.dock[0], c.dock[1], 0.0
        self.driving = False
        self.paused = False
        self.battery = 100.0
        self._battery_at = clock.now_hours()
        self._active = False
        self.errors: list[dict[str, Any]] = []
        self.actions: dict[str, dict[str, Any]] = {}
        self._instant_states: deque[dict[str, Any]] = deque(maxlen=10)
        self._action_defs: dict[str, dict[str, Any]] = {}
        self.loads: list[dict[str, Any]] = []
        self._slow: dict[str, float] = {}
        self._seen: deque[tuple[str, int, str]] = deque(maxlen=64)
        self._node_done = -1
        self._arrived_actions: list[dict[str, Any]] = []
        self._kick = asyncio.Event()
        self._unpaused = asyncio.Event()
        self._unpaused.set()
        self._changed = asyncio.Event()
        self._began_work = asyncio.Event()
        self._worker: asyncio.Task[None] | None = None
        self._ticker: asyncio.Task[None] | None = None
        self._link: Link | None = None
        self.silent: Literal["drop", "mute"] | None = None
        self.messages_in = 0
        self.rejected_in = 0
        self._state_due = False

    # -- lifecycle -----------------------------------------------------------------------------

    def _topic(self, topic: Topic) -> str:
        c = self.config
        return topic_name(c.interface, c.version, c.id, topic)

    def _will(self) -> bytes:
        """The last will for the next connect, with a header of its own: a will kept from the
        first connect would, after a reconnect, break again as the very message (headerId,
        timestamp) of the first break, which the master drops as a duplicate."""
        will = self._headers.wrap(
            self.config.id,
            Topic.CONNECTION,
            self.config.version,
            {"connectionState": "CONNECTIONBROKEN"},
        )
        return encode(will)

    def _new_link(self) -> Link:
        return Link(
            self.broker,
            on_message=self._on_message,
            on_connect=self._on_connect,
            subscriptions=[self._topic(Topic.ORDER), self._topic(Topic.INSTANT_ACTIONS)],
            will=Will(self._topic(Topic.CONNECTION), self._will),
            client_id=f"{self.config.id.manufacturer}-{self.config.id.serial_number}-{id(self):x}",
            driver="loop",  # every vehicle's connection on this loop, no paho thread each
        )

    def start(self) -> None:
        prepare(self.config.version)
        self._link = self._new_link()
        self._link.start()
        self._ticker = asyncio.get_running_loop().create_task(self._tick())

    async def wait_connected(self, timeout_s: float) -> None:
        assert self._link is not None
        await self._link.wait_connected(timeout_s)

    async def stop(self) -> None:
        """Say OFFLINE and disconnect cleanly."""
        for task in (self._ticker, self._worker):
            if task is not None:
                task.cancel()
                with contextlib.suppress(asyncio.CancelledError):
                    await task
        link, self._link = self._link, None
        if link is None:
            return
        if self.silent != "drop":
            message = self._headers.wrap(
                self.config.id,
                Topic.CONNECTION,
                self.config.version,
                {"connectionState": "OFFLINE"},
            )
            await link.publish_confirmed(
                self._topic(Topic.CONNECTION), encode(message), retain=True
            )
        await link.close()

    def _on_connect(self) -> None:
        if self.silent is not None:
            return
        self._send(Topic.CONNECTION, {"connectionState": "ONLINE"}, retain=True)
        self._send(Topic.FACTSHEET, factsheet_body(self.config.robot_type), retain=True)
        self.publish_state()

    # -- disruptions ---------------------------------------------------------------------------

    def break_down(self, detail: str = "") -> None:
        """A fatal error: running work fails, the order is given up."""
        if any(e["errorLevel"] == "FATAL" for e in self.errors):
            return
        self.errors.append(
            {
                "errorType": "robotBreakdown",
                "errorLevel": "FATAL",
                "errorDescription": detail or f"{self.config.robot} broke down",
                "errorReferences": [],
            }
        )
        if self._base_under_way():
            self._abort("broke down")
        self.publish_state()

    def repair(self) -> None:
        self.errors = [e for e in self.errors if e["errorLevel"] != "FATAL"]
        self.publish_state()

    def slow(self, task: str, factor: float) -> None:
        """From now on ``task``'s remaining work takes ``factor`` times as long."""
        self._slow[task] = self._slow.get(task, 1.0) * factor
        self._changed.set()

    async def working(self) -> None:
        """Return once an action of an order is RUNNING (now, or when the next one starts)."""
        self._began_work.clear()
        if any(a["actionStatus"] == _RUNNING for a in self.actions.values()):
            return
        await self._began_work.wait()

    async def go_silent(self, mode: Literal["drop", "mute"]) -> None:
        """Stop talking: ``drop`` the connection (the broker sends the will) or ``mute``."""
        if self.silent is not None:
            return
        self.silent = mode
        if mode == "drop" and self._link is not None:
            link, self._link = self._link, None
            await link.abort()

    async def come_back(self) -> None:
        """Talk again after ``go_silent`` (reconnecting if the connection was dropped)."""
        mode, self.silent = self.silent, None
        if mode == "drop":
            self._link = self._new_link()
            self._link.start()
        elif mode == "mute":
            self.publish_state()

    # -- output --------------------------------------------------------------------------------

    def _send(self, topic: Topic, body: dict[str, Any], *, retain: bool = False) -> None:
        if self._link is None or self.silent is not None:
            return
        message = self._headers.wrap(self.config.id, topic, self.config.version, body)
        self._link.publish(self._topic(topic), encode(message), retain=retain)

    def _settle(self) -> None:
        now = self.clock.now_hours()
        dt = max(0.0, now - self._battery_at)
        self._battery_at = now
        if self._active and not self.paused:
            self.battery -= self.config.drain_per_hour * 100 * dt
        elif not self._busy():
            self.battery += self.config.charge_per_hour * 100 * dt
        self.battery = min(100.0, max(0.0, self.battery))

    def state_body(self) -> dict[str, Any]:
        self._settle()
        body: dict[str, Any] = {
            "orderId": self.order_id,
            "orderUpdateId": self.update_id,
            "lastNodeId": self.last_node_id,
            "lastNodeSequenceId": self.last_seq,
            "nodeStates": [
                {"nodeId": n["nodeId"], "sequenceId": n["sequenceId"], "released": n["released"]}
                for n in self.nodes
            ],
            "edgeStates": [
                {"edgeId": e["edgeId"], "sequenceId": e["sequenceId"], "released": e["released"]}
                for e in self.edges
            ],
            "driving": self.driving and not self.paused,
            "paused": self.paused,
            "actionStates": [*self.actions.values(), *self._instant_states],
            "batteryState": {
                "batteryCharge": round(self.battery, 2),
                "charging": not self._busy() and self.battery < 100.0,
            },
            "operatingMode": "AUTOMATIC",
            "errors": list(self.errors),
            "safetyState": {"eStop": "NONE", "fieldViolation": False},
            "agvPosition": {
                "x": round(self.x, 3),
                "y": round(self.y, 3),
                "theta": self.theta,
                "mapId": self.config.map_id,
                "positionInitialized": True,
            },
            "loads": list(self.loads),
        }
        return body

    def publish_state(self) -> None:
        """Send the state at the end of this turn of the loop: changes made in one instant
        (an order accepted and the drive begun) go out as one state, with all of them."""
        if self._state_due:
            return
        try:
            loop = asyncio.get_running_loop()
        except RuntimeError:  # no loop (a test calling us directly): at once
            self._send(Topic.STATE, self.state_body())
            return
        self._state_due = True
        loop.call_soon(self._publish_state_now)

    def _publish_state_now(self) -> None:
        self._state_due = False
        self._send(Topic.STATE, self.state_body())

    async def _tick(self) -> None:
        """The periodic state, at a phase of the vehicle's own: a fleet started together would
        otherwise report in step, a hundred states in the same millisecond every period."""
        every = self.config.state_every_s
        phase = random.Random(f"{self.config.seed}:{self.config.robot}:state").random()
        await asyncio.sleep(every * phase)
        while True:
            self.publish_state()
            await asyncio.sleep(every)

    # -- input ---------------------------------------------------------------------------------

    def _on_message(self, topic: str, payload: bytes) -> None:
        self.messages_in += 1
        try:
            self._handle(topic, payload)
        except Exception:  # never let one message stop the vehicle
            log.exception("%s: error handling %s", self.config.robot, topic)

    def _error(self, kind: str, description: str, refs: dict[str, str]) -> None:
        self.rejected_in += 1
        log.warning("%s: %s: %s", self.config.robot, kind, description)
        self.errors.append(
            {
                "errorType": kind,
                "errorLevel": "WARNING",
                "errorDescription": description,
                "errorReferences": [
                    {"referenceKey": k, "referenceValue": v} for k, v in refs.items()
                ],
            }
        )
        self.errors = self.errors[-10:]
        self.publish_state()

    def _handle(self, topic: str, payload: bytes) -> None:
        sub = Topic.ORDER if topic.endswith("/order") else Topic.INSTANT_ACTIONS
        try:
            message = json.loads(payload)
        except (UnicodeDecodeError, json.JSONDecodeError) as e:
            self._error("validationError", f"{sub} is not JSON: {e}", {"topic": str(sub)})
            return
        errors = message_errors(sub, message)
        if errors:
            self._error("validationError", "; ".join(errors), {"topic": str(sub)})
            return
        mark = (str(sub), int(message["headerId"]), str(message["timestamp"]))
        if mark in self._seen:
            return  # a duplicate delivery
        self._seen.append(mark)
        if sub is Topic.ORDER:
            self._on_order(message)
        else:
            for action in message["actions"]:
                self._on_instant(action)

    # -- orders --------------------------------------------------------------------------------

    def _busy(self) -> bool:
        """An order is under way (nodes left, or actions not ended)."""
        return bool(self.nodes) or any(
            a["actionStatus"] not in (_FINISHED, _FAILED) for a in self.actions.values()
        )

    def _base_under_way(self) -> bool:
        return any(n["released"] for n in self.nodes) or any(
            a["actionStatus"] not in (_FINISHED, _FAILED, _WAITING) for a in self.actions.values()
        )

    def _fatal(self) -> bool:
        return any(e["errorLevel"] == "FATAL" for e in self.errors)

    def _base_end(self) -> tuple[str, int]:
        released = [n for n in self.nodes if n["released"]]
        if released:
            return released[-1]["nodeId"], released[-1]["sequenceId"]
        return self.last_node_id, self.last_seq

    def _reject(self, kind: str, why: str, order: dict[str, Any]) -> None:
        self._error(
            kind,
            why,
            {
                "topic": "order",
                "headerId": str(order["headerId"]),
                "orderId": str(order["orderId"]),
                "orderUpdateId": str(order["orderUpdateId"]),
            },
        )

    def _unsupported(self, nodes: list[dict[str, Any]]) -> str | None:
        for n in nodes:
            for a in n["actions"]:
                if a["actionType"] not in NODE_ACTIONS:
                    return str(a["actionType"])
        return None

    def _on_order(self, order: dict[str, Any]) -> None:
        oid, uid = str(order["orderId"]), int(order["orderUpdateId"])
        nodes, edges = list(order["nodes"]), list(order["edges"])
        if not nodes or not nodes[0]["released"]:
            self._reject("validationError", "an order needs a released first node", order)
            return
        if oid == self.order_id:
            if uid < self.update_id:
                self._reject("orderUpdateError", "orderUpdateId lower than the current", order)
            elif uid == self.update_id:
                self.publish_state()  # we have it: a resend
            else:
                self._update(order, nodes, edges)
            return
        if self._fatal():
            self._reject("orderError", "the vehicle has a fatal error", order)
        elif self._busy():
            self._reject("orderError", "another order is under way", order)
        elif not self._at(nodes[0]):
            self._reject("noRouteError", "the first node is not where the vehicle is", order)
        elif (bad := self._unsupported(nodes)) is not None:
            self._reject("orderError", f"action type {bad!r} is not supported", order)
        else:
            self._accept(order, nodes, edges)

    def _at(self, node: dict[str, Any]) -> bool:
        if node["nodeId"] == self.last_node_id:
            return True
        pos = node.get("nodePosition")
        if pos is None:
            return False
        tolerance = max(0.5, float(pos.get("allowedDeviationXY", 0.0)))
        return math.hypot(pos["x"] - self.x, pos["y"] - self.y) <= tolerance

    def _add_actions(self, nodes: list[dict[str, Any]]) -> None:
        for n in nodes:
            if not n["released"]:
                continue
            for a in n["actions"]:
                self._action_defs[a["actionId"]] = a
                state = {
                    "actionId": a["actionId"],
                    "actionType": a["actionType"],
                    "actionStatus": _WAITING,
                }
                if "actionDescription" in a:
                    state["actionDescription"] = a["actionDescription"]
                self.actions[a["actionId"]] = state

    def _accept(
        self, order: dict[str, Any], nodes: list[dict[str, Any]], edges: list[dict[str, Any]]
    ) -> None:
        self.order_id, self.update_id = str(order["orderId"]), int(order["orderUpdateId"])
        self.errors = [e for e in self.errors if e["errorLevel"] == "FATAL"]
        self.actions = {}
        self._action_defs = {}
        self._add_actions(nodes)
        first = nodes[0]
        self.last_node_id, self.last_seq = first["nodeId"], first["sequenceId"]
        self.nodes, self.edges = nodes[1:], edges
        self._arrived_actions = list(first["actions"])
        self._node_done = -1
        self._ensure_worker()
        self._kick.set()
        self.publish_state()

    def _update(
        self, order: dict[str, Any], nodes: list[dict[str, Any]], edges: list[dict[str, Any]]
    ) -> None:
        if (nodes[0]["nodeId"], nodes[0]["sequenceId"]) != self._base_end():
            self._reject(
                "orderUpdateError", "the update does not start at the end of the base", order
            )
            return
        if self._fatal():
            self._reject("orderUpdateError", "the vehicle has a fatal error", order)
            return
        if (bad := self._unsupported(nodes)) is not None:
            self._reject("orderUpdateError", f"action type {bad!r} is not supported", order)
            return
        self.update_id = int(order["orderUpdateId"])
        self.nodes = [n for n in self.nodes if n["released"]] + nodes[1:]
        self.edges = [e for e in self.edges if e["released"]] + edges
        self._add_actions(nodes[1:])
        self._ensure_worker()
        self._kick.set()
        self.publish_state()

    def _abort(self, why: str) -> None:
        """Give the order up: actions not ended fail, nothing is left to traverse."""
        if self._worker is not None:
            self._worker.cancel()
            self._worker = None
        for a in self.actions.values():
            if a["actionStatus"] not in (_FINISHED, _FAILED):
                a["actionStatus"] = _FAILED
                a["resultDescription"] = why
        self.nodes, self.edges = [], []
        self.driving = False
        self._set_active(False)

    # -- instant actions -----------------------------------------------------------------------

    def _on_instant(self, action: dict[str, Any]) -> None:
        kind = str(action["actionType"])
        state = {"actionId": action["actionId"], "actionType": kind, "actionStatus": _FINISHED}
        self._instant_states.append(state)
        if kind not in INSTANT_ACTIONS:
            state["actionStatus"] = _FAILED
            self._error(
                "instantActionError",
                f"instant action {kind!r} is not supported",
                {"actionId": str(action["actionId"])},
            )
            return
        if kind == "cancelOrder":
            if not self._busy():
                state["actionStatus"] = _FAILED
                self._error(
                    "noOrderToCancel", "no order to cancel", {"actionId": str(action["actionId"])}
                )
                return
            self._abort("cancelled")
        elif kind in ("startPause", "stopPause"):
            self._settle()
            self.paused = kind == "startPause"
            for a in self.actions.values():
                if a["actionStatus"] == (_RUNNING if self.paused else _PAUSED):
                    a["actionStatus"] = _PAUSED if self.paused else _RUNNING
            if self.paused:
                self._unpaused.clear()
            else:
                self._unpaused.set()
            self._changed.set()
        elif kind == "factsheetRequest":
            self._send(Topic.FACTSHEET, factsheet_body(self.config.robot_type), retain=True)
        self.publish_state()

    # -- doing the work ------------------------------------------------------------------------

    def _ensure_worker(self) -> None:
        if self._worker is None or self._worker.done():
            self._worker = asyncio.get_running_loop().create_task(self._work())

    def _set_active(self, active: bool) -> None:
        self._settle()
        self._active = active

    async def _elapse(self, site_seconds: float, task: str | None) -> None:
        """Let ``site_seconds`` of work pass (at the task's pace), holding while paused."""
        remaining = site_seconds
        while remaining > 1e-6:
            await self._unpaused.wait()
            factor = self._slow.get(task, 1.0) if task else 1.0
            real = self.clock.real_seconds(remaining * factor)
            loop = asyncio.get_running_loop()
            began = loop.time()
            self._changed.clear()
            try:
                async with asyncio.timeout(real):  # no task per wait, as ``wait_for`` makes
                    await self._changed.wait()
            except TimeoutError:
                return
            remaining -= (loop.time() - began) * self.clock.speed / factor

    def _noise(self, key: str) -> float:
        n = self.config.noise
        return random.Random(f"{self.config.seed}:{key}").uniform(1.0 - n, 1.0 + n)

    async def _work(self) -> None:
        while True:
            if self._node_done < self.last_seq:
                for a in self._arrived_actions:
                    await self._run_action(a)
                self._node_done = self.last_seq
                self._arrived_actions = []
                continue
            edge = next((e for e in self.edges if e["sequenceId"] == self.last_seq + 1), None)
            if edge is None or not edge["released"]:
                self._set_active(False)
                self.publish_state()
                self._kick.clear()
                await self._kick.wait()
                continue
            await self._drive(edge)

    async def _drive(self, edge: dict[str, Any]) -> None:
        end = next(n for n in self.nodes if n["sequenceId"] == edge["sequenceId"] + 1)
        pos = end.get("nodePosition")
        distance = math.hypot(pos["x"] - self.x, pos["y"] - self.y) if pos else 0.0
        self._set_active(True)
        self.driving = True
        self.publish_state()
        await self._elapse(distance / self.config.drive_mps, None)
        if pos:
            self.x, self.y = float(pos["x"]), float(pos["y"])
        self.driving = False
        self.last_node_id, self.last_seq = end["nodeId"], end["sequenceId"]
        self.edges = [e for e in self.edges if e is not edge]
        self.nodes = [n for n in self.nodes if n is not end]
        self._arrived_actions = list(end["actions"])
        self.publish_state()

    async def _run_action(self, action: dict[str, Any]) -> None:
        state = self.actions.get(action["actionId"])
        if state is None or state["actionStatus"] != _WAITING:
            return
        params = {p["key"]: p["value"] for p in action.get("actionParameters", [])}
        duration = params.get("duration", 5.0)
        seconds = float(duration) if isinstance(duration, int | float) else 5.0
        task = str(params["task"]) if "task" in params else None
        self._set_active(True)
        state["actionStatus"] = _RUNNING
        self._began_work.set()
        self.publish_state()
        await self._elapse(seconds * self._noise(action["actionId"]), task)
        state["actionStatus"] = _FINISHED
        state["resultDescription"] = f"{action['actionType']} done"
        if action["actionType"] == "pick":
            load: dict[str, Any] = {"loadId": str(params.get("loadId", "load"))}
            if "loadType" in params:
                load["loadType"] = str(params["loadType"])
            self.loads = [load]
        elif action["actionType"] == "drop":
            self.loads = []
        self.publish_state()
