"""The site view: a plan (top view) with building elements, robots and materials.

Elements are the BIM model's footprints when the site has a model, otherwise a schematic
(one box per construction task, where the simulated fleet works on it, or on a grid). Each
element is unbuilt (faint, dashed), in progress (hatched) or as-built (solid), and says so
in its title and in the table under the plan. Robots are drawn where they last reported
and material lots where the fleet put them; the view is fitted to the footprints and those
positions together. A robot at work points to the element it works on; robots far outside
the building (another frame, a yard across town) are drawn in a row above it instead of
shrinking the plan to a dot.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

from sitetwin.api.schemas.status import ElementPublic, MaterialPublic, RobotPublic
from sitetwin.twin.state import ElementState
from sitetwin.ui.fmt import (
    ELEMENT_STATUSES,
    MATERIAL_STATUSES,
    ROBOT_STATUSES,
    clock,
    status_badge,
)
from sitetwin.ui.html import Markup, el, join

__all__ = [
    "PlanElement",
    "bim_elements",
    "render_site_panel",
    "render_site_plan",
    "schematic_elements",
]

Point = tuple[float, float]
WIDTH = 1000.0
MAX_HEIGHT = 620.0
PAD = 40.0
BAND_ROW = 30.0
"""Height of a row of robots outside a building's plan."""
BAND_STEP = 92.0
NEAR = 20.0
"""Metres beyond a building's plan that a position may lie and still be drawn to scale."""
LOT_STEP = 13.0
_DROPPED = re.compile(r"\(\s*(-?\d+(?:\.\d+)?)\s*,\s*(-?\d+(?:\.\d+)?)\s*\)")


@dataclass(frozen=True)
class PlanElement:
    """One thing to draw: a polygon in site metres with a state."""

    key: str
    label: str
    kind: str
    state: str
    polygon: tuple[Point, ...]
    tasks: tuple[str, ...]


def _box(cx: float, cy: float, w: float, h: float) -> tuple[Point, ...]:
    return (
        (cx - w / 2, cy - h / 2),
        (cx + w / 2, cy - h / 2),
        (cx + w / 2, cy + h / 2),
        (cx - w / 2, cy + h / 2),
    )


def schematic_elements(
    elements: Mapping[str, ElementState],
    labels: Mapping[str, str],
    locate: Callable[[str], Point] | None = None,
) -> list[PlanElement]:
    """One box per element of the twin (a construction task): at ``locate(task)`` (where the
    fleet works on it), else on a grid of six columns."""
    out = []
    for i, (tid, e) in enumerate(elements.items()):
        if locate is not None:
            cx, cy = locate(tid)
            poly = _box(cx, cy, 3.0, 2.0)
        else:
            col, row = i % 6, i // 6
            poly = _box(3.0 + col * 5.0, 2.0 + row * 3.5, 4.0, 2.5)
        out.append(
            PlanElement(
                key=tid,
                label=labels.get(tid, tid),
                kind="task",
                state=e.status.value,
                polygon=poly,
                tasks=(tid,),
            )
        )
    return out


def bim_elements(elements: Sequence[ElementPublic]) -> list[PlanElement]:
    """The model's elements as the API gives them (footprint, else the bounding box)."""
    out = []
    for e in elements:
        b = e.bbox
        poly = tuple(e.footprint) or (
            (b.xmin, b.ymin),
            (b.xmax, b.ymin),
            (b.xmax, b.ymax),
            (b.xmin, b.ymax),
        )
        out.append(
            PlanElement(
                key=e.global_id,
                label=e.name or e.ifc_class,
                kind=e.ifc_class,
                state=e.state,
                polygon=tuple((float(x), float(y)) for x, y in poly),
                tasks=e.tasks,
            )
        )
    return out


def _dropped_at(location: str | None) -> Point | None:
    """``dropped at (12, 7)`` -> (12, 7); named places have no coordinates."""
    if not location:
        return None
    m = _DROPPED.search(location)
    return (float(m.group(1)), float(m.group(2))) if m else None


class _Frame:
    """Site metres -> SVG units (y up on site, down on screen), keeping proportions."""

    def __init__(self, points: Sequence[Point], top: float = 0.0) -> None:
        self.top = top
        xs = [p[0] for p in points] or [0.0]
        ys = [p[1] for p in points] or [0.0]
        self.x0, self.x1 = min(xs), max(xs)
        self.y0, self.y1 = min(ys), max(ys)
        w = max(self.x1 - self.x0, 1.0)
        h = max(self.y1 - self.y0, 1.0)
        self.k = min((WIDTH - 2 * PAD) / w, (MAX_HEIGHT - 2 * PAD) / h)
        self.height = round(h * self.k + 2 * PAD + 30 + top, 1)

    def p(self, x: float, y: float) -> Point:
        return (
            round(PAD + (x - self.x0) * self.k, 1),
            round(self.top + PAD + (self.y1 - y) * self.k, 1),
        )

    def inside(self, x: float, y: float) -> bool:
        margin = PAD / self.k
        return (
            self.x0 - margin <= x <= self.x1 + margin and self.y0 - margin <= y <= self.y1 + margin
        )


def _near(plan: Sequence[Point], p: Point) -> bool:
    """Within ``NEAR`` metres of the plan's bounding box."""
    xs, ys = [q[0] for q in plan], [q[1] for q in plan]
    return min(xs) - NEAR <= p[0] <= max(xs) + NEAR and min(ys) - NEAR <= p[1] <= max(ys) + NEAR


def _lots(f: _Frame, placed: Sequence[MaterialPublic], at: Mapping[str, Point]) -> list[Markup]:
    """Material lots where the fleet reported them, side by side when they share a spot;
    a spot's name (``storage``) is written under it."""
    spots: dict[Point, list[MaterialPublic]] = {}
    for m in placed:
        if f.inside(*at[m.id]):
            spots.setdefault(at[m.id], []).append(m)
    out = []
    for spot, lots in spots.items():
        x, y = f.p(*spot)
        name = _DROPPED.sub("", lots[0].location or "").strip()
        for i, m in enumerate(lots):
            out.append(
                el(
                    "g",
                    el("title", f"{m.name or m.id}: on site at {m.location}"),
                    el("rect", x=x - 5 + i * LOT_STEP, y=y - 5, width="10", height="10"),
                    class_="lot",
                    data_material=m.id,
                    data_x=spot[0],
                    data_y=spot[1],
                )
            )
        if name == "storage":
            out.append(el("text", "storage", x=x - 4, y=y + 18, class_="store"))
    return out


def _centre(poly: Sequence[Point]) -> Point:
    return sum(p[0] for p in poly) / len(poly), sum(p[1] for p in poly) / len(poly)


def _element(f: _Frame, e: PlanElement) -> Markup:
    pts = [f.p(x, y) for x, y in e.polygon]
    word = ELEMENT_STATUSES.get(e.state, ("", e.state))[1]
    tasks = f" · tasks {', '.join(e.tasks)}" if e.tasks else ""
    cx, cy = f.p(*_centre(e.polygon))
    xs = [p[0] for p in pts]
    ys = [p[1] for p in pts]
    wide = max(xs) - min(xs) if max(ys) - min(ys) >= 12 else 0.0
    label = e.label if len(e.label) * 6.5 <= wide else e.key
    return el(
        "g",
        el("title", f"{e.label} ({e.kind}): {word}{tasks}"),
        el("polygon", points=" ".join(f"{x},{y}" for x, y in pts)),
        el("text", label, x=cx, y=cy + 4, class_="el-label") if len(label) * 6.5 <= wide else None,
        class_=f"element el-{e.state}",
        data_element=e.key,
        data_state=e.state,
        data_tasks=" ".join(e.tasks),
    )


_SHAPES = {
    "idle": "circle-open",
    "working": "circle",
    "charging": "circle-open",
    "offline": "triangle",
    "error": "triangle",
}


def _robot(
    f: _Frame, r: RobotPublic, target: Point | None, carried: list[str], band: Point | None
) -> Markup:
    """A robot at its position, or at ``band`` (the "elsewhere on site" row) when it is
    outside the plan."""
    assert r.x is not None and r.y is not None
    off_plan = band is not None
    x, y = band if band is not None else f.p(r.x, r.y)
    shape = _SHAPES.get(r.status, "circle")
    if off_plan:
        shape += " off-plan"
    if shape.startswith("triangle"):
        mark = el("polygon", points=f"{x},{y - 9} {x + 9},{y + 7} {x - 9},{y + 7}")
    else:
        mark = el("circle", cx=x, cy=y, r="8")
    word = ROBOT_STATUSES.get(r.status, ("", r.status))[1]
    doing = f" on {r.task}" if r.task else ""
    where = f" at ({r.x:g}, {r.y:g}) m" + (", outside this plan" if off_plan else "")
    link = None
    if target is not None and r.status == "working":
        tx, ty = target
        link = el("line", x1=x, y1=y, x2=tx, y2=ty, class_="robot-link")
    cargo = [
        el(
            "rect",
            el("title", f"carrying {name}"),
            x=x + 9 + 9 * i,
            y=y - 14,
            width="7",
            height="7",
            class_="cargo",
        )
        for i, name in enumerate(carried)
    ]
    return el(
        "g",
        el(
            "title",
            f"{r.id} ({r.type_name or r.type}): {word}{doing}{where}"
            + (f"; carrying {', '.join(carried)}" if carried else ""),
        ),
        link,
        mark,
        cargo,
        el("text", r.id, x=x + 11, y=y + 4, class_="robot-label"),
        class_=f"robot robot-{r.status} {shape}",
        data_robot=r.id,
        data_status=r.status,
        data_task=r.task,
    )


def render_site_plan(
    elements: Sequence[PlanElement],
    robots: Sequence[RobotPublic],
    materials: Sequence[MaterialPublic],
    *,
    source: str,
) -> Markup:
    """The SVG plan: elements, materials lying on site, robots (with what they carry).

    A BIM plan is framed on the building, so its elements stay readable; robots that
    report a position outside it are drawn in a row "elsewhere on site" above the plan (their
    titles give the position), still linked to the element they work on."""
    located = [r for r in robots if r.x is not None and r.y is not None]
    dropped = {
        m.id: p for m in materials if m.status == "delivered" and (p := _dropped_at(m.location))
    }
    points: list[Point] = [p for e in elements for p in e.polygon]
    where = [(r.x, r.y) for r in located if r.x is not None and r.y is not None]
    where += list(dropped.values())
    points += [p for p in where if _near(points, p)] if source == "bim" and points else where
    f = _Frame(points)
    away = [r for r in located if r.x is not None and r.y is not None and not f.inside(r.x, r.y)]
    per_row = max(int((WIDTH - PAD - 160) // BAND_STEP), 1)
    rows = -(-len(away) // per_row)
    if away:
        f = _Frame(points, top=rows * BAND_ROW + 14)
    band = {
        r.id: (PAD + 160 + (i % per_row) * BAND_STEP, (i // per_row) * BAND_ROW + 26)
        for i, r in enumerate(away)
    }
    centre = {t: f.p(*_centre(e.polygon)) for e in elements for t in e.tasks}
    carried: dict[str, list[str]] = {}
    for m in materials:
        if m.status == "carried":
            for rid in m.robots:
                carried.setdefault(rid, []).append(m.name or m.id)
    lots = _lots(f, [m for m in materials if m.id in dropped], dropped)
    in_store = [
        m
        for m in materials
        if m.status == "delivered" and not (m.id in dropped and f.inside(*dropped[m.id]))
    ]
    names = ", ".join(m.name or m.id for m in in_store[:6]) + ("…" if len(in_store) > 6 else "")
    store = (
        el(
            "text",
            f"▣ on site, not on this plan: {len(in_store)} lot{'s' * (len(in_store) != 1)}"
            f" ({names})",
            x=PAD,
            y=f.height - 10,
            class_="store",
        )
        if in_store
        else None
    )
    title = "BIM model footprints" if source == "bim" else "Schematic site plan"
    return el(
        "svg",
        el("title", title),
        el(
            "defs",
            el(
                "pattern",
                el("rect", width="6", height="6", class_="hatch-bg"),
                el("path", d="M0,6 L6,0", class_="hatch-line"),
                id="site-hatch",
                width="6",
                height="6",
                patternUnits="userSpaceOnUse",
            ),
        ),
        el("text", "elsewhere on site:", x=PAD, y=30, class_="store") if away else None,
        el("g", [_element(f, e) for e in elements], class_="elements"),
        el("g", lots, class_="lots"),
        el(
            "g",
            [
                _robot(
                    f,
                    r,
                    centre.get(r.task) if r.task else None,
                    carried.get(r.id, []),
                    band.get(r.id),
                )
                for r in located
            ],
            class_="robots",
        ),
        store,
        xmlns="http://www.w3.org/2000/svg",
        viewBox=f"0 0 {WIDTH:g} {f.height}",
        width="100%",
        class_="site-svg",
        role="img",
        aria_label=f"{title}: {len(elements)} elements, {len(located)} robots",
    )


def _legend() -> Markup:
    items = [
        ("sw-el-unbuilt", "◌ unbuilt"),
        ("sw-el-in_progress", "◐ in progress"),
        ("sw-el-as_built", "■ as-built"),
        ("sw-robot-working", "● robot working"),
        ("sw-robot-idle", "○ robot idle / charging"),
        ("sw-robot-alert", "▲ robot offline / error"),
        ("sw-cargo", "▪ material carried"),
        ("sw-lot", "▣ material on site"),
    ]
    return el(
        "ul",
        *(el("li", el("span", class_=f"swatch {c}", aria_hidden="true"), t) for c, t in items),
        class_="legend",
        aria_label="Legend",
    )


def _material_where(m: MaterialPublic) -> str:
    if m.status == "carried" and m.robots:
        return "on " + ", ".join(m.robots)
    if m.status == "on_order":
        return f"arrives {clock(m.eta_hours)}" if m.eta_hours is not None else "ordered"
    if m.status == "installed":
        return "built in by " + (", ".join(m.installed_by) or "\u2013")
    return m.location or "on site"


def render_site_panel(
    elements: Sequence[PlanElement],
    robots: Sequence[RobotPublic],
    materials: Sequence[MaterialPublic],
    *,
    source: str,
    note: str = "",
    revision: int = 0,
) -> Markup:
    """The plan, its legend, robots without a position, then elements and materials as
    tables (the same facts, readable without the drawing)."""
    unplaced = [r.id for r in robots if r.x is None or r.y is None]
    counts = {s: sum(1 for e in elements if e.state == s) for s in ELEMENT_STATUSES}
    summary = join(
        *(
            el("span", status_badge("el", s, ELEMENT_STATUSES), f" {n} ", class_="count-text")
            for s, n in counts.items()
        )
    )
    element_rows = [
        el(
            "tr",
            el("th", e.label, scope="row"),
            el("td", e.kind),
            el("td", status_badge("el", e.state, ELEMENT_STATUSES)),
            el("td", ", ".join(e.tasks) or "\u2013"),
            data_element=e.key,
        )
        for e in elements
    ]
    material_rows = [
        el(
            "tr",
            el("th", m.name or m.id, el("span", f" ({m.id})", class_="muted"), scope="row"),
            el("td", status_badge("mat", m.status, MATERIAL_STATUSES)),
            el("td", _material_where(m)),
            data_material=m.id,
        )
        for m in materials
    ]
    source_text = "from the BIM model" if source == "bim" else "schematic (no BIM model)"
    return el(
        "div",
        el("p", el("strong", "Elements: "), summary, f" · {source_text}", class_="counts"),
        el("p", note, class_="muted") if note else None,
        _legend(),
        el(
            "div",
            render_site_plan(elements, robots, materials, source=source),
            class_="site-scroll",
        ),
        el("p", "No position reported yet: " + ", ".join(unplaced), class_="muted")
        if unplaced
        else None,
        el(
            "div",
            el(
                "table",
                el("caption", f"{len(elements)} elements"),
                el(
                    "thead",
                    el(
                        "tr",
                        *(el("th", h, scope="col") for h in ("Element", "Kind", "State", "Tasks")),
                    ),
                ),
                el("tbody", element_rows),
                class_="tracker compact",
            ),
            el(
                "table",
                el("caption", f"{len(materials)} material lots"),
                el(
                    "thead",
                    el("tr", *(el("th", h, scope="col") for h in ("Material", "Status", "Where"))),
                ),
                el(
                    "tbody",
                    material_rows or el("tr", el("td", "No materials tracked.", colspan="3")),
                ),
                class_="tracker compact",
            ),
            class_="site-tables",
        ),
        class_="site",
        data_revision=revision,
    )
