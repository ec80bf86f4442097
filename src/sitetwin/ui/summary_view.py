"""The strip at the top of every view: site clock, plan in force, progress, warnings."""

from __future__ import annotations

from sitetwin.api.schemas.sites import SitePublic
from sitetwin.ui.fmt import clock, duration, signed
from sitetwin.ui.html import Markup, el

__all__ = ["render_summary"]


def _fleet(site: SitePublic) -> str:
    if site.fleet.kind != "sim":
        return "robots on site"
    speed = site.fleet.speed
    return "simulated, as fast as possible" if speed is None else f"simulated at {speed:g}\u00d7"


def render_summary(site: SitePublic) -> Markup:
    done = site.tasks.get("completed", 0)
    total = sum(site.tasks.values())
    parts: list[Markup] = [
        el(
            "span",
            el("span", "Site time ", class_="muted"),
            el("strong", clock(site.clock_hours), id="site-clock"),
            el("span", f" ({_fleet(site)})", class_="muted"),
            class_="fact",
        ),
        el(
            "span",
            el("span", "Plan ", class_="muted"),
            el("strong", f"v{site.plan_version}", id="plan-version"),
            f" · makespan {duration(site.plan_makespan_hours)}" if site.plan_makespan_hours else "",
            el(
                "span",
                f" ({signed(site.plan_makespan_hours - site.planned_makespan_hours)} on v1)",
                class_="muted",
            )
            if site.plan_makespan_hours is not None
            and site.planned_makespan_hours is not None
            and site.plan_version > 1
            else None,
            class_="fact",
        ),
        el(
            "span",
            el("span", "Done ", class_="muted"),
            el("strong", f"{done}/{total}"),
            " tasks",
            class_="fact",
        ),
    ]
    if site.complete and site.actual_makespan_hours is not None:
        parts.append(
            el("span", f"✓ complete at {clock(site.actual_makespan_hours)}", class_="fact ok")
        )
    if site.pending_interventions:
        n = site.pending_interventions
        parts.append(el("span", f"{n} update{'s' * (n != 1)} awaiting confirmation", class_="fact"))
    if site.replans_failed:
        parts.append(
            el(
                "span",
                el("span", "⚠ ", aria_hidden="true"),
                f"replan failed: {site.last_replan_failure or 'no plan found'}",
                class_="fact warn",
            )
        )
    if site.error:
        parts.append(el("span", f"⚠ site stopped: {site.error}", class_="fact warn"))
    return el(
        "div",
        *parts,
        class_="summary",
        id="summary-inner",
        data_revision=site.revision,
        data_clock=f"{site.clock_hours:.5f}",
    )
