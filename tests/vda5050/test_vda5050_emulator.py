"""The emulated vehicle keeps the protocol's rules (in this process, no broker: its messages
go nowhere, its state is read directly)."""

from __future__ import annotations

import asyncio
import json
import time
from typing import Any

from sitetwin.fleet.adapter import TaskOrder
from sitetwin.fleet.vda5050.actions import task_stops
from sitetwin.fleet.vda5050.broker import BrokerSettings
from sitetwin.fleet.vda5050.clock import SiteClock
from sitetwin.fleet.vda5050.emulator.vehicle import EmulatedVehicle, VehicleConfig
from sitetwin.fleet.vda5050.fleetfile import FleetFile
from sitetwin.fleet.vda5050.messages import Headers, instant_action, instant_actions_body
from sitetwin.fleet.vda5050.orders import StartNode, build_route, order_body
from sitetwin.fleet.vda5050.topics import Topic, VehicleId

ME = VehicleId("sitetwin", "R2-1")
TOPIC = "uagv/v2/sitetwin/R2-1/"


class Bench:
    """One vehicle, a fast clock (1 site hour = 0.36 real seconds) and a master's headers."""

    def __init__(self) -> None:
        self.vehicle = EmulatedVehicle(
            VehicleConfig(robot="R2-1", id=ME, robot_type="R2", noise=0.0),
            BrokerSettings(),
            SiteClock(10_000),
        )
        self.headers = Headers()

    def send(self, topic: Topic, body: dict[str, Any]) -> None:
        message = self.headers.wrap(ME, topic, "2.0.0", body)
        self.vehicle._on_message(TOPIC + str(topic), json.dumps(message).encode())

    def order(self, order_id: str, hours: float, update: int, start: str | None = None) -> None:
        order = TaskOrder(order_id=order_id, task="T6", robots=("R2-1",), duration_hours=hours)
        node = start or self.vehicle.last_node_id
        route = build_route(
            order_id, StartNode(node), task_stops(order, "R2-1", order_id, []), FleetFile()
        )
        self.send(Topic.ORDER, order_body(route, update))

    def state(self) -> dict[str, Any]:
        return self.vehicle.state_body()

    def errors(self) -> list[str]:
        return [e["errorType"] + ": " + e["errorDescription"] for e in self.state()["errors"]]


async def _settle(seconds: float = 0.05) -> None:
    await asyncio.sleep(seconds)


def test_order_rules_of_a_vehicle() -> None:
    async def scenario() -> None:
        b = Bench()
        b.order("A#1", 0.5, 0)
        await _settle()
        s = b.state()
        assert (s["orderId"], s["lastNodeId"], s["lastNodeSequenceId"]) == ("A#1", "wait:T6", 2)
        assert [n["released"] for n in s["nodeStates"]] == [False]  # it waits before the horizon
        assert s["actionStates"] == []
        b.order("A#1", 0.5, 0)  # a resend: ignored
        assert b.errors() == []
        b.order("B#1", 0.5, 0)  # a new order while one is under way
        assert "another order is under way" in b.errors()[-1]
        b.order("A#1", 0.5, 1, start="wait:T6")  # the release, stitched at the staging node
        await _settle()
        s = b.state()
        assert s["orderUpdateId"] == 1
        assert [a["actionStatus"] for a in s["actionStates"]] == ["RUNNING"]
        b.order("A#1", 0.5, 0)  # lower than the current update
        assert "orderUpdateId lower" in b.errors()[-1]
        b.send(Topic.INSTANT_ACTIONS, instant_actions_body([instant_action("startPause")]))
        assert b.state()["paused"] and b.state()["actionStates"][0]["actionStatus"] == "PAUSED"
        await asyncio.sleep(0.3)
        b.send(Topic.INSTANT_ACTIONS, instant_actions_body([instant_action("stopPause")]))
        assert b.state()["actionStates"][0]["actionStatus"] == "RUNNING"
        await asyncio.sleep(0.3)
        s = b.state()
        assert s["actionStates"][0]["actionStatus"] == "FINISHED" and s["lastNodeId"] == "T6"
        b.order("C#1", 0.5, 0, start="somewhere else")
        assert "noRouteError" in b.errors()[-1]
        b.send(Topic.INSTANT_ACTIONS, instant_actions_body([instant_action("cancelOrder")]))
        assert b.errors()[-1].startswith("noOrderToCancel")
        b.send(Topic.INSTANT_ACTIONS, instant_actions_body([instant_action("dance")]))
        assert "not supported" in b.errors()[-1]
        await b.vehicle.stop()

    asyncio.run(scenario())


def test_cancel_breakdown_and_bad_messages() -> None:
    async def scenario() -> None:
        b = Bench()
        b.order("A#1", 2.0, 0)
        await _settle()
        b.order("A#1", 2.0, 1, start="wait:T6")
        await _settle()
        b.send(Topic.INSTANT_ACTIONS, instant_actions_body([instant_action("cancelOrder")]))
        s = b.state()
        assert s["nodeStates"] == [] and s["actionStates"][0]["actionStatus"] == "FAILED"
        b.order("B#1", 2.0, 0)
        await _settle()
        b.order("B#1", 2.0, 1, start="wait:T6")
        await _settle()
        b.vehicle.break_down()
        s = b.state()
        assert s["actionStates"][0]["actionStatus"] == "FAILED"
        assert s["errors"][0]["errorLevel"] == "FATAL"
        b.order("C#1", 0.1, 0)
        assert "fatal error" in b.errors()[-1]
        b.vehicle.repair()
        assert b.errors() == ["orderError: the vehicle has a fatal error"]
        b.vehicle._on_message(TOPIC + "order", b"{")
        assert b.errors()[-1].startswith("validationError: order is not JSON")
        b.send(Topic.ORDER, {"orderId": "D#1"})
        assert "required property" in b.errors()[-1]
        await b.vehicle.stop()

    asyncio.run(scenario())


class _Capture:
    """Stands in for the vehicle's link: keeps what it publishes, with the time."""

    def __init__(self) -> None:
        self.sent: list[tuple[float, str, dict[str, Any]]] = []

    def publish(self, topic: str, payload: bytes, *, retain: bool = False) -> None:
        del retain  # kept or not, the same message
        self.sent.append((time.monotonic(), topic.rsplit("/", 1)[1], json.loads(payload)))

    async def publish_confirmed(self, topic: str, payload: bytes, *, retain: bool = False) -> None:
        self.publish(topic, payload, retain=retain)

    async def close(self) -> None:
        pass

    def states(self) -> list[dict[str, Any]]:
        return [m for _, t, m in self.sent if t == "state"]


def test_a_fleet_reports_periodically_at_phases_of_its_own() -> None:
    async def scenario() -> None:
        links: list[_Capture] = []
        vehicles = []
        for i in range(8):
            v = EmulatedVehicle(
                VehicleConfig(
                    robot=f"R2-{i + 1}",
                    id=VehicleId("sitetwin", f"R2-{i + 1}"),
                    robot_type="R2",
                    state_every_s=0.4,
                ),
                BrokerSettings(),
                SiteClock(10_000),
            )
            links.append(_Capture())
            v._link = links[-1]  # type: ignore[assignment]
            v._ticker = asyncio.get_running_loop().create_task(v._tick())
            vehicles.append(v)
        began = time.monotonic()
        await asyncio.sleep(0.9)
        firsts = [link.sent[0][0] - began for link in links]
        assert all(len(link.states()) >= 2 for link in links)  # every period, each of them
        assert max(firsts) - min(firsts) > 0.1, firsts  # not all in the same instant
        for v in vehicles:
            await v.stop()

    asyncio.run(scenario())
