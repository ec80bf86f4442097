"""Run a fleet of emulated vehicles until stopped, with scripted disruptions on the site clock."""

from __future__ import annotations

import asyncio
import contextlib
import gc
import logging
import signal
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from sitetwin.domain.models import Project
from sitetwin.errors import UnknownIdError
from sitetwin.fleet.scenario import RobotBreakdown, RobotRepair, TaskSlow
from sitetwin.fleet.vda5050.broker import BrokerSettings
from sitetwin.fleet.vda5050.clock import SiteClock
from sitetwin.fleet.vda5050.emulator.scenario import (
    EmulatorDisruption,
    EmulatorScenario,
    RobotSilent,
)
from sitetwin.fleet.vda5050.emulator.vehicle import EmulatedVehicle, VehicleConfig
from sitetwin.fleet.vda5050.fleetfile import FleetFile

__all__ = ["EmulatorOptions", "make_vehicles", "run_emulator"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class EmulatorOptions:
    broker: BrokerSettings
    fleet: FleetFile
    speed: float = 60.0
    epoch: float | None = None
    robots: tuple[str, ...] | None = None
    """Which robots to run (None: every vehicle of the fleet file marked ``emulated``)."""
    scenario: EmulatorScenario = field(default_factory=EmulatorScenario)
    seed: int = 0
    noise: float = 0.1
    state_every_s: float = 2.0
    drive_mps: float = 1.0
    duration_s: float | None = None
    """Stop after this many real seconds (None: until SIGINT/SIGTERM)."""
    connect_timeout_s: float = 30.0
    project: Project | None = None
    """Run the project's robots, with its VDA 5050 identities (``FleetFile.for_project``)."""


def make_vehicles(options: EmulatorOptions, clock: SiteClock) -> list[EmulatedVehicle]:
    """The vehicles to run, docked 2 m apart along y = 0 (as the simulated fleet docks them)."""
    fleet = options.fleet.for_project(options.project)
    every = fleet.vehicles(options.project)
    if options.robots is None:
        chosen = [v for v in every if v.emulated]
    else:
        by_robot = {v.robot: v for v in every}
        unknown = [r for r in options.robots if r not in by_robot]
        if unknown:
            raise UnknownIdError(f"robot {unknown[0]!r} is not in the fleet file", field="robots")
        chosen = [by_robot[r] for r in options.robots]
    seed = options.scenario.seed if options.scenario.seed is not None else options.seed
    return [
        EmulatedVehicle(
            VehicleConfig(
                robot=v.robot,
                id=v.id,
                robot_type=v.robot_type,
                interface=fleet.interface_name,
                version=fleet.version_for(v.robot),
                map_id=fleet.map_id,
                dock=(2.0 * v.index, 0.0),
                drive_mps=options.drive_mps,
                noise=options.noise,
                seed=seed,
                state_every_s=options.state_every_s,
            ),
            options.broker,
            clock,
        )
        for v in chosen
    ]


async def _disrupt(
    d: EmulatorDisruption, vehicles: dict[str, EmulatedVehicle], clock: SiteClock
) -> None:
    delay = clock.real_seconds((d.at - clock.now_hours()) * 3600.0)
    if delay > 0:
        await asyncio.sleep(delay)
    match d:
        case RobotBreakdown(robot=rid):
            vehicles[rid].break_down()
        case RobotRepair(robot=rid):
            vehicles[rid].repair()
        case TaskSlow(task=tid, factor=factor):
            for v in vehicles.values():
                v.slow(tid, factor)
        case RobotSilent(robot=rid, mode=mode, for_hours=hours, after_work_hours=after):
            if after is not None:
                await vehicles[rid].working()
                await asyncio.sleep(clock.real_seconds(after * 3600.0))
            await vehicles[rid].go_silent(mode)
            if hours is not None:
                await asyncio.sleep(clock.real_seconds(hours * 3600.0))
                await vehicles[rid].come_back()
    log.info("emulator: %s at %.2f h", d.kind, clock.now_hours())


def _check(scenario: EmulatorScenario, vehicles: dict[str, EmulatedVehicle]) -> None:
    for i, d in enumerate(scenario.disruptions):
        robot = getattr(d, "robot", None)
        if robot is not None and robot not in vehicles:
            raise UnknownIdError(
                f"robot {robot!r} is not run by this emulator", field=f"disruptions[{i}].robot"
            )


async def run_emulator(
    options: EmulatorOptions,
    *,
    ready: Callable[[Sequence[EmulatedVehicle]], None] | None = None,
    stop: asyncio.Event | None = None,
) -> None:
    """Run until ``stop`` is set, a signal arrives or ``duration_s`` passes; then say OFFLINE."""
    clock = SiteClock(options.speed, options.epoch)
    vehicles = {v.config.robot: v for v in make_vehicles(options, clock)}
    _check(options.scenario, vehicles)
    stop = stop or asyncio.Event()
    loop = asyncio.get_running_loop()
    for sig in (signal.SIGINT, signal.SIGTERM):
        with contextlib.suppress(NotImplementedError, RuntimeError, ValueError):
            loop.add_signal_handler(sig, stop.set)
    for v in vehicles.values():
        v.start()
    tasks: list[asyncio.Task[None]] = []
    try:
        await asyncio.gather(
            *(v.wait_connected(options.connect_timeout_s) for v in vehicles.values())
        )
        gc.collect()
        gc.freeze()  # what the start made stays out of collections (a full one took 30-60 ms)
        if ready is not None:
            ready(list(vehicles.values()))
        tasks = [
            loop.create_task(_disrupt(d, vehicles, clock)) for d in options.scenario.disruptions
        ]
        with contextlib.suppress(TimeoutError):
            await asyncio.wait_for(stop.wait(), options.duration_s)
    finally:
        for t in tasks:
            t.cancel()
        for t in tasks:
            with contextlib.suppress(asyncio.CancelledError):
                await t
        await asyncio.gather(*(v.stop() for v in vehicles.values()))
        for sig in (signal.SIGINT, signal.SIGTERM):
            with contextlib.suppress(NotImplementedError, RuntimeError, ValueError):
                loop.remove_signal_handler(sig)
