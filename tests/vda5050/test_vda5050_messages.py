"""The vendored schemas, and every kind of message we build checked against them (2.0 and 2.1)."""

from __future__ import annotations

import asyncio
import copy
import dataclasses
import random
from datetime import UTC, datetime
from importlib import resources
from typing import Any

import pytest

from sitetwin.fleet.adapter import TaskOrder
from sitetwin.fleet.vda5050 import schema
from sitetwin.fleet.vda5050.actions import task_stops
from sitetwin.fleet.vda5050.broker import BrokerSettings
from sitetwin.fleet.vda5050.clock import SiteClock, parse_stamp, utc_stamp
from sitetwin.fleet.vda5050.emulator.factsheet import factsheet_body
from sitetwin.fleet.vda5050.emulator.vehicle import EmulatedVehicle, VehicleConfig
from sitetwin.fleet.vda5050.fleetfile import FleetFile
from sitetwin.fleet.vda5050.messages import (
    ActionView,
    Headers,
    StateView,
    connection_body,
    instant_action,
    instant_actions_body,
    parse_state,
)
from sitetwin.fleet.vda5050.orders import StartNode, build_route, order_body
from sitetwin.fleet.vda5050.schema import MessageError, check_message, message_errors
from sitetwin.fleet.vda5050.topics import Topic, VehicleId

VERSIONS = ["2.0.0", "2.1.0"]
ME = VehicleId("sitetwin", "R2-1")
DELIVERY = TaskOrder(
    order_id="T1#1",
    task="T1",
    robots=("R1-1",),
    duration_hours=0.25,
    material="M-T1",
    destination="work area of T7",
)
WORK = TaskOrder(order_id="T8.2#3", task="T8.2", robots=("R2-1", "R3-1"), duration_hours=1.0)


def _wrap(topic: Topic, version: str, body: dict[str, Any]) -> dict[str, Any]:
    return Headers().wrap(ME, topic, version, body)


def test_the_vendored_schemas_and_their_license() -> None:
    root = resources.files("sitetwin.fleet.vda5050").joinpath("schemas")
    license_text = root.joinpath("LICENSE.txt").read_text(encoding="utf-8")
    assert "Verband der Automobilindustrie" in license_text
    assert "Permission is hereby granted, free of charge" in license_text
    provenance = root.joinpath("PROVENANCE.md").read_text(encoding="utf-8")
    assert "33d7dc2507bc56e9970f45645df0d2240b596e2e" in provenance
    for folder in schema.SCHEMA_VERSIONS.values():
        for topic in Topic:
            assert root.joinpath(folder, f"{topic}.schema").is_file()


@pytest.mark.parametrize("version", VERSIONS)
def test_orders_we_send_are_valid(version: str) -> None:
    fleet = FleetFile()
    for order in (DELIVERY, WORK):
        robot = order.robots[0]
        stops = task_stops(order, robot, order.order_id, [])
        route = build_route(order.order_id, StartNode("dock:R2-1", 0.0, 0.0, "site"), stops, fleet)
        for update in (0, 1):
            check_message(Topic.ORDER, _wrap(Topic.ORDER, version, order_body(route, update)))
    # without a known position the first node has none (VDA 5050 allows it for node 0)
    bare = build_route("X#1", StartNode("somewhere"), task_stops(WORK, "R2-1", "X#1", []), fleet)
    assert "nodePosition" not in bare.nodes[0]
    check_message(Topic.ORDER, _wrap(Topic.ORDER, version, order_body(bare, 0)))


@pytest.mark.parametrize("version", VERSIONS)
def test_instant_actions_connection_state_and_factsheet_are_valid(version: str) -> None:
    for legacy in (False, True):
        body = instant_actions_body([instant_action("cancelOrder")], legacy=legacy)
        check_message(Topic.INSTANT_ACTIONS, _wrap(Topic.INSTANT_ACTIONS, version, body))
    for connection in ("ONLINE", "OFFLINE", "CONNECTIONBROKEN"):
        body = connection_body(connection)
        check_message(Topic.CONNECTION, _wrap(Topic.CONNECTION, version, body))
    check_message(Topic.FACTSHEET, _wrap(Topic.FACTSHEET, version, factsheet_body("R2")))

    async def state() -> dict[str, Any]:
        v = EmulatedVehicle(
            VehicleConfig(robot="R2-1", id=ME, robot_type="R2", version=version),
            BrokerSettings(),
            SiteClock(60),
        )
        return v.state_body()

    message = _wrap(Topic.STATE, version, asyncio.run(state()))
    check_message(Topic.STATE, message)
    view = parse_state(message)
    assert view.battery == 1.0 and view.last_node_id == "dock:R2-1" and not view.busy_with_order()


def test_state_views_are_whole_frozen_dataclasses() -> None:
    """``parse_state`` fills its views without their ``__init__``: every field is there, no
    other, they equal views made the ordinary way and stay read-only."""
    body: dict[str, Any] = {
        "orderId": "o1",
        "orderUpdateId": 2,
        "lastNodeId": "n1",
        "lastNodeSequenceId": 0,
        "nodeStates": [{"nodeId": "n2", "sequenceId": 2, "released": True}],
        "edgeStates": [{"edgeId": "e1", "sequenceId": 1, "released": True}],
        "driving": True,
        "actionStates": [
            {"actionId": "a1", "actionType": "pick", "actionStatus": "RUNNING"},
            {
                "actionId": "a2",
                "actionType": "drop",
                "actionStatus": "FINISHED",
                "resultDescription": "done",
            },
        ],
        "batteryState": {"batteryCharge": 80.0, "charging": False},
        "operatingMode": "AUTOMATIC",
        "errors": [],
        "safetyState": {"eStop": "NONE", "fieldViolation": False},
    }
    message = _wrap(Topic.STATE, "2.0.0", body)
    check_message(Topic.STATE, message)
    view = parse_state(message)
    views: list[StateView | ActionView] = [view, *view.actions.values()]
    for v in views:
        assert set(vars(v)) == {f.name for f in dataclasses.fields(v)}
        assert type(v)(**vars(v)) == v
    assert view.actions["a2"].result == "done" and view.actions["a1"].result == ""
    assert view.working and view.battery == 0.8 and view.x is None
    with pytest.raises(dataclasses.FrozenInstanceError):
        view.driving = False  # type: ignore[misc]


def test_invalid_messages_are_named() -> None:
    good = _wrap(Topic.CONNECTION, "2.0.0", connection_body("ONLINE"))
    assert message_errors(Topic.CONNECTION, good) == []
    assert message_errors(Topic.CONNECTION, [good]) == [
        "a connection message must be a JSON object"
    ]
    assert (
        "not a supported VDA 5050 2.x version"
        in message_errors(Topic.CONNECTION, {**good, "version": "1.1.0"})[0]
    )
    missing = copy.deepcopy(good)
    del missing["serialNumber"]
    assert "'serialNumber' is a required property" in message_errors(Topic.CONNECTION, missing)[0]
    wrong = {**good, "connectionState": "ASLEEP"}
    assert "connectionState" in message_errors(Topic.CONNECTION, wrong)[0]
    late = {**good, "timestamp": "2024-01-01T10:00:00"}
    assert "timestamp" in message_errors(Topic.CONNECTION, late)[0]
    with pytest.raises(MessageError, match="invalid connection message"):
        check_message(Topic.CONNECTION, wrong)


def test_headers_count_per_vehicle_and_topic() -> None:
    h = Headers()
    other = VehicleId("sitetwin", "R2-2")
    ids = [
        h.wrap(ME, Topic.ORDER, "2.0.0", {})["headerId"],
        h.wrap(ME, Topic.ORDER, "2.0.0", {})["headerId"],
        h.wrap(ME, Topic.INSTANT_ACTIONS, "2.0.0", {})["headerId"],
        h.wrap(other, Topic.ORDER, "2.0.0", {})["headerId"],
    ]
    assert ids == [0, 1, 0, 0]


def test_stamps_read_as_datetime_writes_them() -> None:
    """``utc_stamp`` formats each second once; the milliseconds round as ``datetime`` does."""
    rng = random.Random(5050)
    times = [rng.uniform(0, 2e9) for _ in range(5000)]
    times += [1.7e9 + k * 0.0007 for k in range(5000)]  # many stamps within a second
    times += [1_765_000_000 + ms / 1000 - 5e-7 for ms in range(0, 3000, 7)]  # at the roundings
    for t in times:
        d = datetime.fromtimestamp(t, tz=UTC)
        assert utc_stamp(t) == d.strftime("%Y-%m-%dT%H:%M:%S.") + f"{d.microsecond // 1000:03d}Z"
        assert abs(parse_stamp(utc_stamp(t)) - t) < 1e-3
