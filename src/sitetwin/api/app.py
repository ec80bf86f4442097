"""The FastAPI application: middleware, error handlers, routers, and the runtime's life.

``create_app(runtime)`` serves the given runtime; its sites are opened when the server
starts and stopped when it stops. Middleware, outermost first: body size limit, CORS (only
when origins are configured; never a wildcard).
"""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager

from fastapi import FastAPI

from sitetwin import __version__
from sitetwin.api.config import ApiSettings
from sitetwin.api.cors import StrictCORS
from sitetwin.api.errors import install_error_handlers
from sitetwin.api.limits import BodyLimit
from sitetwin.api.routes import (
    bim,
    commands,
    events,
    health,
    interventions,
    plans,
    project,
    sites,
    status,
    stream,
    tokens,
)
from sitetwin.api.runtime import Runtime
from sitetwin.ui import ui_router

__all__ = ["DESCRIPTION", "create_app"]

DESCRIPTION = """\
The live digital twin of construction sites: plans, trackers, the event log, commands.

**Auth**: every `/api/` route needs `Authorization: Bearer <token>` (`sitetwin token create
--role viewer|operator|admin`). *viewer* reads, *operator* also sends interventions,
changes, disruptions and replans, *admin* also creates sites and tokens. A token may be
limited to some sites. No token: 401; not enough role, or another site: 403. The event
stream also takes `?access_token=` (for `EventSource`).

**Errors**: always `{"error": "...", "field": "..."}`; 4xx names the problem.
"""


def create_app(runtime: Runtime, settings: ApiSettings | None = None) -> FastAPI:
    settings = settings or ApiSettings.from_env()

    @asynccontextmanager
    async def lifespan(_app: FastAPI) -> AsyncIterator[None]:
        try:
            await runtime.start()
            yield
        finally:
            await runtime.close()

    app = FastAPI(
        title="sitetwin",
        version=__version__,
        description=DESCRIPTION,
        lifespan=lifespan,
        debug=False,
    )
    app.state.runtime = runtime
    app.state.settings = settings
    install_error_handlers(app)
    if settings.cors_origins:
        app.add_middleware(StrictCORS, origins=settings.cors_origins)
    app.add_middleware(BodyLimit, max_bytes=settings.max_body_bytes)
    for module in (
        health,
        sites,
        project,
        plans,
        status,
        events,
        stream,
        interventions,
        commands,
        bim,
        tokens,
    ):
        app.include_router(module.router)
    app.include_router(ui_router)
    return app
