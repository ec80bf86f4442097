"""Whole pages: the sign-in page, a site's page shell, and the dashboard inside it.

The shells hold no site data (a browser cannot send a bearer token with a plain page
load): the script finds the token, then loads the dashboard with it. The dashboard is
rendered with the token's role, so a viewer's page has no operator control at all.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass

from sitetwin.ui.html import Markup, el, join, void
from sitetwin.ui.static_files import static_url

__all__ = ["Tab", "dashboard", "page", "sign_in_page", "site_page"]

HTMX_CONFIG = json.dumps(  # no eval, no inline styles (the CSP forbids both), no history
    {
        "allowEval": False,
        "allowScriptTags": False,
        "includeIndicatorStyles": False,
        "historyEnabled": False,
        "historyCacheSize": 0,
        "selfRequestsOnly": True,
        "defaultSwapStyle": "innerHTML",
        "attributesToSettle": ["class", "width", "height"],
    }
)


def page(title: str, body: Markup, **body_attrs: object) -> Markup:
    head = join(
        void("meta", charset="utf-8"),
        void("meta", name="viewport", content="width=device-width, initial-scale=1"),
        void("meta", name="htmx-config", content=HTMX_CONFIG),
        el("title", title),
        void("link", rel="icon", href=static_url("favicon.svg"), type="image/svg+xml"),
        void("link", rel="stylesheet", href=static_url("sitetwin.css")),
        el("script", src=static_url("htmx.min.js"), defer=True),
        el("script", src=static_url("sitetwin.js"), defer=True),
    )
    return Markup(
        "<!doctype html>\n"
        + el("html", el("head", head), el("body", body, **body_attrs), lang="en")
    )


def sign_in_page() -> Markup:
    form = el(
        "form",
        el("label", "Access token", for_="token"),
        void(
            "input",
            id="token",
            name="token",
            type="password",
            autocomplete="off",
            spellcheck="false",
            required=True,
            placeholder="stk_…",
        ),
        el(
            "label",
            void("input", type="checkbox", name="remember", id="remember"),
            " Keep me signed in on this device",
            class_="check",
        ),
        el("button", "Sign in", type="submit", class_="primary"),
        id="signin-form",
        class_="signin-form",
    )
    body = el(
        "main",
        el("h1", "sitetwin"),
        el("p", "The live digital twin of your construction site.", class_="muted"),
        form,
        el("p", id="signin-message", class_="signin-message", role="alert"),
        el("nav", id="site-list", class_="site-list", aria_label="Sites"),
        el(
            "p",
            "No token? Ask whoever runs the service: ",
            el("code", "sitetwin token create --role viewer"),
            class_="muted",
        ),
        class_="signin",
        id="main",
    )
    return page("sitetwin · sign in", body, data_page="signin")


def site_page(site_id: str, event_types: Sequence[str]) -> Markup:
    body = join(
        el("a", "Skip to the view", href="#main", class_="skip"),
        el(
            "div",
            el("p", "Loading the site…", class_="loading"),
            id="app",
        ),
    )
    return page(
        f"sitetwin · {site_id}",
        body,
        data_page="site",
        data_site=site_id,
        data_ui=f"/ui/sites/{site_id}",
        data_api=f"/api/sites/{site_id}",
        data_event_types=" ".join(sorted(event_types)),
    )


@dataclass(frozen=True)
class Tab:
    """One view of the dashboard: its tab, its panel and what makes it stale."""

    key: str
    title: str
    live: str
    """Event types that refresh it, space-separated (``*``: every event)."""
    content: Markup | None = None
    """Rendered with the dashboard (None: loaded when first shown)."""
    filters: Markup | None = None
    """A filter form above the panel (its id ``KEY-filter``), included in every refresh."""
    extra: Markup | None = None
    """More of the view after its panel (with its own ``data-live``)."""
    refresh_on_show: bool = False
    """Load again each time the tab is shown (forms whose choices go stale)."""


def _tablist(tabs: Sequence[Tab]) -> Markup:
    return el(
        "nav",
        *(
            el(
                "button",
                t.title,
                type="button",
                role="tab",
                id=f"tab-{t.key}",
                aria_controls=f"view-{t.key}",
                aria_selected="true" if i == 0 else "false",
                tabindex="0" if i == 0 else "-1",
                data_tab=t.key,
            )
            for i, t in enumerate(tabs)
        ),
        class_="tabs",
        role="tablist",
        aria_label="Views",
    )


def _panel(ui: str, t: Tab, first: bool) -> Markup:
    body = el(
        "div",
        t.content if t.content is not None else el("p", "Loading…", class_="loading"),
        id=f"{t.key}-body",
        class_="panel-body",
        data_live=t.live,
        data_stale=None if t.content is not None else "1",
        data_refresh_on_show="1" if t.refresh_on_show else None,
        hx_get=f"{ui}/panel/{t.key}",
        hx_trigger="refresh",
        hx_sync="this:queue last",
        hx_include=f"#{t.key}-filter" if t.filters is not None else None,
    )
    return el(
        "section",
        el("h2", t.title, class_="visually-hidden"),
        t.filters,
        body,
        t.extra,
        id=f"view-{t.key}",
        class_="view",
        role="tabpanel",
        aria_labelledby=f"tab-{t.key}",
        tabindex="0",
        hidden=not first,
        data_view=t.key,
    )


def dashboard(
    *,
    ui: str,
    site_id: str,
    site_name: str,
    revision: int,
    who: str,
    role: str,
    summary: Markup,
    command: Markup | None,
    tabs: Sequence[Tab],
) -> Markup:
    """The page's content: top bar (live summary, connection, who), command box, views."""
    topbar = el(
        "header",
        el(
            "div",
            el("a", "sitetwin", href="/ui/", class_="brand"),
            " ",
            el("span", site_name or site_id, class_="site-name"),
            el("span", f" ({site_id})", class_="muted")
            if site_name and site_name != site_id
            else None,
            class_="title",
        ),
        el(
            "div",
            summary,
            id="summary",
            class_="panel-body",
            data_live="*",
            hx_get=f"{ui}/panel/summary",
            hx_trigger="refresh",
            hx_sync="this:queue last",
        ),
        el(
            "div",
            el("span", "○", class_="sym", aria_hidden="true"),
            " connecting…",
            id="conn",
            class_="conn",
            role="status",
            data_state="connecting",
        ),
        el(
            "div",
            el("span", role, class_=f"role role-{role}"),
            f" {who}" if who else "",
            " ",
            el("button", "Sign out", type="button", id="signout", class_="link"),
            class_="user",
        ),
        class_="topbar",
    )
    views = el("main", *(_panel(ui, t, i == 0) for i, t in enumerate(tabs)), id="main")
    return el(
        "div",
        topbar,
        command,
        _tablist(tabs),
        views,
        el("div", id="flash", class_="flash", role="alert"),
        class_="dashboard",
        id="dashboard",
        data_revision=revision,
        data_role=role,
    )
