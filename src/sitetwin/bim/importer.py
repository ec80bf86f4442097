"""IFC -> sitetwin project: from the model's IfcWorkSchedule, or generated from its elements.

A schedule gives tasks (IfcTask, id = Identification or Name), durations (IfcTaskTime
ScheduleDuration, or start/finish), precedences (IfcRelSequence FINISH_START, summary tasks
expanded to their leaves, milestones bridged) and products (IfcRelAssignsToProduct outputs,
IfcRelAssignsToProcess inputs). What IFC has no place for — capability requirements, robot
types — comes from ``Pset_SiteTwinTask`` / ``Pset_SiteTwinRobotType`` (written by our export)
or from the mapping file. IFC2X3 (TaskId, IfcScheduleTimeControl) is read as well.
"""

from __future__ import annotations

from collections.abc import Callable
from collections.abc import Mapping as MappingABC
from pathlib import Path
from typing import Any, Literal, TypeVar

from pydantic import BaseModel, ConfigDict, ValidationError

from sitetwin.bim._files import sha256_file
from sitetwin.bim._ifc import (
    TASK_PSET,
    Entity,
    describe,
    ident,
    open_model,
    parse_datetime,
    parse_duration_hours,
    pset,
)
from sitetwin.bim.errors import ScheduleCycleError, ScheduleError
from sitetwin.bim.generate import Generated, generate_tasks
from sitetwin.bim.links import BimLink, ElementRef
from sitetwin.bim.mapping import Mapping, load_mapping
from sitetwin.domain.models import Project, RobotType, Task
from sitetwin.domain.validation import find_cycle
from sitetwin.errors import FileFormatError, InputError

__all__ = [
    "ROBOT_TYPE_PSET",
    "SITETWIN_PURPOSE",
    "ImportResult",
    "format_amounts",
    "import_model",
    "parse_amounts",
]

ROBOT_TYPE_PSET = "Pset_SiteTwinRobotType"
SITETWIN_PURPOSE = "sitetwin plan"
"""IfcWorkSchedule.Purpose of the schedules sitetwin exports (how write-back finds them)."""

Source = Literal["auto", "schedule", "elements"]
T = TypeVar("T")


class ImportResult(BaseModel):
    """A project read from IFC and its BIM side table."""

    model_config = ConfigDict(frozen=True)

    project: Project
    link: BimLink
    source: Literal["schedule", "elements"]
    schedule: str | None = None
    """``#12 IfcWorkSchedule 'Construction'`` when read from a schedule."""


def parse_amounts(text: str) -> dict[str, int]:
    """``"high_payload, normal_gripper=2"`` -> {"high_payload": 1, "normal_gripper": 2}."""
    out: dict[str, int] = {}
    for part in text.replace(";", ",").split(","):
        if not part.strip():
            continue
        name, _, amount = part.partition("=")
        out[name.strip()] = int(amount) if amount.strip() else 1
    return out


def format_amounts(amounts: MappingABC[str, int | float]) -> str:
    """The inverse of ``parse_amounts`` (amount 1 left implicit)."""
    return ", ".join(k if v == 1 else f"{k}={v:g}" for k, v in amounts.items())


def _parsed(
    entity: Entity,
    pset_name: str,
    prop: str,
    parse: Callable[[str], T],
    props: dict[str, Any],
    path: str,
) -> T:
    """A property parsed, or a ``ScheduleError`` naming entity, property set and property."""
    try:
        return parse(props[prop])
    except ValueError as e:
        raise ScheduleError(
            f"{describe(entity)}: {pset_name}.{prop} {props[prop]!r}: {e}", path=path
        ) from None


def _parse_numbers(text: str) -> dict[str, float]:
    out: dict[str, float] = {}
    for part in text.replace(";", ",").split(","):
        if part.strip():
            name, _, value = part.partition("=")
            out[name.strip()] = float(value)
    return out


# --- schedules -----------------------------------------------------------------------------


def _schedule_tasks(ws: Entity) -> list[Entity]:
    """Every task of a work schedule, nested ones included, in a stable order."""
    roots = [o for rel in ws.Controls or () for o in rel.RelatedObjects if o.is_a("IfcTask")]
    out: list[Entity] = []
    seen: set[int] = set()
    stack = list(reversed(roots))
    while stack:
        task = stack.pop()
        if task.id() in seen:
            continue
        seen.add(task.id())
        out.append(task)
        stack.extend(reversed(_children(task)))
    return out


def _children(task: Entity) -> list[Entity]:
    rels = getattr(task, "IsNestedBy", None) or getattr(task, "IsDecomposedBy", None) or ()
    return [
        o
        for rel in rels
        if rel.is_a("IfcRelNests")
        for o in rel.RelatedObjects
        if o.is_a("IfcTask")
    ]


def _pick_schedule(model: Entity, path: str, wanted: str | None) -> Entity | None:
    schedules = [ws for ws in model.by_type("IfcWorkSchedule") if _schedule_tasks(ws)]
    if wanted is not None:
        for ws in schedules:
            if wanted in (ws.Name, ident(ws), str(ws.GlobalId), f"#{ws.id()}"):
                return ws
        listing = ", ".join(describe(ws) for ws in schedules) or "none with tasks"
        raise ScheduleError(f"no work schedule {wanted!r} (there are: {listing})", path=path)
    if len(schedules) <= 1:
        return schedules[0] if schedules else None
    ours = [ws for ws in schedules if getattr(ws, "Purpose", None) == SITETWIN_PURPOSE]
    if ours:
        return max(ours, key=lambda ws: ws.id())
    listing = ", ".join(describe(ws) for ws in schedules)
    raise ScheduleError(f"several work schedules ({listing}); choose one (--schedule)", path=path)


def _time_control_2x3(task: Entity) -> Entity | None:
    for rel in task.HasAssignments or ():
        if rel.is_a("IfcRelAssignsTasks") and rel.TimeForTask is not None:
            return rel.TimeForTask
    return None


def _duration(
    task: Entity, props: dict[str, Any], template: Any, path: str, days: tuple[float, float]
) -> float:
    """Hours of a leaf task, from the most specific source there is."""
    if isinstance(props.get("DurationHours"), int | float):
        return float(props["DurationHours"])
    where = describe(task)
    time = getattr(task, "TaskTime", None)
    try:
        if time is not None:  # IFC4: IfcTaskTime, ISO 8601 text
            per_day = days[1] if time.DurationType == "WORKTIME" else days[0]
            if time.ScheduleDuration:
                return parse_duration_hours(time.ScheduleDuration, per_day)
            if time.ScheduleStart and time.ScheduleFinish:
                delta = parse_datetime(time.ScheduleFinish) - parse_datetime(time.ScheduleStart)
                return delta.total_seconds() / 3600
        control = _time_control_2x3(task)  # IFC2X3: IfcScheduleTimeControl, seconds
        if control is not None and control.ScheduleDuration is not None:
            return float(control.ScheduleDuration) / 3600
    except ValueError as e:
        raise ScheduleError(f"{where}: {e}", path=path) from None
    if template is not None:
        return float(template.duration_hours)
    raise ScheduleError(
        f"{where}: no duration (IfcTaskTime.ScheduleDuration or ScheduleStart/Finish)", path=path
    )


def _is_milestone(task: Entity) -> bool:
    return bool(getattr(task, "IsMilestone", False))


def _sequences(tasks: list[Entity], path: str) -> list[tuple[Entity, Entity]]:
    """FINISH_START pairs between tasks of the schedule; anything else is refused."""
    members = {t.id() for t in tasks}
    rels = {rel.id(): rel for task in tasks for rel in task.IsPredecessorTo or ()}
    pairs: list[tuple[Entity, Entity]] = []
    for rel in (rels[k] for k in sorted(rels)):  # file order: the order they were written
        task, succ = rel.RelatingProcess, rel.RelatedProcess
        if succ.id() not in members:
            continue
        kind = rel.SequenceType
        if kind not in (None, "FINISH_START", "NOTDEFINED"):
            raise ScheduleError(
                f"{describe(rel)} {describe(task)} -> {describe(succ)}: sequence type {kind} "
                "is not supported (only FINISH_START)",
                path=path,
            )
        if _lag_hours(rel):
            raise ScheduleError(
                f"{describe(rel)}: a time lag is not supported (FINISH_START without lag only)",
                path=path,
            )
        pairs.append((task, succ))
    return pairs


def _lag_hours(rel: Entity) -> float:
    lag = rel.TimeLag
    if lag is None:
        return 0.0
    if isinstance(lag, int | float):  # IFC2X3: IfcTimeMeasure
        return float(lag)
    value = lag.LagValue
    inner = getattr(value, "wrappedValue", value)
    if isinstance(inner, str):
        try:
            return parse_duration_hours(inner)
        except ValueError:
            return 1.0
    return float(inner or 0.0)


def _products(task: Entity) -> list[Entity]:
    outputs = [
        rel.RelatingProduct
        for rel in task.HasAssignments or ()
        if rel.is_a("IfcRelAssignsToProduct") and rel.RelatingProduct.is_a("IfcProduct")
    ]
    inputs = [
        o for rel in task.OperatesOn or () for o in rel.RelatedObjects if o.is_a("IfcProduct")
    ]
    return list({p.id(): p for p in outputs + inputs}.values())


def _leaves(task: Entity) -> list[Entity]:
    kids = _children(task)
    return [leaf for k in kids for leaf in _leaves(k)] if kids else [task]


def _read_schedule(
    ws: Entity, path: str, mapping: Mapping | None, days: tuple[float, float]
) -> tuple[dict[str, Task], dict[str, list[Entity]], dict[str, Entity]]:
    """Tasks, their products, and the IfcTask behind each id."""
    tasks = _schedule_tasks(ws)
    ids: dict[int, str] = {}
    by_id: dict[str, Entity] = {}
    for task in tasks:
        tid = ident(task) or (task.Name or "").strip() or f"#{task.id()}"
        if tid in by_id:
            raise ScheduleError(
                f"task id {tid!r} used by {describe(by_id[tid])} and {describe(task)}; "
                "give each IfcTask a unique Identification",
                path=path,
            )
        ids[task.id()], by_id[tid] = tid, task

    # Precedences between leaves: summary tasks stand for all their leaves.
    after: dict[str, list[str]] = {ids[t.id()]: [] for t in tasks}
    for pred, succ in _sequences(tasks, path):
        for a in _leaves(pred):
            for b in _leaves(succ):
                if ids[a.id()] not in after[ids[b.id()]]:
                    after[ids[b.id()]].append(ids[a.id()])
    leaves = [t for t in tasks if not _children(t)]
    leaf_ids = [ids[t.id()] for t in leaves]
    after = {tid: after[tid] for tid in leaf_ids}
    cycle = find_cycle(after)
    if cycle:
        named = " -> ".join(f"{tid} (#{by_id[tid].id()})" for tid in cycle)
        raise ScheduleCycleError(f"IfcRelSequence cycle {named}", path=path, cycle=cycle)

    out: dict[str, Task] = {}
    products: dict[str, list[Entity]] = {}
    milestones: set[str] = set()
    for task in leaves:
        tid = ids[task.id()]
        props = pset(task, TASK_PSET)
        key = mapping.template_for(tid, task.Name) if mapping else None
        template = mapping.templates[key] if mapping and key else None
        hours = _duration(task, props, template, path, days)
        if _is_milestone(task) or hours == 0:
            milestones.add(tid)
            continue
        if hours < 0:
            raise ScheduleError(f"{describe(task)}: negative duration", path=path)
        if isinstance(props.get("Requires"), str):
            requires = _parsed(task, TASK_PSET, "Requires", parse_amounts, props, path)
        elif template is not None:
            requires = dict(template.requires)
        else:
            raise ScheduleError(
                f"{describe(task)}: no requirements ({TASK_PSET}.Requires, or a mapping "
                "template with this Identification or name)",
                path=path,
            )
        by_type = (
            _parsed(task, TASK_PSET, "DurationByType", _parse_numbers, props, path)
            if isinstance(props.get("DurationByType"), str)
            else dict(template.duration_hours_by_type if template else {})
        )
        fields: dict[str, Any] = {
            "name": task.Name or (template.name if template else tid),
            "description": task.Description or "",
            "duration_hours": hours,
            "duration_hours_by_type": by_type,
            "requires": requires,
            "after": after[tid],
        }
        for prop, name in (("ReleaseHours", "release_hours"), ("DeadlineHours", "deadline_hours")):
            if isinstance(props.get(prop), int | float):
                fields[name] = float(props[prop])
        template_id = props.get("Template") if isinstance(props.get("Template"), str) else None
        if template_id is None and key is not None and key != tid:
            template_id = key
        fields["template"] = template_id
        if template and template.aliases:
            fields["aliases"] = list(template.aliases)
        try:
            out[tid] = Task.model_validate(fields)
        except ValidationError as e:
            first = e.errors()[0]
            where = ".".join(map(str, first["loc"]))
            raise ScheduleError(f"{describe(task)}: {where}: {first['msg']}", path=path) from None
        products[tid] = _products(task)
        for parent in _ancestors(task):
            products[tid] += [p for p in _products(parent) if p not in products[tid]]
    out = _bridge_milestones(out, after, milestones)
    for tid, task_model in out.items():
        if task_model.template is not None and task_model.template not in out:
            out[tid] = task_model.model_copy(update={"template": None})
    return out, products, {tid: by_id[tid] for tid in out}


def _ancestors(task: Entity) -> list[Entity]:
    out: list[Entity] = []
    while True:
        nests = getattr(task, "Nests", None) or ()
        parents = [r.RelatingObject for r in nests if r.RelatingObject.is_a("IfcTask")]
        if not parents:
            return out
        task = parents[0]
        out.append(task)


def _bridge_milestones(
    tasks: dict[str, Task], after: dict[str, list[str]], milestones: set[str]
) -> dict[str, Task]:
    """Drop zero-length tasks, keeping the order they impose (pred -> milestone -> succ)."""
    if not milestones:
        return tasks

    def real_preds(tid: str, seen: frozenset[str] = frozenset()) -> list[str]:
        out: list[str] = []
        for p in after[tid]:
            if p in milestones:
                if p not in seen:
                    out += [q for q in real_preds(p, seen | {p}) if q not in out]
            elif p not in out:
                out.append(p)
        return out

    return {tid: task.model_copy(update={"after": real_preds(tid)}) for tid, task in tasks.items()}


def _robot_types(model: Entity, path: str) -> tuple[dict[str, RobotType], dict[str, int]]:
    """Robot types (and counts) from equipment resources carrying ``Pset_SiteTwinRobotType``."""
    types: dict[str, RobotType] = {}
    counts: dict[str, int] = {}
    for resource in model.by_type("IfcConstructionEquipmentResource"):
        props = pset(resource, ROBOT_TYPE_PSET)
        if not isinstance(props.get("Capabilities"), str):
            continue
        rid = ident(resource) or resource.Name
        types[rid] = RobotType(
            name=resource.Name or "",
            description=resource.Description or "",
            capabilities=_parsed(
                resource, ROBOT_TYPE_PSET, "Capabilities", parse_amounts, props, path
            ),
        )
        if isinstance(props.get("Count"), int):
            counts[rid] = props["Count"]
    return types, counts


# --- the entry point -----------------------------------------------------------------------


def _project(
    path: str,
    name: str,
    capabilities: dict[str, str],
    robot_types: dict[str, RobotType],
    tasks: dict[str, Task],
    fleet: dict[str, int] | None,
) -> Project:
    """Build and validate the project; its errors name the model file."""
    if not robot_types:
        raise FileFormatError(
            f"no robot types: the model has no {ROBOT_TYPE_PSET} resources; "
            "give a mapping file with robot_types",
            path=path,
        )
    try:
        return Project(
            name=name,
            capabilities=capabilities,
            robot_types=robot_types,
            tasks=tasks,
            fleet=fleet,
        )
    except InputError as e:
        raise FileFormatError(
            str(e.args[0]).removeprefix(f"{e.field}: "), path=path, field=e.field
        ) from None
    except ValidationError as e:
        first = e.errors()[0]
        field = ".".join(map(str, first["loc"])) or None
        raise FileFormatError(first["msg"], path=path, field=field) from None


def _element_cycle(generated: Generated, path: str) -> None:
    cycle = find_cycle({tid: t.after for tid, t in generated.tasks.items()})
    if cycle:
        named = " -> ".join(f"{t} ({describe(generated.element_of[t])})" for t in cycle)
        raise ScheduleCycleError(f"mapping makes a cycle {named}", path=path, cycle=cycle)


def import_model(
    path: str | Path,
    mapping: Mapping | str | Path | None = None,
    fleet: MappingABC[str, int] | None = None,
    *,
    source: Source = "auto",
    schedule: str | None = None,
    day_hours: float = 24.0,
    work_day_hours: float = 8.0,
) -> ImportResult:
    """Read an IFC model as a project.

    ``source="auto"`` uses the model's work schedule if it has one (``schedule`` picks one
    by name, Identification, GlobalId or ``#id``), else generates tasks from its elements
    with ``mapping``. ``fleet`` (robot counts per type) beats the mapping's, which beats the
    counts stored on robot-type resources. ``P1D`` lasts ``day_hours``, or ``work_day_hours``
    in a task time whose DurationType is WORKTIME.
    """
    p = str(path)
    rules = load_mapping(mapping) if isinstance(mapping, str | Path) else mapping
    model = open_model(p)
    ws = _pick_schedule(model, p, schedule) if source != "elements" else None
    if source == "schedule" and ws is None:
        raise ScheduleError("no IfcWorkSchedule with tasks", path=p)
    types, counts = _robot_types(model, p)
    if rules is not None:
        types.update(rules.robot_types)
    ifc_tasks: dict[str, str] = {}
    if ws is not None:
        tasks, entities, task_entities = _read_schedule(ws, p, rules, (day_hours, work_day_hours))
        products = {tid: [e.GlobalId for e in es] for tid, es in entities.items()}
        elements = {e.GlobalId: e for es in entities.values() for e in es}
        ifc_tasks = {tid: e.GlobalId for tid, e in task_entities.items()}
    else:
        if rules is None:
            raise FileFormatError(
                "no IfcWorkSchedule with tasks; give a mapping file (--mapping) to generate "
                "tasks from the elements",
                path=p,
            )
        generated = generate_tasks(model, rules, p)
        if not generated.tasks:
            raise FileFormatError("no element matches a rule of the mapping", path=p)
        _element_cycle(generated, p)
        tasks, products = generated.tasks, generated.products
        elements = {e.GlobalId: e for e in generated.element_of.values()}
    chosen_fleet = (
        dict(fleet)
        if fleet is not None
        else (dict(rules.fleet) if rules and rules.fleet is not None else counts or None)
    )
    ifc_project = (model.by_type("IfcProject") or [None])[0]
    name = (rules.name if rules else None) or getattr(ifc_project, "Name", None) or Path(p).stem
    project = _project(
        p,
        name,
        dict(rules.capabilities) if rules else {},
        types,
        tasks,
        chosen_fleet,
    )
    link = BimLink(
        model=Path(p).name,
        model_sha256=sha256_file(p),
        ifc_schema=model.schema_identifier,
        products=products,
        elements={
            gid: ElementRef(ifc_class=e.is_a(), name=getattr(e, "Name", None))
            for gid, e in elements.items()
        },
        ifc_tasks=ifc_tasks,
    )
    return ImportResult(
        project=project,
        link=link,
        source="schedule" if ws is not None else "elements",
        schedule=describe(ws) if ws is not None else None,
    )
