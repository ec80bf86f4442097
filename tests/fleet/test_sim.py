"""The simulated fleet on its own: orders, teams, batteries, disruptions, clocks, delivery."""

from __future__ import annotations

import asyncio
import time
from typing import TypeVar

import pytest
from pydantic import BaseModel

from sitetwin.domain import Project, RobotType, Task
from sitetwin.errors import UnknownIdError
from sitetwin.fleet.adapter import (
    DisruptionNotice,
    MaterialReport,
    MaterialStatus,
    RobotAdapter,
    RobotReport,
    RobotStateReport,
    RobotStatus,
    TaskFailedReport,
    TaskFinishedReport,
    TaskOrder,
    TaskProgressReport,
    TaskStartedReport,
)
from sitetwin.fleet.scenario import MaterialDelay, RobotBreakdown, RobotRepair, TaskSlow
from sitetwin.fleet.sim import SimConfig, SimFleet
from sitetwin.fleet.snapshot import FleetSnapshot, RobotSnapshot, RunningSnapshot

PROJECT = Project(
    name="two robots",
    robot_types={
        "A": RobotType(name="carrier", capabilities=["cargo"], count=1),
        "B": RobotType(name="camera", capabilities=["camera"], count=1),
    },
    tasks={"t": Task(duration_hours=1.0, requires=["cargo"])},
)
EXACT = SimConfig(duration_noise=0.0)


def order(oid: str = "t#1", robots: tuple[str, ...] = ("A-1",), hours: float = 1.0) -> TaskOrder:
    return TaskOrder(order_id=oid, task=oid.split("#")[0], robots=robots, duration_hours=hours)


async def drain(fleet: SimFleet, until: float | None = None) -> list[RobotReport]:
    out: list[RobotReport] = []
    while (r := await fleet.next_report(until)) is not None:
        out.append(r)
        await fleet.ack(r.key)
    return out


R = TypeVar("R", bound=BaseModel)


def of(reports: list[RobotReport], kind: type[R]) -> list[R]:
    return [r for r in reports if isinstance(r, kind)]


def test_the_sim_is_a_robot_adapter() -> None:
    assert isinstance(SimFleet(PROJECT), RobotAdapter)


def test_an_order_starts_progresses_and_finishes() -> None:
    async def go() -> list[RobotReport]:
        fleet = SimFleet(PROJECT, config=EXACT)
        first = await drain(fleet)
        assert {r.robot for r in of(first, RobotStateReport)} == {"A-1", "B-1"}
        await fleet.dispatch(order())
        await fleet.dispatch(order())  # the same order again: ignored
        return await drain(fleet)

    reports = asyncio.run(go())
    (started,) = of(reports, TaskStartedReport)
    (finished,) = of(reports, TaskFinishedReport)
    assert started.at_hours == 0.0 and finished.at_hours == pytest.approx(1.0)
    fractions = [r.fraction for r in of(reports, TaskProgressReport)]
    assert fractions == sorted(fractions) and len(fractions) == 9
    states = [r for r in of(reports, RobotStateReport) if r.robot == "A-1"]
    assert states[0].status is RobotStatus.WORKING
    assert states[-1].status is RobotStatus.IDLE and states[-1].battery == 1.0
    assert any(s.status is RobotStatus.CHARGING for s in states)
    seqs = [r.seq for r in reports]
    assert seqs == sorted(seqs) and len({r.key for r in reports}) == len(reports)


def finish_time(seed: int) -> float:
    async def go() -> float:
        fleet = SimFleet(PROJECT, config=SimConfig(seed=seed, duration_noise=0.2))
        await drain(fleet)
        await fleet.dispatch(order())
        return of(await drain(fleet), TaskFinishedReport)[0].at_hours

    return asyncio.run(go())


def test_duration_noise_is_seeded() -> None:
    assert finish_time(1) == finish_time(1)
    assert finish_time(1) != finish_time(2)
    assert 0.8 <= finish_time(3) <= 1.2


def test_a_team_waits_for_a_member_to_charge_and_starts_together() -> None:
    low = FleetSnapshot(
        at_hours=0.0,
        robots=[
            RobotSnapshot(id="A-1", status=RobotStatus.CHARGING, battery=0.1),
            RobotSnapshot(id="B-1", status=RobotStatus.IDLE, battery=1.0),
        ],
    )

    async def go() -> list[RobotReport]:
        fleet = SimFleet(PROJECT, config=EXACT, snapshot=low)
        await fleet.dispatch(order(robots=("A-1", "B-1")))
        return await drain(fleet)

    reports = asyncio.run(go())
    (started,) = of(reports, TaskStartedReport)
    need = 0.12 * 1.0 * 1.5 + 0.1
    assert started.at_hours == pytest.approx((need - 0.1) / 0.6)
    assert started.robots == ("A-1", "B-1")
    working = [r for r in of(reports, RobotStateReport) if r.status is RobotStatus.WORKING]
    assert {r.robot for r in working} == {"A-1", "B-1"}
    assert {r.at_hours for r in working} == {started.at_hours}


def test_a_breakdown_fails_the_task_and_a_repair_brings_the_robot_back() -> None:
    async def go() -> list[RobotReport]:
        fleet = SimFleet(
            PROJECT,
            config=EXACT,
            disruptions=[RobotBreakdown(at=0.3, robot="A-1"), RobotRepair(at=2.0, robot="A-1")],
        )
        await drain(fleet, until=0.0)
        await fleet.dispatch(order(robots=("A-1", "B-1")))
        return await drain(fleet)

    reports = asyncio.run(go())
    (failed,) = of(reports, TaskFailedReport)
    assert failed.at_hours == pytest.approx(0.3) and "A-1" in failed.reason
    assert not of(reports, TaskFinishedReport)
    notices = [r.disruption.value for r in of(reports, DisruptionNotice)]
    assert notices == ["robot_breakdown", "robot_repaired"]
    a = [r for r in of(reports, RobotStateReport) if r.robot == "A-1"]
    assert RobotStatus.ERROR in [r.status for r in a]
    assert a[-1].status in (RobotStatus.IDLE, RobotStatus.CHARGING)
    b = [r for r in of(reports, RobotStateReport) if r.robot == "B-1"]
    assert b[-1].status in (RobotStatus.IDLE, RobotStatus.CHARGING)


def test_cancel_stops_the_work_and_frees_the_team() -> None:
    async def go() -> list[RobotReport]:
        fleet = SimFleet(PROJECT, config=EXACT)
        await fleet.dispatch(order())
        await drain(fleet, until=0.45)
        await fleet.cancel("t#1")
        return await drain(fleet)

    reports = asyncio.run(go())
    assert not of(reports, TaskFinishedReport)
    assert of(reports, RobotStateReport)[0].status is RobotStatus.CHARGING


def test_pause_holds_the_work_and_resume_carries_on() -> None:
    async def go() -> float:
        fleet = SimFleet(PROJECT, config=EXACT)
        await fleet.dispatch(order())
        await drain(fleet, until=0.25)
        await fleet.pause("A-1")
        await drain(fleet, until=0.75)
        await fleet.resume("A-1")
        return of(await drain(fleet), TaskFinishedReport)[0].at_hours

    assert asyncio.run(go()) == pytest.approx(1.5)
    with pytest.raises(UnknownIdError) as e:
        asyncio.run(SimFleet(PROJECT).pause("Z-9"))
    assert e.value.field == "robot"


def test_a_slow_task_takes_longer() -> None:
    async def go() -> float:
        fleet = SimFleet(PROJECT, config=EXACT, disruptions=[TaskSlow(at=0.5, task="t", factor=2)])
        await fleet.dispatch(order())
        return of(await drain(fleet), TaskFinishedReport)[0].at_hours

    assert asyncio.run(go()) == pytest.approx(1.5)


def test_materials_arrive_and_can_be_delayed() -> None:
    async def go() -> list[RobotReport]:
        fleet = SimFleet(
            PROJECT,
            materials=["M-1", "M-2"],
            config=EXACT,
            disruptions=[
                MaterialDelay(at=0.0, material="M-1", until=1.5),
                MaterialDelay(at=0.5, material="M-2", until=3.0),  # on site already: no effect
            ],
        )
        return await drain(fleet)

    reports = of(asyncio.run(go()), MaterialReport)
    m1 = [(r.status, r.at_hours, r.eta_hours) for r in reports if r.material == "M-1"]
    assert m1 == [(MaterialStatus.ON_ORDER, 0.0, 1.5), (MaterialStatus.DELIVERED, 1.5, None)]
    m2 = [(r.status, r.at_hours) for r in reports if r.material == "M-2"]
    assert m2 == [(MaterialStatus.DELIVERED, 0.0)]


def test_a_delivery_order_carries_its_material() -> None:
    async def go() -> list[RobotReport]:
        fleet = SimFleet(PROJECT, materials=["M-t"], config=EXACT)
        await drain(fleet)
        delivery = order().model_copy(update={"material": "M-t", "destination": "bay 3"})
        await fleet.dispatch(delivery)
        return await drain(fleet)

    steps = [(r.status, r.location, r.robots) for r in of(asyncio.run(go()), MaterialReport)]
    assert steps == [
        (MaterialStatus.CARRIED, None, ("A-1",)),
        (MaterialStatus.DELIVERED, "bay 3", ()),
    ]


def test_duplicates_come_twice_with_the_same_key() -> None:
    async def go() -> list[RobotReport]:
        fleet = SimFleet(PROJECT, config=SimConfig(duration_noise=0, duplicate_rate=1.0))
        await fleet.dispatch(order())
        return await drain(fleet)

    reports = asyncio.run(go())
    keys = [r.key for r in reports]
    assert len(keys) == 2 * len(set(keys))


def test_late_reports_are_all_delivered_out_of_order() -> None:
    async def go(late: float) -> list[RobotReport]:
        fleet = SimFleet(PROJECT, config=SimConfig(duration_noise=0, late_rate=late, seed=5))
        await fleet.dispatch(order())
        return await drain(fleet)

    on_time, late = asyncio.run(go(0.0)), asyncio.run(go(0.5))
    assert sorted(r.seq for r in late) == [r.seq for r in on_time]
    assert [r.seq for r in late] != sorted(r.seq for r in late)


def test_paced_time_follows_the_wall_clock() -> None:
    async def go() -> tuple[float, float, RobotReport | None]:
        fleet = SimFleet(PROJECT, config=SimConfig(duration_noise=0, speed=4 * 3600))
        began = time.monotonic()
        await fleet.dispatch(order(hours=0.5))
        finished = [r for r in await drain(fleet) if isinstance(r, TaskFinishedReport)]
        wall = time.monotonic() - began
        nothing = await fleet.next_report(until_hours=fleet.now_hours() + 0.2)
        return wall, finished[0].at_hours, nothing

    wall, at, nothing = asyncio.run(go())
    assert at == pytest.approx(0.5, abs=0.01)
    assert 0.1 <= wall < 2.0  # 0.5 site hours at 4 h/s is 0.125 s
    assert nothing is None


def test_a_restored_fleet_carries_on_running_work() -> None:
    snap = FleetSnapshot(
        at_hours=2.0,
        robots=[RobotSnapshot(id="A-1", status=RobotStatus.WORKING, battery=0.8, x=3, y=4)],
        running=[RunningSnapshot(order=order(hours=1.0), started_hours=1.5, fraction=0.4)],
        last_seq=41,
    )

    async def go() -> list[RobotReport]:
        fleet = SimFleet(PROJECT, config=EXACT, snapshot=snap)
        return await drain(fleet)

    reports = asyncio.run(go())
    assert not of(reports, TaskStartedReport)
    (finished,) = of(reports, TaskFinishedReport)
    assert finished.at_hours == pytest.approx(2.5)
    assert min(r.seq for r in reports) == 42
