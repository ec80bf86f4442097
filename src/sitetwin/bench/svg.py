"""A box-and-strip plot of solve times per family on a log axis, as plain SVG.

No plotting library: boxes span the quartiles with the median marked, whiskers reach the
minimum and maximum, every instance is a jittered dot (hollow red when not proven
optimal), and reference values (the paper's mean and max) are black marks.
"""

from __future__ import annotations

import math
import random
import statistics
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from xml.sax.saxutils import escape

__all__ = ["Point", "Series", "time_plot"]

COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd")
FLOOR_S = 1e-3
"""Times below a millisecond are drawn at a millisecond."""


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
