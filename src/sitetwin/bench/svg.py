"""Bench plots as plain SVG, no plotting library.

``time_plot``: a box-and-strip plot of solve times per family on a log axis: boxes span
the quartiles with the median marked, whiskers reach the minimum and maximum, every
instance is a jittered dot (hollow red when not proven optimal), and reference values
(the paper's mean and max) are black marks. ``gap_plot``: every instance's gap (to the
known value, or to its own bound) sorted. ``ratio_plot``: one solver's time against
another's per instance, with the diagonal. Every instance mark has ``class="instance"``
and a ``<title>`` naming it. ``target_plot``: a bench's headline figures against their
targets (the twin and UI benches, which measure a few figures, not instances).
"""

from __future__ import annotations

import math
import random
import statistics
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from xml.sax.saxutils import escape

__all__ = [
    "GapMark",
    "Pair",
    "Point",
    "Series",
    "Target",
    "gap_plot",
    "ratio_plot",
    "target_plot",
    "time_plot",
]

COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd")
FLOOR_S = 1e-3
"""Times below a millisecond are drawn at a millisecond."""
MAX_SHARE = 3.0
"""A target plot's axis ends at three times the target."""


@dataclass(frozen=True)
class Point:
    seconds: float
    proven: bool


@dataclass(frozen=True)
class Series:
    """One solver's times, per group (family)."""

    name: str
    points: Mapping[str, Sequence[Point]]
    color: str = COLORS[0]


@dataclass(frozen=True)
class _Frame:
    left: int = 70
    top: int = 40
    plot_w: int = 0
    plot_h: int = 320
    lo: int = -3
    hi: int = 1

    def y(self, seconds: float) -> float:
        v = math.log10(max(seconds, FLOOR_S))
        return self.top + self.plot_h * (self.hi - v) / (self.hi - self.lo)


def _quartiles(values: Sequence[float]) -> tuple[float, float, float]:
    if len(values) < 2:
        return values[0], values[0], values[0]
    q1, q2, q3 = statistics.quantiles(values, n=4, method="inclusive")
    return q1, q2, q3


def _axis(f: _Frame, parts: list[str]) -> None:
    right = f.left + f.plot_w
    for e in range(f.lo, f.hi + 1):
        y = f.y(10.0**e)
        label = f"{10.0**e:g} s"
        parts.append(
            f'<line x1="{f.left}" y1="{y:.1f}" x2="{right}" y2="{y:.1f}" stroke="#ddd"/>'
            f'<text x="{f.left - 6}" y="{y + 4:.1f}" text-anchor="end">{label}</text>'
        )
    bottom = f.top + f.plot_h
    parts.append(
        f'<line x1="{f.left}" y1="{f.top}" x2="{f.left}" y2="{bottom}" stroke="#333"/>'
        f'<line x1="{f.left}" y1="{bottom}" x2="{right}" y2="{bottom}" stroke="#333"/>'
    )


def _box(f: _Frame, x: float, w: float, pts: Sequence[Point], color: str, parts: list[str]) -> None:
    times = sorted(p.seconds for p in pts)
    q1, q2, q3 = _quartiles(times)
    mid = x + w / 2
    parts.append(
        f'<line x1="{mid:.1f}" y1="{f.y(times[0]):.1f}" x2="{mid:.1f}" '
        f'y2="{f.y(times[-1]):.1f}" stroke="{color}"/>'
        f'<rect x="{x:.1f}" y="{f.y(q3):.1f}" width="{w:.1f}" '
        f'height="{max(f.y(q1) - f.y(q3), 1):.1f}" fill="{color}" fill-opacity="0.15" '
        f'stroke="{color}"/>'
        f'<line x1="{x:.1f}" y1="{f.y(q2):.1f}" x2="{x + w:.1f}" y2="{f.y(q2):.1f}" '
        f'stroke="{color}" stroke-width="2"/>'
    )
    jitter = random.Random(len(pts))
    for p in pts:
        px = x + w * (0.15 + 0.7 * jitter.random())
        style = (
            f'fill="{color}" fill-opacity="0.5"'
            if p.proven
            else 'fill="none" stroke="#d62728" stroke-width="1.2"'
        )
        parts.append(f'<circle cx="{px:.1f}" cy="{f.y(p.seconds):.1f}" r="2" {style}/>')


def _reference(f: _Frame, x0: float, x1: float, label: str, seconds: float) -> str:
    y = f.y(seconds)
    return (
        f'<line x1="{x0:.1f}" y1="{y:.1f}" x2="{x1:.1f}" y2="{y:.1f}" stroke="#000" '
        f'stroke-dasharray="4 2"/><text x="{x1 + 3:.1f}" y="{y + 3:.1f}" '
        f'font-size="9">{escape(label)}</text>'
    )


def time_plot(
    title: str,
    groups: Sequence[str],
    series: Sequence[Series],
    references: Mapping[str, Sequence[tuple[str, float]]] | None = None,
) -> str:
    """The SVG document: one column per group, one box per series inside it."""
    references = references or {}
    all_times = [p.seconds for s in series for pts in s.points.values() for p in pts]
    all_times += [v for refs in references.values() for _, v in refs]
    lo = math.floor(math.log10(max(min(all_times, default=1.0), FLOOR_S)))
    hi = math.ceil(math.log10(max(max(all_times, default=1.0), FLOOR_S)))
    col_w = 70 * len(series) + 70
    f = _Frame(plot_w=col_w * max(len(groups), 1), lo=lo, hi=max(hi, lo + 1))
    width, height = f.left + f.plot_w + 20, f.top + f.plot_h + 70
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
        f'viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="11">',
        f'<rect width="{width}" height="{height}" fill="#fff"/>',
        f'<text x="{f.left}" y="22" font-size="14" font-weight="bold">{escape(title)}</text>',
    ]
    _axis(f, parts)
    box_w = 50
    for g, group in enumerate(groups):
        x0 = f.left + g * col_w + 20
        for s_i, s in enumerate(series):
            if pts := s.points.get(group):
                _box(f, x0 + s_i * 70, box_w, pts, s.color, parts)
        for label, value in references.get(group, ()):
            parts.append(_reference(f, x0 - 10, x0 + 70 * len(series) - 20, label, value))
        parts.append(
            f'<text x="{x0 + 35 * len(series) - 10:.1f}" y="{f.top + f.plot_h + 18}" '
            f'text-anchor="middle">{escape(group)}</text>'
        )
    legend_y = f.top + f.plot_h + 45
    x = f.left
    for s in series:
        parts.append(
            f'<rect x="{x}" y="{legend_y - 9}" width="10" height="10" fill="{s.color}"/>'
            f'<text x="{x + 14}" y="{legend_y}">{escape(s.name)}</text>'
        )
        x += 20 + 7 * len(s.name) + 10
    parts.append(
        f'<circle cx="{x + 4}" cy="{legend_y - 4}" r="3" fill="none" stroke="#d62728"/>'
        f'<text x="{x + 12}" y="{legend_y}">not proven optimal</text>'
    )
    parts.append("</svg>")
    return "\n".join(parts) + "\n"


@dataclass(frozen=True)
class GapMark:
    """One instance of a gap plot; ``gap`` None means it has no plan (drawn as a cross)."""

    name: str
    group: str
    gap: float | None
    proven: bool


@dataclass(frozen=True)
class Pair:
    """One instance of a ratio plot: each solver's seconds; ``agree`` None if not both proven."""

    name: str
    x_s: float
    y_s: float
    agree: bool | None


def _header(width: int, height: int, title: str) -> list[str]:
    return [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
        f'viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="11">',
        f'<rect width="{width}" height="{height}" fill="#fff"/>',
        f'<text x="70" y="22" font-size="14" font-weight="bold">{escape(title)}</text>',
    ]


def _step(span: float) -> float:
    """A 1-2-5 tick step giving at most about six ticks over ``span``."""
    raw = span / 6
    base = 10.0 ** math.floor(math.log10(raw))
    return float(next(m * base for m in (1, 2, 5, 10) if m * base >= raw))


def _legend(parts: list[str], x: float, y: float, items: Sequence[tuple[str, str]]) -> None:
    for label, style in items:
        parts.append(
            f'<circle cx="{x + 4}" cy="{y - 4}" r="4" {style}/>'
            f'<text x="{x + 12}" y="{y}">{escape(label)}</text>'
        )
        x += 30 + 7 * len(label)


def gap_plot(title: str, y_label: str, marks: Sequence[GapMark]) -> str:
    """Instances sorted by gap (%), coloured by group; hollow red: not proven optimal."""
    gaps = [100 * m.gap for m in marks if m.gap is not None]
    lo = min(0.0, *gaps) if gaps else 0.0
    hi = max(max(gaps, default=0.0), lo + 1.0)
    step = _step(hi - lo)
    lo, hi = math.floor(lo / step) * step, math.ceil(hi / step) * step
    left, top, plot_h = 70, 40, 300
    plot_w = max(300, min(3 * len(marks), 1200))
    width, height = left + plot_w + 30, top + plot_h + 75

    def y(pct: float) -> float:
        return top + plot_h * (hi - pct) / (hi - lo)

    parts = _header(width, height, title)
    k = 0
    while (v := lo + k * step) <= hi + 1e-9:
        parts.append(
            f'<line x1="{left}" y1="{y(v):.1f}" x2="{left + plot_w}" y2="{y(v):.1f}" '
            f'stroke="#ddd"/><text x="{left - 6}" y="{y(v) + 4:.1f}" '
            f'text-anchor="end">{v:g}%</text>'
        )
        k += 1
    parts.append(
        f'<line x1="{left}" y1="{top}" x2="{left}" y2="{top + plot_h}" stroke="#333"/>'
        f'<line x1="{left}" y1="{y(0):.1f}" x2="{left + plot_w}" y2="{y(0):.1f}" stroke="#333"/>'
        f'<text x="14" y="{top + plot_h / 2:.0f}" transform="rotate(-90 14 '
        f'{top + plot_h / 2:.0f})" text-anchor="middle">{escape(y_label)}</text>'
        f'<text x="{left + plot_w / 2:.0f}" y="{top + plot_h + 20}" text-anchor="middle">'
        f"instances, sorted by gap ({len(marks)})</text>"
    )
    groups = list(dict.fromkeys(m.group for m in marks))
    color = {g: COLORS[i % len(COLORS)] for i, g in enumerate(groups)}
    ordered = sorted(marks, key=lambda m: (m.gap is None, m.gap or 0.0, m.name))
    dx = plot_w / max(len(ordered), 1)
    for i, m in enumerate(ordered):
        cx = left + dx * (i + 0.5)
        tip = f"<title>{escape(m.name)}: {'no plan' if m.gap is None else f'{m.gap:.2%}'}</title>"
        if m.gap is None:
            cy = top + 4
            parts.append(
                f'<path class="instance" d="M{cx - 3:.1f},{cy - 3} l6,6 m0,-6 l-6,6" '
                f'stroke="#d62728" stroke-width="1.5">{tip}</path>'
            )
            continue
        style = (
            f'fill="{color[m.group]}" fill-opacity="0.7"'
            if m.proven
            else 'fill="none" stroke="#d62728" stroke-width="1.2"'
        )
        parts.append(
            f'<circle class="instance" cx="{cx:.1f}" cy="{y(100 * m.gap):.1f}" r="2.5" {style}>'
            f"{tip}</circle>"
        )
    items = [(g, f'fill="{color[g]}"') for g in groups]
    items.append(("not proven optimal", 'fill="none" stroke="#d62728"'))
    _legend(parts, left, top + plot_h + 50, items)
    parts.append("</svg>")
    return "\n".join(parts) + "\n"


def ratio_plot(title: str, x_name: str, y_name: str, pairs: Sequence[Pair]) -> str:
    """Seconds of ``y_name`` against ``x_name`` per instance (log-log), the diagonal y = x.

    Marks above the diagonal are instances where ``x_name`` was faster. Filled: both proven
    with the same value; hollow grey: not both proven; red: both proven, values differ.
    """
    times = [max(t, FLOOR_S) for p in pairs for t in (p.x_s, p.y_s)]
    lo = math.floor(math.log10(min(times, default=FLOOR_S)))
    hi = max(math.ceil(math.log10(max(times, default=1.0))), lo + 1)
    left, top, side = 70, 40, 340
    width, height = max(left + side + 40, 8 * len(title) + 80), top + side + 80

    def pos(seconds: float) -> float:
        return side * (math.log10(max(seconds, FLOOR_S)) - lo) / (hi - lo)

    parts = _header(width, height, title)
    for e in range(lo, hi + 1):
        v = pos(10.0**e)
        parts.append(
            f'<line x1="{left + v:.1f}" y1="{top}" x2="{left + v:.1f}" y2="{top + side}" '
            f'stroke="#ddd"/><line x1="{left}" y1="{top + side - v:.1f}" x2="{left + side}" '
            f'y2="{top + side - v:.1f}" stroke="#ddd"/>'
            f'<text x="{left + v:.1f}" y="{top + side + 14}" text-anchor="middle">'
            f"{10.0**e:g}</text>"
            f'<text x="{left - 6}" y="{top + side - v + 4:.1f}" text-anchor="end">'
            f"{10.0**e:g}</text>"
        )
    parts.append(
        f'<rect x="{left}" y="{top}" width="{side}" height="{side}" fill="none" stroke="#333"/>'
        f'<line x1="{left}" y1="{top + side}" x2="{left + side}" y2="{top}" stroke="#000" '
        f'stroke-dasharray="4 2"/>'
        f'<text x="{left + side / 2:.0f}" y="{top + side + 32}" text-anchor="middle">'
        f"{escape(x_name)} (s)</text>"
        f'<text x="14" y="{top + side / 2:.0f}" transform="rotate(-90 14 {top + side / 2:.0f})" '
        f'text-anchor="middle">{escape(y_name)} (s)</text>'
    )
    styles = {
        True: f'fill="{COLORS[0]}" fill-opacity="0.6"',
        None: 'fill="none" stroke="#888"',
        False: 'fill="#d62728"',
    }
    for p in pairs:
        tip = f"{p.name}: {p.x_s:.3f} s vs {p.y_s:.3f} s"
        parts.append(
            f'<circle class="instance" cx="{left + pos(p.x_s):.1f}" '
            f'cy="{top + side - pos(p.y_s):.1f}" r="2.5" {styles[p.agree]}>'
            f"<title>{escape(tip)}</title></circle>"
        )
    items = [("same optimum", styles[True]), ("not both proven", styles[None])]
    items.append(("optima differ", styles[False]))
    _legend(parts, left, top + side + 60, items)
    parts.append("</svg>")
    return "\n".join(parts) + "\n"


@dataclass(frozen=True)
class Target:
    """A measured figure and its target; ``value`` None when it was not measured."""

    label: str
    value: float | None
    target: float
    unit: str
    higher_is_better: bool = False

    @property
    def met(self) -> bool:
        if self.value is None:
            return False
        return self.value >= self.target if self.higher_is_better else self.value <= self.target


def target_plot(title: str, figures: Sequence[Target]) -> str:
    """One bar per figure, as a share of its target (dashed line = the target).

    Green bars meet their target, red ones miss it; below the target is good for times,
    above it for rates (``higher_is_better``). Bars beyond ``MAX_SHARE`` times the target
    are cut at the edge (the label has the value). Each bar has ``class="figure"``.
    """
    left, top, bar_h, gap, plot_w = 70, 44, 18, 30, 420
    shares = [f.value / f.target for f in figures if f.value is not None and f.target > 0]
    top_share = min(max(2.0, math.ceil(max(shares, default=1.0) * 2) / 2), MAX_SHARE)
    width = left + plot_w + 40
    height = top + len(figures) * (bar_h + gap) + 40

    def x(share: float) -> float:
        return left + plot_w * min(share, top_share) / top_share

    parts = _header(width, height, title)
    bottom = top + len(figures) * (bar_h + gap)
    for k in range(int(top_share / 0.5) + 1):
        parts.append(
            f'<line x1="{x(k / 2):.1f}" y1="{top - 4}" x2="{x(k / 2):.1f}" y2="{bottom}" '
            f'stroke="#eee"/><text x="{x(k / 2):.1f}" y="{bottom + 14}" '
            f'text-anchor="middle">{k / 2:g}x</text>'
        )
    for i, f in enumerate(figures):
        y = top + i * (bar_h + gap) + 14
        share = f.value / f.target if f.value is not None and f.target > 0 else 0.0
        color = "#2ca02c" if f.met else "#d62728"
        shown = "not measured" if f.value is None else f"{f.value:g} {f.unit}"
        goal = f"{'≥' if f.higher_is_better else '≤'} {f.target:g} {f.unit}"
        parts.append(
            f'<text x="{left}" y="{y - 4}">{escape(f.label)}: {escape(shown)} '
            f"(target {escape(goal)})</text>"
            f'<rect class="figure" x="{left}" y="{y}" width="{x(share) - left:.1f}" '
            f'height="{bar_h}" fill="{color}" fill-opacity="0.7">'
            f"<title>{escape(f.label)}: {escape(shown)}</title></rect>"
        )
    parts.append(
        f'<line x1="{x(1):.1f}" y1="{top - 4}" x2="{x(1):.1f}" y2="{bottom}" stroke="#000" '
        f'stroke-dasharray="4 2"/><text x="{x(1) + 4:.1f}" y="{top - 8}">target</text>'
        f'<text x="{left + plot_w / 2:.0f}" y="{bottom + 30}" text-anchor="middle">'
        "measured / target</text>"
    )
    parts.append("</svg>")
    return "\n".join(parts) + "\n"
