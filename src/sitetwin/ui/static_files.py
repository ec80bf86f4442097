"""The UI's static files (CSS, the vendored htmx, the page script), served by the app.

URLs carry the file's content hash (``/ui/static/sitetwin.js?v=1a2b3c4d``), so a browser may
keep a file for a year and still gets a new one the moment it changes. Only the files listed
here are served: no directory listing, no path to walk out of the folder.
"""

from __future__ import annotations

import hashlib
from functools import cache
from pathlib import Path

from fastapi import APIRouter, Query
from fastapi.responses import Response

from sitetwin.api.errors import ApiError

__all__ = ["STATIC_DIR", "router", "static_url"]

STATIC_DIR = Path(__file__).resolve().parent / "static"
MEDIA_TYPES = {
    "htmx.min.js": "text/javascript; charset=utf-8",
    "sitetwin.js": "text/javascript; charset=utf-8",
    "sitetwin.css": "text/css; charset=utf-8",
    "htmx.LICENSE": "text/plain; charset=utf-8",
    "favicon.svg": "image/svg+xml",
}
YEAR = 365 * 24 * 3600

router = APIRouter(include_in_schema=False)


@cache
def _file(name: str) -> tuple[bytes, str]:
    data = (STATIC_DIR / name).read_bytes()
    return data, hashlib.sha256(data).hexdigest()[:12]


def static_url(name: str) -> str:
    """The versioned URL of a static file."""
    return f"/ui/static/{name}?v={_file(name)[1]}"


@router.get("/ui/static/{name}")
def static_file(name: str, v: str | None = Query(default=None, max_length=40)) -> Response:
    if name not in MEDIA_TYPES:
        raise ApiError(404, f"no static file {name!r}", field="name")
    data, digest = _file(name)
    cache_control = f"public, max-age={YEAR}, immutable" if v == digest else "no-cache"
    return Response(
        data,
        media_type=MEDIA_TYPES[name],
        headers={
            "Cache-Control": cache_control,
            "ETag": f'"{digest}"',
            "X-Content-Type-Options": "nosniff",
        },
    )
