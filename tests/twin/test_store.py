"""The event store on SQLite and PostgreSQL: revisions, idempotency, sites, migrations."""

from __future__ import annotations

import threading
from pathlib import Path

import pytest
import sqlalchemy as sa
from alembic.config import Config
from alembic.script import ScriptDirectory

from sitetwin.errors import InvalidValueError
from sitetwin.fleet.adapter import RobotStatus
from sitetwin.twin.errors import StoreError
from sitetwin.twin.events import RobotStatusChanged, TaskProgress
from sitetwin.twin.store import DEFAULT_URL, ENV_URL, MIGRATIONS, EventStore, database_url


def status(robot: str = "R1-1", battery: float = 1.0) -> RobotStatusChanged:
    return RobotStatusChanged(robot=robot, status=RobotStatus.IDLE, battery=battery)


def test_revisions_start_at_one_and_have_no_gaps(db_url: str) -> None:
    with EventStore(db_url) as store:
        revs = [store.append("a", status(), at_hours=i * 0.1).event.revision for i in range(5)]
        assert revs == [1, 2, 3, 4, 5]
        assert store.last_revision("a") == 5
        assert [e.revision for e in store.events("a")] == revs
        assert [e.revision for e in store.events("a", since=3)] == [4, 5]
        assert [e.revision for e in store.events("a", since=1, limit=2)] == [2, 3]


def test_a_known_key_returns_the_stored_event(db_url: str) -> None:
    with EventStore(db_url) as store:
        first = store.append("a", status(battery=0.5), at_hours=1.0, key="r1")
        again = store.append("a", status(battery=0.9), at_hours=2.0, key="r1")
        assert not first.duplicate and again.duplicate
        assert again.event == first.event
        assert store.by_key("a", "r1") == first.event
        assert store.by_key("a", "nope") is None
        assert len(store.events("a")) == 1


def test_sites_are_independent(db_url: str) -> None:
    with EventStore(db_url) as store:
        store.append("a", status(), at_hours=0, key="k")
        b = store.append("b", status(), at_hours=0, key="k")  # the same key on another site
        assert not b.duplicate and b.event.revision == 1
        store.append("a", status(), at_hours=0)
        assert store.sites() == ["a", "b"]
        assert store.last_revision("a") == 2 and store.last_revision("b") == 1
        assert store.last_revision("c") == 0 and store.events("c") == []


def test_events_read_back_equal_to_what_was_appended(db_url: str) -> None:
    with EventStore(db_url) as store:
        written = [
            store.append("a", status(battery=0.123456789), at_hours=1 / 3).event,
            store.append(
                "a", TaskProgress(task="T1", order_id="T1#1", fraction=0.25, seq=7), at_hours=2.5
            ).event,
        ]
    with EventStore(db_url) as reopened:
        assert reopened.events("a") == written
        assert all(e.wall_time.tzinfo is not None for e in reopened.events("a"))


def test_append_many_is_one_transaction_in_order(db_url: str) -> None:
    with EventStore(db_url) as store:
        out = store.append_many(
            "a",
            [(status(), 0.0, "x"), (status(), 0.1, "x"), (status(), 0.2, None)],
        )
        assert [(o.event.revision, o.duplicate) for o in out] == [(1, False), (1, True), (2, False)]


def test_concurrent_appends_stay_gapless_and_store_each_key_once(db_url: str) -> None:
    with EventStore(db_url) as store:

        def writer(n: int) -> None:
            for i in range(20):
                store.append("a", status(), at_hours=0, key=f"k{i % 10}-{n % 2}")

        threads = [threading.Thread(target=writer, args=(n,)) for n in range(4)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        events = store.events("a")
        assert [e.revision for e in events] == list(range(1, 21))
        assert len({e.key for e in events}) == 20


def test_opening_twice_migrates_once(db_url: str) -> None:
    with EventStore(db_url) as one:
        one.append("a", status(), at_hours=0)
    with EventStore(db_url) as two:
        assert two.last_revision("a") == 1
        with two.engine.connect() as conn:
            versions = conn.execute(sa.text("SELECT version_num FROM twin_alembic_version"))
            assert [v for (v,) in versions] == [head()]


def head() -> str:
    """The newest migration in the package (others may add theirs after ours)."""
    cfg = Config()
    cfg.set_main_option("script_location", str(MIGRATIONS))
    cfg.set_main_option("path_separator", "os")
    (only,) = ScriptDirectory.from_config(cfg).get_heads()
    return str(only)


def test_sqlite_runs_in_wal_mode(tmp_path: Path) -> None:
    with EventStore(f"sqlite:///{tmp_path / 'w.db'}") as store, store.engine.connect() as conn:
        assert conn.exec_driver_sql("PRAGMA journal_mode").scalar() == "wal"


def test_the_url_comes_from_the_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(ENV_URL, raising=False)
    assert database_url() == DEFAULT_URL == "sqlite:///./sitetwin.db"
    monkeypatch.setenv(ENV_URL, "postgresql://u@h/db")
    assert database_url() == "postgresql+psycopg://u@h/db"
    assert database_url("sqlite:///x.db") == "sqlite:///x.db"


def test_bad_site_ids_are_refused(tmp_path: Path) -> None:
    with EventStore(f"sqlite:///{tmp_path / 's.db'}") as store:
        for bad in ["", "a b", "../x", "x" * 101]:
            with pytest.raises(InvalidValueError) as e:
                store.append(bad, status(), at_hours=0)
            assert e.value.field == "site"
        assert store.sites() == []


def test_an_unreachable_database_is_a_store_error() -> None:
    with pytest.raises(StoreError, match="cannot open the event store") as e:
        EventStore("postgresql+psycopg://nobody:secret@127.0.0.1:1/none?connect_timeout=2")
    assert "secret" not in str(e.value)
