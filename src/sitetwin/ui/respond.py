"""HTML responses with the headers every UI page needs.

The Content-Security-Policy allows scripts and styles from this origin only (no inline
script, no eval: htmx is configured not to use it), so a text that slipped past escaping
still could not run. Fragments carry live site data and are never cached.
"""

from __future__ import annotations

from fastapi.responses import HTMLResponse

from sitetwin.ui.html import Markup

__all__ = ["CSP", "html_response"]

CSP = "; ".join(
    (
        "default-src 'self'",
        "script-src 'self'",
        "style-src 'self'",
        "img-src 'self' data:",
        "connect-src 'self'",
        "media-src 'self' blob:",
        "object-src 'none'",
        "base-uri 'none'",
        "form-action 'self'",
        "frame-ancestors 'none'",
    )
)


def html_response(markup: Markup, status: int = 200) -> HTMLResponse:
    return HTMLResponse(
        str(markup),
        status_code=status,
        headers={
            "Content-Security-Policy": CSP,
            "Cache-Control": "no-store",
            "X-Content-Type-Options": "nosniff",
            "Referrer-Policy": "no-referrer",
            "X-Frame-Options": "DENY",
        },
    )
