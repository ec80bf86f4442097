"""The fleet behind a served site: the simulation (new or resumed from the log) or VDA 5050.

Every fleet is wrapped in ``Cooperative``: a simulation at maximum speed never waits for
anything, and without a pause between reports it would keep the event loop from answering
HTTP requests until the run is over.
"""

from __future__ import annotations

import asyncio
import secrets
import time
from datetime import datetime

from sitetwin.api.registry import SiteConfig
from sitetwin.api.site_view import sim_places
from sitetwin.domain.models import Project
from sitetwin.errors import InvalidValueError
from sitetwin.fleet.adapter import RobotAdapter, RobotReport, TaskOrder
from sitetwin.fleet.scenario import check_scenario
from sitetwin.fleet.sim import SimConfig, SimFleet
from sitetwin.twin.materials import materials_of
from sitetwin.twin.orchestrator import TwinOptions
from sitetwin.twin.resume import fleet_snapshot
from sitetwin.twin.state import TaskStatus, TwinState

__all__ = ["Cooperative", "make_fleet", "vda5050_identity"]


class Cooperative:
    """A ``RobotAdapter`` that lets other tasks run before each report it hands out."""

    def __init__(self, inner: RobotAdapter) -> None:
        self.inner = inner

    def now_hours(self) -> float:
        return self.inner.now_hours()

    async def dispatch(self, order: TaskOrder) -> None:
        await self.inner.dispatch(order)

    async def cancel(self, order_id: str) -> None:
        await self.inner.cancel(order_id)

    async def pause(self, robot: str) -> None:
        await self.inner.pause(robot)

    async def resume(self, robot: str) -> None:
        await self.inner.resume(robot)

    async def next_report(self, until_hours: float | None = None) -> RobotReport | None:
        await asyncio.sleep(0)
        return await self.inner.next_report(until_hours)

    async def ack(self, key: str) -> None:
        await self.inner.ack(key)

    async def close(self) -> None:
        await self.inner.close()


def _sim(
    config: SiteConfig, state: TwinState, project: Project | None, options: TwinOptions
) -> SimFleet:
    """A simulation of the site's fleet; after a restart it carries on from the log."""
    resumed = state.project is not None
    base = state.initial_project if state.initial_project is not None else project
    if base is None:
        raise InvalidValueError(
            f"site {config.id!r} has no log yet: give a project", field="project"
        )
    materials = (
        list(state.materials)
        if resumed
        else [m.id for m in materials_of(base, options.delivery_capabilities)]
    )
    f = config.fleet
    check_scenario(f.scenario, base, materials)
    return SimFleet(
        state.project or base,
        materials=materials,
        config=SimConfig(
            seed=f.scenario.seed if f.scenario.seed is not None else f.seed,
            speed=f.speed,
            duration_noise=f.duration_noise,
            duplicate_rate=f.duplicate_rate,
            late_rate=f.late_rate,
        ),
        disruptions=f.scenario.disruptions,
        snapshot=fleet_snapshot(state) if resumed else None,
        places=sim_places(config, len((state.project or base).robots)),
    )


def vda5050_identity(
    config: SiteConfig, saved: SiteConfig | None, log_began: datetime | None
) -> SiteConfig:
    """Fix a VDA 5050 site's clock and order ids for its whole life.

    A new site starts its clock now (or at the given epoch, to share a clock with simulated
    vehicles) and gets a fresh order namespace (vehicles drop orders
    whose ids they have seen, so a new log must not reuse ``T1#1``); a resumed site keeps
    the clock of its log and the namespace it was first given (kept in the registry).
    """
    if config.fleet.kind != "vda5050":
        return config
    old = saved.fleet if saved is not None else None
    if log_began is not None:
        epoch = log_began.timestamp() if old is None or old.epoch is None else old.epoch
        namespace = (old.order_namespace if old is not None else None) or f"{config.id}:"
    else:
        epoch = config.fleet.epoch if config.fleet.epoch is not None else time.time()
        namespace = f"{config.id}.{secrets.token_hex(3)}:"
    fleet = config.fleet.model_copy(update={"epoch": epoch, "order_namespace": namespace})
    return config.model_copy(update={"fleet": fleet})


def _vda5050(
    config: SiteConfig, state: TwinState, project: Project | None, options: TwinOptions
) -> RobotAdapter:
    """The MQTT / VDA 5050 adapter (``sitetwin.fleet.vda5050``) for the site's vehicles."""
    from sitetwin.fleet.vda5050 import BrokerSettings, VdaSettings, load_fleet_file, make_adapter
    from sitetwin.fleet.vda5050.fleetfile import FleetFile

    f = config.fleet
    if not f.broker:
        raise InvalidValueError("a VDA 5050 fleet needs --broker mqtt://HOST:PORT", field="broker")
    if f.speed is None:
        raise InvalidValueError("real robots cannot run at maximum speed", field="speed")
    base = state.project or project
    if base is None:
        raise InvalidValueError(
            f"site {config.id!r} has no log yet: give a project", field="project"
        )
    settings = VdaSettings(
        broker=BrokerSettings.for_service(f.broker),  # the environment adds password, TLS
        fleet=load_fleet_file(f.fleet_file) if f.fleet_file else FleetFile(),
        speed=f.speed,
        epoch=f.epoch,
        order_namespace=f.order_namespace or f"{config.id}:",
    )
    resumed = state.project is not None
    # Orders under way are followed, not sent again; the site re-sends the merely dispatched.
    running = [
        t.order
        for t in state.tasks.values()
        if t.order is not None and t.status is TaskStatus.ONGOING
    ]
    materials = [] if resumed else [m.id for m in materials_of(base, options.delivery_capabilities)]
    return make_adapter(settings, project=base, materials=materials, running=running)


def make_fleet(
    config: SiteConfig, state: TwinState, project: Project | None, options: TwinOptions
) -> tuple[RobotAdapter, SimFleet | None]:
    """The fleet to open the site with, and the simulation behind it (None for real robots)."""
    if config.fleet.kind == "sim":
        sim = _sim(config, state, project, options)
        return Cooperative(sim), sim
    return Cooperative(_vda5050(config, state, project, options)), None
