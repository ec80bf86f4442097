"""``sitetwin robot-emulator``: the typer command (registered in ``sitetwin.cli``)."""

from __future__ import annotations

import asyncio
import json
import logging
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Annotated

import typer

from sitetwin.domain import load_project, paper_case_study
from sitetwin.errors import SiteTwinError
from sitetwin.fleet.vda5050.broker import BrokerSettings, tls_options
from sitetwin.fleet.vda5050.emulator.run import EmulatorOptions, run_emulator
from sitetwin.fleet.vda5050.emulator.scenario import EmulatorScenario, load_emulator_scenario
from sitetwin.fleet.vda5050.emulator.vehicle import EmulatedVehicle
from sitetwin.fleet.vda5050.fleetfile import load_fleet_file

__all__ = ["SWITCH_INTERVAL_S", "emulator_main", "robot_emulator_cmd"]

SWITCH_INTERVAL_S = 0.001
"""GIL switch interval of the emulator: every vehicle has its MQTT network thread, and with
the default 5 ms each message handed between a thread and the event loop can wait that long."""


def robot_emulator_cmd(
    fleet: Annotated[Path, typer.Option(help="Fleet file (YAML): robot types → vehicles.")],
    broker: Annotated[
        str, typer.Option(help="mqtt://HOST:PORT, or mqtts://HOST:PORT for TLS.")
    ] = "mqtt://127.0.0.1:1883",
    speed: Annotated[float, typer.Option(help="Site hours per real hour.", min=0.001)] = 60.0,
    robots: Annotated[
        str | None, typer.Option(help="Comma-separated robot ids (default: all emulated).")
    ] = None,
    scenario: Annotated[
        Path | None, typer.Option(help="Disruptions (YAML): breakdown, repair, slow, silent.")
    ] = None,
    project: Annotated[
        str | None,
        typer.Option(help="Project file (or 'paper'): its robots and their VDA 5050 identities."),
    ] = None,
    username: Annotated[str | None, typer.Option(envvar="SITETWIN_MQTT_USERNAME")] = None,
    password: Annotated[str | None, typer.Option(envvar="SITETWIN_MQTT_PASSWORD")] = None,
    ca_file: Annotated[Path | None, typer.Option(help="CA to trust (PEM) for TLS.")] = None,
    cert_file: Annotated[Path | None, typer.Option(help="Client certificate (PEM).")] = None,
    key_file: Annotated[Path | None, typer.Option(help="Client key (PEM).")] = None,
    tls_insecure: Annotated[bool, typer.Option(help="Skip the TLS host name check.")] = False,
    epoch: Annotated[
        float | None, typer.Option(help="Unix time of site hour 0 (default: now).")
    ] = None,
    seed: Annotated[int, typer.Option(help="Seed of the duration noise.")] = 0,
    noise: Annotated[float, typer.Option(help="Duration noise (0-1).", min=0, max=0.99)] = 0.1,
    state_every: Annotated[
        float, typer.Option(help="Real seconds between periodic states.", min=0.05)
    ] = 2.0,
    duration: Annotated[
        float | None, typer.Option(help="Stop after this many real seconds.")
    ] = None,
    log_level: Annotated[str, typer.Option(help="debug, info, warning or error.")] = "warning",
) -> None:
    """Run VDA 5050 vehicles of our robot types against an MQTT broker until stopped."""
    sys.setswitchinterval(SWITCH_INTERVAL_S)
    logging.basicConfig(
        level=log_level.upper(), format="%(asctime)s %(levelname)s %(name)s: %(message)s"
    )
    tls = tls_options(ca_file, cert_file, key_file, tls_insecure)
    options = EmulatorOptions(
        broker=BrokerSettings.from_url(broker, username=username, password=password, tls=tls),
        fleet=load_fleet_file(fleet),
        project=(paper_case_study() if project == "paper" else load_project(project))
        if project
        else None,
        speed=speed,
        epoch=epoch,
        robots=tuple(r.strip() for r in robots.split(",") if r.strip()) if robots else None,
        scenario=load_emulator_scenario(scenario) if scenario else EmulatorScenario(),
        seed=seed,
        noise=noise,
        state_every_s=state_every,
        duration_s=duration,
    )

    def ready(vehicles: Sequence[EmulatedVehicle]) -> None:
        ids = [v.config.robot for v in vehicles]
        print(json.dumps({"emulator": "ready", "robots": ids}), flush=True)

    asyncio.run(run_emulator(options, ready=ready))


def emulator_main(argv: Sequence[str] | None = None) -> int:
    """``python -m sitetwin.fleet.vda5050.emulator``: the command alone; exit 2 on bad input."""
    app = typer.Typer(add_completion=False, pretty_exceptions_enable=False)
    app.command()(robot_emulator_cmd)
    try:
        app(args=list(argv) if argv is not None else None)
    except SiteTwinError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0
