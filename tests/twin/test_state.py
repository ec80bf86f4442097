"""The state is a pure fold: trackers, late and stale reports, materials, elements, blocks."""

from __future__ import annotations

import copy
from datetime import UTC, datetime

import pytest

from sitetwin.changes import RobotDown
from sitetwin.domain import paper_case_study
from sitetwin.domain.models import Plan
from sitetwin.fleet.adapter import MaterialStatus, RobotStatus, TaskOrder
from sitetwin.solver import SolveOptions, solve
from sitetwin.twin.diff import diff_plans
from sitetwin.twin.errors import TwinError
from sitetwin.twin.events import (
    ChangeApplied,
    Event,
    EventData,
    MaterialStatusChanged,
    PlanAdopted,
    ProjectLoaded,
    RobotStatusChanged,
    TaskDispatched,
    TaskFailed,
    TaskFinished,
    TaskProgress,
    TaskStarted,
)
from sitetwin.twin.materials import materials_of
from sitetwin.twin.state import ElementStatus, TaskStatus, TwinState, apply, fold

PROJECT = paper_case_study()
PLAN: Plan = solve(PROJECT, SolveOptions(workers=1)).plan  # type: ignore[assignment]


class Log:
    """Builds a site's events by hand, revision by revision."""

    def __init__(self) -> None:
        self.events: list[Event] = []

    def add(self, data: EventData, at: float = 0.0) -> Log:
        self.events.append(
            Event(
                site="s",
                revision=len(self.events) + 1,
                at_hours=at,
                wall_time=datetime(2026, 1, 1, tzinfo=UTC),
                data=data,
            )
        )
        return self

    def state(self) -> TwinState:
        return fold(self.events)


def loaded() -> Log:
    return (
        Log()
        .add(ProjectLoaded(project=PROJECT, materials=tuple(materials_of(PROJECT))))
        .add(PlanAdopted(version=1, reason="initial plan", plan=PLAN, diff=diff_plans(None, PLAN)))
    )


def dispatch(log: Log, task: str, robots: tuple[str, ...], n: int = 1, at: float = 0.0) -> str:
    oid = f"{task}#{n}"
    order = TaskOrder(order_id=oid, task=task, robots=robots, duration_hours=0.5)
    log.add(TaskDispatched(order=order, plan_version=1), at)
    return oid


def test_a_loaded_site_has_every_tracker() -> None:
    s = loaded().state()
    assert set(s.tasks) == set(PROJECT.tasks) and set(s.robots) == {r.id for r in PROJECT.robots}
    assert s.version == 1 and s.plan == PLAN and s.revision == 2
    assert s.tasks["T8"].desired is not None
    assert s.tasks["T8"].status is TaskStatus.UNINITIATED
    assert s.tasks["T1"].status is TaskStatus.BLOCKED  # its material is still on order
    assert s.materials["M-T1"].installed_by == ("T7",) and s.materials["M-T1"].name == (
        "Electrical Conduit"
    )
    assert "T1" not in s.elements and s.elements["T7"].status is ElementStatus.UNBUILT
    assert not s.complete


def test_apply_returns_a_new_state_and_leaves_the_old_one() -> None:
    log = loaded()
    before = log.state()
    snapshot = copy.deepcopy(before)
    dispatch(log, "T6", ("R2-1",))
    after = apply(before, log.events[-1])
    assert before == snapshot
    assert after.robots["R2-1"].task == "T6" and before.robots["R2-1"].task is None
    assert after == log.state()


def test_events_must_follow_in_revision_order() -> None:
    log = loaded()
    with pytest.raises(TwinError):
        apply(TwinState(), log.events[1])


def test_a_task_runs_through_the_trackers() -> None:
    log = loaded()
    oid = dispatch(log, "T6", ("R2-1",))
    assert log.state().tasks["T6"].dispatched
    log.add(TaskStarted(task="T6", order_id=oid, robots=("R2-1",), seq=1), 0.1)
    log.add(RobotStatusChanged(robot="R2-1", status=RobotStatus.WORKING, task="T6", seq=2), 0.1)
    s = log.state()
    assert s.tasks["T6"].status is TaskStatus.ONGOING and s.tasks["T6"].started_hours == 0.1
    assert s.robots["R2-1"].task == "T6" and s.robots["R2-1"].task_description == "Drill Wall"
    assert s.elements["T6"].status is ElementStatus.IN_PROGRESS
    log.add(TaskProgress(task="T6", order_id=oid, fraction=0.5, seq=3), 0.35)
    log.add(TaskProgress(task="T6", order_id=oid, fraction=0.4, seq=4), 0.3)  # late: ignored
    assert log.state().tasks["T6"].progress == 0.5
    log.add(TaskFinished(task="T6", order_id=oid, robots=("R2-1",), seq=5), 0.6)
    s = log.state()
    assert s.tasks["T6"].status is TaskStatus.COMPLETED
    assert s.tasks["T6"].reported is not None and s.tasks["T6"].reported.end_hours == 0.6
    assert s.robots["R2-1"].task is None
    assert s.elements["T6"].status is ElementStatus.AS_BUILT


def test_a_late_robot_report_does_not_overwrite_a_newer_one() -> None:
    log = loaded()
    log.add(RobotStatusChanged(robot="R1-1", status=RobotStatus.CHARGING, battery=0.5, seq=9), 1)
    log.add(RobotStatusChanged(robot="R1-1", status=RobotStatus.WORKING, battery=0.9, seq=4), 0.5)
    r = log.state().robots["R1-1"]
    assert r.status is RobotStatus.CHARGING and r.battery == 0.5 and r.last_seq == 9


def test_reports_about_a_withdrawn_order_change_nothing() -> None:
    log = loaded()
    old = dispatch(log, "T6", ("R2-1",))
    log.add(TaskFailed(task="T6", order_id=old, robots=("R2-1",), reason="broke"), 0.2)
    failed = log.state().tasks["T6"]
    assert failed.status is TaskStatus.FAILED and failed.failure == "broke"
    new = dispatch(log, "T6", ("R2-2",), n=2, at=0.3)
    log.add(TaskStarted(task="T6", order_id=old, robots=("R2-1",)), 0.1)  # a late start
    log.add(TaskFinished(task="T6", order_id=old, robots=("R2-1",)), 0.15)
    t = log.state().tasks["T6"]
    assert t.status is TaskStatus.UNINITIATED and t.order_id == new and t.attempts == 2


def test_materials_move_and_are_installed() -> None:
    log = loaded()
    log.add(
        MaterialStatusChanged(material="M-T1", status=MaterialStatus.DELIVERED, location="yard")
    )
    assert log.state().tasks["T1"].status is TaskStatus.UNINITIATED
    for task, robots in (("T1", ("R1-1",)), ("T6", ("R2-1",)), ("T7", ("R2-1",))):
        oid = dispatch(log, task, robots)
        log.add(TaskStarted(task=task, order_id=oid, robots=robots))
        log.add(TaskFinished(task=task, order_id=oid, robots=robots))
    m = log.state().materials["M-T1"]
    assert m.status is MaterialStatus.INSTALLED


def test_a_robot_taken_down_blocks_its_planned_tasks() -> None:
    log = loaded()
    planned = [a.id for a in PLAN.tasks if "R2-1" in a.robots]
    log.add(ChangeApplied(changes=(RobotDown(robot="R2-1"),), source="fleet"))
    s = log.state()
    assert s.robots["R2-1"].down and s.robots["R2-1"].down_source == "fleet"
    assert s.project is not None and s.project.robots_down == ["R2-1"]
    assert all(s.tasks[t].status is TaskStatus.BLOCKED for t in planned)
    assert s.needs_replan


def test_fold_of_a_log_equals_the_state_built_step_by_step() -> None:
    log = loaded()
    oid = dispatch(log, "T14", ("R7-1",))
    log.add(TaskStarted(task="T14", order_id=oid, robots=("R7-1",)), 0.0)
    log.add(RobotStatusChanged(robot="R7-1", status=RobotStatus.WORKING, seq=1), 0.0)
    state = TwinState()
    for e in log.events:
        state = apply(state, e)
    assert state == log.state() == fold(log.events[3:], fold(log.events[:3]))
