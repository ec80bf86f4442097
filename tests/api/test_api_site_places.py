"""The simulated fleet works where the site plan draws the work: task spots on the BIM
elements that the tasks build, parking and storage just outside the building, all in the
model's frame; the served BIM site reports positions on its footprints."""

from __future__ import annotations

import asyncio
from dataclasses import dataclass

from sitetwin.api.site_view import PARKING_GAP, work_places
from sitetwin.domain import Project, RobotType, Task
from sitetwin.fleet.adapter import MaterialReport, RobotReport, RobotStateReport, TaskOrder
from sitetwin.fleet.sim import SimConfig, SimFleet, SitePlaces, task_location


@dataclass(frozen=True)
class Box:
    xmin: float
    ymin: float
    xmax: float
    ymax: float


@dataclass(frozen=True)
class Element:
    global_id: str
    bbox: Box


WALL = Element("wall", Box(0.0, 0.0, 6.0, 0.2))
DUCT = Element("duct", Box(1.0, 1.0, 1.4, 3.0))
PROJECT = Project(
    name="two carriers",
    robot_types={"A": RobotType(name="carrier", capabilities=["cargo"], count=2)},
    tasks={
        "drill": Task(duration_hours=1.0, requires=["cargo"]),
        "paint": Task(duration_hours=1.0, requires=["cargo"]),
    },
)


def test_tasks_spread_along_their_element_and_parking_lies_below_the_plan() -> None:
    places = work_places([WALL, DUCT], {"drill": ["wall"], "paint": ["wall"], "fit": ["duct"]}, 3)
    assert places is not None
    assert places.tasks == {"drill": (1.5, 0.1), "paint": (4.5, 0.1), "fit": (1.2, 2.0)}
    assert places.task("inspect") == places.centre == (3.0, 1.5), "no element: the middle"
    assert places.parking == ((1.0, -PARKING_GAP), (3.0, -PARKING_GAP), (5.0, -PARKING_GAP))
    assert places.park(4) == places.parking[1]
    assert places.storage == (-PARKING_GAP, -PARKING_GAP)
    assert work_places([], {"drill": ["wall"]}, 3) is None


def _run(fleet: SimFleet, *orders: TaskOrder) -> list[RobotReport]:
    async def go() -> list[RobotReport]:
        out: list[RobotReport] = []
        for o in orders:
            await fleet.dispatch(o)
        while (r := await fleet.next_report()) is not None:
            out.append(r)
            await fleet.ack(r.key)
        return out

    return asyncio.run(go())


def test_robots_work_at_the_task_spot_and_park_when_idle() -> None:
    places = work_places([WALL], {"drill": ["wall"]}, 2)
    assert places is not None
    fleet = SimFleet(
        PROJECT, materials=["M-1"], config=SimConfig(duration_noise=0.0), places=places
    )
    team = TaskOrder(
        order_id="drill#1",
        task="drill",
        robots=("A-1", "A-2"),
        duration_hours=1.0,
        material="M-1",
        destination="work area of drill",
    )
    reports = _run(fleet, team)
    where = [
        (r.robot, r.status.value, r.x, r.y) for r in reports if isinstance(r, RobotStateReport)
    ]
    assert where[:2] == [("A-1", "idle", 1.5, -PARKING_GAP), ("A-2", "idle", 4.5, -PARKING_GAP)]
    working = [(rid, x, y) for rid, status, x, y in where if status == "working"]
    assert working == [("A-1", 2.8, 0.1), ("A-2", 3.2, 0.1)], "side by side on the wall"
    last = {rid: (x, y) for rid, _, x, y in where}
    assert last == {"A-1": (1.5, -PARKING_GAP), "A-2": (4.5, -PARKING_GAP)}, "parked again"
    lots = [r.location for r in reports if isinstance(r, MaterialReport) and r.location]
    assert lots == ["storage (-1.5, -1.5)", "work area of drill (3, 0.1)"]


def test_without_places_the_fleet_keeps_its_own_frame_and_names() -> None:
    fleet = SimFleet(PROJECT, materials=["M-1"], config=SimConfig(duration_noise=0.0))
    order = TaskOrder(order_id="paint#1", task="paint", robots=("A-2",), duration_hours=0.5)
    reports = _run(fleet, order)
    states = [r for r in reports if isinstance(r, RobotStateReport) and r.robot == "A-2"]
    assert [(r.x, r.y) for r in states if r.status.value == "working"] == [task_location("paint")]
    assert (states[0].x, states[0].y) == (states[-1].x, states[-1].y) == (2.0, 0.0)
    lots = [r.location for r in reports if isinstance(r, MaterialReport)]
    assert lots == ["storage"]
    assert SitePlaces().at("storage", (1.0, 2.0)) == "storage"
