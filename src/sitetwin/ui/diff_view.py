"""What moved between two plan versions, in words: ``Install Window Frame (T8): start
0:15 → 1:15 (+1 h); team R2-2 → R2-1``, and the makespan before and after."""

from __future__ import annotations

from collections.abc import Mapping

from sitetwin.twin.diff import EPS, PlanDiff, TaskMove
from sitetwin.ui.fmt import DASH, clock, duration, signed
from sitetwin.ui.html import Markup, el, join

__all__ = ["makespan_text", "move_text", "render_diff", "task_label"]


def task_label(labels: Mapping[str, str], tid: str) -> str:
    """``Install Window Frame (T8)``, or the bare id when the task has no name."""
    name = labels.get(tid, "")
    return f"{name} ({tid})" if name and name != tid else tid


def move_text(m: TaskMove, labels: Mapping[str, str]) -> str:
    """One moved task as a line a site manager can read."""
    who = task_label(labels, m.task)
    b, a = m.before, m.after
    if b is None and a is not None:
        team = ", ".join(a.robots)
        return f"{who}: new, {clock(a.start_hours)}\u2013{clock(a.end_hours)} with {team}"
    if a is None or b is None:
        return f"{who}: no longer in the plan"
    parts = []
    if abs(a.start_hours - b.start_hours) > EPS:
        parts.append(
            f"start {clock(b.start_hours)} → {clock(a.start_hours)} "
            f"({signed(a.start_hours - b.start_hours)})"
        )
    old_len, new_len = b.end_hours - b.start_hours, a.end_hours - a.start_hours
    if abs(new_len - old_len) > EPS:
        parts.append(f"duration {duration(old_len)} → {duration(new_len)}")
    if m.robots_changed:
        old, new = ", ".join(b.robots) or DASH, ", ".join(a.robots) or DASH
        parts.append(f"team {old} → {new}")
    return f"{who}: " + ("; ".join(parts) if parts else "unchanged")


def makespan_text(diff: PlanDiff) -> str:
    """``makespan 5 h 15 min → 5 h 45 min (+30 min)``."""
    after = diff.makespan_after_hours
    if diff.makespan_before_hours is None:
        return f"makespan {duration(after)}"
    before = diff.makespan_before_hours
    return f"makespan {duration(before)} → {duration(after)} ({signed(after - before)})"


def render_diff(diff: PlanDiff, labels: Mapping[str, str], *, limit: int = 50) -> Markup:
    """The makespan change and a list of the tasks that moved (the first ``limit``)."""
    moved = diff.moved
    items = [el("li", move_text(m, labels), data_task=m.task) for m in moved[:limit]]
    more = len(moved) - limit
    if more > 0:
        items.append(el("li", f"… and {more} more", class_="muted"))
    count = "no task moved" if not moved else f"{len(moved)} task{'s' * (len(moved) != 1)} moved"
    return join(
        el("p", el("strong", makespan_text(diff)), f"; {count}", class_="diff-head"),
        el("ul", items, class_="diff") if items else None,
    )
