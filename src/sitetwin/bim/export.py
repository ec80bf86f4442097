"""Plan -> IFC 4D schedule: one IfcWorkSchedule, an IfcTask per task, robots as equipment.

Each task gets Identification = task id, an IfcTaskTime whose ScheduleStart / ScheduleFinish /
ScheduleDuration are set directly from the plan (the calendar-aware editing API would snap them
to working days), FINISH_START IfcRelSequences for its precedences, its products (from the
``BimLink``) as outputs, and the robot types of its team as IfcConstructionEquipmentResources.
``Pset_SiteTwinTask`` / ``Pset_SiteTwinRobotType`` keep what IFC has no attribute for
(requirements, nominal durations, capabilities, fleet), so re-importing the file gives the
project back. Linked products start in ``Pset_SiteTwinStatus`` State ``unbuilt``.

With a model, the schedule goes into a copy of it (IFC4 / IFC4X3); without, into a minimal IFC4
file. GlobalIds are derived from the inputs: the same export twice gives the same ids.
"""

from __future__ import annotations

import hashlib
import uuid
from datetime import datetime, timedelta
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict

from sitetwin.bim._files import atomic_write, sha256_file
from sitetwin.bim._ifc import (
    TASK_PSET,
    Entity,
    format_datetime,
    format_duration,
    ifcopenshell,
    open_model,
    set_pset,
)
from sitetwin.bim.errors import LinkError, PlanMismatchError, UnsupportedSchemaError
from sitetwin.bim.importer import ROBOT_TYPE_PSET, SITETWIN_PURPOSE, format_amounts
from sitetwin.bim.links import BimLink
from sitetwin.domain.models import Plan, Project
from sitetwin.errors import SiteTwinError
from sitetwin.plan.check import check

__all__ = [
    "MODEL_PSET",
    "STATUS_PSET",
    "ExportSummary",
    "TaskStatus",
    "bump_revision",
    "export_schedule",
    "read_revision",
    "validation_errors",
    "write_schedule",
]

STATUS_PSET = "Pset_SiteTwinStatus"
"""On products: State (unbuilt / in progress / as-built), Robot, Time, Task."""
MODEL_PSET = "Pset_SiteTwinModel"
"""On the IfcProject: Revision (incremented by every sitetwin write) and Updated."""
WRITE_SCHEMAS = ("IFC4", "IFC4X3")
_NAMESPACE = uuid.UUID("0d3cbd5e-52f1-4d7b-9a53-4a1c2f1a7c11")


class TaskStatus:
    """IfcTask.Status labels sitetwin writes."""

    NOT_STARTED = "NOT STARTED"
    STARTED = "IN PROGRESS"
    COMPLETED = "COMPLETED"


class ExportSummary(BaseModel):
    """What an export wrote."""

    model_config = ConfigDict(frozen=True)

    path: str
    bytes: int
    tasks: int
    sequences: int
    products: int
    resources: int
    revision: int
    schedule_start: str
    schedule_finish: str


def validation_errors(model: Entity) -> list[str]:
    """Schema errors of an IFC file per ``ifcopenshell.validate`` (empty when it is valid)."""
    import ifcopenshell.validate

    make_logger: Any = ifcopenshell.validate.json_logger  # untyped in ifcopenshell
    logger = make_logger()
    ifcopenshell.validate.validate(model, logger)
    return [
        f"{s.get('instance', '')}: {s['message']}"
        for s in logger.statements
        if s.get("level") in ("error", "ERROR", "critical")
    ]


def _check_plan(project: Project, plan: Plan, plan_path: str, project_path: str) -> None:
    """The plan must be a valid plan of this project (same tasks, robots, rules)."""
    violations = check(project, plan)
    if violations:
        more = f" (+{len(violations) - 1} more)" if len(violations) > 1 else ""
        raise PlanMismatchError(
            f"{plan_path}: not a plan of {project_path}: {violations[0].message}{more}",
        )


def _base_file(model: str | Path | None, project: Project) -> Any:
    if model is not None:
        f = open_model(model)
        if f.schema not in WRITE_SCHEMAS:
            raise UnsupportedSchemaError(
                f"cannot add an IFC4 schedule to a {f.schema_identifier} model "
                f"(sitetwin writes into {', '.join(WRITE_SCHEMAS)}); export without --model",
                path=str(model),
            )
        if not f.by_type("IfcProject"):
            raise UnsupportedSchemaError("the model has no IfcProject", path=str(model))
        return f
    f = ifcopenshell.api.project.create_file(version="IFC4")
    ifcopenshell.api.root.create_entity(f, ifc_class="IfcProject", name=project.name)
    units = [
        ifcopenshell.api.unit.add_si_unit(f, unit_type=unit_type)
        for unit_type in ("LENGTHUNIT", "TIMEUNIT")
    ]
    ifcopenshell.api.unit.assign_unit(f, units=units)
    return f


def read_revision(f: Any) -> int:
    """The revision stored on the model's IfcProject (0 if sitetwin never wrote it)."""
    projects = f.by_type("IfcProject")
    props = ifcopenshell.util.element.get_pset(projects[0], MODEL_PSET) if projects else None
    value = (props or {}).get("Revision")
    return value if isinstance(value, int) else 0


def bump_revision(f: Any, when: datetime) -> int:
    """Increment the model revision stored on the IfcProject; returns the new one."""
    revision = read_revision(f) + 1
    set_pset(
        f,
        f.by_type("IfcProject")[0],
        MODEL_PSET,
        {"Revision": revision, "Updated": format_datetime(when)},
    )
    return revision


def _seed(project: Project, plan: Plan, start: datetime, model: str | Path | None) -> str:
    h = hashlib.sha256()
    h.update(project.model_dump_json().encode())
    h.update(plan.model_dump_json().encode())
    h.update(start.isoformat().encode())
    if model is not None:
        h.update(sha256_file(model).encode())
    return h.hexdigest()


def _fix_guids(f: Any, first_new_id: int, seed: str) -> None:
    """Deterministic GlobalIds for the entities this export created."""
    for entity in sorted(f.by_type("IfcRoot"), key=lambda e: e.id()):
        if entity.id() >= first_new_id:
            key = uuid.uuid5(_NAMESPACE, f"{seed}/{entity.id()}")
            entity.GlobalId = ifcopenshell.guid.compress(key.hex)


def export_schedule(
    project: Project,
    plan: Plan,
    *,
    start: datetime,
    model: str | Path | None = None,
    link: BimLink | None = None,
    name: str | None = None,
    created: datetime | None = None,
    plan_path: str = "plan",
    project_path: str = "project",
) -> tuple[Any, ExportSummary]:
    """The plan as an IFC file in memory (an ``ifcopenshell.file``) and a summary.

    ``start`` is the wall-clock time of plan hour 0. ``link`` gives the products of each task;
    they must exist in ``model``. Raises ``PlanMismatchError`` for a plan of another project.
    """
    _check_plan(project, plan, plan_path, project_path)
    created = created or datetime.now().replace(microsecond=0)
    f = _base_file(model, project)
    first_new_id = max((e.id() for e in f), default=0) + 1
    products_of = _resolve_products(f, project, link, str(model) if model else None)

    finish = start + timedelta(hours=plan.makespan_hours)
    ws = ifcopenshell.api.sequence.add_work_schedule(
        f,
        name=name or f"{project.name}: plan",
        predefined_type="PLANNED",
        start_time=format_datetime(start),
    )
    ws.Purpose = SITETWIN_PURPOSE
    ws.CreationDate = format_datetime(created)
    ws.StartTime = format_datetime(start)
    ws.FinishTime = format_datetime(finish)

    resources = _robot_resources(f, project)
    tasks: dict[str, Entity] = {}
    by_id = plan.by_id
    for a in (by_id[tid] for tid in project.tasks):  # project order: a re-import keeps it
        task = project.tasks[a.id]
        ifc_task = ifcopenshell.api.sequence.add_task(
            f,
            work_schedule=ws,
            name=task.name or a.id,
            description=task.description or None,
            identification=a.id,
            predefined_type="CONSTRUCTION",
        )
        ifc_task.Status = TaskStatus.NOT_STARTED
        time = ifcopenshell.api.sequence.add_task_time(f, task=ifc_task)
        time.DurationType = "ELAPSEDTIME"
        time.ScheduleStart = format_datetime(start + timedelta(hours=a.start_hours))
        time.ScheduleFinish = format_datetime(start + timedelta(hours=a.end_hours))
        time.ScheduleDuration = format_duration(a.end_hours - a.start_hours)
        props: dict[str, Any] = {
            "Requires": format_amounts(task.requires),
            "DurationHours": float(task.duration_hours),
            "Robots": ", ".join(a.robots),
        }
        if task.duration_hours_by_type:
            props["DurationByType"] = format_amounts(task.duration_hours_by_type)
        if task.template:
            props["Template"] = task.template
        if task.release_hours:
            props["ReleaseHours"] = float(task.release_hours)
        if task.deadline_hours is not None:
            props["DeadlineHours"] = float(task.deadline_hours)
        set_pset(f, ifc_task, TASK_PSET, props)
        for robot_type in dict.fromkeys(project.robot_by_id[r].type for r in a.robots):
            ifcopenshell.api.sequence.assign_process(
                f, relating_process=ifc_task, related_object=resources[robot_type]
            )
        tasks[a.id] = ifc_task

    sequences = 0
    for tid, task in project.tasks.items():
        for pred in task.after:
            f.create_entity(
                "IfcRelSequence",
                GlobalId=ifcopenshell.guid.new(),
                RelatingProcess=tasks[pred],
                RelatedProcess=tasks[tid],
                SequenceType="FINISH_START",
            )
            sequences += 1

    linked: dict[int, Entity] = {}
    for tid, elements in products_of.items():
        for element in elements:
            ifcopenshell.api.sequence.assign_product(
                f, relating_product=element, related_object=tasks[tid]
            )
            linked[element.id()] = element
    for element in linked.values():
        if not ifcopenshell.util.element.get_pset(element, STATUS_PSET):
            set_pset(f, element, STATUS_PSET, {"State": "unbuilt"})

    revision = bump_revision(f, created)
    for rel in f.by_type("IfcRelDeclares"):  # a SET: ifcopenshell fills it in hash order
        rel.RelatedDefinitions = sorted(rel.RelatedDefinitions, key=lambda e: e.id())
    _fix_guids(f, first_new_id, _seed(project, plan, start, model))
    summary = ExportSummary(
        path="",
        bytes=0,
        tasks=len(tasks),
        sequences=sequences,
        products=len(linked),
        resources=len(resources),
        revision=revision,
        schedule_start=format_datetime(start),
        schedule_finish=format_datetime(finish),
    )
    return f, summary


def _resolve_products(
    f: Any, project: Project, link: BimLink | None, model: str | None
) -> dict[str, list[Entity]]:
    """The model's products for each task of the link; every one must exist."""
    if link is None or model is None:
        return {}
    out: dict[str, list[Entity]] = {}
    for tid, gids in link.products.items():
        if tid not in project.tasks:
            continue
        for gid in gids:
            try:
                element = f.by_guid(gid)
            except RuntimeError:
                raise LinkError(
                    f"product {gid} of task {tid} is not in {model} (links from {link.model})",
                    path=model,
                ) from None
            out.setdefault(tid, []).append(element)
    return out


def _robot_resources(f: Any, project: Project) -> dict[str, Entity]:
    """One IfcConstructionEquipmentResource per robot type, with capabilities and count."""
    out: dict[str, Entity] = {}
    for rid, robot_type in project.robot_types.items():
        resource = ifcopenshell.api.resource.add_resource(
            f, ifc_class="IfcConstructionEquipmentResource", name=robot_type.name or rid
        )
        resource.Identification = rid
        if robot_type.description:
            resource.Description = robot_type.description
        props: dict[str, Any] = {"Capabilities": format_amounts(robot_type.capabilities)}
        count = project.fleet.get(rid) if project.fleet is not None else robot_type.count
        if count is not None:
            props["Count"] = count
        set_pset(f, resource, ROBOT_TYPE_PSET, props)
        out[rid] = resource
    return out


def write_schedule(
    out: str | Path,
    project: Project,
    plan: Plan,
    *,
    start: datetime,
    model: str | Path | None = None,
    link: BimLink | None = None,
    name: str | None = None,
    created: datetime | None = None,
    plan_path: str = "plan",
    project_path: str = "project",
    validate: bool = True,
) -> ExportSummary:
    """Export and write atomically; with ``validate`` the file must pass ifcopenshell.validate."""
    created = created or datetime.now().replace(microsecond=0)
    f, summary = export_schedule(
        project,
        plan,
        start=start,
        model=model,
        link=link,
        name=name,
        created=created,
        plan_path=plan_path,
        project_path=project_path,
    )
    f.header.file_name.name = Path(out).name
    f.header.file_name.time_stamp = format_datetime(created)
    if validate and (errors := validation_errors(f)):
        raise SiteTwinError(f"export would not be valid IFC: {errors[0]} ({len(errors)} errors)")
    data = f.to_string().encode()
    atomic_write(out, data)
    return summary.model_copy(update={"path": str(out), "bytes": len(data)})
