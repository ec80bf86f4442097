"""The sites the service runs and how (fleet, speed, scenario, BIM model), kept in the
database so that a restarted server opens every site again. The project itself is not here:
it is the first event of the site's log."""

from __future__ import annotations

from datetime import UTC, datetime
from typing import Annotated, Literal

import sqlalchemy as sa
from pydantic import BaseModel, ConfigDict, Field, field_validator
from sqlalchemy.engine import Engine

from sitetwin.api import tables
from sitetwin.fleet.scenario import Scenario
from sitetwin.twin.store import check_site_id

__all__ = ["BimConfig", "FleetConfig", "SiteConfig", "SiteRegistry"]


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class FleetConfig(_Frozen):
    """Which fleet drives a site. ``sim`` options are ignored by ``vda5050`` and back."""

    kind: Literal["sim", "vda5050"] = "sim"
    speed: Annotated[float, Field(gt=0, le=1_000_000)] | None = 60.0
    """Site hours per real hour (60 for the demo); None: as fast as possible (sim only)."""
    seed: int = 0
    duration_noise: Annotated[float, Field(ge=0, lt=1)] = 0.1
    duplicate_rate: Annotated[float, Field(ge=0, le=1)] = 0.0
    late_rate: Annotated[float, Field(ge=0, le=1)] = 0.0
    scenario: Scenario = Scenario()
    """Scripted disruptions and operator actions (sim)."""
    broker: str | None = None
    """``mqtt://host:port`` of the VDA 5050 broker."""


class BimConfig(_Frozen):
    """The site's IFC model (served and written by the service) and its task links."""

    model: str
    links: str | None = None


class SiteConfig(_Frozen):
    id: str
    fleet: FleetConfig = FleetConfig()
    bim: BimConfig | None = None

    @field_validator("id")
    @classmethod
    def _id(cls, value: str) -> str:
        check_site_id(value)
        return value


class SiteRegistry:
    def __init__(self, engine: Engine) -> None:
        self.engine = engine

    def save(self, config: SiteConfig) -> None:
        text = config.model_dump_json()
        now = datetime.now(UTC)
        with self.engine.begin() as conn:
            done = conn.execute(
                sa.update(tables.sites)
                .where(tables.sites.c.id == config.id)
                .values(config=text, updated_at=now)
            )
            if not done.rowcount:
                conn.execute(
                    sa.insert(tables.sites).values(id=config.id, config=text, updated_at=now)
                )

    def all(self) -> list[SiteConfig]:
        query = sa.select(tables.sites.c.config).order_by(tables.sites.c.id)
        with tables.read(self.engine) as conn:
            return [SiteConfig.model_validate_json(str(v)) for v in conn.execute(query).scalars()]
