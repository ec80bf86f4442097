"""Every event type survives JSON, and the packages export what they say."""

from __future__ import annotations

from datetime import UTC, datetime

import pytest

import sitetwin.fleet
import sitetwin.twin
from sitetwin.changes import SetDuration
from sitetwin.domain import Assignment, Plan, paper_case_study
from sitetwin.fleet.adapter import DisruptionKind, MaterialStatus, RobotStatus, TaskOrder
from sitetwin.twin.diff import diff_plans
from sitetwin.twin.events import (
    ChangeApplied,
    DisruptionReported,
    Event,
    EventData,
    Evidence,
    InterventionConfirmed,
    InterventionReceived,
    InterventionRejected,
    MaterialStatusChanged,
    PlanAdopted,
    Preview,
    ProjectLoaded,
    ReplanFailed,
    RobotStatusChanged,
    TaskCancelled,
    TaskDispatched,
    TaskFailed,
    TaskFinished,
    TaskProgress,
    TaskStarted,
    event_adapter,
)
from sitetwin.twin.materials import materials_of

PLAN = Plan(tasks=[Assignment(id="T1", start_hours=0, end_hours=0.25, robots=["R1-1"])])
ORDER = TaskOrder(order_id="T1#1", task="T1", robots=("R1-1",), duration_hours=0.25)
SAMPLES: list[EventData] = [
    ProjectLoaded(project=paper_case_study(), materials=tuple(materials_of(paper_case_study()))),
    PlanAdopted(
        version=2, reason="r", plan=PLAN, diff=diff_plans(None, PLAN), at_hours=1, baseline=PLAN
    ),
    ReplanFailed(reason="r", message="m", at_hours=1),
    TaskDispatched(order=ORDER, plan_version=1),
    TaskCancelled(task="T1", order_id="T1#1", reason="x"),
    TaskStarted(task="T1", order_id="T1#1", robots=("R1-1",), seq=1),
    TaskProgress(task="T1", order_id="T1#1", fraction=0.5, seq=2),
    TaskFinished(task="T1", order_id="T1#1", robots=("R1-1",), seq=3),
    TaskFailed(task="T1", order_id="T1#1", robots=("R1-1",), reason="stuck", seq=4),
    RobotStatusChanged(robot="R1-1", status=RobotStatus.CHARGING, x=1, y=2, battery=0.5),
    MaterialStatusChanged(material="M-T1", status=MaterialStatus.ON_ORDER, eta_hours=2),
    DisruptionReported(disruption=DisruptionKind.ROBOT_BREAKDOWN, source="fleet", robot="R1-1"),
    ChangeApplied(changes=(SetDuration(task="T8", hours=2),), source="text", intervention="i1"),
    InterventionReceived(
        intervention="i1",
        text="window frame takes 2 h",
        preview=Preview(
            backend="rules",
            changes=(SetDuration(task="T8", hours=2),),
            evidence=(Evidence(text="2 h", span=(19, 22), confidence=0.9),),
        ),
    ),
    InterventionConfirmed(intervention="i1"),
    InterventionRejected(intervention="i1", reason="no"),
]


@pytest.mark.parametrize("data", SAMPLES, ids=lambda d: d.type)
def test_every_event_round_trips_through_json(data: EventData) -> None:
    event = Event(
        site="s", revision=1, at_hours=0.5, wall_time=datetime.now(UTC), key="k", data=data
    )
    again = event_adapter.validate_json(event_adapter.dump_json(event))
    assert again == event and again.type == data.type


def test_every_type_has_a_sample() -> None:
    types = {d.type for d in SAMPLES}
    assert len(types) == len(SAMPLES) == 16


@pytest.mark.parametrize("module", [sitetwin.twin, sitetwin.fleet])
def test_the_public_names_exist(module: object) -> None:
    names = module.__all__  # type: ignore[attr-defined]
    assert names == sorted(names, key=lambda n: (not n.isupper(), n[0].islower(), n))
    for name in names:
        assert hasattr(module, name), name
