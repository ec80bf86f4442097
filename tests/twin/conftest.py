"""Backends for the twin tests: each test gets a fresh SQLite file and a fresh PostgreSQL
database on a server this test session starts itself (and stops at the end)."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest

from twin.pgcluster import PgCluster, find_bin_dir

BACKENDS = ["sqlite", "postgresql"]


@pytest.fixture(scope="session")
def pg_cluster() -> Iterator[PgCluster]:
    bin_dir = find_bin_dir()
    if bin_dir is None:
        if os.environ.get("SITETWIN_TEST_POSTGRES") == "0":
            pytest.skip("PostgreSQL tests disabled by SITETWIN_TEST_POSTGRES=0")
        pytest.fail(
            "PostgreSQL server binaries (initdb, pg_ctl) not found: "
            "run scripts/bootstrap.sh or apt-get install postgresql"
        )
    cluster = PgCluster(bin_dir)
    cluster.start()
    try:
        yield cluster
    finally:
        cluster.stop()


@pytest.fixture(params=BACKENDS)
def db_url(request: pytest.FixtureRequest, tmp_path: Path) -> str:
    """A URL of an empty database, once per backend."""
    if request.param == "sqlite":
        return f"sqlite:///{tmp_path / 'twin.db'}"
    cluster: PgCluster = request.getfixturevalue("pg_cluster")
    return cluster.create_database()
