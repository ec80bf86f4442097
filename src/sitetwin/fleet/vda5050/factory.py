"""``make_adapter``: the one call a service needs to drive a VDA 5050 fleet.

For ``sitetwin serve --fleet vda5050 --broker …``::

    settings = VdaSettings(
        broker=BrokerSettings.from_url(url, username=…, password=…, tls=TlsSettings(…)),
        fleet=load_fleet_file(path), speed=1.0, epoch=site_start_unix,
        order_namespace=f"{site_id}:",
    )
    adapter = make_adapter(settings, project=project, materials=[m.id for m in …],
                           running=[order of every task the log says is running])
    await adapter.connect()   # optional: fail fast on a bad broker or credentials

``materials`` are the lots on site at the start (reported delivered to storage once; a
resumed site passes none); ``running`` are orders already under way before a restart, which
the adapter follows without sending them again.
"""

from __future__ import annotations

from collections.abc import Iterable

from sitetwin.domain.models import Project
from sitetwin.fleet.adapter import RobotAdapter, TaskOrder
from sitetwin.fleet.vda5050.adapter import VdaAdapter
from sitetwin.fleet.vda5050.settings import VdaSettings

__all__ = ["make_adapter"]


def make_adapter(
    settings: VdaSettings,
    *,
    project: Project | None = None,
    materials: Iterable[str] = (),
    running: Iterable[TaskOrder] = (),
) -> VdaAdapter:
    """A ``RobotAdapter`` for the VDA 5050 fleet ``settings`` describes (connects lazily)."""
    adapter = VdaAdapter(settings, project=project, materials=materials, running=running)
    _: RobotAdapter = adapter  # it is one (checked by mypy)
    return adapter
