"""Fleet file, task → action mapping, orders and the team tracker: pure logic, no broker."""

from __future__ import annotations

import asyncio
from pathlib import Path
from typing import Any

import pytest

from sitetwin.domain import load_project, paper_case_study
from sitetwin.domain.models import Project
from sitetwin.errors import FileFormatError, InvalidValueError
from sitetwin.fleet.adapter import RobotAdapter, TaskOrder
from sitetwin.fleet.vda5050 import VdaSettings, make_adapter
from sitetwin.fleet.vda5050.actions import WORK_ACTION, base_task, choose_rule, task_stops
from sitetwin.fleet.vda5050.adapter import VdaAdapter
from sitetwin.fleet.vda5050.broker import BrokerSettings
from sitetwin.fleet.vda5050.clock import SiteClock
from sitetwin.fleet.vda5050.emulator.run import EmulatorOptions, make_vehicles
from sitetwin.fleet.vda5050.fleetfile import PAPER_FLEET, FleetFile, load_fleet_file
from sitetwin.fleet.vda5050.messages import ActionView, ErrorView, Headers, StateView
from sitetwin.fleet.vda5050.orders import StartNode, build_route, order_body
from sitetwin.fleet.vda5050.schema import check_message
from sitetwin.fleet.vda5050.team import Team
from sitetwin.fleet.vda5050.topics import Topic, VehicleId, parse_topic, topic_name

FLEET = """
interface_name: site7
manufacturer: acme
locations: {storage: [1, 2]}
types:
  R1:
    manufacturer: vda5050-lib
    count: 2
    serial_numbers: [AGV-001]
    emulated: false
    legacy_instant_actions: true
    actions:
      - when: T8
        do: [{type: weld, parameters: {seam: "{task}/{robot}", seconds: "{duration_s}"}}]
  R2: {count: 1, protocol_version: 2.1.0}
"""

DELIVERY = TaskOrder(
    order_id="T1#1", task="T1", robots=("R1-1",), duration_hours=0.25, material="M-T1"
)


def _fleet(tmp_path: Path, text: str = FLEET) -> FleetFile:
    path = tmp_path / "fleet.yaml"
    path.write_text(text, encoding="utf-8")
    return load_fleet_file(path)


def test_the_paper_fleet_file_covers_the_case_study() -> None:
    fleet = load_fleet_file(PAPER_FLEET)
    project = paper_case_study()
    assert [v.robot for v in fleet.vehicles()] == [r.id for r in project.robots]
    assert all(v.emulated for v in fleet.vehicles())


def test_fleet_file_maps_robots_to_vehicles(tmp_path: Path) -> None:
    fleet = _fleet(tmp_path)
    assert fleet.vehicle_id("R1-1") == VehicleId("vda5050-lib", "AGV-001")
    assert fleet.vehicle_id("R1-2") == VehicleId("vda5050-lib", "R1-2")
    assert fleet.vehicle_id("R2-1") == VehicleId("acme", "R2-1")
    assert fleet.vehicle_id("R7-3") == VehicleId("acme", "R7-3")  # a type it does not list
    assert fleet.version_for("R2-1") == "2.1.0" and fleet.version_for("R1-1") == "2.0.0"
    assert [(v.robot, v.emulated) for v in fleet.vehicles()] == [
        ("R1-1", False),
        ("R1-2", False),
        ("R2-1", True),
    ]
    project = paper_case_study()
    assert len(fleet.vehicles(project)) == len(project.robots)
    assert fleet.position("storage") == (1, 2)
    name = topic_name("site7", "2.0.0", VehicleId("acme", "R2-1"), Topic.STATE)
    assert name == "site7/v2/acme/R2-1/state"
    assert parse_topic(name, "site7", "2.1.0") == (VehicleId("acme", "R2-1"), "state")
    assert parse_topic("site7/v1/acme/R2-1/state", "site7", "2.0.0") is None


@pytest.mark.parametrize(
    ("text", "where"),
    [
        ("types: {R1: {serial_numbers: [a/b]}}", "types.R1.serial_numbers"),
        ("types: {R1: {actions: [{do: [{type: x, parameters: {p: '{nope}'}}]}]}}", "nope"),
        ("protocol_version: 3.0.0", "protocol_version"),
        ("types: {R1: {count: 1, serial_numbers: [a, b]}}", "more serial numbers"),
        (
            "types: {R1: {count: 1, serial_numbers: [X]}, R2: {count: 1, serial_numbers: [X]}}",
            "both vehicle",
        ),
        ("interface_name: a+b", "interface_name"),
        ("types: {R1: {colour: red}}", "types.R1.colour"),
    ],
)
def test_fleet_file_errors_name_the_field(tmp_path: Path, text: str, where: str) -> None:
    with pytest.raises(FileFormatError) as e:
        _fleet(tmp_path, text)
    assert where in str(e.value)
    assert "fleet.yaml" in str(e.value)


PROJECT = """\
robot_types:
  R1:
    capabilities: {cargo: 1}
    vda5050: {manufacturer: acme, serial_numbers: [AGV-7, AGV-8]}
  R2:
    capabilities: {grip: 1}
    vda5050: {serial_numbers: [ARM-1]}
tasks:
  T1: {duration_hours: 1, requires: {cargo: 1}}
fleet: {R1: 2, R2: 1}
"""


def _project(tmp: Path, text: str = PROJECT) -> Project:
    (tmp / "project.yaml").write_text(text, encoding="utf-8")
    return load_project(tmp / "project.yaml")


def test_the_project_file_may_map_robot_types_to_vehicles_and_the_fleet_file_wins(
    tmp_path: Path,
) -> None:
    project = _project(tmp_path)
    alone = FleetFile(manufacturer="site").for_project(project)
    assert [v.id for v in alone.vehicles(project)] == [
        VehicleId("acme", "AGV-7"),
        VehicleId("acme", "AGV-8"),
        VehicleId("site", "ARM-1"),
    ]
    fleet = FleetFile.model_validate(
        {"types": {"R1": {"serial_numbers": ["X-1"]}, "R2": {"manufacturer": "arms"}}}
    )
    both = fleet.for_project(project)
    assert [both.vehicle_id(r) for r in ("R1-1", "R1-2", "R2-1")] == [
        VehicleId("acme", "X-1"),  # the fleet file's serials, the project's manufacturer
        VehicleId("acme", "R1-2"),
        VehicleId("arms", "ARM-1"),
    ]
    assert FleetFile().for_project(None) == FleetFile()
    adapter = make_adapter(VdaSettings(fleet=fleet), project=project)
    assert adapter.fleet.vehicle_id("R2-1") == VehicleId("arms", "ARM-1")
    emulated = make_vehicles(
        EmulatorOptions(broker=BrokerSettings(), fleet=fleet, project=project), SiteClock(1.0)
    )
    assert [(v.config.robot, v.config.id) for v in emulated] == [
        (r, both.vehicle_id(r)) for r in ("R1-1", "R1-2", "R2-1")
    ]
    clash = FleetFile.model_validate({"types": {"R2": {"serial_numbers": ["AGV-7"]}}})
    with pytest.raises(
        InvalidValueError, match="together: robots R2-1 and R1-1 are both vehicle sitetwin/AGV-7"
    ):
        clash.for_project(_project(tmp_path, PROJECT.replace("manufacturer: acme, ", "")))


@pytest.mark.parametrize(
    ("entry", "line", "words"),
    [
        ("{serial_numbers: [a/b]}", 4, "'a/b' may only use"),
        ("{manufacturer: 'a b'}", 4, "manufacturer 'a b' may only use"),
        ("{serial_numbers: [A, A]}", 4, "serial numbers repeat"),
        ("{serial: [A]}", 4, "unknown field"),
    ],
)
def test_bad_vehicle_identities_in_a_project_file_name_file_and_line(
    tmp_path: Path, entry: str, line: int, words: str
) -> None:
    text = PROJECT.replace("{manufacturer: acme, serial_numbers: [AGV-7, AGV-8]}", entry)
    with pytest.raises(FileFormatError) as e:
        _project(tmp_path, text)
    assert f"project.yaml:{line}:" in str(e.value) and words in str(e.value)
    assert "robot_types.R1.vda5050" in str(e.value)


def test_actions_follow_the_rules_and_the_vehicles_factsheet(tmp_path: Path) -> None:
    fleet = _fleet(tmp_path)
    rules = fleet.type_spec("R1").actions
    work = TaskOrder(order_id="T8.2#1", task="T8.2", robots=("R1-1",), duration_hours=1.0)
    assert base_task("T8.2") == "T8" and base_task("T8") == "T8"
    assert [a.type for a in choose_rule(work, rules).do] == ["weld"]
    virtual = {"noop", "pick", "drop", "cancelOrder"}
    assert [a.type for a in choose_rule(work, rules, virtual).do] == ["noop"]
    assert [a.type for a in choose_rule(work, []).do] == [WORK_ACTION]
    assert [a.type for a in choose_rule(DELIVERY, rules, virtual).do] == ["pick", "drop"]

    (stop,) = task_stops(work, "R1-1", "ns:T8.2#1", rules)
    assert stop.place == "T8.2"
    (weld,) = stop.actions
    params = {p["key"]: p["value"] for p in weld["actionParameters"]}
    assert params == {"seam": "T8.2/R1-1", "seconds": 3600.0}
    assert weld["actionId"] == "ns:T8.2#1:0:weld"

    pickup, drop = task_stops(DELIVERY, "R1-1", "T1#1", rules, virtual)
    assert (pickup.place, drop.place) == ("storage", "T1 drop-off")
    durations = [
        next(p["value"] for p in s.actions[0]["actionParameters"] if p["key"] == "duration")
        for s in (pickup, drop)
    ]
    assert durations == [450.0, 450.0]  # an equal split of the 0.25 h


def test_route_gathers_at_a_staging_node_and_releases_the_work() -> None:
    fleet = FleetFile(locations={"T1 drop-off": (30.0, 4.0)})
    stops = task_stops(DELIVERY, "R1-1", "T1#1", [])
    route = build_route("T1#1", StartNode("dock:R1-1", 0.0, 0.0, "site"), stops, fleet)
    gather, release = order_body(route, 0), order_body(route, 1)
    assert [(n["nodeId"], n["sequenceId"], n["released"]) for n in gather["nodes"]] == [
        ("dock:R1-1", 0, True),
        ("wait:storage", 2, True),
        ("storage", 4, False),
        ("T1 drop-off", 6, False),
    ]
    assert [(e["sequenceId"], e["released"]) for e in gather["edges"]] == [
        (1, True),
        (3, False),
        (5, False),
    ]
    assert [(n["nodeId"], n["sequenceId"], n["released"]) for n in release["nodes"]] == [
        ("wait:storage", 2, True),
        ("storage", 4, True),
        ("T1 drop-off", 6, True),
    ]
    assert release["orderUpdateId"] == 1 and all(e["released"] for e in release["edges"])
    assert route.nodes[1]["nodePosition"]["x"] == route.nodes[2]["nodePosition"]["x"]
    assert route.work_actions == ("T1#1:0:pick", "T1#1:1:drop")


@pytest.mark.parametrize("version", ["2.0.0", "2.1.0"])
def test_every_shape_of_order_we_send_is_valid_against_the_schema(version: str) -> None:
    """The adapter sends orders without checking each against the schema (a burst of them
    costs more to check than to send): so every shape ``orders`` builds is checked here —
    delivery and work, from a known position or only a node, with the fleet file's own
    actions and parameters, gather and release, and a held order continued."""
    fleet = FleetFile.model_validate(
        {
            "locations": {"T1 drop-off": [30.0, 4.0]},
            "types": {
                "R1": {
                    "actions": [
                        {
                            "when": "T8",
                            "do": [
                                {
                                    "type": "weld",
                                    "blocking": "SOFT",
                                    "share": 0.5,
                                    "description": "weld {task}",
                                    "parameters": {"seam": "{task}/{robot}", "s": "{duration_s}"},
                                },
                                {"type": "inspect", "at": "destination", "parameters": {"n": 3}},
                            ],
                        }
                    ]
                }
            },
        }
    )
    weld = TaskOrder(order_id="T8#1", task="T8", robots=("R1-1", "R1-2"), duration_hours=0.5)
    work = TaskOrder(order_id="T6#1", task="T6", robots=("R2-1",), duration_hours=0.1)
    rules = fleet.type_spec("R1").actions
    routes = [
        build_route(
            "T1#1",
            StartNode("dock:R1-1", 0.0, 0.0, "site"),
            task_stops(DELIVERY, "R1-1", "T1#1", []),
            fleet,
        ),
        build_route("T8#1", StartNode("dock:R1-2"), task_stops(weld, "R1-2", "T8#1", rules), fleet),
    ]
    first = build_route(
        "T6#1", StartNode("n7", 1.5, -2.25), task_stops(work, "R2-1", "T6#1", []), fleet
    )
    routes += [
        first,
        build_route(
            "T9#1", StartNode("x"), task_stops(work, "R2-1", "T9#1", []), fleet, held=first.held()
        ),
    ]
    headers = Headers()
    for route in routes:
        for update in (route.first_update, route.release_update):
            body = order_body(route, update)
            check_message(
                Topic.ORDER, headers.wrap(VehicleId("m", "s"), Topic.ORDER, version, body)
            )


def test_new_work_continues_a_held_order_as_its_next_update() -> None:
    """VDA 5050 2.x: an update keeps the orderId, raises orderUpdateId by one and starts at
    the last released node (its id and sequenceId); the new work is the new horizon."""
    fleet = FleetFile()
    order = TaskOrder(order_id="T9#1", task="T9", robots=("R2-1",), duration_hours=0.5)
    t8 = order.model_copy(update={"order_id": "T8#1", "task": "T8"})
    first = build_route("T8#1", StartNode("dock"), task_stops(t8, "R2-1", "T8#1", []), fleet)
    held = first.held()
    assert (held.order_id, held.update, held.node["nodeId"]) == ("T8#1", 0, "wait:T8")
    moved = build_route(
        "T9#1", StartNode("x"), task_stops(order, "R2-1", "T9#1", []), fleet, held=held
    )
    gather, release = order_body(moved, 1), order_body(moved, 2)
    assert (gather["orderId"], moved.first_update, moved.release_update) == ("T8#1", 1, 2)
    assert [(n["nodeId"], n["sequenceId"], n["released"]) for n in gather["nodes"]] == [
        ("wait:T8", 2, True),
        ("wait:T9", 4, True),
        ("T9", 6, False),
    ]
    assert [(e["edgeId"], e["sequenceId"], e["released"]) for e in gather["edges"]] == [
        ("wait:T8->wait:T9", 3, True),
        ("wait:T9->T9", 5, False),
    ]
    assert [(n["nodeId"], n["sequenceId"]) for n in release["nodes"]] == [("wait:T9", 4), ("T9", 6)]
    assert [e["sequenceId"] for e in release["edges"]] == [5]
    assert moved.work_actions == ("T9#1:0:sitetwinTask",)  # ids of the new task's order
    again = TaskOrder(order_id="T9#2", task="T9", robots=("R2-1",), duration_hours=0.5)
    same = build_route(
        "T9#2", StartNode("x"), task_stops(again, "R2-1", "T9#2", []), fleet, held=moved.held()
    )
    assert same.first_update == 2 and same.staging_seq == 4  # the same place: no new node
    body = order_body(same, 2)
    assert [(n["nodeId"], n["sequenceId"]) for n in body["nodes"]] == [("wait:T9", 4), ("T9", 6)]
    for update, b in [(1, gather), (2, release), (2, body), (3, order_body(same, 3))]:
        check_message(Topic.ORDER, Headers().wrap(VehicleId("m", "s"), Topic.ORDER, "2.0.0", b))
        assert b["orderUpdateId"] == update
    with pytest.raises(ValueError, match="no order update 0"):
        order_body(same, 0)


def _view(**changes: Any) -> StateView:
    fields: dict[str, Any] = {
        "header_id": 1,
        "at_unix": 100.0,
        "order_id": "T8#1",
        "order_update_id": 0,
        "last_node_id": "wait:T8",
        "last_node_seq": 2,
        "driving": False,
        "paused": False,
        "battery": 1.0,
        "charging": False,
        "x": 0.0,
        "y": 0.0,
        "map_id": "site",
        "nodes": (("T8", 4, False),),
        "actions": {},
        "errors": (),
        "loads": 0,
    }
    fields.update(changes)
    return StateView(**fields)


def _team() -> Team:
    order = TaskOrder(order_id="T8#1", task="T8", robots=("R2-1", "R3-1"), duration_hours=1.0)
    team = Team(order, "T8#1")
    fleet = FleetFile()
    for rid in order.robots:
        stops = task_stops(order, rid, "T8#1", [])
        team.members[rid].route = build_route("T8#1", StartNode("dock"), stops, fleet)
        team.members[rid].sent = 0
    return team


def _actions(status: str) -> dict[str, ActionView]:
    return {"T8#1:0:sitetwinTask": ActionView("T8#1:0:sitetwinTask", "sitetwinTask", status)}


def test_team_releases_only_when_all_wait_and_starts_when_all_run() -> None:
    team = _team()
    team.observe("R2-1", _view())
    assert team.events() == []  # R3-1 is not there yet
    team.observe("R3-1", _view(last_node_id="dock", last_node_seq=0, nodes=(("wait:T8", 2, True),)))
    assert team.events() == []
    team.observe("R3-1", _view(at_unix=101.0))
    assert [e.kind for e in team.events()] == ["release"]
    team.observe(
        "R2-1", _view(order_update_id=1, at_unix=102.0, actions=_actions("RUNNING"), nodes=())
    )
    assert team.events() == []
    team.observe("R3-1", _view(order_update_id=1, at_unix=102.5, actions=_actions("WAITING")))
    assert team.events() == []
    team.observe(
        "R3-1", _view(order_update_id=1, at_unix=103.0, actions=_actions("RUNNING"), nodes=())
    )
    (started,) = team.events()
    assert (started.kind, started.at_unix) == ("started", 103.0)
    team.observe(
        "R2-1", _view(order_update_id=1, at_unix=110.0, actions=_actions("FINISHED"), nodes=())
    )
    (progress,) = team.events()
    assert (progress.kind, progress.fraction) == ("progress", 0.5)
    team.observe(
        "R3-1", _view(order_update_id=1, at_unix=111.0, actions=_actions("FINISHED"), nodes=())
    )
    (finished,) = team.events()
    assert (finished.kind, finished.at_unix) == ("finished", 111.0)
    team.observe("R3-1", _view(order_update_id=1, at_unix=112.0, actions=_actions("FAILED")))
    assert team.events() == []  # over


def test_team_fails_on_a_failed_action_a_rejection_or_a_lost_member() -> None:
    team = _team()
    refs = (("topic", "order"), ("orderId", "T8#1"), ("orderUpdateId", "0"))
    team.observe(
        "R3-1", _view(order_id="", errors=(ErrorView("orderError", "WARNING", "no", refs),))
    )
    (failed,) = team.events()
    assert failed.kind == "failed" and "R3-1 rejected the order: no" in failed.reason

    team = _team()
    team.lose("R2-1", "robot R2-1 is offline", 50.0)
    assert team.events() == []  # not started: the twin replans and withdraws the order
    team.started = team.released = True
    team.lose("R2-1", "robot R2-1 is offline", 60.0)
    (failed,) = team.events()
    assert failed.reason == "robot R2-1 is offline" and failed.at_unix == 60.0

    team = _team()
    team.released = True
    team.observe("R2-1", _view(order_update_id=1, actions=_actions("FAILED")))
    assert team.events()[0].kind == "failed"


def test_make_adapter_gives_a_robot_adapter() -> None:
    settings = VdaSettings(broker=BrokerSettings.from_url("mqtt://u:p@broker.example:1884"))
    adapter = make_adapter(settings, project=paper_case_study())
    assert isinstance(adapter, RobotAdapter)
    assert settings.broker.port == 1884 and settings.broker.username == "u"
    assert (
        settings.broker.password is not None and settings.broker.password.get_secret_value() == "p"
    )
    assert adapter.now_hours() < 0.01
    secure = BrokerSettings.from_url("mqtts://broker.example")
    assert (
        secure.port == 8883
        and secure.tls is not None
        and secure.url == "mqtts://broker.example:8883"
    )
    env = BrokerSettings.from_env(
        {
            "SITETWIN_MQTT_URL": "mqtt://h:1",
            "SITETWIN_MQTT_PASSWORD": "s",
            "SITETWIN_MQTT_USERNAME": "x",
        }
    )
    assert (env.host, env.port, env.username) == ("h", 1, "x")


class _QuietLink:
    """Stands in for the adapter's link: ``waiting`` says whether states wait to be handed
    over; nothing goes anywhere."""

    connected = True
    connects = 1

    def __init__(self, waiting: bool) -> None:
        self.waiting = waiting

    def publish(self, topic: str, payload: bytes, *, retain: bool = False) -> None:
        del topic, payload, retain

    async def close(self) -> None:
        pass


@pytest.mark.parametrize("waiting", [False, True])
def test_a_burst_of_dispatches_lets_waiting_states_in_between(waiting: bool) -> None:
    """With states read and waiting for the loop, each dispatch gives the loop a turn, so the
    vehicles' answers to the first orders of a burst are handled before the last are built;
    with none waiting, a burst goes out without a pause."""

    async def main() -> list[int]:
        adapter = make_adapter(VdaSettings(), project=paper_case_study())
        assert isinstance(adapter, VdaAdapter)
        adapter._link = _QuietLink(waiting)  # type: ignore[assignment]
        turns = 0

        async def other() -> None:
            nonlocal turns
            while True:
                turns += 1
                await asyncio.sleep(0)

        task = asyncio.get_running_loop().create_task(other())
        await asyncio.sleep(0)
        seen = []
        for i in range(5):
            await adapter.dispatch(
                TaskOrder(
                    order_id=f"T{i}#1", task=f"T{i + 1}", robots=("R1-1",), duration_hours=0.1
                )
            )
            seen.append(turns)
        task.cancel()
        await adapter.close()
        return seen

    seen = asyncio.run(main())
    if waiting:
        assert seen == sorted(set(seen)) and len(set(seen)) == 5  # a turn after each
    else:
        assert len(set(seen)) == 1  # no turn in between


def test_a_tracked_team_finds_its_work_in_an_order_it_continued() -> None:
    """After a restart the twin's running T9#2 may be the update of a held order T1#1: the
    team knows it by its actions' ids."""
    order = TaskOrder(order_id="T9#2", task="T9", robots=("R2-1",), duration_hours=1.0)
    team = Team.tracked(order, "T9#2")
    team.started = True
    work = {"T9#2:0:sitetwinTask": ActionView("T9#2:0:sitetwinTask", "sitetwinTask", "RUNNING")}
    old = {"T1#1:0:sitetwinTask": ActionView("T1#1:0:sitetwinTask", "sitetwinTask", "FINISHED")}
    team.observe("R2-1", _view(order_id="T7#1", order_update_id=3, actions=old, nodes=()))
    assert team.events() == []  # not ours: nothing of T9#2 in it
    team.observe("R2-1", _view(order_id="T1#1", order_update_id=3, actions={**old, **work}))
    assert team.events() == []
    done = {k: ActionView(k, "sitetwinTask", "FINISHED") for k in work}
    team.observe("R2-1", _view(order_id="T1#1", order_update_id=3, actions=done, nodes=()))
    assert [e.kind for e in team.events()] == ["finished"]
