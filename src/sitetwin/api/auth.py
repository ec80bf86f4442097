"""Bearer tokens with roles: viewer (read) < operator (commands) < admin (sites, tokens).

A token is shown once, when it is made; the database keeps only its SHA-256 (tokens are 256
random bits, so a plain hash is as good as a slow one and costs nothing per request). A
token may be limited to some sites; ``None`` means every site.
"""

from __future__ import annotations

import hashlib
import json
import secrets
from collections.abc import Sequence
from datetime import UTC, datetime
from enum import StrEnum

import sqlalchemy as sa
from pydantic import BaseModel, ConfigDict
from sqlalchemy.engine import Engine

from sitetwin.api import tables
from sitetwin.errors import InvalidValueError
from sitetwin.twin.store import check_site_id

__all__ = ["IssuedToken", "Principal", "Role", "TokenInfo", "TokenStore", "hash_token"]

PREFIX = "stk_"


class Role(StrEnum):
    VIEWER = "viewer"
    OPERATOR = "operator"
    ADMIN = "admin"

    @property
    def rank(self) -> int:
        return _RANK[self]


_RANK = {Role.VIEWER: 0, Role.OPERATOR: 1, Role.ADMIN: 2}


class TokenInfo(BaseModel):
    """What is known about a token (never the token itself)."""

    model_config = ConfigDict(frozen=True)

    id: str
    role: Role
    name: str
    sites: tuple[str, ...] | None
    created_at: datetime
    revoked_at: datetime | None = None


class Principal(BaseModel):
    """The caller behind a valid token."""

    model_config = ConfigDict(frozen=True)

    token_id: str
    role: Role
    name: str
    sites: tuple[str, ...] | None

    def can(self, role: Role) -> bool:
        return self.role.rank >= role.rank

    def sees(self, site: str) -> bool:
        return self.sites is None or site in self.sites


class IssuedToken(BaseModel):
    model_config = ConfigDict(frozen=True)

    token: str
    info: TokenInfo


def hash_token(token: str) -> str:
    return hashlib.sha256(token.encode()).hexdigest()


def _info(row: sa.Row[tuple[object, ...]]) -> TokenInfo:
    m = row._mapping
    sites = m["sites"]
    return TokenInfo(
        id=str(m["id"]),
        role=Role(str(m["role"])),
        name=str(m["name"]),
        sites=tuple(json.loads(str(sites))) if sites is not None else None,
        created_at=_utc(m["created_at"]),
        revoked_at=_utc(m["revoked_at"]) if m["revoked_at"] is not None else None,
    )


def _utc(value: object) -> datetime:
    assert isinstance(value, datetime)
    return value.replace(tzinfo=UTC) if value.tzinfo is None else value.astimezone(UTC)


class TokenStore:
    """Tokens in the event store's database (``engine`` is the store's)."""

    def __init__(self, engine: Engine) -> None:
        self.engine = engine

    def create(self, role: Role, name: str = "", sites: Sequence[str] | None = None) -> IssuedToken:
        """A new token; the returned ``token`` is the only copy of the secret."""
        if len(name) > 200:
            raise InvalidValueError("at most 200 characters", field="name")
        for site in sites or ():
            check_site_id(site)
        token = PREFIX + secrets.token_urlsafe(32)
        info = TokenInfo(
            id="tok_" + secrets.token_hex(6),
            role=role,
            name=name,
            sites=tuple(sites) if sites is not None else None,
            created_at=datetime.now(UTC),
        )
        with self.engine.begin() as conn:
            conn.execute(
                sa.insert(tables.tokens).values(
                    id=info.id,
                    hash=hash_token(token),
                    role=info.role.value,
                    name=info.name,
                    sites=json.dumps(list(info.sites)) if info.sites is not None else None,
                    created_at=info.created_at,
                    revoked_at=None,
                )
            )
        return IssuedToken(token=token, info=info)

    def verify(self, token: str) -> Principal | None:
        """The caller of a token, or None if it is unknown or revoked."""
        if not token.startswith(PREFIX) or len(token) > 100:
            return None
        query = sa.select(tables.tokens).where(
            tables.tokens.c.hash == hash_token(token), tables.tokens.c.revoked_at.is_(None)
        )
        with tables.read(self.engine) as conn:
            row = conn.execute(query).first()
        if row is None:
            return None
        info = _info(row)
        return Principal(token_id=info.id, role=info.role, name=info.name, sites=info.sites)

    def list(self) -> list[TokenInfo]:
        query = sa.select(tables.tokens).order_by(tables.tokens.c.created_at)
        with tables.read(self.engine) as conn:
            return [_info(row) for row in conn.execute(query)]

    def revoke(self, token_id: str) -> bool:
        """Revoke a token; False if there is no such (unrevoked) token."""
        with self.engine.begin() as conn:
            done = conn.execute(
                sa.update(tables.tokens)
                .where(tables.tokens.c.id == token_id, tables.tokens.c.revoked_at.is_(None))
                .values(revoked_at=datetime.now(UTC))
            )
        return bool(done.rowcount)
