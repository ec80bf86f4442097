"""Sites and their append-only event log.

Revision ID: 0001
Revises:
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0001"
down_revision: str | None = None
branch_labels: str | None = None
depends_on: str | None = None


def upgrade() -> None:
    op.create_table(
        "twin_sites",
        sa.Column("id", sa.String(100), primary_key=True),
        sa.Column("last_revision", sa.Integer, nullable=False),
        sa.Column("created_at", sa.DateTime(timezone=True), nullable=False),
    )
    op.create_table(
        "twin_events",
        sa.Column("site", sa.String(100), sa.ForeignKey("twin_sites.id"), nullable=False),
        sa.Column("revision", sa.Integer, nullable=False),
        sa.Column("type", sa.String(40), nullable=False),
        sa.Column("at_hours", sa.Double, nullable=False),
        sa.Column("wall_time", sa.DateTime(timezone=True), nullable=False),
        sa.Column("key", sa.String(200), nullable=True),
        sa.Column("data", sa.Text, nullable=False),
        sa.PrimaryKeyConstraint("site", "revision", name="pk_twin_events"),
        sa.UniqueConstraint("site", "key", name="uq_twin_events_key"),
    )


def downgrade() -> None:
    op.drop_table("twin_events")
    op.drop_table("twin_sites")
