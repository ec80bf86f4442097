"""What every error looks like, and the base of the public models."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict

__all__ = ["ERRORS", "Create", "ErrorPublic", "Public"]


class Public(BaseModel):
    model_config = ConfigDict(frozen=True)


class Create(BaseModel):
    """A request body: unknown fields are refused (a typo must not be ignored)."""

    model_config = ConfigDict(frozen=True, extra="forbid")


class ErrorPublic(Public):
    """Every 4xx/5xx answer: a one-line message and the field or id it is about."""

    error: str
    field: str | None = None


def _error(description: str) -> dict[str, object]:
    return {"model": ErrorPublic, "description": description}


ERRORS: dict[int | str, dict[str, object]] = {
    401: _error("No token, or an unknown or revoked one"),
    403: _error("The token's role or sites do not allow this"),
}
"""Responses every protected route documents."""
