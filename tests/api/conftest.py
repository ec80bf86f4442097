"""Databases for the API tests: a SQLite file per test, and a PostgreSQL database on the
throw-away server of ``twin.pgcluster`` (started once per session)."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest

from twin.pgcluster import PgCluster, find_bin_dir


@pytest.fixture(scope="session")
def api_pg_cluster() -> Iterator[PgCluster]:
    bin_dir = find_bin_dir()
    if bin_dir is None:
        if os.environ.get("SITETWIN_TEST_POSTGRES") == "0":
            pytest.skip("PostgreSQL tests disabled by SITETWIN_TEST_POSTGRES=0")
        pytest.fail("PostgreSQL server binaries (initdb, pg_ctl) not found")
    cluster = PgCluster(bin_dir)
    cluster.start()
    try:
        yield cluster
    finally:
        cluster.stop()


@pytest.fixture
def sqlite_url(tmp_path: Path) -> str:
    return f"sqlite:///{tmp_path / 'api.db'}"


@pytest.fixture(params=["sqlite", "postgresql"])
def db_url(request: pytest.FixtureRequest, tmp_path: Path) -> str:
    """An empty database, once per backend."""
    if request.param == "sqlite":
        return f"sqlite:///{tmp_path / 'api.db'}"
    cluster: PgCluster = request.getfixturevalue("api_pg_cluster")
    return cluster.create_database("api")
