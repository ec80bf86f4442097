"""A robot's part of a task as a VDA 5050 order, in two updates: gather, then release.

Team start (why two updates): every member gets its own order whose *base* (released nodes)
ends at a **staging node** at the first work place, and whose *horizon* (unreleased nodes)
holds the work itself — the work places with their actions::

    update 0:  start ──► wait:T7  ┄┄►  T7 [sitetwinTask]        (┄┄ = horizon, not released)
    update 1:            wait:T7  ──►  T7 [sitetwinTask]        (all released)

A vehicle drives its base and stops at the staging node: it may not enter the horizon, so no
work action starts (they are not even in its ``actionStates`` yet). When *every* member reports
``lastNodeId`` = the staging node with nothing of its base left, the adapter sends update 1 to
all members at once; it stitches at the staging node (same ``nodeId`` and ``sequenceId``), and
as the staging node sits at the work place the work actions go INITIALIZING/RUNNING together.

The first node is where the vehicle last reported itself (``lastNodeId`` and ``agvPosition``),
as VDA 5050 requires of a new order. Sequence ids: nodes even from 0, edges odd between them.

Replans: a vehicle that holds an order it has not started (gathered, work not released) and is
given new work — the same task again, another team, another task — gets it as the next *update
of the order it holds* (``Held``): the same orderId, orderUpdateId + 1, nodes from the held
order's last released node (its staging node), then the new staging node (the same one when
the place is the same) and the new work as the horizon, which replaces the old horizon::

    held:      start ──► wait:T7  ┄┄►  T7                      (update 0)
    update 1:            wait:T7  ──►  wait:T9  ┄┄►  T9        (gather for T9)
    update 2:                          wait:T9  ──►  T9        (release)

No ``cancelOrder``, no stop: the vehicle drives on. Work taken from a vehicle for good is still
cancelled (the adapter holds an order only for a while).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from sitetwin.fleet.vda5050.actions import Stop
from sitetwin.fleet.vda5050.fleetfile import FleetFile

__all__ = [
    "STAGING_SEQUENCE",
    "Held",
    "Route",
    "StartNode",
    "build_route",
    "order_body",
    "staging_id",
]

STAGING_SEQUENCE = 2
"""The staging node's sequenceId: the second node of every order we send."""


def staging_id(place: str) -> str:
    return f"wait:{place}"


@dataclass(frozen=True)
class StartNode:
    """Where the vehicle is: its last node and (if it reports one) its position."""

    node_id: str
    x: float | None = None
    y: float | None = None
    map_id: str | None = None


@dataclass(frozen=True)
class Held:
    """An order a vehicle holds unstarted: where its released base ends, its last update."""

    order_id: str
    update: int
    node: dict[str, Any]
    """The last released node (as sent: id, sequenceId, position)."""


@dataclass(frozen=True)
class Route:
    """One member's order for one task (both updates)."""

    order_id: str
    nodes: tuple[dict[str, Any], ...]
    """All nodes; ``released`` as in update 0 (start and staging released, work not)."""
    edges: tuple[dict[str, Any], ...]
    staging: str
    work_actions: tuple[str, ...]
    """The action ids of the task's actions, in order."""
    first_update: int = 0
    """The gather update's orderUpdateId (above 0 when the route continues a held order)."""
    staging_seq: int = STAGING_SEQUENCE

    @property
    def release_update(self) -> int:
        return self.first_update + 1

    def held(self) -> Held:
        """What a vehicle that confirmed the gather update holds, to continue from."""
        node = next(n for n in self.nodes if n["sequenceId"] == self.staging_seq)
        return Held(self.order_id, self.first_update, {**node, "actions": []})


def _position(x: float, y: float, map_id: str) -> dict[str, Any]:
    return {"x": round(x, 3), "y": round(y, 3), "mapId": map_id, "allowedDeviationXY": 0.5}


def _node(
    node_id: str, seq: int, released: bool, position: dict[str, Any] | None, actions: Sequence[Any]
) -> dict[str, Any]:
    node: dict[str, Any] = {
        "nodeId": node_id,
        "sequenceId": seq,
        "released": released,
        "actions": list(actions),
    }
    if position is not None:
        node["nodePosition"] = position
    return node


def _edge(start: str, end: str, seq: int, released: bool) -> dict[str, Any]:
    return {
        "edgeId": f"{start}->{end}",
        "sequenceId": seq,
        "released": released,
        "startNodeId": start,
        "endNodeId": end,
        "actions": [],
    }


def build_route(
    order_id: str,
    start: StartNode,
    stops: Sequence[Stop],
    fleet: FleetFile,
    *,
    held: Held | None = None,
) -> Route:
    """The order for one vehicle: from ``start`` to the staging node, then the ``stops``; or,
    given ``held``, the update of that order that goes on from its staging node instead."""
    if not stops:
        raise ValueError("a task needs at least one stop")
    map_id = fleet.map_id
    wait = staging_id(stops[0].place)
    wx, wy = fleet.position(stops[0].place)
    nodes: list[dict[str, Any]]
    edges: list[dict[str, Any]]
    if held is not None:
        first = {**held.node, "released": True, "actions": []}
        nodes, edges, seq = [first], [], int(first["sequenceId"])
        if first["nodeId"] != wait:
            edges.append(_edge(first["nodeId"], wait, seq + 1, True))
            seq += 2
            nodes.append(_node(wait, seq, True, _position(wx, wy, map_id), []))
        order_id, first_update = held.order_id, held.update + 1
    else:
        on = start.map_id or map_id
        start_pos = (
            _position(start.x, start.y, on) if start.x is not None and start.y is not None else None
        )
        nodes = [
            _node(start.node_id, 0, True, start_pos, []),
            _node(wait, STAGING_SEQUENCE, True, _position(wx, wy, map_id), []),
        ]
        edges = [_edge(start.node_id, wait, 1, True)]
        seq, first_update = STAGING_SEQUENCE, 0
    staging_seq = seq
    previous = wait
    for stop in stops:
        x, y = fleet.position(stop.place)
        edges.append(_edge(previous, stop.place, seq + 1, False))
        seq += 2
        nodes.append(_node(stop.place, seq, False, _position(x, y, map_id), stop.actions))
        previous = stop.place
    return Route(
        order_id=order_id,
        nodes=tuple(nodes),
        edges=tuple(edges),
        staging=wait,
        work_actions=tuple(a["actionId"] for s in stops for a in s.actions),
        first_update=first_update,
        staging_seq=staging_seq,
    )


def order_body(route: Route, update: int) -> dict[str, Any]:
    """The order message without its header: the gather update (``route.first_update``), or
    the release (``route.release_update``): from the staging node on, everything released."""
    if update == route.first_update:
        nodes, edges = list(route.nodes), list(route.edges)
    elif update == route.release_update:
        at = route.staging_seq
        nodes = [{**n, "released": True} for n in route.nodes if n["sequenceId"] >= at]
        edges = [{**e, "released": True} for e in route.edges if e["sequenceId"] > at]
    else:
        raise ValueError(f"no order update {update}")
    return {"orderId": route.order_id, "orderUpdateId": update, "nodes": nodes, "edges": edges}
