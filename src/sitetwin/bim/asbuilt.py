"""As-built write-back: the twin reports a task done, the model records it.

``mark_as_built`` sets the IfcTask's Status, its IfcTaskTime ActualStart / ActualFinish /
ActualDuration / Completion and ``Pset_SiteTwinTask.ActualRobots``; on each product of the
task it sets ``Pset_SiteTwinStatus``: State (``as-built`` once every task of that product in
the schedule is completed, ``in progress`` before), Robot, Time and Task. Every write bumps
``Pset_SiteTwinModel.Revision`` on the IfcProject and replaces the file in one rename under a
lock, so a concurrent reader (the download route: ``current_model``) always gets a whole
model of one revision. Writing the same facts again changes nothing (the twin may replay its
event log).
"""

from __future__ import annotations

from collections.abc import Sequence
from datetime import datetime
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict

from sitetwin.bim._files import atomic_write, locked, sha256_bytes
from sitetwin.bim._ifc import (
    TASK_PSET,
    Entity,
    describe,
    format_datetime,
    format_duration,
    ident,
    ifcopenshell,
    open_model,
    parse_datetime,
    set_pset,
)
from sitetwin.bim.errors import (
    IfcFileError,
    RevisionConflictError,
    TaskNotInModelError,
    UnsupportedSchemaError,
)
from sitetwin.bim.export import STATUS_PSET, TaskStatus, bump_revision, read_revision
from sitetwin.bim.importer import SITETWIN_PURPOSE
from sitetwin.errors import InvalidValueError

__all__ = [
    "AS_BUILT",
    "IN_PROGRESS",
    "UNBUILT",
    "ModelSnapshot",
    "WriteBack",
    "current_model",
    "element_states",
    "mark_as_built",
    "mark_started",
    "model_revision",
    "schedule_start",
]

UNBUILT, IN_PROGRESS, AS_BUILT = "unbuilt", "in progress", "as-built"
"""Element layers of the paper's digital twin (``Pset_SiteTwinStatus.State``)."""


class WriteBack(BaseModel):
    """What one write-back did."""

    model_config = ConfigDict(frozen=True)

    task: str
    revision: int
    changed: bool
    """False when the model already said so (nothing written)."""
    products: dict[str, str]
    """GlobalId -> State of each product of the task after the write."""


class ModelSnapshot(BaseModel):
    """The current model as served by ``GET /api/sites/{site}/bim/model.ifc``."""

    model_config = ConfigDict(frozen=True)

    data: bytes
    filename: str
    sha256: str
    """A strong ETag."""
    revision: int
    media_type: str = "application/x-step"


def _task(model: Any, task_id: str, path: str) -> tuple[Entity, Entity | None]:
    """The IfcTask of a task id and its work schedule: sitetwin's newest schedule first."""
    ours = [
        ws
        for ws in model.by_type("IfcWorkSchedule")
        if getattr(ws, "Purpose", None) == SITETWIN_PURPOSE
    ]
    for ws in sorted(ours, key=lambda w: -w.id()):
        for task in _schedule_tasks(ws):
            if ident(task) == task_id:
                return task, ws
    found = [t for t in model.by_type("IfcTask") if ident(t) == task_id]
    if len(found) == 1:
        return found[0], ifcopenshell.util.sequence.get_task_work_schedule(found[0])
    if found:
        listing = ", ".join(describe(t) for t in found)
        raise TaskNotInModelError(f"{path}: task {task_id!r} is ambiguous ({listing})")
    raise TaskNotInModelError(f"{path}: no IfcTask with Identification {task_id!r}")


def _schedule_tasks(ws: Entity) -> list[Entity]:
    return list(ifcopenshell.util.sequence.get_work_schedule_tasks(ws))


def _products(task: Entity) -> list[Entity]:
    outputs = ifcopenshell.util.sequence.get_task_outputs(task)
    inputs = ifcopenshell.util.sequence.get_task_inputs(task)
    return sorted({p.id(): p for p in (*outputs, *inputs)}.values(), key=lambda p: p.id())


def _product_state(product: Entity, ws: Entity | None) -> str:
    """as-built when every task of the product (in this schedule) is completed."""
    inputs, outputs = ifcopenshell.util.sequence.get_tasks_for_product(product)
    tasks = [
        t
        for t in {t.id(): t for t in (*inputs, *outputs)}.values()
        if ws is None or ifcopenshell.util.sequence.get_task_work_schedule(t) == ws
    ]
    done = [t for t in tasks if t.Status == TaskStatus.COMPLETED]
    if tasks and len(done) == len(tasks):
        return AS_BUILT
    started = [t for t in tasks if t.Status in (TaskStatus.COMPLETED, TaskStatus.STARTED)]
    return IN_PROGRESS if started else UNBUILT


def _write(
    model_path: str | Path,
    task_id: str,
    robots: Sequence[str],
    status: str,
    actual_start: datetime,
    actual_finish: datetime | None,
    expected_revision: int | None,
) -> WriteBack:
    path = str(model_path)
    if actual_finish is not None and actual_finish < actual_start:
        raise InvalidValueError(
            f"actual finish {format_datetime(actual_finish)} is before the start "
            f"{format_datetime(actual_start)}",
            field="actual_finish",
        )
    if not Path(path).is_file():
        raise IfcFileError("no such file", path=path)
    with locked(path):
        model = open_model(path)
        if model.schema == "IFC2X3":
            raise UnsupportedSchemaError(
                "as-built write-back needs IFC4 task times (IfcTaskTime)", path=path
            )
        revision = read_revision(model)
        if expected_revision is not None and expected_revision != revision:
            raise RevisionConflictError(
                f"{path}: model is at revision {revision}, not {expected_revision}"
            )
        task, ws = _task(model, task_id, path)
        time = task.TaskTime or ifcopenshell.api.sequence.add_task_time(model, task=task)
        wanted: dict[str, Any] = {"ActualStart": format_datetime(actual_start)}
        if actual_finish is not None:
            wanted |= {
                "ActualFinish": format_datetime(actual_finish),
                "ActualDuration": format_duration(
                    (actual_finish - actual_start).total_seconds() / 3600
                ),
                "Completion": 1.0,
            }
        team = ", ".join(robots)
        when = format_datetime(actual_finish or actual_start)
        products = _products(task)
        # The task's own record decides: products were written with it (replays are no-ops).
        same = (
            task.Status == status
            and all(getattr(time, k) == v for k, v in wanted.items())
            and ifcopenshell.util.element.get_pset(task, TASK_PSET, "ActualRobots") == team
        )
        if same:
            return WriteBack(
                task=task_id,
                revision=revision,
                changed=False,
                products={p.GlobalId: _product_state(p, ws) for p in products},
            )
        task.Status = status
        for attr, value in wanted.items():
            setattr(time, attr, value)
        set_pset(model, task, TASK_PSET, {"ActualRobots": team})
        states: dict[str, str] = {}
        for product in products:
            state = _product_state(product, ws)
            set_pset(
                model,
                product,
                STATUS_PSET,
                {"State": state, "Robot": team, "Time": when, "Task": task_id},
            )
            states[product.GlobalId] = state
        new_revision = bump_revision(model, datetime.now())
        atomic_write(path, model.to_string().encode())
    return WriteBack(task=task_id, revision=new_revision, changed=True, products=states)


def mark_as_built(
    model_path: str | Path,
    task_id: str,
    robots: Sequence[str],
    actual_start: datetime,
    actual_finish: datetime,
    *,
    expected_revision: int | None = None,
) -> WriteBack:
    """Record a finished task in the model (atomically, new revision); see the module doc.

    ``expected_revision`` makes the write conditional (``RevisionConflictError`` otherwise).
    Raises ``TaskNotInModelError`` when the model has no IfcTask with that Identification.
    """
    return _write(
        model_path,
        task_id,
        robots,
        TaskStatus.COMPLETED,
        actual_start,
        actual_finish,
        expected_revision,
    )


def mark_started(
    model_path: str | Path,
    task_id: str,
    robots: Sequence[str],
    actual_start: datetime,
    *,
    expected_revision: int | None = None,
) -> WriteBack:
    """Record a task under way: Status IN PROGRESS, ActualStart, products ``in progress``."""
    return _write(
        model_path, task_id, robots, TaskStatus.STARTED, actual_start, None, expected_revision
    )


def _open_bytes(data: bytes, path: str) -> Any:
    try:
        return ifcopenshell.file.from_string(data.decode("utf-8", errors="replace"))
    except (ifcopenshell.Error, RuntimeError, ValueError) as e:
        raise IfcFileError(f"not an IFC file ({e})", path=path) from None


def current_model(model_path: str | Path) -> ModelSnapshot:
    """The model's bytes as they are now, with revision and hash (one consistent read)."""
    path = Path(model_path)
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise IfcFileError("no such file", path=str(path)) from None
    return ModelSnapshot(
        data=data,
        filename=path.name,
        sha256=sha256_bytes(data),
        revision=read_revision(_open_bytes(data, str(path))),
    )


def model_revision(model_path: str | Path) -> int:
    """The revision stored in the model (0 if sitetwin never wrote it)."""
    return read_revision(open_model(model_path))


def schedule_start(model_path: str | Path) -> datetime | None:
    """Wall-clock time of plan hour 0: StartTime of the newest sitetwin schedule in the model.

    The twin counts hours from the plan start; this turns them into the datetimes that
    ``mark_as_built`` records (``schedule_start(m) + timedelta(hours=h)``).
    """
    model = open_model(model_path)
    ours = [
        ws
        for ws in model.by_type("IfcWorkSchedule")
        if getattr(ws, "Purpose", None) == SITETWIN_PURPOSE and isinstance(ws.StartTime, str)
    ]
    if not ours:
        return None
    return parse_datetime(max(ours, key=lambda ws: ws.id()).StartTime)


def element_states(model_path: str | Path) -> dict[str, str]:
    """GlobalId -> ``Pset_SiteTwinStatus.State`` of every product that has one."""
    model = open_model(model_path)
    out: dict[str, str] = {}
    for product in model.by_type("IfcProduct"):
        state = ifcopenshell.util.element.get_pset(product, STATUS_PSET, "State")
        if isinstance(state, str):
            out[product.GlobalId] = state
    return out
