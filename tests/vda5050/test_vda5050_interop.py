"""The paper case study run by the twin's orchestrator over a real broker, with vehicles in
other processes: the two cargo robots are third-party virtual AGVs (vda-5050-lib 1.4.0 in
Node.js), the rest are our emulator. A second run disrupts the emulated robots (a breakdown
and repair, a vehicle whose connection drops) and still completes.
"""

from __future__ import annotations

import asyncio
import time
from pathlib import Path
from typing import Any

import pytest

from sitetwin.domain import paper_case_study
from sitetwin.domain.models import Project
from sitetwin.fleet.adapter import (
    RobotReport,
    RobotStateReport,
    TaskFinishedReport,
    TaskOrder,
    TaskStartedReport,
)
from sitetwin.fleet.vda5050 import VdaAdapter, VdaSettings, make_adapter
from sitetwin.fleet.vda5050.topics import Topic
from sitetwin.plan.check import check
from sitetwin.solver import SolveOptions
from sitetwin.twin.events import PlanAdopted
from sitetwin.twin.materials import materials_of
from sitetwin.twin.orchestrator import RunSummary, TwinOptions, TwinService
from sitetwin.twin.state import TwinState, apply
from sitetwin.twin.store import EventStore
from vda5050.bus import (
    Broker,
    Observer,
    Proc,
    collect,
    new_interface,
    run,
    start_emulator,
    start_virtual_agvs,
    write_fleet,
)

SPEED = 1200.0
"""Site hours per real hour: the 5.25 h case study takes about 16 s of real time."""

OPTIONS = TwinOptions(solve=SolveOptions(workers=1, seed=0, time_limit_s=10))

R1_ACTIONS = [
    {
        "when": "delivery",
        "do": [
            {
                "type": "pick",
                "at": "pickup",
                "share": 0.4,
                "parameters": {
                    "stationType": "floor",
                    "loadType": "EPAL",
                    "duration": "{duration_s}",
                },
            },
            {
                "type": "drop",
                "at": "destination",
                "share": 0.4,
                "parameters": {
                    "stationType": "floor",
                    "loadType": "EPAL",
                    "duration": "{duration_s}",
                },
            },
        ],
    },
    {"when": "any", "do": [{"type": "noop", "parameters": {"duration": "{duration_s}"}}]},
]


def _fleet_types(project: Project, third_party: bool) -> dict[str, Any]:
    types: dict[str, Any] = {}
    for name in project.robot_types:
        count = project.count(name)
        if count == 0:
            continue
        types[name] = {"count": count}
        if name == "R1" and third_party:
            types[name] = {
                "count": count,
                "manufacturer": "vda5050-lib",
                "emulated": False,
                "legacy_instant_actions": True,
                "actions": R1_ACTIONS,
            }
    return types


def _audit(events: list[Any]) -> list[str]:
    state = TwinState()
    problems: list[str] = []
    for e in events:
        if isinstance(e.data, PlanAdopted):
            d = e.data
            assert state.project is not None
            if d.at_hours is None:
                found = check(state.project, d.plan)
            else:
                found = check(state.project, d.plan, previous=d.baseline, at_hours=d.at_hours)
            problems += [f"v{d.version}: {v.message}" for v in found]
        state = apply(state, e)
    return problems


def _run_site(
    broker: Broker,
    tmp: Path,
    *,
    third_party: bool,
    scenario: str | None,
    timeout_s: float,
    restart_broker_at_hours: float | None = None,
) -> tuple[RunSummary, Observer, list[str], dict[str, int]]:
    project = paper_case_study()
    interface = new_interface()
    fleet_path = tmp / "fleet.yaml"
    fleet = write_fleet(fleet_path, interface, _fleet_types(project, third_party))
    observer = Observer(broker, interface)
    observer.start()
    epoch = time.time()
    procs: list[Proc] = []
    try:
        if third_party:
            procs.append(
                start_virtual_agvs(
                    broker,
                    interface,
                    "vda5050-lib",
                    ["R1-1", "R1-2"],
                    time_lapse=SPEED,
                    docks=[(0.0, 0.0), (2.0, 0.0)],
                )
            )
        path = None
        if scenario is not None:
            path = tmp / "scenario.yaml"
            path.write_text(scenario, encoding="utf-8")
        procs.append(start_emulator(broker, fleet_path, speed=SPEED, epoch=epoch, scenario=path))
        settings = VdaSettings(
            broker=broker.settings(),
            fleet=fleet,
            speed=SPEED,
            epoch=epoch,
            offline_grace_s=2.5,
            silence_timeout_s=5.0,
        )

        async def go() -> tuple[RunSummary, list[str], dict[str, int]]:
            with EventStore(f"sqlite:///{tmp / 'twin.db'}") as store:
                service = TwinService(store, OPTIONS)
                adapter = make_adapter(
                    settings, project=project, materials=[m.id for m in materials_of(project)]
                )
                try:
                    await adapter.connect()
                    site = await service.open_site("site", adapter, project)
                    restart = None
                    if restart_broker_at_hours is not None:
                        at = epoch + restart_broker_at_hours * 3600.0 / SPEED
                        restart = asyncio.create_task(_restart(broker, at - time.time()))
                    summary = await asyncio.wait_for(site.run(stop_when_stalled=False), timeout_s)
                    if restart is not None:
                        await restart
                    stats = {
                        "reconnects": adapter.stats.reconnects,
                        "received": adapter.stats.received,
                        "rejected": adapter.stats.rejected,
                        "orders": adapter.stats.orders_sent,
                        "resent": adapter.stats.orders_resent,
                    }
                    return summary, _audit(store.events("site")), stats
                finally:
                    await service.close()

        summary, problems, stats = run(go())
        return summary, observer, problems, stats
    finally:
        for p in procs:
            p.stop()
        observer.stop()


async def _restart(broker: Broker, after_s: float) -> None:
    await asyncio.sleep(max(0.0, after_s))
    await asyncio.to_thread(broker.stop)
    await asyncio.sleep(0.3)
    await asyncio.to_thread(broker.start)


def _action_types(observer: Observer, serials: set[str]) -> set[str]:
    return {
        a["actionType"]
        for o in observer.of(Topic.ORDER)
        if o["serialNumber"] in serials
        for n in o["nodes"]
        for a in n["actions"]
    }


@pytest.mark.usefixtures("npm_lib")
def test_case_study_with_third_party_virtual_agvs(bus: Broker, tmp_path: Path) -> None:
    summary, observer, problems, stats = _run_site(
        bus, tmp_path, third_party=True, scenario=None, timeout_s=90
    )
    shown = {"complete", "actual_makespan_hours", "plan_versions", "events", "wall_s"}
    print(f"\ninterop: {summary.model_dump_json(include=shown)} {stats}")
    assert summary.complete
    assert problems == []
    assert summary.actual_makespan_hours is not None
    assert summary.planned_makespan_hours == 5.25
    assert observer.invalid == []
    assert stats["rejected"] == 0
    assert _action_types(observer, {"R1-1", "R1-2"}) == {"pick", "drop"}
    assert _action_types(observer, {"R2-1", "R2-2", "R3-1", "R6-1", "R7-1"}) == {"sitetwinTask"}
    finished = {
        m["serialNumber"]
        for m in observer.of(Topic.STATE)
        for a in m["actionStates"]
        if a["actionType"] == "drop" and a["actionStatus"] == "FINISHED"
    }
    assert finished == {"R1-1", "R1-2"}, "both virtual AGVs delivered"


DISRUPTIONS = """
disruptions:
  - {at: 0.6, kind: robot_breakdown, robot: R2-1}
  - {at: 1.6, kind: robot_repair, robot: R2-1}
  - {at: 3.0, kind: robot_silent, robot: R2-2, mode: drop, for_hours: 1.5}
  - {at: 0.3, kind: task_slow, task: T10, factor: 1.5}
"""


def test_case_study_survives_breakdown_a_vehicle_dropping_off_and_a_broker_restart(
    bus: Broker, tmp_path: Path
) -> None:
    """Also the broker restarts mid-run (1.2 site hours in, well apart from R2-2 dropping off
    at 3.0): every vehicle's will is published and they all reconnect within the grace, so no
    running task is lost for it."""
    summary, observer, problems, stats = _run_site(
        bus,
        tmp_path,
        third_party=False,
        scenario=DISRUPTIONS,
        timeout_s=90,
        restart_broker_at_hours=1.2,
    )
    shown = {"complete", "actual_makespan_hours", "plan_versions", "replan_reasons", "wall_s"}
    print(f"\ndisrupted: {summary.model_dump_json(include=shown)}")
    assert summary.complete
    assert problems == []
    assert summary.plan_versions >= 3
    down = [r for r in summary.replan_reasons if "down" in r or "is offline" in r]
    assert any("R2-1" in r for r in down) and any("R2-2" in r for r in down)
    assert all("R2-1" in r or "R2-2" in r for r in down), "the broker restart took robots down"
    assert stats["reconnects"] == 1
    assert observer.invalid == []
    wills = [
        m
        for m in observer.of(Topic.CONNECTION, "R2-2")
        if m["connectionState"] == "CONNECTIONBROKEN"
    ]
    assert wills, "R2-2's last will was not published"


@pytest.mark.usefixtures("npm_lib")
def test_pause_resume_and_cancel_on_a_third_party_vehicle(bus: Broker, tmp_path: Path) -> None:
    """startPause / stopPause / cancelOrder reach the virtual AGV (under the legacy key it
    reads), and after a cancel it takes the next order from where it stands."""
    interface = new_interface()
    types = {"R1": _fleet_types(paper_case_study(), True)["R1"]}
    fleet = write_fleet(tmp_path / "fleet.yaml", interface, types)
    observer = Observer(bus, interface)
    observer.start()
    speed = 360.0
    agvs = start_virtual_agvs(bus, interface, "vda5050-lib", ["R1-1"], time_lapse=speed)
    long = TaskOrder(
        order_id="T4#1", task="T4", robots=("R1-1",), duration_hours=1.0, material="M-T4"
    )
    again = long.model_copy(update={"order_id": "T4#2", "duration_hours": 0.1})

    async def go() -> list[RobotReport]:
        adapter = VdaAdapter(
            VdaSettings(broker=bus.settings(), fleet=fleet, speed=speed, epoch=time.time())
        )
        got: list[RobotReport] = []
        try:
            await adapter.connect()
            await collect(adapter, lambda r: isinstance(r, RobotStateReport), 10, got)
            await asyncio.sleep(0.3)  # its factsheet
            await adapter.dispatch(long)
            await collect(adapter, lambda r: isinstance(r, TaskStartedReport), 10, got)
            await adapter.pause("R1-1")
            await collect(adapter, lambda r: isinstance(r, RobotStateReport) and r.paused, 5, got)
            await adapter.resume("R1-1")
            await collect(
                adapter, lambda r: isinstance(r, RobotStateReport) and not r.paused, 5, got
            )
            await adapter.cancel("T4#1")
            await settle_state(adapter)
            await adapter.dispatch(again)
            await collect(adapter, lambda r: isinstance(r, TaskFinishedReport), 15, got)
            assert adapter.stats.rejected == 0
            return got
        finally:
            await adapter.close()

    async def settle_state(adapter: VdaAdapter) -> None:
        deadline = time.monotonic() + 5
        while time.monotonic() < deadline:
            s = adapter.vehicle_state("R1-1")
            if s is not None and not s.busy_with_order():
                return
            await asyncio.sleep(0.05)
        raise AssertionError("the cancelled order is still under way")

    try:
        got = run(go())
    finally:
        agvs.stop()
        observer.stop()
    finished = [r for r in got if isinstance(r, TaskFinishedReport)]
    assert [r.order_id for r in finished] == ["T4#2"]
    cancelled = [
        a
        for m in observer.of(Topic.STATE, "R1-1")
        for a in m["actionStates"]
        if a["actionId"].startswith("T4#1:") and a["actionStatus"] == "FAILED"
    ]
    assert cancelled, "the virtual AGV did not cancel the order"
    assert observer.invalid == []


@pytest.mark.usefixtures("npm_lib")
def test_a_third_party_vehicle_takes_a_replan_as_an_update_of_the_order_it_holds(
    bus: Broker, tmp_path: Path
) -> None:
    """The virtual AGV gathers for T4 with R1-2, which never comes; the replan gives T4 to it
    alone: the same orderId, updates 1 (new horizon) and 2 (release), and it delivers."""
    interface = new_interface()
    types = {"R1": _fleet_types(paper_case_study(), True)["R1"]}
    fleet = write_fleet(tmp_path / "fleet.yaml", interface, types)
    observer = Observer(bus, interface)
    observer.start()
    speed = 360.0
    agvs = start_virtual_agvs(bus, interface, "vda5050-lib", ["R1-1"], time_lapse=speed)
    pair = TaskOrder(
        order_id="T4#1", task="T4", robots=("R1-1", "R1-2"), duration_hours=0.1, material="M-T4"
    )
    alone = pair.model_copy(update={"order_id": "T4#2", "robots": ("R1-1",)})

    async def go() -> VdaAdapter:
        adapter = VdaAdapter(
            VdaSettings(broker=bus.settings(), fleet=fleet, speed=speed, epoch=time.time())
        )
        try:
            await adapter.connect()
            await collect(adapter, lambda r: isinstance(r, RobotStateReport), 10)
            await asyncio.sleep(0.3)  # its factsheet
            await adapter.dispatch(pair)
            deadline = time.monotonic() + 10
            while (s := adapter.vehicle_state("R1-1")) is None or s.last_node_id != "wait:storage":
                assert time.monotonic() < deadline, "R1-1 did not reach its staging node"
                await asyncio.sleep(0.05)
            await adapter.cancel("T4#1")
            await adapter.dispatch(alone)
            await collect(adapter, lambda r: isinstance(r, TaskFinishedReport), 15)
            return adapter
        finally:
            await adapter.close()

    try:
        adapter = run(go())
    finally:
        agvs.stop()
        observer.stop()
    assert adapter.stats.orders_continued == 1 and adapter.stats.rejected == 0
    orders = [(o["orderId"], o["orderUpdateId"]) for o in observer.of(Topic.ORDER, "R1-1")]
    assert orders == [("T4#1", 0), ("T4#1", 1), ("T4#1", 2)]
    cancels = [
        a
        for m in observer.of(Topic.INSTANT_ACTIONS, "R1-1")
        for a in m["actions"]
        if a["actionType"] == "cancelOrder"
    ]
    assert cancels == []
    states = observer.of(Topic.STATE, "R1-1")
    assert not [e for m in states for e in m["errors"]], "the virtual AGV refused an update"
    assert observer.invalid == []
