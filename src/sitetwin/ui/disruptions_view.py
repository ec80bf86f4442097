"""The disruptions panel (operators): report a robot down or repaired, a material late, a
task slower; and every disruption reported so far."""

from __future__ import annotations

from collections.abc import Sequence

from sitetwin.api.schemas.status import DisruptionPublic, MaterialPublic, RobotPublic, TaskPublic
from sitetwin.ui.fmt import clock
from sitetwin.ui.html import Markup, el, join, void

__all__ = ["render_disruption_forms", "render_disruption_list"]


def _form(site_url: str, kind: str, legend: str, *fields: Markup, button: str) -> Markup:
    return el(
        "form",
        el(
            "fieldset",
            el("legend", legend),
            void("input", type="hidden", name="kind", value=kind),
            *fields,
            el("button", button, type="submit"),
        ),
        hx_post=f"{site_url}/disruptions",
        hx_target="#disruptions-body",
        hx_swap="innerHTML",
        hx_disabled_elt="find button",
        class_="disrupt-form",
        id=f"disrupt-{kind}",
    )


def _select(name: str, label: str, options: Sequence[tuple[str, str]], field_id: str) -> Markup:
    opts = [el("option", text, value=value) for value, text in options] or [
        el("option", "(none)", value="", disabled=True, selected=True)
    ]
    return el(
        "label",
        label,
        " ",
        el("select", opts, name=name, id=field_id, required=True, disabled=not options),
    )


def render_disruption_forms(
    site_url: str,
    robots: Sequence[RobotPublic],
    tasks: Sequence[TaskPublic],
    materials: Sequence[MaterialPublic],
    *,
    now_hours: float,
    message: Markup | None = None,
) -> Markup:
    """The four report forms (not refreshed live: they would lose what is being typed)."""
    down = {"offline", "error"}
    up = [
        (r.id, f"{r.id} ({r.type_name or r.type})")
        for r in robots
        if r.status not in down and not r.down
    ]
    broken = [(r.id, f"{r.id} ({r.status})") for r in robots if r.status in down or r.down]
    open_tasks = [(t.id, f"{t.id} {t.name}") for t in tasks if t.status != "completed"]
    lots = [
        (m.id, f"{m.name or m.id} ({m.id})")
        for m in materials
        if m.status in ("on_order", "delivered")
    ]
    return join(
        el("div", message, class_="disrupt-message", role="status") if message else None,
        el(
            "div",
            _form(
                site_url,
                "robot_breakdown",
                "Robot down",
                _select("robot", "Robot", up, "disrupt-down-robot"),
                button="Mark down",
            ),
            _form(
                site_url,
                "robot_repaired",
                "Robot repaired",
                _select("robot", "Robot", broken, "disrupt-up-robot"),
                button="Mark repaired",
            ),
            _form(
                site_url,
                "material_delayed",
                "Material late",
                _select("material", "Material", lots, "disrupt-material"),
                el(
                    "label",
                    "arrives at ",
                    void(
                        "input",
                        type="text",
                        name="until",
                        inputmode="decimal",
                        pattern=r"\d{1,4}(:[0-5]\d)?|\d{1,4}\.\d+",
                        size="6",
                        value=clock(now_hours + 1),
                        required=True,
                        id="disrupt-until",
                        title="site time h:mm, e.g. 2:30",
                    ),
                    el("span", f" (site time h:mm; now {clock(now_hours)})", class_="muted"),
                ),
                button="Report late",
            ),
            _form(
                site_url,
                "task_slow",
                "Task slower",
                _select("task", "Task", open_tasks, "disrupt-task"),
                el(
                    "label",
                    "takes \u00d7 ",
                    void(
                        "input",
                        type="number",
                        name="factor",
                        min="1.05",
                        max="100",
                        step="0.05",
                        value="1.5",
                        required=True,
                        id="disrupt-factor",
                    ),
                ),
                button="Report slower",
            ),
            class_="disrupt-forms",
        ),
    )


def render_disruption_list(disruptions: Sequence[DisruptionPublic], *, revision: int = 0) -> Markup:
    """Every disruption reported (by operators, the fleet or the twin), newest first."""
    rows = [
        el(
            "tr",
            el("td", el("time", clock(d.at_hours))),
            el("td", d.disruption.replace("_", " ")),
            el("td", d.robot or d.task or d.material or "\u2013"),
            el("td", d.source),
            el("td", d.detail or "\u2013"),
            data_revision=d.revision,
        )
        for d in reversed(disruptions)
    ] or [el("tr", el("td", "None reported yet.", colspan="5", class_="empty"))]
    heads = ("Site time", "What", "Subject", "Reported by", "Detail")
    return el(
        "table",
        el(
            "caption",
            f"{len(disruptions)} disruption{'s' * (len(disruptions) != 1)}, newest first",
        ),
        el("thead", el("tr", *(el("th", h, scope="col") for h in heads))),
        el("tbody", rows),
        class_="tracker compact",
        data_revision=revision,
    )
