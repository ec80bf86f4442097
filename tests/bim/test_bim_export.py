"""Plan -> IFC 4D schedule: valid IFC, exact times, and a lossless round trip."""

from __future__ import annotations

import shutil
from datetime import datetime
from pathlib import Path
from typing import Any

import pytest
from bimtest import CREATED, DEMO, START, Solved, by_identification, ifc2x3_model

from sitetwin.bim._ifc import ifcopenshell, open_model, pset
from sitetwin.bim.errors import LinkError, PlanMismatchError, UnsupportedSchemaError
from sitetwin.bim.export import STATUS_PSET, validation_errors, write_schedule
from sitetwin.bim.importer import import_model
from sitetwin.bim.links import BimLink
from sitetwin.domain import paper_case_study
from sitetwin.domain.models import Assignment, Plan
from sitetwin.plan.check import assert_valid


def test_round_trip_keeps_tasks_durations_precedences(solved: Solved) -> None:
    """import -> solve -> export -> import gives the same project and product links."""
    again = import_model(solved.schedule)
    original = solved.imported.project
    assert again.source == "schedule"
    assert list(again.project.tasks) == list(original.tasks)
    assert again.project.tasks == original.tasks
    assert again.project.robot_types == original.robot_types
    assert again.project.fleet == original.fleet
    assert again.link.products == solved.imported.link.products
    assert_valid(again.project, solved.plan)


def test_export_is_valid_ifc(solved: Solved) -> None:
    model = open_model(solved.schedule)
    assert validation_errors(model) == []
    assert model.schema == "IFC4"


@pytest.mark.filterwarnings(
    # ifcopenshell's express rule runner leaves its rule file open (ResourceWarning)
    "ignore:Exception ignored in.*express/rules:pytest.PytestUnraisableExceptionWarning"
)
def test_export_passes_express_rules(solved: Solved) -> None:
    import ifcopenshell.validate

    logger = ifcopenshell.validate.json_logger()  # type: ignore[no-untyped-call]
    ifcopenshell.validate.validate(str(solved.schedule), logger, express_rules=True)
    assert logger.statements == []


def test_task_times_are_the_plan(solved: Solved) -> None:
    """ScheduleStart/Finish are plan hours from the start, to the second, not snapped."""
    model = open_model(solved.schedule)
    (ws,) = model.by_type("IfcWorkSchedule")
    assert (ws.PredefinedType, ws.Purpose) == ("PLANNED", "sitetwin plan")
    assert ws.StartTime == "2025-01-06T08:00:00"
    assert ws.FinishTime == "2025-01-06T13:15:00"  # the case study's 5.25 h
    for a in solved.plan.tasks:
        task = by_identification(model, a.id)
        time = task.TaskTime
        assert datetime.fromisoformat(time.ScheduleStart) == START + (a.start_hours * _HOUR)
        assert datetime.fromisoformat(time.ScheduleFinish) == START + (a.end_hours * _HOUR)
        assert task.Status == "NOT STARTED"
        robots = pset(task, "Pset_SiteTwinTask")["Robots"].split(", ")
        assert robots == a.robots
        resources: set[Any] = ifcopenshell.util.sequence.get_task_resources(task)
        assert {r.Identification for r in resources} == {rid.split("-")[0] for rid in a.robots}
        assert all(r.is_a("IfcConstructionEquipmentResource") for r in resources)


_HOUR = datetime(2000, 1, 1, 1) - datetime(2000, 1, 1)


def test_sequences_and_products(solved: Solved) -> None:
    model = open_model(solved.schedule)
    project = solved.imported.project
    pairs = {
        (r.RelatingProcess.Identification, r.RelatedProcess.Identification, r.SequenceType)
        for r in model.by_type("IfcRelSequence")
    }
    assert pairs == {
        (p, t, "FINISH_START") for t, task in project.tasks.items() for p in task.after
    }
    for tid, gids in solved.imported.link.products.items():
        outputs = ifcopenshell.util.sequence.get_task_outputs(by_identification(model, tid))
        assert {o.GlobalId for o in outputs} == set(gids)
    states = {
        p.GlobalId: pset(p, STATUS_PSET).get("State")
        for p in model.by_type("IfcProduct")
        if pset(p, STATUS_PSET)
    }
    assert set(states) == {g for gids in solved.imported.link.products.values() for g in gids}
    assert set(states.values()) == {"unbuilt"}


def test_export_is_deterministic(solved: Solved, tmp_path: Path) -> None:
    a, b = tmp_path / "a.ifc", tmp_path / "b.ifc"
    project, link = solved.imported.project, solved.imported.link
    for out in (a, b):
        write_schedule(
            out, project, solved.plan, start=START, model=DEMO, link=link, created=CREATED
        )
    assert a.read_text().replace("a.ifc", "b.ifc") == b.read_text()


def test_without_model_a_minimal_ifc4(solved: Solved, tmp_path: Path) -> None:
    out = tmp_path / "only-schedule.ifc"
    summary = write_schedule(out, solved.imported.project, solved.plan, start=START)
    model = open_model(out)
    assert summary.products == 0 and summary.tasks == 18 and summary.bytes == out.stat().st_size
    assert validation_errors(model) == []
    assert not model.by_type("IfcWall") and len(model.by_type("IfcTask")) == 18
    assert import_model(out).project.tasks == solved.imported.project.tasks


def test_plan_of_another_project_writes_nothing(solved: Solved, tmp_path: Path) -> None:
    out = tmp_path / "out.ifc"
    out.write_bytes(b"keep me")
    other = solved.plan.model_copy(
        update={
            "tasks": [
                *solved.plan.tasks,
                Assignment(id="T99", start_hours=0, end_hours=1, robots=["R1-1"]),
            ]
        }
    )
    with pytest.raises(PlanMismatchError, match=r"plan.json: not a plan of site.yaml: .*T99"):
        write_schedule(
            out,
            solved.imported.project,
            other,
            start=START,
            plan_path="plan.json",
            project_path="site.yaml",
        )
    shorter = Plan(tasks=[a for a in solved.plan.tasks if a.id != "T14"])
    with pytest.raises(PlanMismatchError, match="T14"):
        write_schedule(out, solved.imported.project, shorter, start=START)
    assert out.read_bytes() == b"keep me"
    assert list(tmp_path.iterdir()) == [out]


def test_links_must_fit_the_model(solved: Solved, tmp_path: Path) -> None:
    link = solved.imported.link
    wrong = BimLink.model_validate(
        {**link.model_dump(), "products": {"T2": ["0000000000000000000000"]}}
    )
    out = tmp_path / "out.ifc"
    with pytest.raises(LinkError, match=r"product 0000000000000000000000 of task T2 is not in"):
        write_schedule(
            out, solved.imported.project, solved.plan, start=START, model=DEMO, link=wrong
        )
    assert not out.exists()


def test_no_schedule_into_ifc2x3(solved: Solved, tmp_path: Path) -> None:
    old = tmp_path / "old.ifc"
    ifc2x3_model(old, schedule=False)
    with pytest.raises(
        UnsupportedSchemaError, match="cannot add an IFC4 schedule to a IFC2X3 model"
    ):
        write_schedule(
            tmp_path / "out.ifc", solved.imported.project, solved.plan, start=START, model=old
        )


def test_case_study_file_exports_too(solved: Solved, tmp_path: Path) -> None:
    """The paper's project file (no BIM behind it) exports with the same plan."""
    out = tmp_path / "paper.ifc"
    shutil.copy(DEMO, tmp_path / "unused.ifc")
    summary = write_schedule(out, paper_case_study(), solved.plan, start=START)
    assert summary.sequences == 13 and summary.resources == 7


def test_ifc4x3_models_take_schedules(solved: Solved, tmp_path: Path) -> None:
    base = tmp_path / "ifc4x3.ifc"
    f = ifcopenshell.api.project.create_file(version="IFC4X3")
    ifcopenshell.api.root.create_entity(f, ifc_class="IfcProject", name="Alignment job")
    f.write(str(base))
    out = tmp_path / "out.ifc"
    write_schedule(out, solved.imported.project, solved.plan, start=START, model=base)
    model = open_model(out)
    assert model.schema_identifier == "IFC4X3_ADD2"
    assert validation_errors(model) == []
    assert import_model(out).project.tasks == solved.imported.project.tasks


def test_re_export_adds_a_newer_schedule(solved: Solved, tmp_path: Path) -> None:
    """A replan exported into the exported model: import and write-back use the newest."""
    from sitetwin.bim.asbuilt import mark_as_built

    project, link = solved.imported.project, solved.imported.link
    later = Plan(
        tasks=[
            a.model_copy(update={"start_hours": a.start_hours + 1, "end_hours": a.end_hours + 1})
            for a in solved.plan.tasks
        ]
    )
    out = tmp_path / "twice.ifc"
    write_schedule(out, project, later, start=START, model=solved.schedule, link=link)
    model = open_model(out)
    schedules = model.by_type("IfcWorkSchedule")
    assert len(schedules) == 2 and validation_errors(model) == []
    gids = [e.GlobalId for e in model.by_type("IfcRoot")]
    assert len(gids) == len(set(gids))
    again = import_model(out)
    assert again.schedule is not None and f"#{max(s.id() for s in schedules)}" in again.schedule
    a = later.by_id["T1"]
    mark_as_built(out, "T1", a.robots, START, START)
    model = open_model(out)
    newest = max(schedules, key=lambda s: s.id()).id()
    statuses = set()
    for task in (t for t in model.by_type("IfcTask") if t.Identification == "T1"):
        ws: Any = ifcopenshell.util.sequence.get_task_work_schedule(task)
        statuses.add((task.Status, ws.id()))
    assert statuses == {("COMPLETED", newest), ("NOT STARTED", min(s.id() for s in schedules))}
