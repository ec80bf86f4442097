"""The adapter against a real mosquitto and our emulator in a separate process.

Every test watches the bus with an ``Observer`` and ends by asserting that every message on it
(ours, the emulator's) matched the VDA 5050 schema of its version.
"""

from __future__ import annotations

import asyncio
import signal
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from sitetwin.fleet.adapter import (
    MaterialReport,
    MaterialStatus,
    RobotReport,
    RobotStateReport,
    RobotStatus,
    TaskFailedReport,
    TaskFinishedReport,
    TaskOrder,
    TaskStartedReport,
)
from sitetwin.fleet.vda5050.adapter import VdaAdapter
from sitetwin.fleet.vda5050.broker import TlsSettings
from sitetwin.fleet.vda5050.fleetfile import FleetFile
from sitetwin.fleet.vda5050.link import BrokerError
from sitetwin.fleet.vda5050.settings import VdaSettings
from sitetwin.fleet.vda5050.topics import Topic, VehicleId
from vda5050.bus import (
    Broker,
    FakeVehicle,
    Observer,
    Proc,
    collect,
    new_interface,
    quiet,
    run,
    settings_for,
    settle,
    start_emulator,
    write_fleet,
)

SPEED = 360.0
"""Site hours per real hour in these tests: 0.1 site hour is one real second."""


class Rig:
    """A fleet file, an emulator process running it, an observer and adapter settings."""

    def __init__(self, broker: Broker, tmp: Path, types: dict[str, object], **fleet: object):
        self.broker = broker
        self.interface = new_interface()
        self.path = tmp / "fleet.yaml"
        self.fleet: FleetFile = write_fleet(self.path, self.interface, types, **fleet)
        self.epoch = time.time()
        self.observer = Observer(broker, self.interface)
        self.observer.start()
        self.procs: list[Proc] = []

    def emulator(self, robots: list[str] | None = None, scenario: str | None = None) -> Proc:
        path = None
        if scenario is not None:
            path = self.path.with_name(f"scenario-{len(self.procs)}.yaml")
            path.write_text(scenario, encoding="utf-8")
        proc = start_emulator(
            self.broker, self.path, speed=SPEED, epoch=self.epoch, robots=robots, scenario=path
        )
        self.procs.append(proc)
        return proc

    def settings(self, **options: object) -> VdaSettings:
        return settings_for(self.broker, self.fleet, speed=SPEED, epoch=self.epoch, **options)

    def close(self) -> None:
        for p in self.procs:
            p.stop()
        self.observer.stop()

    def assert_valid_bus(self) -> None:
        assert self.observer.messages, "nothing seen on the bus"
        assert self.observer.invalid == []


@pytest.fixture
def rig(bus: Broker, tmp_path: Path) -> Iterator[Rig]:
    r = Rig(bus, tmp_path, {"R2": {"count": 2}, "R3": {"count": 1}}, locations={"T8": [12, 0]})
    try:
        yield r
    finally:
        r.close()


Check = Callable[[RobotReport], bool]


def _online(robots: set[str]) -> Check:
    """True once each of ``robots`` has reported a status other than offline."""
    seen: set[str] = set()

    def check(r: RobotReport) -> bool:
        if isinstance(r, RobotStateReport) and r.status is not RobotStatus.OFFLINE:
            seen.add(r.robot)
        return robots <= seen

    return check


def _kind(kind: str, task: str | None = None) -> Check:
    return lambda r: r.kind == kind and (task is None or getattr(r, "task", None) == task)


def _status(robot: str, *, offline: bool) -> Check:
    def check(r: RobotReport) -> bool:
        return (
            isinstance(r, RobotStateReport)
            and r.robot == robot
            and (r.status is RobotStatus.OFFLINE) == offline
        )

    return check


def _material(material: str, status: MaterialStatus) -> Check:
    return lambda r: isinstance(r, MaterialReport) and r.material == material and r.status is status


def _battery(level: float) -> Check:
    return lambda r: isinstance(r, RobotStateReport) and abs(r.battery - level) < 1e-9


def _first_running(observer: Observer, serial: str, action_prefix: str) -> float:
    """Real time (from the vehicle's stamps) its first work action of an order was RUNNING."""
    from sitetwin.fleet.vda5050.clock import parse_stamp

    for m in observer.of(Topic.STATE, serial):
        for a in m["actionStates"]:
            if a["actionId"].startswith(action_prefix) and a["actionStatus"] == "RUNNING":
                return parse_stamp(m["timestamp"])
    raise AssertionError(f"{serial} never ran {action_prefix}")


def test_team_starts_together_when_the_last_member_arrives(rig: Rig) -> None:
    """R3-1 is paused, so R2-1 reaches the staging node alone and waits; nothing of the task
    starts until R3-1 is resumed and arrives too; then both work actions run together."""
    rig.emulator()

    async def scenario() -> tuple[list[RobotReport], float]:
        adapter = VdaAdapter(rig.settings())
        got: list[RobotReport] = []
        try:
            await adapter.connect()
            await collect(adapter, _online({"R2-1", "R2-2", "R3-1"}), 10, got)
            await adapter.pause("R3-1")
            order = TaskOrder(
                order_id="T8#1", task="T8", robots=("R2-1", "R3-1"), duration_hours=0.2
            )
            await adapter.dispatch(order)
            await quiet(adapter, 1.5, got)
            r2 = adapter.vehicle_state("R2-1")
            r3 = adapter.vehicle_state("R3-1")
            assert r2 is not None and r2.last_node_id == "wait:T8"
            assert r3 is not None and r3.paused and r3.last_node_id != "wait:T8"
            assert not any(r.kind == "task_started" for r in got)
            resumed = time.time()
            await adapter.resume("R3-1")
            await collect(adapter, _kind("task_started"), 10, got)
            await collect(adapter, _kind("task_finished"), 10, got)
            assert adapter.stats.rejected == 0
            return got, resumed
        finally:
            await adapter.close()

    got, resumed = run(scenario())
    r2 = _first_running(rig.observer, "R2-1", "T8#1:")
    r3 = _first_running(rig.observer, "R3-1", "T8#1:")
    assert r2 > resumed and r3 > resumed
    assert abs(r2 - r3) < 0.25, "team members started apart"
    started = next(r for r in got if isinstance(r, TaskStartedReport))
    assert started.robots == ("R2-1", "R3-1")
    orders = rig.observer.of(Topic.ORDER)
    assert sorted((o["serialNumber"], o["orderUpdateId"]) for o in orders) == [
        ("R2-1", 0),
        ("R2-1", 1),
        ("R3-1", 0),
        ("R3-1", 1),
    ]
    release = next(o for o in orders if o["orderUpdateId"] == 1)
    assert all(n["released"] for n in release["nodes"])
    gather = next(o for o in orders if o["orderUpdateId"] == 0)
    assert [n["released"] for n in gather["nodes"]] == [True, True, False]
    rig.assert_valid_bus()


def test_cancel_withdraws_the_order_and_the_vehicle_takes_the_next(rig: Rig) -> None:
    rig.emulator(robots=["R2-2"])

    async def scenario() -> list[RobotReport]:
        adapter = VdaAdapter(rig.settings())
        got: list[RobotReport] = []
        try:
            await collect(adapter, _online({"R2-2"}), 10, got)
            long = TaskOrder(order_id="T10#1", task="T10", robots=("R2-2",), duration_hours=2.0)
            await adapter.dispatch(long)
            await collect(adapter, _kind("task_started", "T10"), 10, got)
            await adapter.cancel("T10#1")
            await quiet(adapter, 0.7, got)
            state = adapter.vehicle_state("R2-2")
            assert state is not None and not state.busy_with_order()
            assert {a.status for a in state.actions.values() if a.id.startswith("T10#1")} == {
                "FAILED"
            }
            short = TaskOrder(order_id="T10#2", task="T10", robots=("R2-2",), duration_hours=0.1)
            await adapter.dispatch(short)
            await collect(adapter, _kind("task_finished", "T10"), 10, got)
            return got
        finally:
            await adapter.close()

    got = run(scenario())
    finished = [r for r in got if isinstance(r, TaskFinishedReport)]
    assert [r.order_id for r in finished] == ["T10#2"]
    cancels = [
        a
        for m in rig.observer.of(Topic.INSTANT_ACTIONS, "R2-2")
        for a in m["actions"]
        if a["actionType"] == "cancelOrder"
    ]
    assert len(cancels) == 1
    rig.assert_valid_bus()


def test_cancelling_a_delivery_under_way_puts_its_material_down(rig: Rig) -> None:
    """A replan may withdraw a delivery that has begun (the twin then sends it again): what the
    vehicle carried is reported on site again, as on a failure. Without it the material stayed
    carried and the delivery's next attempt waited for it for ever (the case study hung)."""
    rig.emulator(robots=["R2-2"])

    async def scenario() -> list[RobotReport]:
        adapter = VdaAdapter(rig.settings())
        got: list[RobotReport] = []
        try:
            await collect(adapter, _online({"R2-2"}), 10, got)
            delivery = TaskOrder(
                order_id="T2#1", task="T2", robots=("R2-2",), duration_hours=2.0, material="M-T2"
            )
            await adapter.dispatch(delivery)
            await collect(adapter, _material("M-T2", MaterialStatus.CARRIED), 10, got)
            await adapter.cancel("T2#1")
            await collect(adapter, _material("M-T2", MaterialStatus.DELIVERED), 5, got)
            return got
        finally:
            await adapter.close()

    got = run(scenario())
    materials = [r for r in got if isinstance(r, MaterialReport) and r.material == "M-T2"]
    assert [(r.status, r.location) for r in materials] == [
        (MaterialStatus.CARRIED, None),
        (MaterialStatus.DELIVERED, "dropped during T2"),
    ]
    assert not [r for r in got if isinstance(r, TaskFailedReport | TaskFinishedReport)]
    rig.assert_valid_bus()


def test_cancelling_a_delivery_not_begun_moves_no_material(rig: Rig) -> None:
    """Withdrawn before its team started (here: a member that never comes), nothing was
    carried and nothing is reported of the material."""
    rig.emulator(robots=["R2-1"])

    async def scenario() -> list[RobotReport]:
        adapter = VdaAdapter(rig.settings(hold_s=0))
        got: list[RobotReport] = []
        try:
            await collect(adapter, _online({"R2-1"}), 10, got)
            pair = TaskOrder(
                order_id="T2#1",
                task="T2",
                robots=("R2-1", "R2-2"),
                duration_hours=0.2,
                material="M-T2",
            )
            await adapter.dispatch(pair)
            await quiet(adapter, 0.5, got)
            await adapter.cancel("T2#1")
            await quiet(adapter, 0.5, got)
            return got
        finally:
            await adapter.close()

    got = run(scenario())
    assert not [r for r in got if isinstance(r, MaterialReport)]
    assert not [r for r in got if isinstance(r, TaskStartedReport)]


def test_a_replan_updates_an_order_the_vehicle_holds_unstarted(rig: Rig) -> None:
    """R2-1 gathers for T10 with R3-1, which never comes: the order waits at wait:T10. The
    plan gives R2-1 T9 instead, then T9 alone: each is the next update of the same order
    (no cancelOrder, no new orderId), and T9 gets done. Work taken away for good is still
    cancelled, once the hold runs out."""
    rig.emulator(robots=["R2-1"])
    robots = ("R2-1", "R3-1")

    def order(oid: str, team: tuple[str, ...] = robots) -> TaskOrder:
        return TaskOrder(order_id=oid, task=oid[:2], robots=team, duration_hours=0.1)

    async def held_at(adapter: VdaAdapter, node: str, update: int) -> None:
        def there() -> bool:
            s = adapter.vehicle_state("R2-1")
            return s is not None and (s.last_node_id, s.order_update_id) == (node, update)

        await settle(there, 10)

    async def scenario() -> VdaAdapter:
        adapter = VdaAdapter(rig.settings(hold_s=1.0))
        got: list[RobotReport] = []
        try:
            await collect(adapter, _online({"R2-1"}), 10, got)
            await adapter.dispatch(order("T1#1"))
            await held_at(adapter, "wait:T1", 0)
            await adapter.cancel("T1#1")
            await adapter.dispatch(order("T9#1"))  # another task, the same team
            await held_at(adapter, "wait:T9", 1)
            await adapter.cancel("T9#1")
            await adapter.dispatch(order("T9#2", ("R2-1",)))  # the same task, R2-1 alone
            await collect(adapter, _kind("task_finished", "T9"), 15, got)
            assert not [r for r in got if r.kind == "task_failed"]
            await adapter.dispatch(order("T8#1"))
            await held_at(adapter, "wait:T8", 0)
            await adapter.cancel("T8#1")  # and nothing new for R2-1: cancelled after 1 s
            await held_at(adapter, "wait:T8", 0)  # still there, with nothing left to do:
            state = adapter.vehicle_state("R2-1")
            await settle(lambda: adapter.vehicle_state("R2-1") is not state, 5)
            await quiet(adapter, 1.5, got)
            state = adapter.vehicle_state("R2-1")
            assert state is not None and not state.busy_with_order()
            return adapter
        finally:
            await adapter.close()

    adapter = run(scenario())
    assert adapter.stats.orders_continued == 2
    orders = [(o["orderId"], o["orderUpdateId"]) for o in rig.observer.of(Topic.ORDER, "R2-1")]
    assert orders == [("T1#1", 0), ("T1#1", 1), ("T1#1", 2), ("T1#1", 3), ("T8#1", 0)]
    cancels = [
        (m["timestamp"], a["actionType"])
        for m in rig.observer.of(Topic.INSTANT_ACTIONS, "R2-1")
        for a in m["actions"]
        if a["actionType"] == "cancelOrder"
    ]
    assert len(cancels) == 1, "only the order nothing new came for was cancelled"
    states = rig.observer.of(Topic.STATE, "R2-1")
    assert not [e for m in states for e in m["errors"]], "the vehicle refused an update"
    finished = {
        a["actionId"] for m in states for a in m["actionStates"] if a["actionStatus"] == "FINISHED"
    }
    assert "T9#2:0:sitetwinTask" in finished and not any(a.startswith("T1#1:") for a in finished)
    rig.assert_valid_bus()


def test_a_new_adapter_follows_orders_already_running(rig: Rig) -> None:
    """After a restart the twin hands the running orders to a fresh adapter (``running=``):
    it does not send them again, and reports their end under the same key."""
    rig.emulator(robots=["R2-1"])
    order = TaskOrder(order_id="T11#1", task="T11", robots=("R2-1",), duration_hours=0.2)

    async def before() -> None:
        adapter = VdaAdapter(rig.settings())
        try:
            await collect(adapter, _online({"R2-1"}), 10)
            await adapter.dispatch(order)
            await collect(adapter, _kind("task_started", "T11"), 10)
        finally:
            await adapter.close()

    async def after() -> list[RobotReport]:
        adapter = VdaAdapter(rig.settings(), running=[order])
        try:
            return await collect(adapter, _kind("task_finished", "T11"), 10)
        finally:
            await adapter.close()

    run(before())
    got = run(after())
    assert got[-1].key == "vda:T11#1:finished"
    assert len(rig.observer.of(Topic.ORDER)) == 2  # gather and release, from the first adapter
    rig.assert_valid_bus()


def test_broker_restart_loses_no_completion_and_resends_unconfirmed_orders(rig: Rig) -> None:
    """The broker goes down while R2-1 works: the task finishes meanwhile, and an order for
    R2-2 sent during the outage is resent; both complete once the broker is back."""
    rig.emulator()

    async def scenario(adapter: VdaAdapter) -> list[RobotReport]:
        got: list[RobotReport] = []
        await collect(adapter, _online({"R2-1", "R2-2"}), 10, got)
        await adapter.dispatch(
            TaskOrder(order_id="T1#1", task="T1", robots=("R2-1",), duration_hours=0.2)
        )
        await collect(adapter, _kind("task_started", "T1"), 10, got)
        await asyncio.to_thread(rig.broker.stop)
        await adapter.dispatch(
            TaskOrder(order_id="T2#1", task="T2", robots=("R2-2",), duration_hours=0.1)
        )
        await asyncio.sleep(2.5)  # T1 (0.2 h = 2 s) finishes on the vehicle meanwhile
        await asyncio.to_thread(rig.broker.start)
        done: set[str] = set()

        def both(r: RobotReport) -> bool:
            if r.kind == "task_finished":
                done.add(r.task)
            return done == {"T1", "T2"}

        await collect(adapter, both, 20, got)
        return got

    async def main() -> tuple[list[RobotReport], VdaAdapter]:
        adapter = VdaAdapter(rig.settings())
        try:
            return await scenario(adapter), adapter
        finally:
            await adapter.close()

    got, adapter = run(main())
    assert adapter.stats.reconnects >= 1
    assert adapter.stats.orders_resent >= 1
    finished = [r.key for r in got if r.kind == "task_finished"]
    assert sorted(finished) == ["vda:T1#1:finished", "vda:T2#1:finished"]


def test_last_will_marks_a_killed_vehicle_offline_and_goodbye_marks_offline(rig: Rig) -> None:
    killed = rig.emulator(robots=["R2-1"])
    stopped = rig.emulator(robots=["R2-2"])

    async def scenario() -> list[RobotReport]:
        adapter = VdaAdapter(rig.settings(offline_grace_s=0.3))
        got: list[RobotReport] = []
        try:
            await collect(adapter, _online({"R2-1", "R2-2"}), 10, got)
            killed.stop(signal.SIGKILL)
            await collect(
                adapter,
                _status("R2-1", offline=True),
                10,
                got,
            )
            stopped.stop(signal.SIGTERM)
            await collect(
                adapter,
                _status("R2-2", offline=True),
                10,
                got,
            )
            assert not adapter.online("R2-1") and not adapter.online("R2-2")
            return got
        finally:
            await adapter.close()

    run(scenario())
    states = {m["serialNumber"]: m["connectionState"] for m in rig.observer.of(Topic.CONNECTION)}
    assert states == {"R2-1": "CONNECTIONBROKEN", "R2-2": "OFFLINE"}
    rig.assert_valid_bus()


def test_the_same_will_again_after_online_is_a_new_break(bus: Broker, tmp_path: Path) -> None:
    """A vehicle may make its last will once, at its first connect, and leave those very bytes
    at every break (headerId, timestamp and all): the will after a broker restart, then again
    when the vehicle drops off later. The second is a new break, not a duplicate — dropped as
    one, the vehicle stayed online until the silence timeout, which it beat by coming back."""
    r = Rig(bus, tmp_path, {"R9": {"count": 1}})
    fake = FakeVehicle(bus, r.interface, VehicleId("sitetwin", "R9-1"))
    fake.start()
    try:

        async def scenario() -> tuple[list[RobotReport], VdaAdapter]:
            adapter = VdaAdapter(r.settings(offline_grace_s=0.3))
            got: list[RobotReport] = []
            try:
                await adapter.connect()
                await asyncio.sleep(0.2)
                will = fake.message({"connectionState": "CONNECTIONBROKEN"})
                for _ in range(2):
                    fake.send(Topic.CONNECTION, fake.message({"connectionState": "ONLINE"}))
                    fake.send(Topic.STATE, fake.state())
                    await collect(adapter, _status("R9-1", offline=False), 5, got)
                    fake.send(Topic.CONNECTION, will)
                    fake.send(Topic.CONNECTION, will)  # delivered twice: one break
                    await collect(adapter, _status("R9-1", offline=True), 5, got)
                return got, adapter
            finally:
                await adapter.close()

        got, adapter = run(scenario())
        statuses = [x.status for x in got if isinstance(x, RobotStateReport)]
        assert statuses.count(RobotStatus.OFFLINE) == 2
        assert adapter.stats.duplicates == 2
        r.assert_valid_bus()
    finally:
        fake.stop()
        r.close()


SILENT = """
disruptions:
  - {kind: robot_silent, robot: R2-1, mode: mute, after_work_hours: 0.02, for_hours: 0.3}
"""
"""Silent 0.2 s after its work began (tied to the task: a fixed time after the emulator's start
raced the order), for 3 s: past the 1 s silence timeout."""


def test_a_vehicle_gone_silent_fails_its_task_and_is_cleaned_up_when_back(rig: Rig) -> None:
    """R2-1 stops talking (still connected) while it works: after the silence timeout it is
    offline and its task failed; when it talks again it is back, and the order it still
    carries out is cancelled."""
    rig.emulator(
        robots=["R2-1"],
        scenario=SILENT,
    )

    async def scenario() -> list[RobotReport]:
        adapter = VdaAdapter(rig.settings(silence_timeout_s=1.0))
        got: list[RobotReport] = []
        try:
            await collect(adapter, _online({"R2-1"}), 10, got)
            await adapter.dispatch(
                TaskOrder(order_id="T6#1", task="T6", robots=("R2-1",), duration_hours=2.0)
            )
            await collect(adapter, _kind("task_failed", "T6"), 15, got)
            await collect(
                adapter,
                _status("R2-1", offline=False),
                15,
                got,
            )
            await quiet(adapter, 1.0, got)
            state = adapter.vehicle_state("R2-1")
            assert state is not None and not state.busy_with_order()
            return got
        finally:
            await adapter.close()

    got = run(scenario())
    failed = next(r for r in got if isinstance(r, TaskFailedReport))
    assert "silent" in failed.reason
    statuses = [r.status for r in got if isinstance(r, RobotStateReport)]
    assert RobotStatus.OFFLINE in statuses
    cancels = [
        a
        for m in rig.observer.of(Topic.INSTANT_ACTIONS, "R2-1")
        for a in m["actions"]
        if a["actionType"] == "cancelOrder"
    ]
    assert cancels, "the order left on the vehicle was not cancelled"
    rig.assert_valid_bus()


def test_the_factsheet_decides_which_rule_a_vehicle_gets(bus: Broker, tmp_path: Path) -> None:
    """A fleet-file rule maps T77 to 'weld', which our emulator's factsheet does not list: the
    adapter falls back to the next rule that fits (our sitetwinTask) and the task completes."""
    r = Rig(
        bus,
        tmp_path,
        {"R2": {"count": 1, "actions": [{"when": "T77", "do": [{"type": "weld"}]}]}},
    )
    try:
        r.emulator()

        async def scenario() -> None:
            adapter = VdaAdapter(r.settings())
            try:
                await collect(adapter, _online({"R2-1"}), 10)
                await asyncio.sleep(0.3)  # the factsheet follows the first state
                await adapter.dispatch(
                    TaskOrder(order_id="T77#1", task="T77", robots=("R2-1",), duration_hours=0.1)
                )
                await collect(adapter, _kind("task_finished"), 10)
            finally:
                await adapter.close()

        run(scenario())
        order = r.observer.of(Topic.ORDER)[0]
        types = [a["actionType"] for n in order["nodes"] for a in n["actions"]]
        assert types == ["sitetwinTask"]
        r.assert_valid_bus()
    finally:
        r.close()


def test_an_order_the_vehicle_rejects_fails_the_task(bus: Broker, tmp_path: Path) -> None:
    r = Rig(bus, tmp_path, {"R9": {"count": 1}})
    fake = FakeVehicle(bus, r.interface, VehicleId("sitetwin", "R9-1"))
    fake.start()
    try:

        async def scenario() -> list[RobotReport]:
            adapter = VdaAdapter(r.settings())
            try:
                await adapter.connect()
                await asyncio.sleep(0.2)
                fake.send(Topic.STATE, fake.state())
                await collect(adapter, _online({"R9-1"}), 5)
                await adapter.dispatch(
                    TaskOrder(order_id="T5#1", task="T5", robots=("R9-1",), duration_hours=0.1)
                )
                await asyncio.sleep(0.2)
                refs = {"topic": "order", "orderId": "T5#1", "orderUpdateId": "0"}
                error = {
                    "errorType": "orderError",
                    "errorLevel": "WARNING",
                    "errorDescription": "cannot do that here",
                    "errorReferences": [
                        {"referenceKey": k, "referenceValue": v} for k, v in refs.items()
                    ],
                }
                fake.send(Topic.STATE, fake.state(errors=[error]))
                return await collect(adapter, _kind("task_failed"), 5)
            finally:
                await adapter.close()

        got = run(scenario())
        last = got[-1]
        assert isinstance(last, TaskFailedReport)
        assert "R9-1 rejected the order: cannot do that here" in last.reason
        assert r.observer.of(Topic.ORDER), "no order went out"
        r.assert_valid_bus()
    finally:
        fake.stop()
        r.close()


def test_duplicates_invalid_and_unauthorised_messages_are_dropped(
    bus: Broker, tmp_path: Path
) -> None:
    r = Rig(bus, tmp_path, {"R9": {"count": 1}})
    me = VehicleId("sitetwin", "R9-1")
    fake = FakeVehicle(bus, r.interface, me)
    intruder = FakeVehicle(bus, r.interface, me, user="intruder")
    fake.start()
    intruder.start()
    try:

        async def scenario() -> tuple[list[RobotReport], VdaAdapter]:
            adapter = VdaAdapter(r.settings())
            got: list[RobotReport] = []
            try:
                await adapter.connect()
                await asyncio.sleep(0.2)
                fake.send(Topic.CONNECTION, fake.message({"connectionState": "ONLINE"}))
                first = fake.state()
                fake.send(Topic.STATE, first)
                fake.send(Topic.STATE, first)  # the same message again
                await collect(adapter, _online({"R9-1"}), 5, got)
                fake.send(Topic.STATE, b"{not json")
                broken = fake.state()
                del broken["driving"]
                fake.send(Topic.STATE, broken)
                fake.send(Topic.STATE, fake.state(batteryState={"batteryCharge": "full"}))
                fake.send(Topic.STATE, {**fake.state(), "serialNumber": "R9-2"})
                fake.send(Topic.STATE, {**fake.state(), "version": "3.0.0"})
                fake.send(Topic.STATE, {**fake.state(), "timestamp": "yesterday"})
                fake.send(Topic.STATE, fake.state(), vehicle=VehicleId("sitetwin", "R8-1"))
                fake.send(Topic.STATE, b" " * (1 << 20) + b"{}")
                await settle(lambda: adapter.stats.rejected == 8)
                received = adapter.stats.received
                intruder.send(
                    Topic.STATE, fake.state(batteryState={"batteryCharge": 5.0, "charging": False})
                )
                await quiet(adapter, 0.5, got)
                assert adapter.stats.received == received, "the broker let the intruder publish"
                fake.send(
                    Topic.STATE, fake.state(batteryState={"batteryCharge": 50.0, "charging": False})
                )
                await collect(
                    adapter,
                    _battery(0.5),
                    5,
                    got,
                )
                return got, adapter
            finally:
                await adapter.close()

        got, adapter = run(scenario())
        assert adapter.stats.duplicates == 1
        assert adapter.stats.rejected == 8, list(adapter.stats.reasons)
        reasons = " | ".join(adapter.stats.reasons)
        for words in (
            "not JSON",
            "driving",
            "batteryCharge",
            "differ from the topic",
            "3.0.0",
            "yesterday",
            "unknown vehicle",
            "more than 1048576",
        ):
            assert words in reasons
        assert all(x.battery != 0.05 for x in got if isinstance(x, RobotStateReport))
    finally:
        fake.stop()
        intruder.stop()
        r.close()


def test_credentials_and_tls(bus: Broker, tmp_path: Path) -> None:
    fleet = write_fleet(tmp_path / "fleet.yaml", new_interface(), {"R9": {"count": 1}})

    async def connect(settings: VdaSettings) -> None:
        adapter = VdaAdapter(settings)
        try:
            await adapter.connect(timeout_s=1.5)
        finally:
            await adapter.close()

    run(connect(VdaSettings(broker=bus.settings(tls=True), fleet=fleet)))
    wrong = bus.settings().model_copy(update={"password": None, "username": "sitetwin"})
    with pytest.raises(BrokerError, match="refused"):
        run(connect(VdaSettings(broker=wrong, fleet=fleet)))
    anonymous = bus.settings().model_copy(update={"username": None, "password": None})
    with pytest.raises(BrokerError, match="refused"):
        run(connect(VdaSettings(broker=anonymous, fleet=fleet)))
    untrusted = bus.settings(tls=True).model_copy(update={"tls": TlsSettings()})
    with pytest.raises(BrokerError):
        run(connect(VdaSettings(broker=untrusted, fleet=fleet, connect_timeout_s=2)))
