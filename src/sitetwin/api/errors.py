"""Every failure becomes ``{"error": message, "field": field}`` with a status that names it.

Typed sitetwin errors keep their one-line messages: unknown ids in a body, cycles, bad
values and changes that do not apply are 422; decisions that clash with the site's state
(an intervention decided already, a change that leaves no feasible plan) are 409; unknown
sites are 404; a database that fails is 503. Anything else is a 500 that says only
"internal error": the traceback goes to the server log, never to the client.
"""

from __future__ import annotations

import logging
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException

from sitetwin.api.runtime import SiteExistsError
from sitetwin.errors import (
    ChangeError,
    DependencyCycleError,
    FileFormatError,
    InputError,
    InvalidValueError,
    SiteTwinError,
    UncoverableTaskError,
    UnknownIdError,
    WindowError,
)
from sitetwin.twin.errors import (
    InterventionError,
    ReplanError,
    SiteNotReadyError,
    StoreError,
    UnknownSiteError,
)

__all__ = ["ApiError", "error_response", "install_error_handlers", "status_of"]

log = logging.getLogger(__name__)

_STATUS: tuple[tuple[type[Exception], int], ...] = (
    (UnknownSiteError, 404),
    (SiteExistsError, 409),
    (InterventionError, 409),
    (ReplanError, 409),
    (SiteNotReadyError, 409),
    (StoreError, 503),
    (FileFormatError, 400),
    (UnknownIdError, 422),
    (DependencyCycleError, 422),
    (ChangeError, 422),
    (InvalidValueError, 422),
    (WindowError, 422),
    (UncoverableTaskError, 422),
    (InputError, 400),
)


class ApiError(Exception):
    """An error the API itself raises (auth, unknown path ids, missing BIM model)."""

    def __init__(
        self,
        status: int,
        message: str,
        *,
        field: str | None = None,
        headers: dict[str, str] | None = None,
    ) -> None:
        super().__init__(message)
        self.status = status
        self.message = message
        self.field = field
        self.headers = headers


def status_of(error: SiteTwinError) -> int:
    for kind, status in _STATUS:
        if isinstance(error, kind):
            return status
    return 400


def error_response(
    status: int, message: str, field: str | None = None, headers: dict[str, str] | None = None
) -> JSONResponse:
    return JSONResponse({"error": message, "field": field}, status_code=status, headers=headers)


def _field(loc: tuple[Any, ...] | list[Any]) -> str | None:
    parts = [str(p) for p in loc]
    if parts and parts[0] in ("body", "query", "path", "header"):
        parts = parts[1:]
    return ".".join(parts) or None


async def _api_error(_request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, ApiError)
    return error_response(exc.status, exc.message, exc.field, exc.headers)


async def _sitetwin_error(_request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, SiteTwinError)
    status = status_of(exc)
    if status >= 500:
        log.error("request failed: %s", exc)
    return error_response(status, str(exc), getattr(exc, "field", None))


async def _validation_error(_request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, RequestValidationError)
    errors = list(exc.errors())
    if not errors:
        return error_response(422, "invalid request")
    first = errors[0]
    if first.get("type") == "json_invalid":
        ctx = first.get("ctx") or {}
        why = ctx.get("error", "")
        return error_response(400, f"malformed JSON: {why}".rstrip(": "), "body")
    field = _field(first.get("loc", ()))
    message = str(first.get("msg", "invalid value")).removeprefix("Value error, ")
    more = f" (and {len(errors) - 1} more problems)" if len(errors) > 1 else ""
    return error_response(422, f"{field}: {message}{more}" if field else message + more, field)


async def _http_error(_request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, HTTPException)
    detail = exc.detail if isinstance(exc.detail, str) else "request refused"
    if exc.status_code == 404 and detail == "Not Found":
        detail = "no such route"
    field = "body" if exc.status_code == 413 else None
    return error_response(exc.status_code, detail, field, dict(exc.headers or {}) or None)


async def _unexpected(_request: Request, exc: Exception) -> JSONResponse:
    log.error("unexpected error", exc_info=exc)
    return error_response(500, "internal error")


def install_error_handlers(app: FastAPI) -> None:
    app.add_exception_handler(ApiError, _api_error)
    app.add_exception_handler(SiteTwinError, _sitetwin_error)
    app.add_exception_handler(RequestValidationError, _validation_error)
    app.add_exception_handler(HTTPException, _http_error)
    app.add_exception_handler(Exception, _unexpected)
