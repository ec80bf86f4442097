"""Alembic migrations of the event store, run by ``sitetwin.twin.store`` on open."""
