"""The browser UI of the twin: server-rendered HTML + htmx + one small script, no build step.

A site manager's tablet view: task and robot status trackers, a live Gantt with plan
versions and diffs, a site plan (BIM footprints or a schematic), the command box (typed or
spoken updates, previewed as a readable diff, applied only on Confirm), the disruptions
panel and the events log. Live through the API's event stream; signed in with an API token
(viewers get no operator control).

    router          ``ui_router``: every route below, included by the API app
    panels          pages (sign-in, site shell, dashboard) and the viewer's fragments
    actions         operator POSTs: interventions (preview, confirm, cancel), disruptions
    signin          token check for the sign-in page;  transcribe: speech to text proxy
    static_files    CSS, vendored htmx, sitetwin.js, with content-hashed URLs
    *_view          pure rendering: public models -> HTML (testable without a server)
    data            the public models a handle's state gives (what the views draw)
    html, fmt       escaping builder; how times and statuses are written
"""

from sitetwin.ui.router import ui_router

__all__ = ["ui_router"]
