"""How the API service runs, from the environment (``SITETWIN_*``) or from code.

``SITETWIN_CORS_ORIGINS``   comma-separated origins allowed to call the API from a browser
                            (``https://ops.example.com,http://localhost:5173``); no wildcard.
                            Empty (the default) allows no cross-origin caller: the UI is
                            served by the same app.
``SITETWIN_MAX_BODY_BYTES`` largest request body accepted (default 1 MB); larger ones get 413.
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping
from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, field_validator

__all__ = ["ApiSettings"]

_ORIGIN = re.compile(
    r"^https?://[A-Za-z0-9.-]+(:\d{1,5})?$|^https?://\[[0-9A-Fa-f:]+\](:\d{1,5})?$"
)


class ApiSettings(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    cors_origins: tuple[str, ...] = ()
    max_body_bytes: Annotated[int, Field(ge=1024, le=100_000_000)] = 1_000_000
    stream_ping_s: Annotated[float, Field(gt=0)] = 15.0
    """Keep-alive comments on idle event streams (proxies drop silent connections)."""
    stream_retry_ms: Annotated[int, Field(ge=100)] = 2000
    """How long a browser's EventSource waits before it reconnects."""

    @field_validator("cors_origins")
    @classmethod
    def _strict(cls, origins: tuple[str, ...]) -> tuple[str, ...]:
        for origin in origins:
            if not _ORIGIN.match(origin):
                raise ValueError(
                    f"{origin!r} is not an origin like https://host[:port] (no wildcard, no path)"
                )
        return origins

    @classmethod
    def from_env(cls, env: Mapping[str, str] | None = None) -> ApiSettings:
        env = os.environ if env is None else env
        values: dict[str, object] = {}
        origins = env.get("SITETWIN_CORS_ORIGINS", "").strip()
        if origins:
            values["cors_origins"] = tuple(o.strip() for o in origins.split(",") if o.strip())
        if env.get("SITETWIN_MAX_BODY_BYTES"):
            values["max_body_bytes"] = env["SITETWIN_MAX_BODY_BYTES"]
        return cls.model_validate(values)
