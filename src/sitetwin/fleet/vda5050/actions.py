"""A task as VDA 5050 actions for one robot: the places it visits and what it does there.

Rules come from the fleet file (per robot type) and then the built-in ones below; the first rule
that matches the task *and* whose action types the vehicle supports wins. What a vehicle supports
is what its factsheet lists (``protocolFeatures.agvActions``); before a factsheet is known every
rule counts as supported. So a vehicle that only knows ``noop``, ``pick`` and ``drop`` (the
virtual AGV of vda-5050-lib) gets pick/drop for deliveries and ``noop`` for other work, while
our emulator gets ``sitetwinTask`` with the task id as a parameter.

Parameter strings may use placeholders (``fleetfile.PLACEHOLDERS``); a string that is exactly
``{duration_s}`` or ``{duration_h}`` becomes a number, so vehicles that want a numeric
``duration`` (seconds of site time) get one.
"""

from __future__ import annotations

import re
from collections.abc import Collection, Sequence
from dataclasses import dataclass
from typing import Any

from sitetwin.fleet.adapter import TaskOrder
from sitetwin.fleet.sim import STORAGE
from sitetwin.fleet.vda5050.fleetfile import ActionRule, ActionSpec, ParamValue

__all__ = ["BUILTIN_RULES", "WORK_ACTION", "Stop", "base_task", "choose_rule", "task_stops"]

WORK_ACTION = "sitetwinTask"
"""Our custom action type: do the sitetwin task named by the ``task`` parameter."""

_LOAD = {"stationType": "floor", "loadType": "EPAL", "loadId": "{material}"}

BUILTIN_RULES: tuple[ActionRule, ...] = (
    ActionRule(
        when="delivery",
        do=(
            ActionSpec(
                type="pick",
                at="pickup",
                description="pick {material} for {task}",
                parameters={**_LOAD, "task": "{task}", "duration": "{duration_s}"},
            ),
            ActionSpec(
                type="drop",
                at="destination",
                description="drop {material} at {destination}",
                parameters={**_LOAD, "task": "{task}", "duration": "{duration_s}"},
            ),
        ),
    ),
    ActionRule(
        when="any",
        do=(
            ActionSpec(
                type=WORK_ACTION,
                description="{description}",
                parameters={"task": "{task}", "order": "{order}", "duration": "{duration_s}"},
            ),
        ),
    ),
    ActionRule(
        when="any",
        do=(ActionSpec(type="noop", parameters={"task": "{task}", "duration": "{duration_s}"}),),
    ),
)

_COPY = re.compile(r"^(.*)\.\d+$")


def base_task(task: str) -> str:
    """The catalogue task a copy repeats: ``T8`` for ``T8.2``."""
    m = _COPY.match(task)
    return m.group(1) if m else task


@dataclass(frozen=True)
class Stop:
    """A place of the route and the actions (VDA 5050 action objects) done there, in order."""

    place: str
    actions: tuple[dict[str, Any], ...]


def _matches(rule: ActionRule, order: TaskOrder) -> bool:
    delivery = order.material is not None
    match rule.when:
        case "any":
            return True
        case "delivery":
            return delivery
        case "work":
            return not delivery
        case task:
            return task in (order.task, base_task(order.task))


def choose_rule(
    order: TaskOrder, rules: Sequence[ActionRule], supported: Collection[str] | None = None
) -> ActionRule:
    """The first of ``rules`` and then the built-in rules that fits the task and the vehicle."""
    candidates = [r for r in (*rules, *BUILTIN_RULES) if _matches(r, order)]
    for rule in candidates:
        if supported is None or all(a.type in supported for a in rule.do):
            return rule
    return candidates[0]  # nothing fits: the vehicle will say why it rejects the order


def _destination(order: TaskOrder) -> str:
    return order.destination or f"{order.task} drop-off"


def _place(spec: ActionSpec, order: TaskOrder) -> str:
    if spec.at == "pickup":
        return STORAGE
    if spec.at == "destination":
        return _destination(order)
    return order.task


def _render(value: ParamValue, values: dict[str, Any]) -> ParamValue:
    if not isinstance(value, str):
        return value
    if value in ("{duration_s}", "{duration_h}"):
        return float(values[value[1:-1]])
    return value.format(**values)


def task_stops(
    order: TaskOrder,
    robot: str,
    vda_order_id: str,
    rules: Sequence[ActionRule],
    supported: Collection[str] | None = None,
) -> list[Stop]:
    """The places ``robot`` visits for ``order`` and the actions at each (ids are stable)."""
    rule = choose_rule(order, rules, supported)
    given = sum(a.share or 0.0 for a in rule.do)
    unshared = [a for a in rule.do if a.share is None]
    default_share = max(0.0, 1.0 - given) / len(unshared) if unshared else 0.0
    stops: list[Stop] = []
    for i, spec in enumerate(rule.do):
        share = spec.share if spec.share is not None else default_share
        seconds = round(order.duration_hours * 3600.0 * share, 3)
        values: dict[str, Any] = {
            "task": order.task,
            "order": order.order_id,
            "robot": robot,
            "team": ",".join(order.robots),
            "material": order.material or "",
            "destination": _destination(order),
            "description": order.description or order.task,
            "duration_s": seconds,
            "duration_h": round(seconds / 3600.0, 6),
        }
        action: dict[str, Any] = {
            "actionType": spec.type,
            "actionId": f"{vda_order_id}:{i}:{spec.type}",
            "blockingType": spec.blocking,
            "actionParameters": [
                {"key": k, "value": _render(v, values)} for k, v in spec.parameters.items()
            ],
        }
        if spec.description is not None:
            action["actionDescription"] = spec.description.format(**values)
        place = _place(spec, order)
        if stops and stops[-1].place == place:
            stops[-1] = Stop(place, (*stops[-1].actions, action))
        else:
            stops.append(Stop(place, (action,)))
    return stops
