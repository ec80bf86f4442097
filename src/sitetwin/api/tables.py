"""The API's own tables, in the event store's database (created by migration 0002)."""

from __future__ import annotations

import sqlalchemy as sa
from sqlalchemy.engine import Connection, Engine

__all__ = ["metadata", "read", "sites", "tokens"]

metadata = sa.MetaData()

tokens = sa.Table(
    "api_tokens",
    metadata,
    sa.Column("id", sa.String(40), primary_key=True),
    sa.Column("hash", sa.String(64), nullable=False, unique=True),
    sa.Column("role", sa.String(20), nullable=False),
    sa.Column("name", sa.String(200), nullable=False),
    sa.Column("sites", sa.Text, nullable=True),
    sa.Column("created_at", sa.DateTime(timezone=True), nullable=False),
    sa.Column("revoked_at", sa.DateTime(timezone=True), nullable=True),
)

sites = sa.Table(
    "api_sites",
    metadata,
    sa.Column("id", sa.String(100), primary_key=True),
    sa.Column("config", sa.Text, nullable=False),
    sa.Column("updated_at", sa.DateTime(timezone=True), nullable=False),
)


def read(engine: Engine) -> Connection:
    """A read-only connection: on SQLite it takes no write lock, so reads never queue behind
    the sites' appends (the event store's ``sitetwin_read`` option)."""
    return engine.connect().execution_options(sitetwin_read=True)
