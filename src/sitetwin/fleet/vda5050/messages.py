"""VDA 5050 message bodies we build, and a typed reading of the ``state`` messages we receive.

Every message starts with the same header (``headerId`` per topic and sender, ``timestamp``,
``version``, ``manufacturer``, ``serialNumber``); ``Headers`` numbers them.
"""

from __future__ import annotations

import json
import uuid
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any, TypeVar

from sitetwin.fleet.vda5050.clock import parse_stamp, utc_stamp
from sitetwin.fleet.vda5050.topics import Topic, VehicleId

__all__ = [
    "ActionView",
    "ErrorView",
    "Headers",
    "StateView",
    "connection_body",
    "encode",
    "instant_action",
    "instant_actions_body",
    "parse_state",
]

ENDED = frozenset({"FINISHED", "FAILED"})
BUSY = frozenset({"INITIALIZING", "RUNNING", "PAUSED"})


class Headers:
    """Header ids per (vehicle, topic), incremented with each message sent."""

    def __init__(self) -> None:
        self._next: dict[tuple[VehicleId, Topic], int] = {}

    def wrap(
        self, vehicle: VehicleId, topic: Topic, version: str, body: dict[str, Any]
    ) -> dict[str, Any]:
        key = (vehicle, topic)
        n = self._next.get(key, 0)
        self._next[key] = (n + 1) % 2**32
        return {
            "headerId": n,
            "timestamp": utc_stamp(),
            "version": version,
            "manufacturer": vehicle.manufacturer,
            "serialNumber": vehicle.serial_number,
            **body,
        }


_ENCODER = json.JSONEncoder(separators=(",", ":"), check_circular=False)
"""Compact; our messages are trees, so no check for cycles (a quarter of the time)."""


def encode(message: dict[str, Any]) -> bytes:
    return _ENCODER.encode(message).encode()


def instant_action(
    action_type: str, parameters: dict[str, Any] | None = None, *, blocking: str = "HARD"
) -> dict[str, Any]:
    """An instant action with a fresh id (``ia-…``, so our own are recognisable)."""
    action: dict[str, Any] = {
        "actionType": action_type,
        "actionId": f"ia-{uuid.uuid4().hex[:16]}",
        "blockingType": blocking,
    }
    if parameters:
        action["actionParameters"] = [{"key": k, "value": v} for k, v in parameters.items()]
    return action


def instant_actions_body(
    actions: Iterable[dict[str, Any]], *, legacy: bool = False
) -> dict[str, Any]:
    """``{"actions": […]}`` (2.x); ``legacy`` repeats them under ``instantActions`` (1.1)."""
    listed = list(actions)
    body: dict[str, Any] = {"actions": listed}
    if legacy:
        body["instantActions"] = listed
    return body


def connection_body(state: str) -> dict[str, Any]:
    return {"connectionState": state}


# -- reading state messages --------------------------------------------------------------------


@dataclass(frozen=True)
class ActionView:
    id: str
    type: str
    status: str
    result: str = ""


@dataclass(frozen=True)
class ErrorView:
    type: str
    level: str
    description: str
    references: tuple[tuple[str, str], ...]

    def ref(self, key: str) -> str | None:
        return next((v for k, v in self.references if k == key), None)


@dataclass(frozen=True)
class StateView:
    """The parts of a (schema-valid) state message the adapter acts on."""

    header_id: int
    at_unix: float
    order_id: str
    order_update_id: int
    last_node_id: str
    last_node_seq: int
    driving: bool
    paused: bool
    battery: float | None
    """0-1."""
    charging: bool
    x: float | None
    y: float | None
    map_id: str | None
    nodes: tuple[tuple[str, int, bool], ...]
    """(nodeId, sequenceId, released) still to be traversed."""
    actions: dict[str, ActionView]
    errors: tuple[ErrorView, ...]
    loads: int

    @property
    def fatal(self) -> tuple[ErrorView, ...]:
        return tuple(e for e in self.errors if e.level == "FATAL")

    @property
    def base_left(self) -> bool:
        """Released nodes still to be traversed."""
        return any(released for _, _, released in self.nodes)

    def busy_with_order(self) -> bool:
        """An order is under way: nodes to traverse or order actions not ended."""
        return bool(self.nodes) or any(
            a.status not in ENDED for a in self.actions.values() if not a.id.startswith("ia-")
        )

    @property
    def working(self) -> bool:
        return self.driving or any(a.status in BUSY for a in self.actions.values())


_V = TypeVar("_V")


def _view(cls: type[_V], fields: dict[str, Any]) -> _V:
    """A frozen view with every field given, its fields put straight into its ``__dict__``:
    the generated ``__init__`` of a frozen dataclass sets each field through
    ``object.__setattr__`` (3.3 against 0.9 µs for a ``StateView``, on every state)."""
    view = object.__new__(cls)
    view.__dict__.update(fields)
    return view


def parse_state(message: dict[str, Any]) -> StateView:
    """A ``StateView`` of a state message that passed schema validation."""
    battery = message.get("batteryState") or {}
    position = message.get("agvPosition") or None
    charge = battery.get("batteryCharge")
    errors = tuple(
        ErrorView(
            type=str(e.get("errorType", "")),
            level=str(e.get("errorLevel", "")),
            description=str(e.get("errorDescription", "")),
            references=tuple(
                (str(r.get("referenceKey")), str(r.get("referenceValue")))
                for r in e.get("errorReferences") or []
            ),
        )
        for e in message.get("errors", [])
    )
    return _view(
        StateView,
        {
            "header_id": int(message["headerId"]),
            "at_unix": parse_stamp(message["timestamp"]),
            "order_id": str(message["orderId"]),
            "order_update_id": int(message["orderUpdateId"]),
            "last_node_id": str(message["lastNodeId"]),
            "last_node_seq": int(message["lastNodeSequenceId"]),
            "driving": bool(message["driving"]),
            "paused": bool(message.get("paused", False)),
            "battery": min(1.0, max(0.0, float(charge) / 100.0)) if charge is not None else None,
            "charging": bool(battery.get("charging", False)),
            "x": float(position["x"]) if position else None,
            "y": float(position["y"]) if position else None,
            "map_id": str(position["mapId"]) if position else None,
            "nodes": tuple(
                (str(n["nodeId"]), int(n["sequenceId"]), bool(n["released"]))
                for n in message.get("nodeStates", [])
            ),
            "actions": {
                str(a["actionId"]): _view(
                    ActionView,
                    {
                        "id": str(a["actionId"]),
                        "type": str(a.get("actionType", "")),
                        "status": str(a["actionStatus"]),
                        "result": str(a.get("resultDescription", "")),
                    },
                )
                for a in message.get("actionStates", [])
            },
            "errors": errors,
            "loads": len(message.get("loads") or []),
        },
    )
