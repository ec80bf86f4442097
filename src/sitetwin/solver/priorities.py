"""Priority rules for serial list schedules, and forward-backward improvement of a schedule.

Both list schedulers (pools in ``warmstart``, robot by robot in ``unitlist``) take a rank
per task. The rules are the classic RCPSP ones; forward-backward improvement (Tormos and
Lova 2001, "justification") then schedules the tasks backwards in order of their latest
end, and forwards again in order of that backward schedule's starts: each round packs the
schedule tighter and never makes it longer than the best kept. The backward pass runs on
the instance with its precedences reversed and without windows; it only yields an order,
and the forward pass that uses the order respects every window.
"""

from __future__ import annotations

import heapq
import random
from collections import defaultdict
from collections.abc import Callable, Hashable, Iterator, Mapping, Sequence
from dataclasses import replace
from typing import Protocol, TypeVar

from sitetwin.solver.instance import Instance, topological_order

__all__ = [
    "best_of",
    "conflict_partners",
    "justified",
    "priority_rules",
    "reversed_instance",
    "serial_order",
    "within_deadlines",
]

RANDOM_PASSES = 8
"""Randomised perturbations of the longest-path rule, after the fixed rules."""
JUSTIFY_ROUNDS = 6
"""At most this many forward-backward rounds per starting schedule."""


class Placed(Protocol):
    @property
    def id(self) -> str: ...
    @property
    def start(self) -> int: ...
    @property
    def end(self) -> int: ...


P = TypeVar("P", bound=Placed)
Scheduler = Callable[[Instance, Callable[[str], Hashable]], Sequence[P]]


def serial_order(inst: Instance, rank: Callable[[str], Hashable]) -> Iterator[str]:
    """The tasks in serial list order: of those whose predecessors the caller has placed
    (yielded before), the one of least ``rank``. A task's successors are released when
    the caller asks for the next one, so it places each task before that."""
    waiting = {tid: sum(1 for p in t.after if p in inst.tasks) for tid, t in inst.tasks.items()}
    succ: dict[str, list[str]] = defaultdict(list)
    for t in inst.tasks.values():
        for p in t.after:
            succ[p].append(t.id)
    ready = [(rank(tid), tid) for tid, n in waiting.items() if n == 0]
    heapq.heapify(ready)
    while ready:
        _, tid = heapq.heappop(ready)
        yield tid
        for s in succ[tid]:
            waiting[s] -= 1
            if waiting[s] == 0:
                heapq.heappush(ready, (rank(s), s))


def conflict_partners(inst: Instance) -> dict[str, set[str]]:
    """Per task, the tasks it may not overlap."""
    partners: dict[str, set[str]] = defaultdict(set)
    for a, b in inst.conflicts:
        partners[a].add(b)
        partners[b].add(a)
    return partners


def within_deadlines(inst: Instance, plan: Sequence[P] | None) -> list[P] | None:
    """``plan`` as a list when it meets every deadline (a hint must be feasible), else None."""
    if plan is None:
        return None
    if any(x.end > d for x in plan if (d := inst.tasks[x.id].deadline) is not None):
        return None
    return list(plan)


def priority_rules(inst: Instance) -> list[Mapping[str, Hashable]]:
    """Longest remaining path, most successors, greatest rank positional weight, most
    remaining work, then randomised perturbations of the path rule (seeded: reproducible)."""
    ids = list(inst.tasks)
    shortest = {t: min(m.duration for m in inst.tasks[t].modes) for t in ids}
    succs: dict[str, list[str]] = defaultdict(list)
    for t in ids:
        for p in inst.tasks[t].after:
            if p in inst.tasks:
                succs[p].append(t)
    tail: dict[str, int] = {}
    desc: dict[str, frozenset[str]] = {}
    for t in reversed(topological_order(inst)):
        tail[t] = shortest[t] + max((tail[s] for s in succs[t]), default=0)
        desc[t] = frozenset(succs[t]).union(*(desc[s] for s in succs[t]))
    if inst.assignment:
        size = {t: sum(inst.project.tasks[t].requires.values()) for t in ids}
    else:
        size = {t: max((m.size for m in inst.tasks[t].modes), default=0) for t in ids}
    work = {t: shortest[t] * size[t] for t in ids}
    rules: list[Mapping[str, Hashable]] = [
        {t: (-tail[t], t) for t in ids},
        {t: (-len(desc[t]), -tail[t], t) for t in ids},
        {t: (-(shortest[t] + sum(shortest[s] for s in succs[t])), -tail[t], t) for t in ids},
        {t: (-(work[t] + sum(work[s] for s in desc[t])), -tail[t], t) for t in ids},
    ]
    rng = random.Random(0)
    for _ in range(RANDOM_PASSES):
        rules.append({t: (-tail[t] * rng.uniform(0.7, 1.3), t) for t in ids})
    return rules


def reversed_instance(inst: Instance) -> Instance:
    """The free tasks with every precedence turned around and no windows."""
    succs: dict[str, list[str]] = defaultdict(list)
    for t in inst.tasks.values():
        for p in t.after:
            if p in inst.tasks:
                succs[p].append(t.id)
    tasks = {
        tid: replace(t, release=0, deadline=None, after=tuple(succs[tid]))
        for tid, t in inst.tasks.items()
    }
    return replace(inst, tasks=tasks, at=0)


def _makespan(plan: Sequence[Placed]) -> int:
    return max((x.end for x in plan), default=0)


def _justified(
    inst: Instance, back: Instance, schedule: Scheduler[P], plan: Sequence[P]
) -> Sequence[P]:
    """Forward-backward rounds from ``plan`` while they shorten it."""
    for _ in range(JUSTIFY_ROUNDS):
        latest_first = {x.id: (-x.end, x.id) for x in plan}
        backward = schedule(back, latest_first.__getitem__)
        if len(backward) != len(plan):
            return plan
        # The backward schedule's end is the forward start mirrored: latest first.
        earliest_first = {x.id: (-x.end, x.id) for x in backward}
        forward = schedule(inst, earliest_first.__getitem__)
        if len(forward) != len(plan) or _makespan(forward) >= _makespan(plan):
            return plan
        plan = forward
    return plan


def justified(inst: Instance, schedule: Scheduler[P], plan: Sequence[P]) -> Sequence[P]:
    """``plan`` improved by forward-backward rounds (never longer)."""
    return _justified(inst, reversed_instance(inst), schedule, plan)


def best_of(inst: Instance, schedule: Scheduler[P]) -> Sequence[P] | None:
    """The shortest schedule over the priority rules, each improved forward-backward;
    None when a schedule cannot place every task."""
    back = reversed_instance(inst)
    best: Sequence[P] | None = None
    for rule in priority_rules(inst):
        plan = schedule(inst, rule.__getitem__)
        if len(plan) != len(inst.tasks):
            return None
        plan = _justified(inst, back, schedule, plan)
        if best is None or _makespan(plan) < _makespan(best):
            best = plan
    return best
