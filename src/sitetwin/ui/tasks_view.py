"""The task status tracker: counts per status, then every task with planned next to actual.

Filtering happens here (not in the browser) so that a live refresh keeps the filter and a
300-task site sends only the rows that are asked for.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

from sitetwin.api.schemas.status import TaskPublic
from sitetwin.ui.fmt import DASH, TASK_STATUSES, clock, duration, signed, status_badge
from sitetwin.ui.html import Markup, el, join

__all__ = ["LATE_HOURS", "filter_tasks", "render_task_counts", "render_task_tracker"]

LATE_HOURS = 1 / 60
"""A start more than a minute after the plan's is shown as late."""


def _matches(t: TaskPublic, needle: str) -> bool:
    team = (t.planned.robots if t.planned else ()) + (t.actual.robots if t.actual else ())
    hay = " ".join((t.id, t.name, *team)).casefold()
    return all(word in hay for word in needle.casefold().split())


def filter_tasks(tasks: Sequence[TaskPublic], status: str = "", q: str = "") -> list[TaskPublic]:
    """Tasks in ``status`` (every status when empty) whose id, name or team contains every
    word of ``q``."""
    return [t for t in tasks if (not status or t.status == status) and (not q or _matches(t, q))]


def render_task_counts(tasks: Sequence[TaskPublic], active: str = "") -> Markup:
    """One button per status with its count; pressing one filters the table to it."""
    counts = Counter(t.status for t in tasks)
    shown = [s for s in TASK_STATUSES if s != "cancelled" or counts[s]]
    buttons = [
        el(
            "button",
            el("span", TASK_STATUSES[s][0], class_="sym", aria_hidden="true"),
            " ",
            el("span", str(counts[s]), class_="n"),
            " ",
            TASK_STATUSES[s][1],
            type="button",
            class_=f"count task-{s}",
            data_filter_status=s,
            aria_pressed="true" if active == s else "false",
        )
        for s in shown
    ]
    all_button = el(
        "button",
        el("span", str(len(tasks)), class_="n"),
        " all",
        type="button",
        class_="count",
        data_filter_status="",
        aria_pressed="true" if not active else "false",
    )
    return el(
        "div", all_button, buttons, class_="counts", role="group", aria_label="Tasks per status"
    )


def _window(start: float | None, end: float | None, running: bool = False) -> Markup:
    if start is None:
        return Markup(DASH)
    end_text = "running" if running else clock(end)
    return join(el("time", clock(start)), f" {DASH} ", el("time", end_text))


def _team(t: TaskPublic) -> Markup:
    planned = ", ".join(t.planned.robots) if t.planned else ""
    actual = ", ".join(t.actual.robots) if t.actual else ""
    if actual and actual != planned:
        return join(
            el("span", actual),
            el("span", f" (planned {planned or DASH})", class_="muted"),
        )
    return join(planned or actual or DASH)


def _status_cell(t: TaskPublic) -> Markup:
    note = None
    if t.status == "blocked" and t.blocked_by:
        note = t.blocked_by
    elif t.status == "failed" and t.failure:
        note = t.failure
    elif t.status == "ongoing" and t.progress > 0:
        note = f"{round(t.progress * 100)} %"
    return join(
        status_badge("task", t.status, TASK_STATUSES),
        el("span", f" {note}", class_="note") if note else None,
    )


def _late(t: TaskPublic) -> Markup | None:
    if t.planned is None or t.actual is None:
        return None
    delta = t.actual.start_hours - t.planned.start_hours
    if abs(delta) <= LATE_HOURS:
        return None
    word = "late" if delta > 0 else "early"
    return el("span", f"{word} {signed(delta)}", class_=f"note {word}")


def _row(t: TaskPublic) -> Markup:
    planned = t.planned
    actual = t.actual
    return el(
        "tr",
        el("th", t.id, scope="row"),
        el("td", t.name or DASH),
        el("td", _status_cell(t), class_="status"),
        el(
            "td",
            _window(planned.start_hours, planned.end_hours) if planned else DASH,
            el("span", f" ({duration(t.duration_hours)})", class_="muted") if planned else None,
        ),
        el(
            "td",
            _window(
                actual.start_hours if actual else None,
                actual.end_hours if actual else None,
                running=actual is not None and actual.end_hours is None,
            ),
            " " if actual else None,
            _late(t),
        ),
        el("td", _team(t)),
        id=f"task-{t.id}",
        data_task=t.id,
        data_status=t.status,
        class_=f"row-{t.status}",
    )


def render_task_tracker(
    tasks: Sequence[TaskPublic], *, status: str = "", q: str = "", revision: int = 0
) -> Markup:
    """Counts over every task, then the table of the tasks that pass the filter."""
    shown = filter_tasks(tasks, status, q)
    head = el(
        "tr",
        *(el("th", h, scope="col") for h in ("ID", "Task", "Status", "Planned", "Actual", "Team")),
    )
    body = [_row(t) for t in shown] or [
        el("tr", el("td", "No task matches the filter.", colspan="6", class_="empty"))
    ]
    caption = f"{len(shown)} of {len(tasks)} tasks" + (f", status {status}" if status else "")
    caption += f', matching "{q}"' if q else ""
    return join(
        render_task_counts(tasks, status),
        el(
            "table",
            el("caption", caption, el("span", " · times are site clock h:mm", class_="muted")),
            el("thead", head),
            el("tbody", body),
            class_="tracker tasks",
            data_revision=revision,
        ),
    )
