"""The event store: an append-only log per site in SQLite (WAL) or PostgreSQL.

``EventStore(url)`` opens the database and brings its schema to the latest alembic revision
(no manual step). The URL is the argument, else ``$SITETWIN_DATABASE_URL``, else
``sqlite:///./sitetwin.db``; ``postgresql://`` URLs use psycopg 3.

``append`` is one transaction: it locks the site's row, returns the stored event if the
idempotency key is already there (a report delivered twice is stored once), and otherwise
writes the event with the next revision (gapless, from 1). Once ``append`` returns, the
event is committed: that is the acknowledgement a robot report waits for.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable, Sequence
from datetime import UTC, datetime
from pathlib import Path
from types import TracebackType
from typing import Any, NamedTuple

import sqlalchemy as sa
from alembic import command
from alembic.config import Config
from sqlalchemy import event as sa_event
from sqlalchemy.engine import Connection, Engine
from sqlalchemy.exc import IntegrityError, SQLAlchemyError

from sitetwin.errors import InvalidValueError
from sitetwin.twin.errors import StoreError
from sitetwin.twin.events import Event, EventData, event_data_adapter

__all__ = [
    "DEFAULT_URL",
    "ENV_URL",
    "MIGRATIONS",
    "Appended",
    "EventStore",
    "check_site_id",
    "database_url",
    "migrate",
]

DEFAULT_URL = "sqlite:///./sitetwin.db"
ENV_URL = "SITETWIN_DATABASE_URL"
MIGRATIONS = Path(__file__).parent / "migrations"
_SITE_ID = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]{0,99}$")

_meta = sa.MetaData()
_sites = sa.Table(
    "twin_sites",
    _meta,
    sa.Column("id", sa.String(100), primary_key=True),
    sa.Column("last_revision", sa.Integer, nullable=False),
    sa.Column("created_at", sa.DateTime(timezone=True), nullable=False),
)
_events = sa.Table(
    "twin_events",
    _meta,
    sa.Column("site", sa.String(100), nullable=False),
    sa.Column("revision", sa.Integer, nullable=False),
    sa.Column("type", sa.String(40), nullable=False),
    sa.Column("at_hours", sa.Double, nullable=False),
    sa.Column("wall_time", sa.DateTime(timezone=True), nullable=False),
    sa.Column("key", sa.String(200), nullable=True),
    sa.Column("data", sa.Text, nullable=False),
)

# Statements built once: building them per call costs more than SQLite takes to run them.
_LOCK_SITE = (
    sa.select(_sites.c.last_revision).where(_sites.c.id == sa.bindparam("site")).with_for_update()
)
_NEW_SITE = sa.insert(_sites)
_BY_KEYS = sa.select(_events).where(
    _events.c.site == sa.bindparam("site"),
    _events.c.key.in_(sa.bindparam("keys", expanding=True)),
)
_INSERT_EVENTS = sa.insert(_events)
_SET_LAST = (
    sa.update(_sites)
    .where(_sites.c.id == sa.bindparam("sid"))
    .values(last_revision=sa.bindparam("last"))
)


class Appended(NamedTuple):
    """The stored event, and whether it was already there (same idempotency key)."""

    event: Event
    duplicate: bool


def database_url(url: str | None = None) -> str:
    """The URL to use: the argument, ``$SITETWIN_DATABASE_URL`` or ``./sitetwin.db``."""
    chosen = url or os.environ.get(ENV_URL) or DEFAULT_URL
    if chosen.startswith("postgresql://") or chosen.startswith("postgres://"):
        chosen = "postgresql+psycopg://" + chosen.split("://", 1)[1]
    return chosen


def _utc(value: datetime) -> datetime:
    return value.replace(tzinfo=UTC) if value.tzinfo is None else value.astimezone(UTC)


def check_site_id(site: str) -> None:
    """Refuse a site id that is empty, too long or has characters URLs and logs dislike."""
    if not _SITE_ID.match(site):
        raise InvalidValueError(
            f"site id {site!r} must be 1-100 letters, digits, '.', '_' or '-'", field="site"
        )


def _engine(url: str) -> Engine:
    if not url.startswith("sqlite"):
        return sa.create_engine(url, pool_pre_ping=True)
    engine = sa.create_engine(url, connect_args={"timeout": 30, "check_same_thread": False})

    @sa_event.listens_for(engine, "connect")
    def _connect(dbapi: Any, _record: Any) -> None:
        dbapi.isolation_level = None  # transactions are begun below, not by the driver
        cursor = dbapi.cursor()
        cursor.execute("PRAGMA journal_mode=WAL")
        cursor.execute("PRAGMA synchronous=NORMAL")  # durable across process crashes in WAL
        cursor.execute("PRAGMA foreign_keys=ON")
        cursor.close()

    @sa_event.listens_for(engine, "begin")
    def _begin(conn: Connection) -> None:
        # Writers take the lock up front, so two appends never deadlock on an upgrade.
        read = conn.get_execution_options().get("sitetwin_read", False)
        conn.exec_driver_sql("BEGIN" if read else "BEGIN IMMEDIATE")

    return engine


def migrate(engine: Engine) -> None:
    """Bring the schema to the newest revision (``alembic upgrade head``)."""
    cfg = Config()
    cfg.set_main_option("script_location", str(MIGRATIONS))
    cfg.set_main_option("path_separator", "os")
    with engine.begin() as conn:
        cfg.attributes["connection"] = conn
        command.upgrade(cfg, "head")


class EventStore:
    """Sites' event logs in one database. Close it (or use ``with``) to release connections."""

    def __init__(self, url: str | None = None, *, clock: Callable[[], datetime] | None = None):
        self.url = database_url(url)
        self._clock = clock or (lambda: datetime.now(UTC))
        try:
            self.engine = _engine(self.url)
            migrate(self.engine)
        except SQLAlchemyError as e:
            if hasattr(self, "engine"):
                self.engine.dispose()
            raise StoreError(f"cannot open the event store {self.safe_url}: {e}") from e

    @property
    def safe_url(self) -> str:
        """The URL without its password, for messages."""
        return sa.make_url(self.url).render_as_string(hide_password=True)

    def close(self) -> None:
        self.engine.dispose()

    def __enter__(self) -> EventStore:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    # -- writing ----------------------------------------------------------------------------

    def append(
        self, site: str, data: EventData, *, at_hours: float, key: str | None = None
    ) -> Appended:
        """Store one event (or return the one already stored under ``key``)."""
        return self.append_many(site, [(data, at_hours, key)])[0]

    def append_many(
        self, site: str, items: Sequence[tuple[EventData, float, str | None]]
    ) -> list[Appended]:
        """Store several events in one transaction, in order (``(data, at_hours, key)``)."""
        check_site_id(site)
        for attempt in range(3):
            try:
                with self.engine.begin() as conn:
                    return self._append(conn, site, items)
            except IntegrityError as e:
                # Two first appends raced to create the site row: the loser retries.
                if attempt == 2:
                    raise StoreError(f"cannot append to site {site!r}: {e.orig}") from e
            except SQLAlchemyError as e:
                raise StoreError(f"cannot append to site {site!r}: {e}") from e
        raise AssertionError("unreachable")

    def _append(
        self, conn: Connection, site: str, items: Sequence[tuple[EventData, float, str | None]]
    ) -> list[Appended]:
        last = conn.execute(_LOCK_SITE, {"site": site}).scalar_one_or_none()
        if last is None:
            conn.execute(_NEW_SITE, {"id": site, "last_revision": 0, "created_at": self._clock()})
            last = 0
        keys = [key for _, _, key in items if key is not None]
        stored: dict[str, Event] = {}
        if keys:
            found = conn.execute(_BY_KEYS, {"site": site, "keys": keys})
            stored = {row.key: _to_event(row) for row in found}
        out: list[Appended] = []
        rows: list[dict[str, Any]] = []
        for data, at_hours, key in items:
            if key is not None and key in stored:
                out.append(Appended(stored[key], True))
                continue
            last += 1
            text = event_data_adapter.dump_json(data).decode()
            wall = _utc(self._clock())
            event = Event(
                site=site,
                revision=last,
                at_hours=float(at_hours),
                wall_time=wall,
                key=key,
                data=event_data_adapter.validate_json(text),
            )
            rows.append(
                {
                    "site": site,
                    "revision": last,
                    "type": data.type,
                    "at_hours": float(at_hours),
                    "wall_time": wall,
                    "key": key,
                    "data": text,
                }
            )
            if key is not None:
                stored[key] = event
            out.append(Appended(event, False))
        if rows:
            conn.execute(_INSERT_EVENTS, rows)
            conn.execute(_SET_LAST, {"sid": site, "last": last})
        return out

    # -- reading ----------------------------------------------------------------------------

    def _read(self) -> Connection:
        return self.engine.connect().execution_options(sitetwin_read=True)

    def by_key(self, site: str, key: str) -> Event | None:
        """The event stored under an idempotency key, if any."""
        with self._read() as conn:
            row = conn.execute(_BY_KEYS, {"site": site, "keys": [key]}).first()
        return _to_event(row) if row is not None else None

    def events(self, site: str, since: int = 0, limit: int | None = None) -> list[Event]:
        """A site's events with revision > ``since``, oldest first."""
        query = (
            sa.select(_events)
            .where(_events.c.site == site, _events.c.revision > since)
            .order_by(_events.c.revision)
        )
        if limit is not None:
            query = query.limit(limit)
        try:
            with self._read() as conn:
                return [_to_event(row) for row in conn.execute(query)]
        except SQLAlchemyError as e:
            raise StoreError(f"cannot read site {site!r}: {e}") from e

    def last_revision(self, site: str) -> int:
        """The newest revision of a site (0 if it has no events)."""
        with self._read() as conn:
            value = conn.execute(
                sa.select(_sites.c.last_revision).where(_sites.c.id == site)
            ).scalar_one_or_none()
        return int(value or 0)

    def sites(self) -> list[str]:
        """Every site with at least one event."""
        with self._read() as conn:
            return [
                str(v) for v in conn.execute(sa.select(_sites.c.id).order_by(_sites.c.id)).scalars()
            ]


def _to_event(row: sa.Row[Any]) -> Event:
    return Event(
        site=row.site,
        revision=row.revision,
        at_hours=row.at_hours,
        wall_time=_utc(row.wall_time),
        key=row.key,
        data=event_data_adapter.validate_json(row.data),
    )
