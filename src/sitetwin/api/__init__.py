"""The twin's HTTP API (FastAPI): REST under ``/api/sites/{site}/``, Server-Sent Events,
bearer tokens with roles. ``create_app(Runtime(db_url, boot=...))`` builds it; ``serve``
runs it with uvicorn.

    config      settings from the environment (CORS origins, body limit)
    auth        tokens (hash only) and roles;  deps: the routes' dependencies
    runtime     the store, the tokens and every open site with its fleet, loop and feed
    registry    how each site runs, saved so that a restart opens it again
    fleets      the simulation or the VDA 5050 adapter behind a site
    feed        one log reader per site fanning events out;  streaming: one SSE client
    errors      every error as {"error", "field"};  limits: 413 for large bodies
    schemas     request / response bodies;  views: state -> public models
    routes      one module per resource, thin
"""

import sitetwin.api._imports  # noqa: F401  (first: fastapi without its import warning)
from sitetwin.api.app import create_app
from sitetwin.api.config import ApiSettings
from sitetwin.api.runtime import Runtime

__all__ = ["ApiSettings", "Runtime", "create_app"]
