"""Alembic environment: migrate the connection the store hands over, under a lock.

The store opens a transaction and passes its connection in ``config.attributes``; on
PostgreSQL an advisory lock makes concurrent first starts wait for each other (SQLite's
``BEGIN IMMEDIATE`` already does).
"""

from __future__ import annotations

from alembic import context
from sqlalchemy import text

VERSION_TABLE = "twin_alembic_version"
_LOCK_ID = 51_7359_2801

connection = context.config.attributes["connection"]
context.configure(connection=connection, version_table=VERSION_TABLE)
with context.begin_transaction():
    if connection.dialect.name == "postgresql":
        connection.execute(text(f"SELECT pg_advisory_xact_lock({_LOCK_ID})"))
    context.run_migrations()
