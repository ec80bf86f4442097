"""Gantt and timeline views of a plan: lane data for UIs, a terminal chart, a standalone SVG.

Everything here only reads the project and the plan (no solver import) and is tolerant of
invalid plans, so a broken plan can still be looked at: unknown tasks are labelled with their
id, robots outside the fleet get no lane.
"""

from __future__ import annotations

import math
from xml.sax.saxutils import escape, quoteattr

from pydantic import BaseModel, ConfigDict

from sitetwin.domain.models import Assignment, Plan, Project
from sitetwin.plan.frozen import EPS

__all__ = ["Bar", "Lane", "critical_path", "lanes", "svg_gantt", "text_gantt"]


class Bar(BaseModel):
    """One task on one robot's lane."""

    model_config = ConfigDict(frozen=True)

    task: str
    label: str
    start: float
    end: float


class Lane(BaseModel):
    """One robot of the fleet and what it does, bars in time order."""

    model_config = ConfigDict(frozen=True)

    robot: str
    robot_type: str
    down: bool = False
    bars: tuple[Bar, ...] = ()


def _label(project: Project, tid: str) -> str:
    task = project.tasks.get(tid)
    return (task.label if task else "") or tid


def lanes(project: Project, plan: Plan) -> list[Lane]:
    """One lane per fleet robot, in ``project.robots`` order, bars sorted by start."""
    bars: dict[str, list[Bar]] = {r.id: [] for r in project.robots}
    for a in plan.tasks:
        for rid in dict.fromkeys(a.robots):
            if rid in bars:
                bars[rid].append(
                    Bar(
                        task=a.id,
                        label=_label(project, a.id),
                        start=a.start_hours,
                        end=a.end_hours,
                    )
                )
    down = set(project.robots_down)
    return [
        Lane(
            robot=r.id,
            robot_type=r.type,
            down=r.id in down,
            bars=tuple(sorted(bars[r.id], key=lambda b: (b.start, b.end, b.task))),
        )
        for r in project.robots
    ]


def _fmt(hours: float) -> str:
    value = round(hours, 4)
    return f"{value if value != 0 else 0.0:g}"


def _tick_step(span: float, max_ticks: int) -> float:
    """The smallest 'nice' step (1, 2, 2.5, 5 x 10^k hours) giving at most ``max_ticks`` steps."""
    max_ticks = max(max_ticks, 1)
    for k in range(-3, 10):
        for base in (1.0, 2.0, 2.5, 5.0):
            step = base * 10.0**k
            if span / step <= max_ticks + EPS:
                return step
    return span


def _ticks(span: float, step: float) -> list[float]:
    return [i * step for i in range(math.floor(span / step + EPS) + 1)]


def _span(plan: Plan) -> float:
    """The time range shown: 0 to the makespan (1 h for an empty plan)."""
    makespan = plan.makespan_hours
    return makespan if makespan > EPS else 1.0


def text_gantt(project: Project, plan: Plan, *, width: int = 72) -> str:
    """A plain-text Gantt chart about ``width`` characters wide, one row per robot.

    Bars alternate ``#`` and ``=`` so that back-to-back tasks stay distinguishable; a task id
    is written inside its bar when it fits. The last rows are the time axis in hours.
    """
    rows = lanes(project, plan)
    span = _span(plan)
    names = [f"{lane.robot} (down)" if lane.down else lane.robot for lane in rows]
    pad = max((len(n) for n in names), default=0)
    cols = max(width - pad - 3, 10)

    def col(t: float) -> int:
        return min(max(round(t / span * cols), 0), cols)

    lines = [f"{project.name}: makespan {_fmt(plan.makespan_hours)} h, {len(plan.tasks)} tasks"]
    for name, lane in zip(names, rows, strict=True):
        cells = [" "] * cols
        for i, bar in enumerate(lane.bars):
            lo = col(bar.start)
            hi = max(col(bar.end), lo + 1)
            if lo >= cols:
                lo, hi = cols - 1, cols
            length = hi - lo
            cells[lo:hi] = "#="[i % 2] * length
            if len(bar.task) <= length:
                at = lo + (length - len(bar.task)) // 2
                cells[at : at + len(bar.task)] = bar.task
        lines.append(f"{name:<{pad}} |{''.join(cells)}|")

    step = _tick_step(span, max(cols // 8, 1))
    ticks = _ticks(span, step)
    axis = ["-"] * (cols + 1)
    labels = [" "] * (cols + 8)
    for t in ticks:
        c = col(t)
        axis[c] = "+"
        text = _fmt(t)
        at = min(c, cols + 1 - len(text))
        if all(ch == " " for ch in labels[max(at - 1, 0) : at + len(text)]):
            labels[at : at + len(text)] = text
    indent = " " * (pad + 1)
    lines.append(f"{indent}{''.join(axis)} h")
    lines.append(f"{indent}{''.join(labels)}".rstrip())
    return "\n".join(lines) + "\n"


_PALETTE = (
    "#8ecae6",
    "#ffb703",
    "#90be6d",
    "#f4a261",
    "#cdb4db",
    "#e9c46a",
    "#84a59d",
    "#f28482",
    "#a8dadc",
    "#bde0fe",
)


def _colours(project: Project) -> dict[str, str]:
    """A stable colour per catalogue task, so copies (``T8.2``) look like their template."""
    order = {t: i for i, t in enumerate(project.tasks)}
    return {
        tid: _PALETTE[order.get(task.template or tid, order[tid]) % len(_PALETTE)]
        for tid, task in project.tasks.items()
    }


def svg_gantt(project: Project, plan: Plan) -> str:
    """A standalone SVG Gantt: one lane per robot, hour gridlines, a hover title per bar."""
    rows = lanes(project, plan)
    span = _span(plan)
    left, top, right, bottom = 96, 34, 24, 16
    lane_h, bar_h, chart_w = 28, 20, 760
    scale = chart_w / span
    height = top + lane_h * len(rows) + bottom
    total_w = left + chart_w + right
    by_id = {a.id: a for a in reversed(plan.tasks)}
    colours = _colours(project)

    def x(t: float) -> float:
        return round(left + t * scale, 2)

    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{total_w}" height="{height}" '
        f'viewBox="0 0 {total_w} {height}" font-family="sans-serif" font-size="11">',
        f"<title>{escape(project.name)}: makespan {_fmt(plan.makespan_hours)} h</title>",
        f'<rect x="0" y="0" width="{total_w}" height="{height}" fill="#ffffff"/>',
    ]
    for i, lane in enumerate(rows):
        y = top + i * lane_h
        fill = "#fde2e2" if lane.down else ("#f4f4f4" if i % 2 == 0 else "#ffffff")
        name = f"{lane.robot} (down)" if lane.down else lane.robot
        out.append(
            f'<rect class="lane" x="{left}" y="{y}" width="{chart_w}" height="{lane_h}" '
            f'fill="{fill}"/>'
        )
        out.append(
            f'<text class="robot" x="{left - 8}" y="{y + lane_h / 2 + 4}" '
            f'text-anchor="end">{escape(name)}</text>'
        )

    step = _tick_step(span, max(chart_w // 60, 1))
    for t in _ticks(span, step):
        out.append(
            f'<line class="grid" x1="{x(t)}" y1="{top}" x2="{x(t)}" '
            f'y2="{top + lane_h * len(rows)}" stroke="#d0d0d0" stroke-width="1"/>'
        )
        out.append(
            f'<text class="tick" x="{x(t)}" y="{top - 8}" text-anchor="middle">{_fmt(t)}</text>'
        )
    out.append(f'<text class="unit" x="{left - 8}" y="{top - 8}" text-anchor="end">hours</text>')

    for i, lane in enumerate(rows):
        by = top + i * lane_h + (lane_h - bar_h) / 2
        for bar in lane.bars:
            a: Assignment | None = by_id.get(bar.task)
            team = ", ".join(a.robots) if a else lane.robot
            bx = x(bar.start)
            bw = max(round((bar.end - bar.start) * scale, 2), 1.0)
            hover = f"{bar.task} {bar.label}\n{_fmt(bar.start)}-{_fmt(bar.end)} h\nrobots: {team}"
            out.append(f'<g class="task" data-task={quoteattr(bar.task)}>')
            out.append(f"<title>{escape(hover)}</title>")
            out.append(
                f'<rect class="bar" x="{bx}" y="{by}" width="{bw}" height="{bar_h}" rx="3" '
                f'fill="{colours.get(bar.task, _PALETTE[-1])}" '
                'stroke="#333333" stroke-width="0.6"/>'
            )
            if len(bar.task) * 6.5 + 4 <= bw:
                out.append(
                    f'<text x="{round(bx + bw / 2, 2)}" y="{by + bar_h / 2 + 4}" '
                    f'text-anchor="middle" pointer-events="none">{escape(bar.task)}</text>'
                )
            out.append("</g>")

    mx = x(plan.makespan_hours)
    out.append(
        f'<line class="makespan" x1="{mx}" y1="{top - 4}" x2="{mx}" '
        f'y2="{top + lane_h * len(rows)}" stroke="#c0392b" stroke-width="1.5" '
        'stroke-dasharray="4 3"/>'
    )
    out.append("</svg>")
    return "\n".join(out) + "\n"


def critical_path(project: Project, plan: Plan) -> list[str]:
    """Task ids of a chain that explains the makespan, first task first.

    Each task of the chain starts exactly when the one before it ends, linked by precedence,
    a shared robot or a conflict (preferred in that order); the chain ends at the makespan.
    Chains whose first task starts at its release or at time 0 are preferred (they show the
    makespan cannot shrink without changing them), then longer ones. Empty for an empty plan.
    """
    entries = list({a.id: a for a in reversed(plan.tasks)}.values())[::-1]
    if not entries:
        return []
    order = {a.id: i for i, a in enumerate(entries)}
    by_id = {a.id: a for a in entries}
    by_robot: dict[str, list[Assignment]] = {}
    for a in entries:
        for rid in dict.fromkeys(a.robots):
            by_robot.setdefault(rid, []).append(a)
    rivals: dict[str, set[str]] = {}
    for x, y in project.conflicts:
        rivals.setdefault(x, set()).add(y)
        rivals.setdefault(y, set()).add(x)

    def tight(p: Assignment, a: Assignment) -> bool:
        return abs(p.end_hours - a.start_hours) <= EPS and p.start_hours < a.start_hours - EPS

    def links(a: Assignment) -> list[tuple[int, Assignment]]:
        """Tight predecessors of ``a`` with the rank of their link (0 = precedence)."""
        task = project.tasks.get(a.id)
        found: dict[str, tuple[int, Assignment]] = {}
        candidates: list[tuple[int, list[Assignment]]] = [
            (0, [by_id[p] for p in (task.after if task else []) if p in by_id]),
            *((1, by_robot[rid]) for rid in dict.fromkeys(a.robots)),
            (2, [by_id[r] for r in sorted(rivals.get(a.id, ())) if r in by_id]),
        ]
        for rank, group in candidates:
            for p in group:
                if p.id not in found and tight(p, a):
                    found[p.id] = (rank, p)
        return list(found.values())

    score: dict[str, tuple[bool, int]] = {}
    back: dict[str, str | None] = {}
    for a in sorted(entries, key=lambda a: (a.start_hours, order[a.id])):
        task = project.tasks.get(a.id)
        release = task.release_hours if task else 0.0
        grounded = abs(a.start_hours) <= EPS or abs(a.start_hours - release) <= EPS
        best: tuple[tuple[bool, int], int, int] = ((grounded, 1), 0, 0)
        back[a.id] = None
        for rank, p in links(a):
            ground, length = score[p.id]
            cand = ((ground, length + 1), -rank, -order[p.id])
            if cand > best:
                best, back[a.id] = cand, p.id
        score[a.id] = best[0]

    makespan = plan.makespan_hours
    last = max(
        (a for a in entries if abs(a.end_hours - makespan) <= EPS),
        key=lambda a: (score[a.id], -order[a.id]),
    )
    chain: list[str] = []
    node: str | None = last.id
    while node is not None:
        chain.append(node)
        node = back[node]
    return chain[::-1]
