"""The robot status tracker: what each robot is doing, its battery, when it last reported.

Offline and error robots are rows that stand out by a marker and words, not by colour only.
The last report is the robot's last status report (a robot reports when its state changes,
so an idle robot may be quiet for long).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

from sitetwin.api.schemas.status import RobotPublic
from sitetwin.ui.fmt import DASH, ROBOT_STATUSES, battery, clock, duration, status_badge
from sitetwin.ui.html import Markup, el, join

__all__ = ["LOW_BATTERY", "render_robot_tracker"]

LOW_BATTERY = 0.2
ALERT = frozenset({"offline", "error"})


def _task(r: RobotPublic) -> Markup:
    if r.task is None:
        return el("span", "idle", class_="muted")
    return join(el("strong", r.task), f" {DASH} {r.task_description}" if r.task_description else "")


def _battery(r: RobotPublic) -> Markup:
    if r.battery is None:
        return Markup(DASH)
    low = r.battery < LOW_BATTERY
    return join(
        el("meter", value=f"{r.battery:.2f}", min="0", max="1", low=str(LOW_BATTERY), optimum="1"),
        " ",
        battery(r.battery),
        el("span", " low", class_="note warn") if low else None,
    )


def _last_report(r: RobotPublic, now_hours: float) -> Markup:
    if r.last_report_hours is None:
        return el("span", "never", class_="muted")
    age = max(now_hours - r.last_report_hours, 0.0)
    return join(
        el("time", clock(r.last_report_hours)),
        el("span", f" ({duration(age)} ago)", class_="muted"),
    )


def _notes(r: RobotPublic) -> list[Markup]:
    notes = []
    if r.down:
        notes.append(el("span", " out of service", class_="note warn"))
    if r.paused:
        notes.append(el("span", " paused", class_="note"))
    if not r.in_fleet:
        notes.append(el("span", " not in the fleet", class_="note"))
    return notes


def _row(r: RobotPublic, now_hours: float) -> Markup:
    alert = r.status in ALERT or r.down
    return el(
        "tr",
        el("th", el("span", "⚠ ", aria_hidden="true") if alert else None, r.id, scope="row"),
        el("td", r.type_name or r.type, el("span", f" ({r.type})", class_="muted")),
        el("td", status_badge("robot", r.status, ROBOT_STATUSES), _notes(r), class_="status"),
        el("td", _task(r)),
        el("td", _battery(r)),
        el("td", _last_report(r, now_hours)),
        id=f"robot-{r.id}",
        data_robot=r.id,
        data_status=r.status,
        class_="alert" if alert else None,
    )


def render_robot_tracker(
    robots: Sequence[RobotPublic], *, now_hours: float, revision: int = 0
) -> Markup:
    counts = Counter(r.status for r in robots)
    summary = el(
        "p",
        join(
            *(
                el(
                    "span",
                    status_badge("robot", s, ROBOT_STATUSES),
                    f" {counts[s]}",
                    class_="count-text",
                )
                for s in ROBOT_STATUSES
                if counts[s] or s in ("idle", "working")
            )
        ),
        class_="counts",
    )
    head = el(
        "tr",
        *(
            el("th", h, scope="col")
            for h in ("Robot", "Type", "Status", "Current task", "Battery", "Last report")
        ),
    )
    rows = [_row(r, now_hours) for r in robots] or [
        el("tr", el("td", "This site has no robots.", colspan="6", class_="empty"))
    ]
    return join(
        summary,
        el(
            "table",
            el(
                "caption", f"{len(robots)} robots", el("span", " · site clock h:mm", class_="muted")
            ),
            el("thead", head),
            el("tbody", rows),
            class_="tracker robots",
            data_revision=revision,
        ),
    )
