"""Run the API with uvicorn: ``sitetwin serve`` and ``sitetwin demo`` are thin over this."""

from __future__ import annotations

import contextlib
import gc
import logging
import socket
import sys
from collections.abc import Callable
from pathlib import Path

import uvicorn

from sitetwin.api.app import create_app
from sitetwin.api.config import ApiSettings
from sitetwin.api.registry import BimConfig, FleetConfig, SiteConfig
from sitetwin.api.runtime import Runtime
from sitetwin.domain import load_project, paper_case_study
from sitetwin.domain.models import Project
from sitetwin.fleet.scenario import Scenario, load_scenario
from sitetwin.fleet.vda5050.broker import BrokerSettings, TlsSettings, url_with_tls

__all__ = ["SWITCH_INTERVAL_S", "Server", "load_site_project", "run_server", "site_config"]

SWITCH_INTERVAL_S = 0.001


def load_site_project(spec: str | None) -> Project | None:
    """``paper`` (the built-in case study), a project file, or None (resume from the log)."""
    if spec is None:
        return None
    return paper_case_study() if spec == "paper" else load_project(spec)


def site_config(
    site: str,
    *,
    fleet: str = "sim",
    speed: float | None = 60.0,
    seed: int = 0,
    scenario: Path | None = None,
    broker: str | None = None,
    broker_tls: TlsSettings | None = None,
    fleet_file: Path | None = None,
    epoch: float | None = None,
    bim_model: Path | None = None,
    bim_links: Path | None = None,
    duplicate_rate: float = 0.0,
    late_rate: float = 0.0,
) -> SiteConfig:
    """A site's configuration from command-line values (files are read here).

    ``broker_tls`` goes into the broker URL's query (``url_with_tls``): the stored config keeps
    it, and a site reopened from the registry connects the same way."""
    if broker_tls is not None and broker:
        broker = url_with_tls(broker, broker_tls)
        BrokerSettings.from_url(broker)  # mqtt:// with TLS files is bad input, named now
    return SiteConfig.model_validate(
        {
            "id": site,
            "fleet": FleetConfig.model_validate(
                {
                    "kind": fleet,
                    "speed": speed,
                    "seed": seed,
                    "scenario": load_scenario(scenario) if scenario else Scenario(),
                    "broker": broker,
                    "fleet_file": str(fleet_file.resolve()) if fleet_file else None,
                    "epoch": epoch,
                    "duplicate_rate": duplicate_rate,
                    "late_rate": late_rate,
                }
            ),
            "bim": BimConfig(
                model=str(bim_model.resolve()),
                links=str(bim_links.resolve()) if bim_links else None,
            )
            if bim_model
            else None,
        }
    )


class Server(uvicorn.Server):
    """uvicorn's server, telling ``on_ready`` once it listens."""

    def __init__(self, config: uvicorn.Config, on_ready: Callable[[], None] | None = None):
        super().__init__(config)
        self.on_ready = on_ready

    async def startup(self, sockets: list[socket.socket] | None = None) -> None:
        await super().startup(sockets)
        # What the start made (app, schemas, projects, plans) stays out of later full
        # collections: one over it took 30-60 ms in the middle of a burst (bench mqtt).
        gc.collect()
        gc.freeze()
        if self.started and self.on_ready is not None:
            self.on_ready()


def run_server(
    runtime: Runtime,
    host: str = "127.0.0.1",
    port: int = 8000,
    *,
    settings: ApiSettings | None = None,
    on_ready: Callable[[], None] | None = None,
    log_level: str = "info",
) -> None:
    """Serve until Ctrl-C or SIGTERM; the sites stop and the store closes on the way out."""
    # Replans build solver models in a worker thread, in Python; with the default 5 ms GIL
    # switch interval every I/O wake-up of the event loop waits up to 5 ms behind them
    # (measured: API p95 during replans 109 ms at 5 ms, 48 ms at 1 ms).
    sys.setswitchinterval(SWITCH_INTERVAL_S)
    logging.basicConfig(level=log_level.upper(), format="%(levelname)s %(name)s: %(message)s")
    config = uvicorn.Config(
        create_app(runtime, settings),
        host=host,
        port=port,
        log_level=log_level,
        timeout_graceful_shutdown=3,
        access_log=False,
        server_header=False,
    )
    with contextlib.suppress(KeyboardInterrupt):  # uvicorn re-raises Ctrl-C after shutdown
        Server(config, on_ready).run()
