"""The Gantt chart: one lane per robot, the plan's bar above what was reported, a "now"
line, the critical path marked, and the previous position of what moved (ghosts).

Server-rendered SVG: one response, nothing to lay out in the browser. The small script
(``sitetwin.js``) only moves the now line and draws dependency arrows on hover or focus,
from the ``data-`` attributes written here.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from sitetwin.api.schemas.plans import ActualBar, GanttPublic, PlanSummary
from sitetwin.plan.gantt import Bar, Lane
from sitetwin.twin.diff import PlanDiff, Window
from sitetwin.ui.diff_view import render_diff, task_label
from sitetwin.ui.fmt import arrows, clock, duration
from sitetwin.ui.html import Markup, el, join

__all__ = [
    "GanttGeometry",
    "GanttOptions",
    "render_gantt",
    "render_gantt_controls",
    "render_gantt_panel",
]

PALETTE_SIZE = 10


@dataclass(frozen=True)
class GanttGeometry:
    """SVG user units; the SVG scales to its box, so these are proportions."""

    left: float = 160.0
    chart: float = 830.0
    right: float = 10.0
    top: float = 30.0
    lane: float = 36.0
    plan_y: float = 4.0
    plan_h: float = 15.0
    actual_y: float = 22.0
    actual_h: float = 9.0
    bottom: float = 8.0

    @property
    def width(self) -> float:
        return self.left + self.chart + self.right


@dataclass(frozen=True)
class GanttOptions:
    """What the chart is drawn with besides the lanes."""

    labels: Mapping[str, str]
    """Task id -> name."""
    templates: Mapping[str, str]
    """Task id -> its catalogue task (colour: copies look like their template)."""
    type_names: Mapping[str, str]
    speed: float | None = None
    """Site hours per real hour, for the moving now line (None: moves on refresh only)."""
    live: bool = True
    """The site is running (the now line moves)."""
    compare: PlanDiff | None = None
    compare_version: int | None = None


def _span(g: GanttPublic, compare: PlanDiff | None) -> float:
    ends = [g.makespan_hours, g.now_hours]
    ends += [a.end if a.end is not None else a.start for a in g.actual]
    if compare is not None and compare.makespan_before_hours is not None:
        ends.append(compare.makespan_before_hours)
    span = max(ends)
    return max(span * 1.03, 1.0)


def _tick_step(span: float, max_ticks: int = 12) -> float:
    """A 'nice' step of 5, 10, 15, 30 min or 1, 2, 4, 6, 12, 24 h for about 12 ticks."""
    for step in (1 / 12, 1 / 6, 0.25, 0.5, 1.0, 2.0, 4.0, 6.0, 12.0, 24.0, 48.0):
        if span / step <= max_ticks:
            return step
    return math.ceil(span / max_ticks / 24) * 24


class _Chart:
    def __init__(self, g: GanttPublic, opts: GanttOptions, geo: GanttGeometry) -> None:
        self.g = g
        self.opts = opts
        self.geo = geo
        self.span = _span(g, opts.compare)
        self.scale = geo.chart / self.span
        self.critical = set(g.critical_path)
        self.moved = {m.task: m for m in opts.compare.moved} if opts.compare else {}
        order = {t: i for i, t in enumerate(dict.fromkeys(opts.templates.values()))}
        self.colour = {tid: order.get(tpl, 0) % PALETTE_SIZE for tid, tpl in opts.templates.items()}

    def x(self, hours: float) -> float:
        return round(self.geo.left + max(hours, 0.0) * self.scale, 1)

    def w(self, start: float, end: float) -> float:
        return round(max((end - start) * self.scale, 1.5), 1)

    def lane_y(self, i: int) -> float:
        return self.geo.top + i * self.geo.lane

    @property
    def height(self) -> float:
        return self.geo.top + self.geo.lane * len(self.g.lanes) + self.geo.bottom

    # -- pieces -----------------------------------------------------------------------------

    def defs(self) -> Markup:
        hatch = el(
            "pattern",
            el("rect", width="6", height="6", class_="hatch-bg"),
            el("path", d="M0,6 L6,0", class_="hatch-line"),
            id="gantt-hatch",
            width="6",
            height="6",
            patternUnits="userSpaceOnUse",
            patternTransform="rotate(0)",
        )
        down = el(
            "pattern",
            el("path", d="M0,8 L8,0", class_="down-line"),
            id="gantt-down",
            width="8",
            height="8",
            patternUnits="userSpaceOnUse",
        )
        arrow = el(
            "marker",
            el("path", d="M0,0 L8,4 L0,8 z", class_="dep-head"),
            id="gantt-arrow",
            viewBox="0 0 8 8",
            refX="8",
            refY="4",
            markerWidth="7",
            markerHeight="7",
            orient="auto",
        )
        return el("defs", hatch, down, arrow)

    def lanes(self) -> Markup:
        geo = self.geo
        out = []
        for i, lane in enumerate(self.g.lanes):
            y = self.lane_y(i)
            cls = "lane" + (" down" if lane.down else "") + (" odd" if i % 2 else "")
            type_name = self.opts.type_names.get(lane.robot_type, lane.robot_type)
            out.append(
                el(
                    "g",
                    el("rect", x="0", y=y, width=geo.width, height=geo.lane, class_="lane-bg"),
                    el(
                        "text",
                        lane.robot + (" (down)" if lane.down else ""),
                        x="6",
                        y=y + 15,
                        class_="lane-name",
                    ),
                    el("text", type_name, x="6", y=y + 29, class_="lane-type"),
                    class_=cls,
                    data_lane=lane.robot,
                )
            )
        return join(out)

    def grid(self) -> Markup:
        geo = self.geo
        step = _tick_step(self.span)
        bottom = self.lane_y(len(self.g.lanes))
        out = [el("text", "site time h:mm", x="6", y=geo.top - 12, class_="axis-unit")]
        for k in range(math.floor(self.span / step + 1e-9) + 1):
            t = k * step
            x = self.x(t)
            out.append(el("line", x1=x, y1=geo.top - 4, x2=x, y2=bottom, class_="tick"))
            out.append(el("text", clock(t), x=x, y=geo.top - 10, class_="tick-label"))
        return join(out)

    def _plan_bar(self, lane_index: int, lane: Lane, bar: Bar) -> Markup:
        geo = self.geo
        y = self.lane_y(lane_index) + geo.plan_y
        x, w = self.x(bar.start), self.w(bar.start, bar.end)
        after = self.g.after.get(bar.task, [])
        crit = bar.task in self.critical
        moved = self.moved.get(bar.task)
        lines = [
            f"{task_label(self.opts.labels, bar.task)}",
            f"planned {clock(bar.start)}\u2013{clock(bar.end)} ({duration(bar.end - bar.start)}) "
            f"on {lane.robot}",
        ]
        if after:
            lines.append("waits for " + ", ".join(after))
        if crit:
            lines.append("on the critical path")
        if moved is not None and moved.before is not None:
            lines.append(
                f"in v{self.opts.compare_version}: {clock(moved.before.start_hours)}\u2013"
                f"{clock(moved.before.end_hours)} with {', '.join(moved.before.robots)}"
            )
        label = ("◆ " if crit else "") + bar.task
        text = (
            el("text", label, x=round(x + 3, 1), y=y + geo.plan_h - 4, class_="bar-label")
            if len(label) * 6.2 + 6 <= w
            else None
        )
        cls = f"bar plan c{self.colour.get(bar.task, 0)}"
        cls += " crit" if crit else ""
        cls += " moved" if moved is not None else ""
        return el(
            "g",
            el("title", "\n".join(lines)),
            el("rect", x=x, y=y, width=w, height=geo.plan_h, rx="2"),
            text,
            class_=cls,
            data_task=bar.task,
            data_after=" ".join(after) or None,
            data_lane=lane.robot,
        )

    def _ghost(self, lane_index: int, task: str, before: Window) -> Markup:
        geo = self.geo
        y = self.lane_y(lane_index) + geo.plan_y
        return el(
            "rect",
            el(
                "title",
                f"{task} in v{self.opts.compare_version}: "
                f"{clock(before.start_hours)}\u2013{clock(before.end_hours)}",
            ),
            x=self.x(before.start_hours),
            y=y,
            width=self.w(before.start_hours, before.end_hours),
            height=geo.plan_h,
            rx="2",
            class_="ghost",
            data_task=task,
        )

    def _actual_bar(self, lane_index: int, a: ActualBar) -> Markup:
        geo = self.geo
        y = self.lane_y(lane_index) + geo.actual_y
        running = a.end is None
        end = self.g.now_hours if running else a.end
        assert end is not None
        end = max(end, a.start)
        what = "running since" if running else "ran"
        span = f"{clock(a.start)}" + ("" if running else f"\u2013{clock(end)}")
        return el(
            "g",
            el("title", f"{task_label(self.opts.labels, a.task)}\nactual: {what} {span}"),
            el("rect", x=self.x(a.start), y=y, width=self.w(a.start, end), height=geo.actual_h),
            class_="bar actual" + (" running" if running else ""),
            data_task=a.task,
            data_start=f"{a.start:.4f}",
            data_lane=a.robot,
        )

    def bars(self) -> Markup:
        index = {lane.robot: i for i, lane in enumerate(self.g.lanes)}
        out = []
        for i, lane in enumerate(self.g.lanes):
            for bar in lane.bars:
                moved = self.moved.get(bar.task)
                if moved is not None and moved.before is not None:
                    b = moved.before
                    if lane.robot in b.robots and (
                        abs(b.start_hours - bar.start) > 1e-6 or abs(b.end_hours - bar.end) > 1e-6
                    ):
                        out.append(self._ghost(i, bar.task, b))
            out.extend(self._plan_bar(i, lane, bar) for bar in lane.bars)
        for a in self.g.actual:
            if a.robot in index:
                out.append(self._actual_bar(index[a.robot], a))
        return join(out)

    def markers(self) -> Markup:
        geo = self.geo
        bottom = self.lane_y(len(self.g.lanes))
        mx = self.x(self.g.makespan_hours)
        nx = self.x(self.g.now_hours)
        near_edge = mx > geo.width - 60
        makespan = el(
            "g",
            el("line", x1=mx, y1=geo.top - 4, x2=mx, y2=bottom, class_="makespan-line"),
            el(
                "text",
                f"end {clock(self.g.makespan_hours)}",
                x=mx - 3 if near_edge else mx + 3,
                y=bottom - 3,
                text_anchor="end" if near_edge else None,
            ),
            class_="makespan",
        )
        now = el(
            "g",
            el("line", x1=nx, y1=geo.top - 6, x2=nx, y2=bottom),
            el("text", f"now {clock(self.g.now_hours)}", x=nx + 3, y=geo.top - 1),
            class_="now",
            id="gantt-now",
        )
        return join(makespan, el("g", class_="deps", id="gantt-deps"), now)

    def svg(self) -> Markup:
        geo = self.geo
        h = round(self.height, 1)
        return el(
            "svg",
            el("title", f"Gantt chart of plan v{self.g.version}"),
            self.defs(),
            self.lanes(),
            self.grid(),
            self.bars(),
            self.markers(),
            xmlns="http://www.w3.org/2000/svg",
            viewBox=f"0 0 {geo.width} {h}",
            width="100%",
            class_="gantt-svg",
            role="group",
            tabindex="0",
            aria_label=(
                f"Gantt chart of plan v{self.g.version}: {len(self.g.lanes)} robots. "
                "Use the arrow keys to step through the tasks."
            ),
            data_left=geo.left,
            data_scale=f"{self.scale:.6f}",
            data_now=f"{self.g.now_hours:.5f}",
            data_speed=f"{self.opts.speed:g}" if self.opts.speed and self.opts.live else None,
            data_live="1" if self.opts.live else "0",
        )


def render_gantt(g: GanttPublic, opts: GanttOptions, geo: GanttGeometry | None = None) -> Markup:
    """The SVG chart alone (the bench and the panel use it)."""
    return _Chart(g, opts, geo or GanttGeometry()).svg()


def _legend() -> Markup:
    items = [
        ("sw-plan", "planned"),
        ("sw-actual", "actual (reported)"),
        ("sw-crit", "◆ critical path"),
        ("sw-ghost", "earlier position (compared version)"),
        ("sw-now", "now"),
        ("sw-down", "robot down"),
    ]
    return el(
        "ul",
        *(
            el("li", el("span", class_=f"swatch {cls}", aria_hidden="true"), text)
            for cls, text in items
        ),
        class_="legend",
        aria_label="Legend",
    )


def render_gantt_controls(
    versions: Sequence[PlanSummary],
    *,
    selected: int | None,
    against: int | None,
    panel_url: str,
) -> Markup:
    """The plan version to show (empty: the one in force, following new ones) and the
    version to compare it with (empty: the one before; 0: none). Changing either
    reloads the chart."""
    latest = versions[-1].version if versions else 0
    shown = selected if selected is not None else latest
    version_opts = [el("option", f"latest (v{latest})", value="", selected=selected is None)]
    for v in reversed(versions):
        version_opts.append(
            el(
                "option",
                f"v{v.version} · {clock(v.adopted_hours)} · {arrows(v.reason)} · "
                f"{duration(v.makespan_hours)}",
                value=str(v.version),
                selected=selected == v.version,
            )
        )
    against_opts = [
        el("option", "the version before", value="", selected=against is None),
        el("option", "nothing", value="0", selected=against == 0),
    ]
    for v in reversed(versions):
        if v.version != shown:
            against_opts.append(
                el("option", f"v{v.version}", value=str(v.version), selected=against == v.version)
            )
    return el(
        "form",
        el(
            "label",
            "Plan version ",
            el("select", version_opts, name="version", id="gantt-version"),
        ),
        el(
            "label",
            "compare with ",
            el("select", against_opts, name="against", id="gantt-against"),
        ),
        class_="filters gantt-controls",
        id="gantt-filter",
        hx_get=panel_url,
        hx_target="#gantt-body",
        hx_trigger="change, submit",
        data_versions=len(versions),
    )


def render_gantt_panel(
    g: GanttPublic,
    opts: GanttOptions,
    versions: Sequence[PlanSummary],
    *,
    revision: int = 0,
) -> Markup:
    """The chart of one version, the critical path in words, the diff to the compared
    version and the legend (the version pickers are ``render_gantt_controls``)."""
    current = next((v for v in versions if v.version == g.version), None)
    heading = f"Plan v{g.version} of {len(versions)}"
    if current is not None:
        heading += f" · adopted {clock(current.adopted_hours)} · {arrows(current.reason)}"
    chain = " → ".join(g.critical_path)
    diff_part: Markup | None = None
    if opts.compare is not None:
        what = f"v{opts.compare_version}" if opts.compare_version else "nothing"
        diff_part = el(
            "section",
            el("h3", f"What moved from {what} to v{g.version}"),
            render_diff(opts.compare, opts.labels),
            class_="gantt-diff",
            aria_label="Plan diff",
        )
    return el(
        "div",
        el("h3", heading, class_="gantt-heading", data_version=g.version),
        el(
            "p",
            el("strong", f"Makespan {duration(g.makespan_hours)}"),
            f" · critical path: {chain}" if chain else "",
            class_="gantt-facts",
        ),
        _legend(),
        el("div", render_gantt(g, opts), class_="gantt-scroll"),
        el(
            "p",
            "Point at or focus a bar to see what it waits for and what waits for it.",
            class_="gantt-detail",
            id="gantt-detail",
            aria_live="polite",
        ),
        diff_part,
        class_="gantt",
        data_revision=revision,
    )
