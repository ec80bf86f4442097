"""The events log: newest first, one line of words per event, filtered by kind and text."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from sitetwin.twin.events import (
    ChangeApplied,
    DisruptionReported,
    Event,
    EventData,
    InterventionConfirmed,
    InterventionReceived,
    InterventionRejected,
    MaterialStatusChanged,
    PlanAdopted,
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
from sitetwin.ui.diff_view import task_label
from sitetwin.ui.fmt import MATERIAL_STATUSES, arrows, battery, clock, duration
from sitetwin.ui.html import Markup, el, join

__all__ = ["GROUPS", "describe_event", "event_group", "filter_events", "render_events"]

GROUPS: dict[str, str] = {
    "": "every kind",
    "tasks": "tasks",
    "robots": "robot reports",
    "materials": "materials",
    "plans": "plans",
    "changes": "changes and disruptions",
    "interventions": "interventions",
}


def event_group(data: EventData) -> str:
    """The filter group of an event."""
    match data:
        case (
            TaskDispatched()
            | TaskCancelled()
            | TaskStarted()
            | TaskProgress()
            | TaskFinished()
            | TaskFailed()
        ):
            return "tasks"
        case RobotStatusChanged():
            return "robots"
        case MaterialStatusChanged():
            return "materials"
        case PlanAdopted() | ReplanFailed() | ProjectLoaded():
            return "plans"
        case ChangeApplied() | DisruptionReported():
            return "changes"
        case _:
            return "interventions"


def describe_event(data: EventData, labels: Mapping[str, str]) -> str:
    """One line a person reads: ``Install Wiring (T12) started by R2-1``."""

    def t(tid: str) -> str:
        return task_label(labels, tid)

    match data:
        case ProjectLoaded(project=p):
            return f"project {p.name!r} loaded: {len(p.tasks)} tasks, {len(p.robots)} robots"
        case PlanAdopted(version=v, reason=reason, plan=plan, diff=diff):
            moved = len(diff.moved)
            return (
                f"plan v{v} adopted ({arrows(reason)}): makespan {duration(plan.makespan_hours)}, "
                f"{moved} task{'s' * (moved != 1)} moved"
            )
        case ReplanFailed(reason=reason, message=message):
            return f"replan failed ({reason}): {message}"
        case TaskDispatched(order=o):
            return f"{t(o.task)} sent to {', '.join(o.robots)}"
        case TaskCancelled(task=tid, reason=reason):
            return f"{t(tid)} order withdrawn" + (f": {reason}" if reason else "")
        case TaskStarted(task=tid, robots=robots):
            return f"{t(tid)} started by {', '.join(robots)}"
        case TaskProgress(task=tid, fraction=fraction):
            return f"{t(tid)} {round(fraction * 100)} % done"
        case TaskFinished(task=tid, robots=robots):
            return f"{t(tid)} completed by {', '.join(robots)}"
        case TaskFailed(task=tid, reason=reason):
            return f"{t(tid)} failed" + (f": {reason}" if reason else "")
        case RobotStatusChanged(robot=rid, status=status, task=task, battery=level):
            doing = f" on {task}" if task else ""
            return f"{rid} {status.value}{doing}, battery {battery(level)}"
        case MaterialStatusChanged(material=mid, status=status, location=loc, robots=robots):
            word = MATERIAL_STATUSES.get(status.value, ("", status.value))[1]
            where = f" at {loc}" if loc else (f" by {', '.join(robots)}" if robots else "")
            return f"material {mid} {word}{where}"
        case DisruptionReported(disruption=kind, source=source, detail=detail):
            subject = data.robot or data.task or data.material or ""
            text = f"{kind.value.replace('_', ' ')} {subject}".strip()
            return f"{text} (reported by {source})" + (f": {detail}" if detail else "")
        case ChangeApplied(descriptions=descriptions, source=source, changes=changes):
            what = "; ".join(descriptions) or f"{len(changes)} change(s)"
            return f"change applied ({source}): {arrows(what)}"
        case InterventionReceived(text=text, preview=preview):
            n = len(preview.changes)
            asks = f", {len(preview.questions)} question(s)" if preview.questions else ""
            return f"site update received: “{text}” → {n} change{'s' * (n != 1)}{asks}"
        case InterventionConfirmed(intervention=iid):
            return f"site update {iid} confirmed"
        case InterventionRejected(intervention=iid, reason=reason):
            return f"site update {iid} cancelled" + (f": {reason}" if reason else "")
    return data.type  # pragma: no cover - every type is matched above


def filter_events(
    events: Sequence[Event], labels: Mapping[str, str], group: str = "", q: str = ""
) -> list[tuple[Event, str]]:
    """Newest first: the events of ``group`` whose line contains every word of ``q``."""
    words = q.casefold().split()
    out = []
    for e in reversed(events):
        if group and event_group(e.data) != group:
            continue
        text = describe_event(e.data, labels)
        hay = f"{e.type} {text}".casefold()
        if all(w in hay for w in words):
            out.append((e, text))
    return out


def render_events(
    events: Sequence[Event],
    labels: Mapping[str, str],
    *,
    group: str = "",
    q: str = "",
    limit: int = 200,
    searched: int = 0,
    revision: int = 0,
) -> Markup:
    """The newest ``limit`` matching events of the ``searched`` latest ones."""
    rows = filter_events(events, labels, group, q)
    shown = rows[:limit]
    body = [
        el(
            "tr",
            el("td", str(e.revision), class_="num"),
            el("td", el("time", clock(e.at_hours))),
            el(
                "td", el("time", e.wall_time.strftime("%H:%M:%S"), datetime=e.wall_time.isoformat())
            ),
            el("td", el("code", e.type)),
            el("td", text),
            data_revision=e.revision,
            data_group=event_group(e.data),
        )
        for e, text in shown
    ] or [el("tr", el("td", "No event matches the filter.", colspan="5", class_="empty"))]
    caption = f"{len(shown)} of {len(rows)} matching events"
    if searched:
        caption += f" (in the latest {searched})"
    return join(
        el(
            "table",
            el("caption", caption),
            el(
                "thead",
                el(
                    "tr",
                    *(
                        el("th", h, scope="col")
                        for h in ("Rev", "Site time", "Stored (UTC)", "Type", "What happened")
                    ),
                ),
            ),
            el("tbody", body),
            class_="tracker events",
            data_revision=revision,
        ),
    )
