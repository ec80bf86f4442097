"""The fleet behind a served site: the simulation (new or resumed from the log) or VDA 5050.

Every fleet is wrapped in ``Cooperative``: a simulation at maximum speed never waits for
anything, and without a pause between reports it would keep the event loop from answering
HTTP requests until the run is over.
"""

from __future__ import annotations

import asyncio
import importlib
from typing import Any

from sitetwin.api.registry import SiteConfig
from sitetwin.domain.models import Project
from sitetwin.errors import InvalidValueError
from sitetwin.fleet.adapter import RobotAdapter, RobotReport, TaskOrder
from sitetwin.fleet.scenario import check_scenario
from sitetwin.fleet.sim import SimConfig, SimFleet
from sitetwin.twin.materials import materials_of
from sitetwin.twin.orchestrator import TwinOptions
from sitetwin.twin.resume import fleet_snapshot
from sitetwin.twin.state import TwinState

__all__ = ["Cooperative", "make_fleet"]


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
    )


def _vda5050(config: SiteConfig) -> RobotAdapter:
    """The MQTT / VDA 5050 adapter (``sitetwin.fleet.vda5050.make_adapter``), if installed."""
    try:
        module: Any = importlib.import_module("sitetwin.fleet.vda5050")
    except ImportError:
        module = None
    make = getattr(module, "make_adapter", None)
    if make is None:
        raise InvalidValueError(
            "the VDA 5050 fleet adapter is not available in this installation", field="fleet"
        )
    if not config.fleet.broker:
        raise InvalidValueError("a VDA 5050 fleet needs --broker mqtt://HOST:PORT", field="broker")
    adapter: RobotAdapter = make(config.fleet)
    return adapter


def make_fleet(
    config: SiteConfig, state: TwinState, project: Project | None, options: TwinOptions
) -> tuple[RobotAdapter, SimFleet | None]:
    """The fleet to open the site with, and the simulation behind it (None for real robots)."""
    if config.fleet.kind == "sim":
        sim = _sim(config, state, project, options)
        return Cooperative(sim), sim
    return Cooperative(_vda5050(config)), None
