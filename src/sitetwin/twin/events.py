"""The twin's event vocabulary: everything that ever happens to a site, as typed, frozen data.

The log is append-only: an ``Event`` is an ``EventData`` (a union on ``type``) in an envelope
with the site, its revision (per site, gapless, from 1), the site-clock time it happened
(``at_hours``), the wall time it was stored, and an optional idempotency ``key`` (a second
append with a stored key returns the stored event). State is a fold of these events
(``sitetwin.twin.state``); nothing else is kept.

Robot reports become ``task_*``, ``robot_status`` and ``material_status`` events with the
robot's ``seq``; decisions of the twin are ``plan_adopted``, ``task_dispatched``,
``task_cancelled``, ``change_applied`` and ``replan_failed``; people's input is
``intervention_*`` and ``change_applied`` with its ``source``.
"""

from __future__ import annotations

from datetime import datetime
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, TypeAdapter

from sitetwin.changes import Change
from sitetwin.domain.models import Plan, Project
from sitetwin.fleet.adapter import DisruptionKind, MaterialStatus, RobotStatus, TaskOrder
from sitetwin.twin.diff import PlanDiff
from sitetwin.twin.materials import Material

__all__ = [
    "ChangeApplied",
    "ChangeSource",
    "DisruptionReported",
    "Event",
    "EventData",
    "Evidence",
    "InterventionConfirmed",
    "InterventionReceived",
    "InterventionRejected",
    "MaterialStatusChanged",
    "PlanAdopted",
    "Preview",
    "ProjectLoaded",
    "ReplanFailed",
    "RobotStatusChanged",
    "TaskCancelled",
    "TaskDispatched",
    "TaskFailed",
    "TaskFinished",
    "TaskProgress",
    "TaskStarted",
    "event_adapter",
    "event_data_adapter",
]

Hours = Annotated[float, Field(allow_inf_nan=False)]

ChangeSource = Literal["typed", "text", "operator", "fleet", "twin"]
"""Where a change came from: a typed request, a confirmed text intervention, an operator's
disruption report, the fleet's reports (robot down/up, late material), or the twin itself."""


class _Data(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class ProjectLoaded(_Data):
    """The site's project as loaded, with the material lots derived from it."""

    type: Literal["project_loaded"] = "project_loaded"
    project: Project
    materials: tuple[Material, ...] = ()


class PlanAdopted(_Data):
    """A new plan version is in force; ``diff`` is against the previous version."""

    type: Literal["plan_adopted"] = "plan_adopted"
    version: Annotated[int, Field(ge=1)]
    reason: str
    plan: Plan
    diff: PlanDiff
    at_hours: Hours | None = None
    """The replanning time T_R (None for the first plan)."""
    baseline: Plan | None = None
    """The as-run plan the replan froze work from: ``plan.check(project, plan,
    previous=baseline, at_hours=at_hours)`` re-verifies the adoption from the log alone."""
    status: str = ""
    objective: float | None = None
    solve_s: float = 0.0


class ReplanFailed(_Data):
    """A replan was needed but found no plan; the current version stays in force."""

    type: Literal["replan_failed"] = "replan_failed"
    reason: str
    message: str
    at_hours: Hours


class TaskDispatched(_Data):
    """The twin sent an order to a robot team (under plan version ``plan_version``)."""

    type: Literal["task_dispatched"] = "task_dispatched"
    order: TaskOrder
    plan_version: int

    @property
    def task(self) -> str:
        return self.order.task


class TaskCancelled(_Data):
    """The twin withdrew an order (its team or timing changed in a new plan)."""

    type: Literal["task_cancelled"] = "task_cancelled"
    task: str
    order_id: str
    reason: str = ""


class TaskStarted(_Data):
    type: Literal["task_started"] = "task_started"
    task: str
    order_id: str
    robots: tuple[str, ...]
    seq: int = 0


class TaskProgress(_Data):
    type: Literal["task_progress"] = "task_progress"
    task: str
    order_id: str
    fraction: Annotated[float, Field(ge=0, le=1)]
    seq: int = 0


class TaskFinished(_Data):
    type: Literal["task_finished"] = "task_finished"
    task: str
    order_id: str
    robots: tuple[str, ...]
    seq: int = 0


class TaskFailed(_Data):
    type: Literal["task_failed"] = "task_failed"
    task: str
    order_id: str
    robots: tuple[str, ...]
    reason: str = ""
    seq: int = 0


class RobotStatusChanged(_Data):
    """A robot's report: status, position (m), battery (0-1), current task."""

    type: Literal["robot_status"] = "robot_status"
    robot: str
    status: RobotStatus
    x: Hours = 0.0
    y: Hours = 0.0
    battery: Annotated[float, Field(ge=0, le=1)] = 1.0
    task: str | None = None
    paused: bool = False
    seq: int = 0


class MaterialStatusChanged(_Data):
    type: Literal["material_status"] = "material_status"
    material: str
    status: MaterialStatus
    location: str | None = None
    robots: tuple[str, ...] = ()
    eta_hours: Hours | None = None
    seq: int = 0


class DisruptionReported(_Data):
    """Something went wrong (or was fixed), whoever noticed it."""

    type: Literal["disruption_reported"] = "disruption_reported"
    disruption: DisruptionKind
    source: ChangeSource
    robot: str | None = None
    task: str | None = None
    material: str | None = None
    detail: str = ""


class ChangeApplied(_Data):
    """Changes to the project, applied in order; ``descriptions`` are for people."""

    type: Literal["change_applied"] = "change_applied"
    changes: tuple[Change, ...] = Field(min_length=1)
    source: ChangeSource
    descriptions: tuple[str, ...] = ()
    intervention: str | None = None


class Evidence(_Data):
    """Where in the text a change was read, and how sure the reader was."""

    text: str
    span: tuple[int, int]
    confidence: float


class Preview(_Data):
    """What an intervention would change, shown before anyone confirms it."""

    backend: str | None = None
    """The interpreter used (None: typed changes only, or no interpreter installed)."""
    changes: tuple[Change, ...] = ()
    descriptions: tuple[str, ...] = ()
    evidence: tuple[Evidence, ...] = ()
    questions: tuple[str, ...] = ()
    error: str | None = None
    """Why the changes cannot be applied to the project as it is (confirming then fails)."""


class InterventionReceived(_Data):
    type: Literal["intervention_received"] = "intervention_received"
    intervention: str
    text: str
    preview: Preview


class InterventionConfirmed(_Data):
    type: Literal["intervention_confirmed"] = "intervention_confirmed"
    intervention: str


class InterventionRejected(_Data):
    type: Literal["intervention_rejected"] = "intervention_rejected"
    intervention: str
    reason: str = ""


EventData = Annotated[
    ProjectLoaded
    | PlanAdopted
    | ReplanFailed
    | TaskDispatched
    | TaskCancelled
    | TaskStarted
    | TaskProgress
    | TaskFinished
    | TaskFailed
    | RobotStatusChanged
    | MaterialStatusChanged
    | DisruptionReported
    | ChangeApplied
    | InterventionReceived
    | InterventionConfirmed
    | InterventionRejected,
    Field(discriminator="type"),
]


class Event(BaseModel):
    """One stored event: the data and where it sits in the site's log."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    site: str
    revision: Annotated[int, Field(ge=1)]
    at_hours: Hours
    """Site-clock hours when it happened (a late robot report keeps its own time)."""
    wall_time: datetime
    """When it was stored (UTC)."""
    key: str | None = None
    data: EventData

    @property
    def type(self) -> str:
        return self.data.type


event_adapter: TypeAdapter[Event] = TypeAdapter(Event)
event_data_adapter: TypeAdapter[EventData] = TypeAdapter(EventData)
