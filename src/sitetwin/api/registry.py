"""The sites the service runs and how (fleet, speed, scenario, BIM model), kept in the
database so that a restarted server opens every site again. The project itself is not here:
it is the first event of the site's log."""

from __future__ import annotations

from datetime import UTC, datetime
from typing import Annotated, Literal
from urllib.parse import urlsplit, urlunsplit

import sqlalchemy as sa
from pydantic import BaseModel, ConfigDict, Field, field_validator
from sqlalchemy.engine import Engine

from sitetwin.api import tables
from sitetwin.fleet.scenario import Scenario
from sitetwin.twin.store import check_site_id

__all__ = ["BimConfig", "FleetConfig", "SiteConfig", "SiteRegistry", "without_secrets"]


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
    fleet_file: str | None = None
    """VDA 5050: which vehicle each robot is (``sitetwin.fleet.vda5050.fleetfile``)."""
    epoch: float | None = None
    """VDA 5050: Unix time of site hour 0, fixed when the site is first opened."""
    order_namespace: str | None = None
    """VDA 5050: prefix of the site's order ids, fixed when the site is first opened."""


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


def without_secrets(config: SiteConfig) -> SiteConfig:
    """The config as it may be stored: no broker password (give it again, or set
    ``SITETWIN_MQTT_PASSWORD``, when the site is opened after a restart)."""
    broker = config.fleet.broker
    if not broker:
        return config
    parts = urlsplit(broker)
    if parts.password is None:
        return config
    netloc = f"{parts.username}@{parts.hostname}" if parts.username else str(parts.hostname)
    netloc += f":{parts.port}" if parts.port else ""
    fleet = config.fleet.model_copy(update={"broker": urlunsplit(parts._replace(netloc=netloc))})
    return config.model_copy(update={"fleet": fleet})


class SiteRegistry:
    def __init__(self, engine: Engine) -> None:
        self.engine = engine

    def save(self, config: SiteConfig) -> None:
        text = without_secrets(config).model_dump_json()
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

    def get(self, site: str) -> SiteConfig | None:
        query = sa.select(tables.sites.c.config).where(tables.sites.c.id == site)
        with tables.read(self.engine) as conn:
            text = conn.execute(query).scalar_one_or_none()
        return SiteConfig.model_validate_json(str(text)) if text is not None else None

    def all(self) -> list[SiteConfig]:
        query = sa.select(tables.sites.c.config).order_by(tables.sites.c.id)
        with tables.read(self.engine) as conn:
            return [SiteConfig.model_validate_json(str(v)) for v in conn.execute(query).scalars()]
