"""What operators do from the page: send a site update for a preview, confirm or cancel
it, report a disruption. Each answers with the fragment that shows the outcome.

A change the twin refuses (unknown id, nothing to apply, no feasible plan) is an outcome
the operator must read, not a broken request: it comes back as an alert in the fragment
(status 200), so the page shows it where the operator is looking.
"""

from __future__ import annotations

from fastapi import APIRouter, Request
from fastapi.responses import HTMLResponse

from sitetwin.api.deps import OperatorSiteDep
from sitetwin.api.disrupt import disrupt
from sitetwin.api.errors import ApiError
from sitetwin.api.runtime import SiteHandle
from sitetwin.api.views import intervention_public, plan_public
from sitetwin.errors import InvalidValueError, SiteTwinError
from sitetwin.fleet.adapter import DisruptionKind
from sitetwin.ui import data
from sitetwin.ui.command_view import (
    render_command_error,
    render_confirmed,
    render_preview,
    render_rejected,
)
from sitetwin.ui.forms import number, read_form, site_time
from sitetwin.ui.html import Markup, el
from sitetwin.ui.panels import disruption_forms
from sitetwin.ui.respond import html_response

__all__ = ["router"]

router = APIRouter(include_in_schema=False)

REPORTABLE = {
    DisruptionKind.ROBOT_BREAKDOWN.value: DisruptionKind.ROBOT_BREAKDOWN,
    DisruptionKind.ROBOT_REPAIRED.value: DisruptionKind.ROBOT_REPAIRED,
    DisruptionKind.MATERIAL_DELAYED.value: DisruptionKind.MATERIAL_DELAYED,
    DisruptionKind.TASK_SLOW.value: DisruptionKind.TASK_SLOW,
}
MAX_TEXT = 4000
MAX_FACTOR = 100.0


def _refused(e: Exception) -> HTMLResponse:
    message = e.message if isinstance(e, ApiError) else str(e)
    return html_response(render_command_error(message))


@router.post("/ui/sites/{site}/interventions")
async def preview(handle: OperatorSiteDep, request: Request) -> HTMLResponse:
    """Read the text, store the intervention with its preview, show it; nothing applied."""
    fields = await read_form(request)
    text = fields.get("text", "").strip()
    if not text:
        return html_response(render_command_error("Type or speak an update first."))
    if len(text) > MAX_TEXT:
        return html_response(render_command_error(f"At most {MAX_TEXT} characters, please."))
    try:
        received = await handle.site.receive_intervention(text)
    except SiteTwinError as e:
        return _refused(e)
    ui = f"/ui/sites/{handle.config.id}"
    return html_response(render_preview(intervention_public(received), ui))


def _known(handle: SiteHandle, intervention: str) -> None:
    if intervention not in handle.site.state.interventions:
        raise ApiError(404, f"unknown intervention {intervention!r}", field="intervention")


@router.post("/ui/sites/{site}/interventions/{intervention}/confirm")
async def confirm(handle: OperatorSiteDep, intervention: str) -> HTMLResponse:
    """Apply the previewed changes and replan; show the new plan and what moved."""
    try:
        _known(handle, intervention)
        adopted = await handle.site.confirm_intervention(intervention)
    except (SiteTwinError, ApiError) as e:
        return _refused(e)
    i = intervention_public(handle.site.state.interventions[intervention])
    plan = plan_public(adopted) if adopted is not None else None
    return html_response(render_confirmed(i, plan, data.labels(handle.site.project)))


@router.post("/ui/sites/{site}/interventions/{intervention}/reject")
async def reject(handle: OperatorSiteDep, intervention: str) -> HTMLResponse:
    try:
        _known(handle, intervention)
        rejected = await handle.site.reject_intervention(intervention, reason="cancelled in the UI")
    except (SiteTwinError, ApiError) as e:
        return _refused(e)
    return html_response(render_rejected(intervention_public(rejected)))


def _done(kind: DisruptionKind, subject: str, simulated: bool) -> Markup:
    what = {
        DisruptionKind.ROBOT_BREAKDOWN: f"{subject} marked down",
        DisruptionKind.ROBOT_REPAIRED: f"{subject} marked repaired",
        DisruptionKind.MATERIAL_DELAYED: f"{subject} reported late",
        DisruptionKind.TASK_SLOW: f"{subject} reported slower",
    }[kind]
    then = (
        "the simulated robots will report it and the twin replans."
        if simulated
        else "the twin replanned."
    )
    return el("p", el("span", "✓ ", aria_hidden="true"), f"{what}: {then}", class_="result ok")


@router.post("/ui/sites/{site}/disruptions")
async def report(handle: OperatorSiteDep, request: Request) -> HTMLResponse:
    """One of the report forms; answers with the forms again and what happened."""
    fields = await read_form(request)
    message: Markup
    try:
        kind = REPORTABLE.get(fields.get("kind", ""))
        if kind is None:
            raise InvalidValueError("choose what happened", field="kind")
        robot = fields.get("robot") or None
        task = fields.get("task") or None
        material = fields.get("material") or None
        factor = number(fields, "factor")
        until = site_time(fields, "until")
        if factor is not None and not 0 < factor <= MAX_FACTOR:
            raise InvalidValueError(f"between 0 and {MAX_FACTOR:g}", field="factor")
        if until is not None and until < 0:
            raise InvalidValueError("site time is never negative", field="until")
        await disrupt(
            handle,
            kind,
            robot=robot,
            task=task,
            material=material,
            factor=factor,
            until_hours=until,
            detail="reported in the UI",
        )
        message = _done(kind, robot or task or material or "", handle.sim is not None)
    except SiteTwinError as e:
        message = render_command_error(str(e))
    return html_response(disruption_forms(handle, message))
