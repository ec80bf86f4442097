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
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from sitetwin.fleet.vda5050.actions import Stop
from sitetwin.fleet.vda5050.fleetfile import FleetFile

__all__ = ["STAGING_SEQUENCE", "Route", "StartNode", "build_route", "order_body", "staging_id"]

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
class Route:
    """One member's order for one task (both updates)."""

    order_id: str
    nodes: tuple[dict[str, Any], ...]
    """All nodes; ``released`` as in update 0 (start and staging released, work not)."""
    edges: tuple[dict[str, Any], ...]
    staging: str
    work_actions: tuple[str, ...]
    """The action ids of the task's actions, in order."""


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


def build_route(order_id: str, start: StartNode, stops: Sequence[Stop], fleet: FleetFile) -> Route:
    """The order for one vehicle: from ``start`` to the staging node, then the ``stops``."""
    if not stops:
        raise ValueError("a task needs at least one stop")
    map_id = fleet.map_id
    first = start.map_id or map_id
    start_pos = (
        _position(start.x, start.y, first) if start.x is not None and start.y is not None else None
    )
    wait = staging_id(stops[0].place)
    wx, wy = fleet.position(stops[0].place)
    nodes = [
        _node(start.node_id, 0, True, start_pos, []),
        _node(wait, STAGING_SEQUENCE, True, _position(wx, wy, map_id), []),
    ]
    edges = [_edge(start.node_id, wait, 1, True)]
    seq = STAGING_SEQUENCE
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
    )


def order_body(route: Route, update: int) -> dict[str, Any]:
    """The order message without its header: update 0 gathers, update 1 releases the work."""
    if update == 0:
        nodes, edges = list(route.nodes), list(route.edges)
    elif update == 1:
        nodes = [{**n, "released": True} for n in route.nodes[1:]]
        edges = [{**e, "released": True} for e in route.edges[1:]]
    else:
        raise ValueError(f"no order update {update}")
    return {"orderId": route.order_id, "orderUpdateId": update, "nodes": nodes, "edges": edges}
