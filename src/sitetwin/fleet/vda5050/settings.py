"""How the VDA 5050 adapter is set up: broker, fleet file, clock, timeouts."""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

from sitetwin.fleet.vda5050.broker import BrokerSettings
from sitetwin.fleet.vda5050.fleetfile import FleetFile

__all__ = ["VdaSettings"]


class VdaSettings(BaseModel):
    """Everything ``make_adapter`` needs."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    broker: BrokerSettings = BrokerSettings()
    fleet: FleetFile = FleetFile()
    speed: Annotated[float, Field(gt=0)] = 1.0
    """Site hours per real hour: 1 on a real site; the emulator must run at the same speed."""
    epoch: float | None = None
    """Unix time of site hour 0. Keep it across restarts so the site clock carries on;
    None starts the clock when the adapter is made."""
    order_namespace: str = ""
    """Prefix of every VDA 5050 orderId we send. Vehicles discard an order whose orderId and
    orderUpdateId they have seen, so a site that starts a new log while its vehicles remember
    the old one's orders (``T1#1``…) needs a new namespace (the site id and a run id)."""
    silence_timeout_s: Annotated[float, Field(gt=0)] = 60.0
    """Real seconds without any message after which a vehicle counts as offline (VDA 5050
    vehicles send state at least every 30 s)."""
    offline_grace_s: Annotated[float, Field(ge=0)] = 5.0
    """Real seconds a vehicle whose connection broke (last will) or that said OFFLINE may
    take to come back before it counts as offline. A broker restart sends every vehicle's will
    and reconnects them within seconds; that must not fail the work under way."""
    hold_s: Annotated[float, Field(ge=0)] = 300.0
    """Real seconds a vehicle keeps an unstarted order of a withdrawn task, so that new work
    for it (a replan) continues that order as its next update instead of a cancel and a new
    order; then it is cancelled. 0 cancels at once."""
    resend_after_s: Annotated[float, Field(gt=0)] = 5.0
    """Real seconds after which an order the vehicle has not confirmed is sent again."""
    robot_report_interval_s: Annotated[float, Field(ge=0)] = 1.0
    """Least real time between two robot reports that only move the position or battery."""
    connect_timeout_s: Annotated[float, Field(gt=0)] = 10.0
