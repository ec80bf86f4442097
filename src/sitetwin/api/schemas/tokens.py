"""Tokens (admin) and the caller's own identity."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from sitetwin.api.auth import Role, TokenInfo
from sitetwin.api.schemas.common import Create, Public

__all__ = ["MePublic", "TokenCreate", "TokenCreated"]


class TokenCreate(Create):
    role: Role
    name: Annotated[str, Field(max_length=200)] = ""
    sites: Annotated[list[str], Field(max_length=100)] | None = None
    """Limit the token to these sites (None: every site)."""


class TokenCreated(Public):
    token: str
    """The secret: shown this once, stored only as a hash."""
    info: TokenInfo


class MePublic(Public):
    token_id: str
    role: Role
    name: str
    sites: tuple[str, ...] | None
    can_operate: bool
    """Show operator controls (commands, disruptions)."""
    can_admin: bool
