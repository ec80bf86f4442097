"""The robot bus: sitetwin drives VDA 5050 2.x vehicles over MQTT.

``make_adapter(settings)`` gives the twin a ``RobotAdapter`` (``adapter.VdaAdapter``) for the
vehicles a fleet file names; ``sitetwin robot-emulator`` (``emulator``) runs vehicles of our
robot types in a separate process. Modules, one job each:

* ``topics``, ``clock``, ``schema`` (the vendored official JSON schemas), ``messages`` — the
  protocol's names, timestamps, validation and message bodies;
* ``broker`` and ``link`` — where the broker is (TLS, credentials) and one QoS 1 connection;
* ``fleetfile`` and ``actions`` — robot ↔ vehicle, and task → VDA 5050 actions;
* ``orders`` and ``team`` — a task as one order per member, gathered at a staging node and
  released together, and the team followed through its members' states;
* ``adapter``, ``settings``, ``factory`` — the adapter itself and how to make one.
"""

from sitetwin.fleet.vda5050.actions import BUILTIN_RULES, WORK_ACTION
from sitetwin.fleet.vda5050.adapter import AdapterStats, OrderAck, VdaAdapter
from sitetwin.fleet.vda5050.broker import BrokerSettings, TlsSettings
from sitetwin.fleet.vda5050.factory import make_adapter
from sitetwin.fleet.vda5050.fleetfile import (
    ActionRule,
    ActionSpec,
    FleetFile,
    VehicleType,
    load_fleet_file,
)
from sitetwin.fleet.vda5050.link import BrokerError
from sitetwin.fleet.vda5050.schema import MessageError, check_message, message_errors
from sitetwin.fleet.vda5050.settings import VdaSettings
from sitetwin.fleet.vda5050.topics import Topic, VehicleId

__all__ = [
    "BUILTIN_RULES",
    "WORK_ACTION",
    "ActionRule",
    "ActionSpec",
    "AdapterStats",
    "BrokerError",
    "BrokerSettings",
    "FleetFile",
    "MessageError",
    "OrderAck",
    "TlsSettings",
    "Topic",
    "VdaAdapter",
    "VdaSettings",
    "VehicleId",
    "VehicleType",
    "check_message",
    "load_fleet_file",
    "make_adapter",
    "message_errors",
]
