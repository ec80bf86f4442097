"""The twin's state as the API shows it: pure functions from state to public models."""

from __future__ import annotations

from collections import Counter

from sitetwin.api.runtime import SiteHandle
from sitetwin.api.schemas.commands import InterventionPublic
from sitetwin.api.schemas.plans import ActualBar, GanttPublic, PlanSummary, PlanVersionPublic
from sitetwin.api.schemas.sites import FleetPublic, SitePublic
from sitetwin.api.schemas.status import (
    ActualPublic,
    DisruptionPublic,
    MaterialPublic,
    RobotPublic,
    TaskPublic,
)
from sitetwin.domain.models import Project
from sitetwin.plan.gantt import critical_path, lanes
from sitetwin.twin.state import (
    DisruptionRecord,
    InterventionState,
    InterventionStatus,
    MaterialState,
    PlanVersion,
    RobotState,
    TaskState,
    TwinState,
)

__all__ = [
    "disruption_public",
    "gantt_public",
    "intervention_public",
    "material_public",
    "plan_public",
    "plan_summary",
    "robot_public",
    "site_public",
    "task_public",
]


def site_public(handle: SiteHandle) -> SitePublic:
    s = handle.site.state
    site = handle.site
    return SitePublic(
        id=handle.config.id,
        name=s.project.name if s.project is not None else "",
        revision=s.revision,
        clock_hours=max(s.clock_hours, site.now()),
        complete=s.complete,
        running=handle.running,
        error=handle.error,
        fleet=FleetPublic(kind=handle.config.fleet.kind, speed=handle.config.fleet.speed),
        has_bim=handle.config.bim is not None,
        plan_version=s.version,
        planned_makespan_hours=s.plans[0].plan.makespan_hours if s.plans else None,
        plan_makespan_hours=s.plan.makespan_hours if s.plan is not None else None,
        actual_makespan_hours=s.actual_makespan_hours,
        tasks=dict(Counter(t.status.value for t in s.tasks.values())),
        robots=dict(Counter(r.status.value for r in s.robots.values())),
        pending_interventions=sum(
            1 for i in s.interventions.values() if i.status is InterventionStatus.PENDING
        ),
        replans_failed=s.replans_failed,
        last_replan_failure=s.last_replan_failure,
        duplicates_ignored=site.duplicates_ignored,
        reports_rejected=site.reports_rejected,
    )


def task_public(project: Project, t: TaskState) -> TaskPublic:
    task = project.tasks.get(t.id)
    actual = None
    if t.started_hours is not None:
        actual = ActualPublic(
            start_hours=t.started_hours, end_hours=t.finished_hours, robots=t.robots
        )
    return TaskPublic(
        id=t.id,
        name=t.description,
        status=t.status.value,
        planned=t.desired,
        actual=actual,
        progress=t.progress,
        duration_hours=task.duration_hours if task else 0.0,
        after=tuple(task.after) if task else (),
        release_hours=task.release_hours if task else 0.0,
        deadline_hours=task.deadline_hours if task else None,
        order_id=t.order_id,
        attempts=t.attempts,
        blocked_by=t.blocked_by,
        failure=t.failure,
        material=t.material,
    )


def robot_public(project: Project, r: RobotState) -> RobotPublic:
    rt = project.robot_types.get(r.type)
    return RobotPublic(
        id=r.id,
        type=r.type,
        type_name=rt.name if rt is not None else "",
        status=r.status.value,
        task=r.task,
        task_description=r.task_description,
        battery=r.battery,
        x=r.x,
        y=r.y,
        paused=r.paused,
        down=r.down,
        in_fleet=r.in_fleet,
        last_report_hours=r.last_report_hours,
    )


def material_public(m: MaterialState) -> MaterialPublic:
    return MaterialPublic(
        id=m.id,
        name=m.name,
        status=m.status.value,
        delivered_by=m.delivered_by,
        installed_by=m.installed_by,
        location=m.location,
        robots=m.robots,
        eta_hours=m.eta_hours,
        updated_hours=m.updated_hours,
    )


def disruption_public(d: DisruptionRecord) -> DisruptionPublic:
    return DisruptionPublic(
        revision=d.revision,
        at_hours=d.at_hours,
        disruption=d.disruption.value,
        source=d.source,
        robot=d.robot,
        task=d.task,
        material=d.material,
        detail=d.detail,
    )


def plan_summary(p: PlanVersion) -> PlanSummary:
    return PlanSummary(
        version=p.version,
        reason=p.reason,
        at_hours=p.at_hours,
        adopted_hours=p.adopted_hours,
        makespan_hours=p.plan.makespan_hours,
        moved=len(p.diff.moved),
        status=p.status,
        objective=p.objective,
    )


def plan_public(p: PlanVersion) -> PlanVersionPublic:
    return PlanVersionPublic(
        **plan_summary(p).model_dump(),
        revision=p.revision,
        tasks=list(p.plan.tasks),
        diff=p.diff,
    )


def gantt_public(state: TwinState, p: PlanVersion, now_hours: float) -> GanttPublic:
    """Lanes of plan version ``p`` against the project as it is now, with the actual runs."""
    project = state.project
    assert project is not None
    actual = [
        ActualBar(robot=rid, task=t.id, start=t.started_hours, end=t.finished_hours)
        for t in state.tasks.values()
        if t.started_hours is not None
        for rid in t.robots
    ]
    return GanttPublic(
        version=p.version,
        now_hours=now_hours,
        makespan_hours=p.plan.makespan_hours,
        lanes=lanes(project, p.plan),
        actual=actual,
        critical_path=critical_path(project, p.plan),
        after={tid: list(task.after) for tid, task in project.tasks.items() if task.after},
    )


def intervention_public(i: InterventionState) -> InterventionPublic:
    return InterventionPublic(
        id=i.id,
        text=i.text,
        status=i.status.value,
        preview=i.preview,
        received_revision=i.received_revision,
        decided_revision=i.decided_revision,
        reason=i.reason,
        applied=i.applied,
    )
