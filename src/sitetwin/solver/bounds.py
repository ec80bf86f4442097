"""Lower bounds on the sum of task ends, added to the model as redundant linear constraints.

CP-SAT's linear relaxation of a NoOverlap / Cumulative says almost nothing about the sum of
end times, which is what makes the full objective slow to prove. Each *machine group* below
is a set of tasks that all need a robot from one set of types (or that pairwise conflict);
relaxed to a single or parallel machine problem, its sum of ends has a bound that we compute
exactly ourselves:

* one machine (a pool of one robot, or a conflict clique): a subset dynamic programme over
  the precedence ideals of the group, charging every prefix its least possible makespan
  (release dates and precedences respected) — exact for ``1|prec|sum C`` and a valid bound
  with release dates;
* ``c`` machines: shortest-processing-time list scheduling from the group's earliest head,
  optimal for ``P||sum C`` and so a bound for the real problem.
"""

from __future__ import annotations

import heapq
from collections.abc import Iterable
from dataclasses import dataclass

from sitetwin.solver.instance import Instance

__all__ = ["EndSumBound", "conflict_cliques", "end_sum_bounds", "heads"]

MAX_DP_TASKS = 16
MAX_DP_STATES = 4096
"""Precedence ideals per DP layer before falling back to the SPT bound (keeps it ~ms)."""


@dataclass(frozen=True)
class EndSumBound:
    """``sum(end[t] for t in tasks) >= value``."""

    tasks: tuple[str, ...]
    value: int


def heads(inst: Instance) -> dict[str, int]:
    """Earliest start of every free task: releases pushed along precedences (fastest modes)."""
    head: dict[str, int] = {}

    def visit(tid: str) -> int:
        if tid in head:
            return head[tid]
        if tid in inst.frozen:
            return inst.frozen[tid].start
        t = inst.tasks[tid]
        start = t.release
        for p in t.after:
            if p in inst.frozen:
                start = max(start, inst.frozen[p].end)
            else:
                start = max(start, visit(p) + _shortest(inst, p))
        head[tid] = start
        return start

    for tid in inst.tasks:
        visit(tid)
    return head


def _shortest(inst: Instance, tid: str) -> int:
    return min(m.duration for m in inst.tasks[tid].modes)


def _groups(inst: Instance) -> list[tuple[frozenset[str], int]]:
    """Machine groups: (tasks, number of machines)."""
    type_sets = {
        frozenset(t for m in task.modes for t, _ in m.team) for task in inst.tasks.values()
    }
    type_sets |= {frozenset([t]) for t in inst.capacity}
    # Pools shared between alternatives (R2 serves both heavy and precise work) form one group.
    type_sets |= {a | b for a in type_sets for b in type_sets if a & b}
    groups: dict[frozenset[str], int] = {}
    for types in type_sets:
        members = frozenset(
            tid
            for tid, task in inst.tasks.items()
            if all(any(t in types for t, _ in m.team) for m in task.modes)
        )
        machines = sum(inst.capacity[t] for t in types)
        if len(members) > 1 and machines > 0:
            groups[members] = min(groups.get(members, machines), machines)
    for clique in conflict_cliques(inst.conflicts):
        if len(clique) > 2:
            groups[frozenset(clique)] = 1
    return list(groups.items())


def conflict_cliques(pairs: list[tuple[str, str]]) -> list[list[str]]:
    """Cover the conflict edges with cliques (greedy), so each becomes one NoOverlap."""
    adj: dict[str, set[str]] = {}
    for a, b in pairs:
        adj.setdefault(a, set()).add(b)
        adj.setdefault(b, set()).add(a)
    uncovered = {frozenset(p) for p in pairs}
    cliques: list[list[str]] = []
    while uncovered:
        a, b = sorted(min(uncovered, key=sorted))
        clique = [a, b]
        for c in sorted(adj[a] & adj[b], key=lambda n: -len(adj[n])):
            if all(c in adj[x] for x in clique):
                clique.append(c)
        cliques.append(clique)
        uncovered -= {frozenset((x, y)) for x in clique for y in clique if x != y}
    return cliques


def end_sum_bounds(inst: Instance) -> list[EndSumBound]:
    """Bounds that beat the trivial one (each task ends no earlier than its head + duration)."""
    if inst.frozen:
        return []  # started work blocks machines in ways these relaxations ignore
    head = heads(inst)
    out: list[EndSumBound] = []
    for members, machines in _groups(inst):
        ids = sorted(members)
        trivial = sum(head[t] + _shortest(inst, t) for t in ids)
        value = _parallel_machines(
            [_shortest(inst, t) for t in ids], min(head[t] for t in ids), machines
        )
        if len(ids) <= MAX_DP_TASKS and (dp := _prefix_dp(inst, ids, head, machines)):
            value = max(value, dp)
        if value > trivial:
            out.append(EndSumBound(tuple(ids), value))
    return out


def _parallel_machines(durations: Iterable[int], start: int, machines: int) -> int:
    """Sum of ends of SPT list scheduling on identical machines, all free from ``start``."""
    free = [start] * machines
    total = 0
    for p in sorted(durations):
        t = heapq.heappop(free) + p
        total += t
        heapq.heappush(free, t)
    return total


def _prefix_dp(inst: Instance, ids: list[str], head: dict[str, int], machines: int) -> int | None:
    """Least sum of prefix makespan bounds over all precedence-feasible completion orders.

    In any schedule the first k tasks to finish form a precedence ideal, and the k-th end is
    at least that ideal's least makespan on the group's machines (exact for one machine,
    an energy bound for several). A subset DP over ideals takes the best order. None when
    the group has too many ideals to enumerate quickly.
    """
    index = {t: k for k, t in enumerate(ids)}
    n = len(ids)
    dur = [_shortest(inst, t) for t in ids]
    rel = [head[t] for t in ids]
    preds = [0] * n
    for t in ids:
        for p in _ancestors(inst, t):
            if p in index:
                preds[index[t]] |= 1 << index[p]

    by_head = sorted(range(n), key=lambda k: rel[k])

    def makespan(mask: int) -> int:
        """A lower bound on the makespan of ``mask``; exact (earliest head first) on one
        machine, else max over release thresholds t of t + (work released from t) / machines."""
        members = [k for k in by_head if mask >> k & 1]
        if machines == 1:
            time = 0
            for k in members:
                time = max(time, rel[k]) + dur[k]
            return time
        best = max(rel[k] + dur[k] for k in members)
        work = 0
        for k in reversed(members):
            work += dur[k]
            best = max(best, rel[k] - (-work // machines))
        return best

    best: dict[int, int] = {0: 0}
    for _ in range(n):
        nxt: dict[int, int] = {}
        for mask, cost in best.items():
            for k in range(n):
                if not mask >> k & 1 and preds[k] & mask == preds[k]:
                    m2 = mask | 1 << k
                    if m2 not in nxt or cost < nxt[m2]:
                        nxt[m2] = cost
        if len(nxt) > MAX_DP_STATES:
            return None
        best = {mask: cost + makespan(mask) for mask, cost in nxt.items()}
    return best[(1 << n) - 1]


def _ancestors(inst: Instance, tid: str) -> set[str]:
    seen: set[str] = set()
    stack = list(inst.tasks[tid].after)
    while stack:
        p = stack.pop()
        if p not in seen and p in inst.tasks:
            seen.add(p)
            stack.extend(inst.tasks[p].after)
    return seen
