"""The command box and what it answers: a preview of the changes read from a site update
(with questions for anything unclear), then the result of Confirm (the new plan and what
moved) or of Cancel (nothing changed).

Nothing is applied before Confirm: the preview is the twin's stored intervention.
"""

from __future__ import annotations

from collections.abc import Mapping

from sitetwin.api.schemas.commands import InterventionPublic
from sitetwin.api.schemas.plans import PlanVersionPublic
from sitetwin.ui.diff_view import render_diff
from sitetwin.ui.fmt import arrows, clock
from sitetwin.ui.html import Markup, el, join, void

__all__ = [
    "SPEECH_MODES",
    "render_command_box",
    "render_command_error",
    "render_confirmed",
    "render_preview",
    "render_rejected",
]

MIC = Markup(
    '<svg class="icon" viewBox="0 0 16 16" width="16" height="16" aria-hidden="true">'
    '<rect x="5.5" y="1" width="5" height="9" rx="2.5"/>'
    '<path d="M3 7.5a5 5 0 0 0 10 0M8 12.5V15M5.5 15h5" fill="none" stroke-width="1.5"/></svg>'
)
RESULT_MOVES = 6
"""Moved tasks listed under a confirmed update (the Gantt's diff lists them all)."""
SPEECH_MODES = ("server", "browser")
"""``server``: audio goes to the service's transcription endpoint; ``browser``: the
browser's own speech recognition, where it has one (the button hides itself otherwise)."""


def render_command_box(site_url: str, speech: str) -> Markup:
    """The form: a line of text, Speak, Preview; answers go to ``#command-result``."""
    return el(
        "section",
        el(
            "form",
            el("label", "Site update", for_="command-text", class_="command-label"),
            void(
                "input",
                id="command-text",
                name="text",
                type="text",
                maxlength="4000",
                required=True,
                autocomplete="off",
                placeholder="Type what changed, e.g. “one of the spray robots is down”",
            ),
            el(
                "button",
                MIC,
                el("span", " Speak"),
                type="button",
                id="speak",
                class_="speak",
                data_speech=speech,
                aria_pressed="false",
                title="Speak the update instead of typing it",
            ),
            el("button", "Preview", type="submit", class_="primary", id="command-preview"),
            id="command-form",
            class_="command-form",
            hx_post=f"{site_url}/interventions",
            hx_target="#command-result",
            hx_swap="innerHTML",
            hx_disabled_elt="find button",
        ),
        el("div", id="command-result", class_="command-result", aria_live="polite"),
        class_="command",
        id="command",
        aria_label="Command box",
    )


def _dismiss() -> Markup:
    return el("button", "Close", type="button", class_="link", data_dismiss="1")


def _changes(i: InterventionPublic) -> Markup:
    p = i.preview
    lines = [arrows(d) for d in p.descriptions] or [c.kind.replace("_", " ") for c in p.changes]
    if not lines:
        return el("p", "No change could be read from this.", class_="muted")
    quoted = [ev.text for ev in p.evidence] if len(p.evidence) == len(lines) else []
    items = [
        el(
            "li",
            el("span", "Δ ", aria_hidden="true"),
            line,
            el("span", f" — from “{quoted[k]}”", class_="muted") if quoted else None,
        )
        for k, line in enumerate(lines)
    ]
    return el("ul", items, class_="changes")


def render_preview(i: InterventionPublic, site_url: str) -> Markup:
    """What the update would change; Confirm only when there is something that applies."""
    p = i.preview
    can_apply = bool(p.changes) and p.error is None
    questions = (
        el(
            "div",
            el("h4", "Questions"),
            el(
                "ul",
                [el("li", el("span", "? ", aria_hidden="true"), arrows(q)) for q in p.questions],
            ),
            el("p", "Answer by sending a clearer update.", class_="muted"),
            class_="questions",
        )
        if p.questions
        else None
    )
    error = (
        el("p", el("span", "⚠ ", aria_hidden="true"), "Cannot apply: ", p.error, class_="error")
        if p.error
        else None
    )
    reader = f" (read by {p.backend})" if p.backend else ""
    return el(
        "div",
        el("p", "You wrote ", el("q", i.text), el("span", reader, class_="muted")),
        el("h4", "Changes it would make"),
        _changes(i),
        questions,
        error,
        el(
            "div",
            el(
                "button",
                "Confirm and replan",
                type="button",
                class_="primary",
                id="command-confirm",
                hx_post=f"{site_url}/interventions/{i.id}/confirm",
                hx_target="#command-result",
                hx_disabled_elt="closest .actions",
                disabled=not can_apply,
            ),
            el(
                "button",
                "Cancel",
                type="button",
                id="command-cancel",
                hx_post=f"{site_url}/interventions/{i.id}/reject",
                hx_target="#command-result",
            ),
            el("span", " Nothing is changed until you confirm.", class_="muted"),
            class_="actions",
        ),
        class_="preview",
        id="command-preview-card",
        data_intervention=i.id,
        role="region",
        aria_label="Preview of the site update",
    )


def render_confirmed(
    i: InterventionPublic, plan: PlanVersionPublic | None, labels: Mapping[str, str]
) -> Markup:
    """The changes applied and the plan they led to, with what moved."""
    if plan is None:
        return el("div", "This update was confirmed already.", class_="result", role="status")
    return el(
        "div",
        el(
            "p",
            el("span", "✓ ", aria_hidden="true"),
            el("strong", "Applied: "),
            arrows("; ".join(i.preview.descriptions)) or i.text,
        ),
        el(
            "p",
            f"Plan v{plan.version} adopted at {clock(plan.adopted_hours)} ({arrows(plan.reason)}).",
            class_="plan-adopted",
            data_version=plan.version,
        ),
        render_diff(plan.diff, labels, limit=RESULT_MOVES),
        el(
            "div",
            el(
                "button",
                "Show it in the Gantt",
                type="button",
                data_show_tab="gantt",
                data_dismiss="1",
                class_="primary",
            ),
            _dismiss(),
            class_="actions",
        ),
        class_="result ok",
        role="status",
        id="command-applied",
    )


def render_rejected(i: InterventionPublic) -> Markup:
    return el(
        "div",
        el("span", "✕ ", aria_hidden="true"),
        f"Dropped “{i.text}”: nothing was changed. ",
        _dismiss(),
        class_="result",
        role="status",
        id="command-dropped",
    )


def render_command_error(message: str) -> Markup:
    return join(
        el(
            "div",
            el("span", "⚠ ", aria_hidden="true"),
            message,
            " ",
            _dismiss(),
            class_="result error",
            role="alert",
        )
    )
