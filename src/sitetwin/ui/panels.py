"""The pages and the panels (HTML fragments) a viewer may read.

Every fragment route takes the bearer token like the REST routes (the same dependencies,
so the same 401/403 rules); the page shells and the sign-in page are public and hold no
site data. Each panel is re-fetched by the page when an event it depends on arrives.
"""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Query
from fastapi.responses import HTMLResponse, RedirectResponse

from sitetwin.api.auth import Role
from sitetwin.api.deps import OperatorSiteDep, SiteDep, SitePath, Viewer
from sitetwin.api.runtime import SiteHandle
from sitetwin.api.streaming import EVENT_TYPES
from sitetwin.errors import InvalidValueError
from sitetwin.twin.store import check_site_id
from sitetwin.ui import data
from sitetwin.ui.command_view import render_command_box
from sitetwin.ui.disruptions_view import render_disruption_forms, render_disruption_list
from sitetwin.ui.events_view import GROUPS, render_events
from sitetwin.ui.fmt import TASK_STATUSES
from sitetwin.ui.gantt_view import GanttOptions, render_gantt_controls, render_gantt_panel
from sitetwin.ui.html import Markup, el, join, void
from sitetwin.ui.pages import Tab, dashboard, sign_in_page, site_page
from sitetwin.ui.respond import html_response
from sitetwin.ui.robots_view import render_robot_tracker
from sitetwin.ui.site_plan import render_site_panel
from sitetwin.ui.summary_view import render_summary
from sitetwin.ui.tasks_view import render_task_tracker
from sitetwin.ui.transcribe import TranscribeSettings

__all__ = ["LIVE", "router"]

router = APIRouter(include_in_schema=False)

_TASK_EVENTS = (
    "task_dispatched task_cancelled task_started task_progress task_finished task_failed "
    "plan_adopted change_applied material_status disruption_reported"
)
LIVE: dict[str, str] = {
    "tasks": _TASK_EVENTS,
    "robots": "robot_status task_dispatched task_started task_finished task_failed "
    "task_cancelled change_applied",
    "gantt": "plan_adopted task_started task_finished task_failed task_cancelled change_applied",
    "gantt-controls": "plan_adopted",
    "site": "robot_status task_started task_finished material_status",
    "events": "*",
    "disruptions-list": "disruption_reported",
}
"""Which events make each panel stale (``*``: all)."""
EVENTS_SEARCHED = 2000
"""The events log searches the latest this many events (a refresh reads them all)."""
Text = Annotated[str, Query(max_length=200)]


def _ui(handle: SiteHandle) -> str:
    return f"/ui/sites/{handle.config.id}"


# -- pages ------------------------------------------------------------------------------------


@router.get("/")
def root() -> RedirectResponse:
    return RedirectResponse("/ui/", status_code=307)


@router.get("/ui")
def ui_root() -> RedirectResponse:
    return RedirectResponse("/ui/", status_code=307)


@router.get("/ui/")
def sign_in() -> HTMLResponse:
    return html_response(sign_in_page())


@router.get("/ui/sites/{site}")
def site_shell(site: SitePath) -> HTMLResponse:
    check_site_id(site)
    return html_response(site_page(site, sorted(EVENT_TYPES)))


# -- filters ------------------------------------------------------------------------------------


def _task_filter(ui: str) -> Markup:
    options = [el("option", "every status", value="")] + [
        el("option", f"{sym} {word}", value=s) for s, (sym, word) in TASK_STATUSES.items()
    ]
    return el(
        "form",
        el("label", "Status ", el("select", options, name="status", id="tasks-status")),
        el(
            "label",
            "Search ",
            void(
                "input",
                type="search",
                name="q",
                id="tasks-q",
                maxlength="200",
                placeholder="id, name or robot",
                autocomplete="off",
            ),
        ),
        id="tasks-filter",
        class_="filters",
        role="search",
        hx_get=f"{ui}/panel/tasks",
        hx_target="#tasks-body",
        hx_trigger="input delay:250ms, change, submit",
    )


def _event_filter(ui: str) -> Markup:
    options = [el("option", text, value=key) for key, text in GROUPS.items()]
    return el(
        "form",
        el("label", "Kind ", el("select", options, name="group", id="events-group")),
        el(
            "label",
            "Search ",
            void(
                "input",
                type="search",
                name="q",
                id="events-q",
                maxlength="200",
                placeholder="e.g. T7 or R2-1",
                autocomplete="off",
            ),
        ),
        id="events-filter",
        class_="filters",
        role="search",
        hx_get=f"{ui}/panel/events",
        hx_target="#events-body",
        hx_trigger="input delay:250ms, change, submit",
    )


def _disruption_list_box(ui: str, handle: SiteHandle) -> Markup:
    return el(
        "div",
        render_disruption_list(_disruptions(handle), revision=handle.site.state.revision),
        id="disruptions-list",
        class_="panel-body",
        data_live=LIVE["disruptions-list"],
        hx_get=f"{ui}/panel/disruptions-list",
        hx_trigger="refresh",
        hx_sync="this:queue last",
    )


# -- the dashboard ------------------------------------------------------------------------------


@router.get("/ui/sites/{site}/dashboard")
def dashboard_fragment(principal: Viewer, handle: SiteDep) -> HTMLResponse:
    ui = _ui(handle)
    state = handle.site.state
    operator = principal.can(Role.OPERATOR)
    site = data.site(handle)
    tabs = [
        Tab("tasks", "Tasks", LIVE["tasks"], _tasks(handle, "", ""), filters=_task_filter(ui)),
        Tab("robots", "Robots", LIVE["robots"], _robots(handle)),
        Tab("gantt", "Gantt", LIVE["gantt"], filters=_gantt_controls_box(handle, None, None)),
        Tab("site", "Site", LIVE["site"]),
        Tab("events", "Events", LIVE["events"], filters=_event_filter(ui)),
    ]
    if operator:
        tabs.append(
            Tab(
                "disruptions",
                "Disruptions",
                "",
                extra=_disruption_list_box(ui, handle),
                refresh_on_show=True,
            )
        )
    speech = TranscribeSettings.from_env().speech_mode
    return html_response(
        dashboard(
            ui=ui,
            site_id=handle.config.id,
            site_name=site.name,
            revision=state.revision,
            who=principal.name,
            role=principal.role.value,
            summary=render_summary(site),
            command=render_command_box(ui, speech) if operator else None,
            tabs=tabs,
        )
    )


# -- panels -------------------------------------------------------------------------------------


def _tasks(handle: SiteHandle, status: str, q: str) -> Markup:
    if status and status not in TASK_STATUSES:
        raise InvalidValueError(f"unknown status {status!r}", field="status")
    return render_task_tracker(
        data.tasks(handle), status=status, q=q.strip(), revision=handle.site.state.revision
    )


def _robots(handle: SiteHandle) -> Markup:
    now = max(handle.site.now(), handle.site.state.clock_hours)
    return render_robot_tracker(
        data.robots(handle), now_hours=now, revision=handle.site.state.revision
    )


def _disruptions(handle: SiteHandle) -> list[data.DisruptionPublic]:
    return data.disruptions(handle)


def _version(text: str, field: str) -> int | None:
    if not text.strip():
        return None
    try:
        return int(text)
    except ValueError:
        raise InvalidValueError(f"{text!r} is not a plan version", field=field) from None


@router.get("/ui/sites/{site}/panel/summary")
def summary_panel(handle: SiteDep) -> HTMLResponse:
    return html_response(render_summary(data.site(handle)))


@router.get("/ui/sites/{site}/panel/tasks")
def tasks_panel(handle: SiteDep, status: Text = "", q: Text = "") -> HTMLResponse:
    return html_response(_tasks(handle, status, q))


@router.get("/ui/sites/{site}/panel/robots")
def robots_panel(handle: SiteDep) -> HTMLResponse:
    return html_response(_robots(handle))


def _gantt_controls(handle: SiteHandle, selected: int | None, against: int | None) -> Markup:
    versions = [data.plan_summary(p) for p in handle.site.state.plans]
    return render_gantt_controls(
        versions, selected=selected, against=against, panel_url=f"{_ui(handle)}/panel/gantt"
    )


def _gantt_controls_box(handle: SiteHandle, selected: int | None, against: int | None) -> Markup:
    """The version pickers, refreshed (keeping the choice) when a plan is adopted."""
    return el(
        "div",
        _gantt_controls(handle, selected, against),
        id="gantt-controls",
        class_="panel-body",
        data_live=LIVE["gantt-controls"],
        hx_get=f"{_ui(handle)}/panel/gantt-controls",
        hx_trigger="refresh",
        hx_include="#gantt-filter",
        hx_sync="this:queue last",
    )


@router.get("/ui/sites/{site}/panel/gantt-controls")
def gantt_controls_panel(handle: SiteDep, version: Text = "", against: Text = "") -> HTMLResponse:
    return html_response(
        _gantt_controls(handle, _version(version, "version"), _version(against, "against"))
    )


@router.get("/ui/sites/{site}/panel/gantt")
def gantt_panel(handle: SiteDep, version: Text = "", against: Text = "") -> HTMLResponse:
    selected = _version(version, "version")
    compare = _version(against, "against")
    g = data.gantt_data(handle, selected, compare)
    project = handle.site.project
    opts = GanttOptions(
        labels=data.labels(project),
        templates=data.templates(project),
        type_names=data.type_names(project),
        speed=handle.config.fleet.speed if handle.sim is not None else 1.0,
        live=handle.running and not handle.site.state.complete,
        compare=g.diff,
        compare_version=g.compare_version,
    )
    return html_response(
        render_gantt_panel(
            g.gantt,
            opts,
            g.versions,
            revision=handle.site.state.revision,
        )
    )


@router.get("/ui/sites/{site}/panel/site")
def site_panel(handle: SiteDep) -> HTMLResponse:
    found = data.site_elements(handle)
    return html_response(
        render_site_panel(
            found.elements,
            data.robots(handle),
            data.materials(handle),
            source=found.source,
            note=found.note,
            revision=handle.site.state.revision,
        )
    )


@router.get("/ui/sites/{site}/panel/events")
def events_panel(handle: SiteDep, group: Text = "", q: Text = "") -> HTMLResponse:
    if group not in GROUPS:
        raise InvalidValueError(f"unknown kind {group!r}", field="group")
    revision = handle.site.state.revision
    since = max(revision - EVENTS_SEARCHED, 0)
    events = handle.site.events(since=since)
    return html_response(
        render_events(
            events,
            data.labels(handle.site.project),
            group=group,
            q=q.strip(),
            searched=len(events) if since > 0 else 0,
            revision=revision,
        )
    )


@router.get("/ui/sites/{site}/panel/disruptions-list")
def disruptions_list_panel(handle: SiteDep) -> HTMLResponse:
    return html_response(
        render_disruption_list(_disruptions(handle), revision=handle.site.state.revision)
    )


def disruption_forms(handle: SiteHandle, message: Markup | None = None) -> Markup:
    """The report forms with the site's robots, open tasks and materials as they are now."""
    return render_disruption_forms(
        _ui(handle),
        data.robots(handle),
        data.tasks(handle),
        data.materials(handle),
        now_hours=max(handle.site.now(), handle.site.state.clock_hours),
        message=message,
    )


@router.get("/ui/sites/{site}/panel/disruptions")
def disruptions_panel(handle: OperatorSiteDep) -> HTMLResponse:
    return html_response(join(disruption_forms(handle)))
