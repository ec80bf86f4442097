"""The live state of a site: a pure fold of its event log (``S_t = F(S_{t-1}, event)``).

``apply(state, event)`` returns a new state and never changes the old one; ``fold(events)``
replays a log from scratch, so a restart rebuilds exactly the state the service held.

The trackers follow the paper: each task is uninitiated / ongoing / completed (plus blocked,
failed, cancelled) with its *desired* window from the plan in force next to its *reported*
start, end and team; each robot shows its current task (with its description) or none,
its status, battery, position and last report. Materials and BIM elements (one per task that
is not a delivery, keyed by task id) follow from the task events.

Reports can arrive late: a robot's status only moves to a report with a higher ``seq`` than
the last one applied, progress only grows, and reports about an order that is no longer the
task's current one (cancelled, failed) are kept in the log but change nothing.
"""

from __future__ import annotations

from collections.abc import Iterable
from enum import StrEnum

from pydantic import BaseModel, ConfigDict

from sitetwin.changes import RobotDown, RobotUp
from sitetwin.changes import apply as apply_changes
from sitetwin.domain.models import Plan, Project
from sitetwin.fleet.adapter import (
    UP_STATUSES,
    DisruptionKind,
    MaterialStatus,
    RobotStatus,
    TaskOrder,
)
from sitetwin.twin.diff import PlanDiff, Window
from sitetwin.twin.errors import TwinError
from sitetwin.twin.events import (
    ChangeApplied,
    ChangeSource,
    DisruptionReported,
    Event,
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
)

__all__ = [
    "DisruptionRecord",
    "ElementState",
    "ElementStatus",
    "InterventionState",
    "InterventionStatus",
    "MaterialState",
    "PlanVersion",
    "RobotState",
    "TaskState",
    "TaskStatus",
    "TwinState",
    "apply",
    "fold",
]


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class TaskStatus(StrEnum):
    UNINITIATED = "uninitiated"
    ONGOING = "ongoing"
    COMPLETED = "completed"
    BLOCKED = "blocked"
    """Not started and cannot be: its material is on order or a planned robot is down."""
    FAILED = "failed"
    """Stopped unfinished; it is planned again by the next replan."""
    CANCELLED = "cancelled"
    """Its order was withdrawn by the twin; it will be dispatched again."""


_WAITING = (TaskStatus.UNINITIATED, TaskStatus.BLOCKED, TaskStatus.FAILED, TaskStatus.CANCELLED)


class TaskState(_Frozen):
    id: str
    description: str
    status: TaskStatus = TaskStatus.UNINITIATED
    desired: Window | None = None
    """The task's window and team in the plan in force."""
    started_hours: float | None = None
    started_revision: int | None = None
    """The revision of the current run's ``task_started``."""
    finished_hours: float | None = None
    robots: tuple[str, ...] = ()
    """The team that reported the current (or last) run."""
    progress: float = 0.0
    progress_hours: float | None = None
    order: TaskOrder | None = None
    """The order in force (dispatched, running or finished); None when withdrawn or failed."""
    dispatched_hours: float | None = None
    attempts: int = 0
    failure: str | None = None
    overrun_hours: float | None = None
    """When the twin last recorded this task as overrunning."""
    blocked_by: str | None = None
    material: str | None = None
    """The lot this task moves, for a delivery task."""

    @property
    def order_id(self) -> str | None:
        return self.order.order_id if self.order is not None else None

    @property
    def dispatched(self) -> bool:
        """An order is out but the team has not started."""
        return self.order is not None and self.status in _WAITING

    @property
    def reported(self) -> Window | None:
        if self.started_hours is None:
            return None
        end = self.finished_hours if self.finished_hours is not None else self.started_hours
        return Window(start_hours=self.started_hours, end_hours=end, robots=self.robots)


class RobotState(_Frozen):
    id: str
    type: str
    status: RobotStatus = RobotStatus.IDLE
    task: str | None = None
    """The task the robot is assigned to (dispatched or running); None when idle."""
    task_description: str = ""
    battery: float | None = None
    x: float | None = None
    y: float | None = None
    paused: bool = False
    last_report_hours: float | None = None
    last_seq: int = 0
    down: bool = False
    """Out of service in the project (``robots_down``)."""
    down_source: ChangeSource | None = None
    in_fleet: bool = True

    @property
    def free(self) -> bool:
        """Can take an order now."""
        return (
            self.in_fleet
            and not self.down
            and not self.paused
            and self.task is None
            and self.status in (RobotStatus.IDLE, RobotStatus.CHARGING)
        )


class MaterialState(_Frozen):
    id: str
    name: str
    delivered_by: str
    installed_by: tuple[str, ...]
    status: MaterialStatus = MaterialStatus.ON_ORDER
    location: str | None = None
    robots: tuple[str, ...] = ()
    eta_hours: float | None = None
    updated_hours: float | None = None
    last_seq: int = 0


class ElementStatus(StrEnum):
    UNBUILT = "unbuilt"
    IN_PROGRESS = "in_progress"
    AS_BUILT = "as_built"


class ElementState(_Frozen):
    """A building element, for now one per construction task (the BIM issue maps them to IFC)."""

    task: str
    status: ElementStatus = ElementStatus.UNBUILT
    updated_hours: float | None = None


class PlanVersion(_Frozen):
    version: int
    reason: str
    plan: Plan
    diff: PlanDiff
    at_hours: float | None
    revision: int
    adopted_hours: float
    status: str = ""
    objective: float | None = None


class InterventionStatus(StrEnum):
    PENDING = "pending"
    CONFIRMED = "confirmed"
    REJECTED = "rejected"


class InterventionState(_Frozen):
    id: str
    text: str
    preview: Preview
    status: InterventionStatus = InterventionStatus.PENDING
    received_revision: int
    decided_revision: int | None = None
    reason: str = ""
    applied: bool = False


class DisruptionRecord(_Frozen):
    revision: int
    at_hours: float
    disruption: DisruptionKind
    source: ChangeSource
    robot: str | None = None
    task: str | None = None
    material: str | None = None
    detail: str = ""


class TwinState(_Frozen):
    """Everything the twin knows about one site at one revision."""

    site: str = ""
    revision: int = 0
    clock_hours: float = 0.0
    project: Project | None = None
    """The project as it is now (initial project + every change applied)."""
    initial_project: Project | None = None
    plans: tuple[PlanVersion, ...] = ()
    tasks: dict[str, TaskState] = {}
    robots: dict[str, RobotState] = {}
    materials: dict[str, MaterialState] = {}
    elements: dict[str, ElementState] = {}
    interventions: dict[str, InterventionState] = {}
    disruptions: tuple[DisruptionRecord, ...] = ()
    last_change_revision: int = 0
    replans_failed: int = 0
    last_replan_failure: str | None = None
    event_counts: dict[str, int] = {}
    max_seq: int = 0
    """The highest sender ``seq`` of any report (a resumed simulation counts on from it)."""

    @property
    def current(self) -> PlanVersion | None:
        return self.plans[-1] if self.plans else None

    @property
    def plan(self) -> Plan | None:
        return self.plans[-1].plan if self.plans else None

    @property
    def version(self) -> int:
        return self.plans[-1].version if self.plans else 0

    @property
    def complete(self) -> bool:
        return bool(self.tasks) and all(
            t.status is TaskStatus.COMPLETED for t in self.tasks.values()
        )

    @property
    def actual_makespan_hours(self) -> float | None:
        """When the last task finished, once every task has."""
        if not self.complete:
            return None
        return max(t.finished_hours or 0.0 for t in self.tasks.values())

    @property
    def needs_replan(self) -> bool:
        """A change was applied after the plan in force was adopted."""
        current = self.current
        return current is not None and self.last_change_revision > current.revision


def fold(events: Iterable[Event], state: TwinState | None = None) -> TwinState:
    """Replay ``events`` (in revision order) onto ``state`` (an empty site by default)."""
    s = state or TwinState()
    for e in events:
        s = apply(s, e)
    return s


def apply(state: TwinState, event: Event) -> TwinState:
    """The state after one more event; ``state`` itself is not changed."""
    if event.revision != state.revision + 1 or (state.site and event.site != state.site):
        raise TwinError(
            f"event {event.site}#{event.revision} does not follow {state.site}#{state.revision}"
        )
    counts = dict(state.event_counts)
    counts[event.type] = counts.get(event.type, 0) + 1
    s = state.model_copy(
        update={
            "site": event.site,
            "revision": event.revision,
            "clock_hours": max(state.clock_hours, event.at_hours),
            "event_counts": counts,
            "max_seq": max(state.max_seq, getattr(event.data, "seq", 0)),
        }
    )
    return _Fold(s, event).run()


class _Fold:
    """Applies one event: each handler returns the state with that event's effect."""

    def __init__(self, state: TwinState, event: Event) -> None:
        self.s = state
        self.e = event
        self.at = event.at_hours

    def run(self) -> TwinState:
        handler = getattr(self, f"_{self.e.data.type}")
        result: TwinState = handler(self.e.data)
        return result

    # -- helpers --------------------------------------------------------------------------

    def _with(self, **update: object) -> TwinState:
        return self.s.model_copy(update=update)

    def _task(self, tid: str, **update: object) -> dict[str, TaskState]:
        tasks = dict(self.s.tasks)
        if tid in tasks:
            tasks[tid] = tasks[tid].model_copy(update=update)
        return tasks

    def _release(self, robots: dict[str, RobotState], team: Iterable[str], tid: str) -> None:
        for rid in team:
            r = robots.get(rid)
            if r is not None and r.task == tid:
                robots[rid] = r.model_copy(update={"task": None, "task_description": ""})

    def _element(self, tid: str, status: ElementStatus) -> dict[str, ElementState]:
        elements = self.s.elements
        if tid not in elements:
            return elements
        out = dict(elements)
        out[tid] = ElementState(task=tid, status=status, updated_hours=self.at)
        return out

    def _current(self, tid: str, order_id: str) -> TaskState | None:
        """The task, if ``order_id`` is its order in force."""
        t = self.s.tasks.get(tid)
        return t if t is not None and t.order_id == order_id else None

    # -- project and plans ------------------------------------------------------------------

    def _project_loaded(self, d: ProjectLoaded) -> TwinState:
        p = d.project
        delivered = {m.delivered_by: m.id for m in d.materials}
        tasks = {
            tid: TaskState(id=tid, description=t.label, material=delivered.get(tid))
            for tid, t in p.tasks.items()
        }
        down = set(p.robots_down)
        robots = {
            r.id: RobotState(id=r.id, type=r.type, down=r.id in down, down_source=None)
            for r in p.robots
        }
        materials = {
            m.id: MaterialState(
                id=m.id, name=m.name, delivered_by=m.delivered_by, installed_by=m.installed_by
            )
            for m in d.materials
        }
        elements = {tid: ElementState(task=tid) for tid in p.tasks if tid not in delivered}
        self.s = self._with(
            project=p,
            initial_project=p,
            tasks=tasks,
            robots=robots,
            materials=materials,
            elements=elements,
        )
        return _refresh_blocked(self.s, None)

    def _plan_adopted(self, d: PlanAdopted) -> TwinState:
        version = PlanVersion(
            version=d.version,
            reason=d.reason,
            plan=d.plan,
            diff=d.diff,
            at_hours=d.at_hours,
            revision=self.e.revision,
            adopted_hours=self.at,
            status=d.status,
            objective=d.objective,
        )
        by_id = d.plan.by_id
        tasks = {}
        for tid, t in self.s.tasks.items():
            a = by_id.get(tid)
            update: dict[str, object] = {"desired": Window.of(a) if a else None}
            if t.status in (TaskStatus.FAILED, TaskStatus.CANCELLED) and not t.dispatched:
                update["status"] = TaskStatus.UNINITIATED
            tasks[tid] = t.model_copy(update=update)
        self.s = self._with(plans=(*self.s.plans, version), tasks=tasks)
        return _refresh_blocked(self.s, None)

    def _replan_failed(self, d: ReplanFailed) -> TwinState:
        return self._with(
            replans_failed=self.s.replans_failed + 1,
            last_replan_failure=f"{d.reason}: {d.message}",
        )

    def _change_applied(self, d: ChangeApplied) -> TwinState:
        if self.s.project is None:
            raise TwinError("change applied before a project was loaded")
        project = apply_changes(self.s.project, d.changes)
        down = set(project.robots_down)
        sources: dict[str, ChangeSource | None] = {}
        for c in d.changes:
            if isinstance(c, RobotDown):
                sources[c.robot] = d.source
            elif isinstance(c, RobotUp):
                sources[c.robot] = None
        robots = {}
        in_fleet = {r.id: r for r in project.robots}
        for rid, r in self.s.robots.items():
            robots[rid] = r.model_copy(
                update={
                    "down": rid in down,
                    "down_source": sources.get(rid, r.down_source) if rid in down else None,
                    "in_fleet": rid in in_fleet,
                }
            )
        for rid, robot in in_fleet.items():
            if rid not in robots:
                robots[rid] = RobotState(id=rid, type=robot.type)
        interventions = self.s.interventions
        if d.intervention is not None and d.intervention in interventions:
            interventions = dict(interventions)
            interventions[d.intervention] = interventions[d.intervention].model_copy(
                update={"applied": True}
            )
        self.s = self._with(
            project=project,
            robots=robots,
            interventions=interventions,
            last_change_revision=self.e.revision,
        )
        return _refresh_blocked(self.s, None)

    # -- orders and task reports ------------------------------------------------------------

    def _task_dispatched(self, d: TaskDispatched) -> TwinState:
        t = self.s.tasks.get(d.task)
        if t is None:
            return self.s
        tasks = self._task(
            d.task,
            order=d.order,
            dispatched_hours=self.at,
            attempts=t.attempts + 1,
            status=TaskStatus.UNINITIATED,
            blocked_by=None,
        )
        robots = dict(self.s.robots)
        for rid in d.order.robots:
            if rid in robots:
                robots[rid] = robots[rid].model_copy(
                    update={"task": d.task, "task_description": t.description}
                )
        return self._with(tasks=tasks, robots=robots)

    def _task_cancelled(self, d: TaskCancelled) -> TwinState:
        return self._task_stopped(d.task, d.order_id, TaskStatus.CANCELLED, d.reason or "cancelled")

    def _task_started(self, d: TaskStarted) -> TwinState:
        t = self._current(d.task, d.order_id)
        if t is None or t.status not in _WAITING:
            return self.s
        tasks = self._task(
            d.task,
            status=TaskStatus.ONGOING,
            started_hours=self.at,
            started_revision=self.e.revision,
            robots=d.robots,
            blocked_by=None,
        )
        robots = dict(self.s.robots)
        for rid in d.robots:
            if rid in robots:
                robots[rid] = robots[rid].model_copy(
                    update={"task": d.task, "task_description": t.description}
                )
        return self._with(
            tasks=tasks, robots=robots, elements=self._element(d.task, ElementStatus.IN_PROGRESS)
        )

    def _task_progress(self, d: TaskProgress) -> TwinState:
        t = self._current(d.task, d.order_id)
        if t is None or t.status is not TaskStatus.ONGOING or d.fraction <= t.progress:
            return self.s
        return self._with(tasks=self._task(d.task, progress=d.fraction, progress_hours=self.at))

    def _task_finished(self, d: TaskFinished) -> TwinState:
        t = self._current(d.task, d.order_id)
        if t is None or t.status is TaskStatus.COMPLETED:
            return self.s
        tasks = self._task(
            d.task,
            status=TaskStatus.COMPLETED,
            started_hours=t.started_hours if t.started_hours is not None else self.at,
            finished_hours=self.at,
            robots=d.robots,
            progress=1.0,
            progress_hours=self.at,
            blocked_by=None,
        )
        robots = dict(self.s.robots)
        self._release(robots, d.robots, d.task)
        materials = self.s.materials
        for m in materials.values():
            if d.task in m.installed_by and all(
                tasks[i].status is TaskStatus.COMPLETED for i in m.installed_by if i in tasks
            ):
                materials = dict(materials)
                materials[m.id] = m.model_copy(
                    update={
                        "status": MaterialStatus.INSTALLED,
                        "robots": (),
                        "location": m.location,
                        "updated_hours": self.at,
                    }
                )
        return self._with(
            tasks=tasks,
            robots=robots,
            materials=materials,
            elements=self._element(d.task, ElementStatus.AS_BUILT),
        )

    def _task_failed(self, d: TaskFailed) -> TwinState:
        return self._task_stopped(d.task, d.order_id, TaskStatus.FAILED, d.reason or "failed")

    def _task_stopped(self, task: str, order_id: str, status: TaskStatus, why: str) -> TwinState:
        """A cancelled or failed task: its robots are free and it must be done again."""
        t = self._current(task, order_id)
        if t is None or t.status is TaskStatus.COMPLETED:
            return self.s
        robots = dict(self.s.robots)
        self._release(robots, self.s.robots, task)
        tasks = self._task(
            task,
            status=status,
            order=None,
            started_hours=None,
            started_revision=None,
            progress=0.0,
            progress_hours=None,
            failure=why,
        )
        return self._with(
            tasks=tasks, robots=robots, elements=self._element(task, ElementStatus.UNBUILT)
        )

    # -- robots and materials ---------------------------------------------------------------

    def _robot_status(self, d: RobotStatusChanged) -> TwinState:
        r = self.s.robots.get(d.robot)
        if r is None or (d.seq and d.seq <= r.last_seq):
            return self.s
        update: dict[str, object] = {
            "status": d.status,
            "x": d.x,
            "y": d.y,
            "battery": d.battery,
            "paused": d.paused,
            "last_report_hours": self.at,
            "last_seq": max(d.seq, r.last_seq),
        }
        # ``task`` stays the twin's assignment (orders in force): a late "working on T"
        # from a withdrawn order must not tie the robot to T again.
        robots = dict(self.s.robots)
        robots[d.robot] = r.model_copy(update=update)
        self.s = self._with(robots=robots)
        if (r.status in UP_STATUSES) == (d.status in UP_STATUSES):
            return self.s
        affected = [
            tid
            for tid, t in self.s.tasks.items()
            if t.desired is not None and d.robot in t.desired.robots
        ]
        return _refresh_blocked(self.s, affected)

    def _material_status(self, d: MaterialStatusChanged) -> TwinState:
        m = self.s.materials.get(d.material)
        if m is None or (d.seq and d.seq <= m.last_seq):
            return self.s
        materials = dict(self.s.materials)
        materials[d.material] = m.model_copy(
            update={
                "status": d.status,
                "location": d.location,
                "robots": d.robots,
                "eta_hours": d.eta_hours,
                "updated_hours": self.at,
                "last_seq": max(d.seq, m.last_seq),
            }
        )
        self.s = self._with(materials=materials)
        return _refresh_blocked(self.s, [m.delivered_by])

    def _disruption_reported(self, d: DisruptionReported) -> TwinState:
        record = DisruptionRecord(
            revision=self.e.revision,
            at_hours=self.at,
            disruption=d.disruption,
            source=d.source,
            robot=d.robot,
            task=d.task,
            material=d.material,
            detail=d.detail,
        )
        self.s = self._with(disruptions=(*self.s.disruptions, record))
        if d.disruption is DisruptionKind.TASK_OVERRUN and d.task in self.s.tasks:
            self.s = self._with(tasks=self._task(d.task, overrun_hours=self.at))
        return self.s

    # -- interventions ----------------------------------------------------------------------

    def _intervention_received(self, d: InterventionReceived) -> TwinState:
        interventions = dict(self.s.interventions)
        interventions[d.intervention] = InterventionState(
            id=d.intervention, text=d.text, preview=d.preview, received_revision=self.e.revision
        )
        return self._with(interventions=interventions)

    def _decide(self, iid: str, status: InterventionStatus, reason: str = "") -> TwinState:
        i = self.s.interventions.get(iid)
        if i is None or i.status is not InterventionStatus.PENDING:
            return self.s
        interventions = dict(self.s.interventions)
        interventions[iid] = i.model_copy(
            update={"status": status, "decided_revision": self.e.revision, "reason": reason}
        )
        return self._with(interventions=interventions)

    def _intervention_confirmed(self, d: InterventionConfirmed) -> TwinState:
        return self._decide(d.intervention, InterventionStatus.CONFIRMED)

    def _intervention_rejected(self, d: InterventionRejected) -> TwinState:
        return self._decide(d.intervention, InterventionStatus.REJECTED, d.reason)


def _blocker(state: TwinState, t: TaskState) -> str | None:
    """Why a task that has not started cannot start, or None."""
    if t.material is not None:
        m = state.materials.get(t.material)
        if m is not None and m.status is MaterialStatus.ON_ORDER:
            eta = f", due {m.eta_hours:g} h" if m.eta_hours is not None else ""
            return f"material {m.id} is on order{eta}"
    if t.desired is not None:
        for rid in t.desired.robots:
            r = state.robots.get(rid)
            if r is not None and (r.down or r.status not in UP_STATUSES):
                return f"robot {rid} is {'down' if r.down else r.status.value}"
    return None


def _refresh_blocked(state: TwinState, only: Iterable[str] | None) -> TwinState:
    """Mark waiting tasks blocked (or no longer blocked)."""
    ids = state.tasks.keys() if only is None else only
    tasks: dict[str, TaskState] | None = None
    for tid in ids:
        t = state.tasks.get(tid)
        if t is None or t.status not in (TaskStatus.UNINITIATED, TaskStatus.BLOCKED):
            continue
        if t.dispatched:
            continue
        reason = _blocker(state, t)
        status = TaskStatus.BLOCKED if reason else TaskStatus.UNINITIATED
        if status is not t.status or reason != t.blocked_by:
            tasks = tasks if tasks is not None else dict(state.tasks)
            tasks[tid] = t.model_copy(update={"status": status, "blocked_by": reason})
    return state if tasks is None else state.model_copy(update={"tasks": tasks})
