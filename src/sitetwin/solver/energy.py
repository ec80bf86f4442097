"""Precedence-energy bounds on the makespan and on task starts (redundant linear constraints).

Every descendant of a task starts after the task ends, so on each pool it must fit the
least energy (robot-units x time) it needs there after that end: ``makespan >= end[t] +
ceil(E_r(desc(t)) / cap_r)``. Likewise every ancestor ends before a task starts, so
``start[t] >= head(anc(t)) + ceil(E_r(anc(t)) / cap_r)``. CP-SAT's cumulative propagators
reason about energy in time windows but not along the precedence graph, and its linear
relaxation knows nothing of it either; on RCPSP instances with scarce resources these
constraints lift the makespan bound as soon as a branch pushes a task late.

Only bounds that beat what precedences already give (longest path, shortest modes) are
kept. Multi-mode tasks count their least energy over modes (zero when a mode avoids the
pool), so the bounds hold for every mode choice.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass

from sitetwin.solver.bounds import heads
from sitetwin.solver.instance import Instance, topological_order
from sitetwin.solver.skills import skill_pools

__all__ = ["EnergyBounds", "energy_bounds"]


@dataclass(frozen=True)
class EnergyBounds:
    """``makespan >= end[t] + tail`` per ``tails[t]``, ``start[t] >= value`` per ``starts``,
    and ``makespan >= makespan_lb``."""

    tails: tuple[tuple[str, int], ...] = ()
    starts: tuple[tuple[str, int], ...] = ()
    makespan_lb: int = 0


def _closure(direct: dict[str, list[str]], order: list[str]) -> dict[str, frozenset[str]]:
    """Everything reachable through ``direct``, visiting ``order`` (neighbours come first)."""
    out: dict[str, frozenset[str]] = {}
    for t in order:
        out[t] = frozenset(direct[t]).union(*(out[n] for n in direct[t]))
    return out


def _pools(inst: Instance) -> list[tuple[int, dict[str, int]]]:
    """(capacity, least energy per task) of every pool.

    Pooled models: each robot type. Robot-by-robot models (``one_per_robot``, MSPSP-like),
    where each robot covers one capability unit: the Hall-type capability sets of
    ``solver.skills`` (each capability, all robots, and the tightest sets in between).
    """

    def duration(t: str) -> int:
        return min(m.duration for m in inst.tasks[t].modes)

    if not inst.assignment:
        return [
            (cap, {t: min(m.duration * m.uses(r) for m in d.modes) for t, d in inst.tasks.items()})
            for r, cap in inst.capacity.items()
            if cap > 0
        ]
    return [
        (p.holders, {t: duration(t) * q for t, q in p.demand.items()}) for p in skill_pools(inst)
    ]


def energy_bounds(inst: Instance) -> EnergyBounds:
    """The bounds for an instance without started work (empty otherwise)."""
    if inst.frozen or not inst.tasks:
        return EnergyBounds()
    ids = list(inst.tasks)
    shortest = {t: min(m.duration for m in inst.tasks[t].modes) for t in ids}
    pools = _pools(inst)
    preds = {t: [p for p in inst.tasks[t].after if p in inst.tasks] for t in ids}
    succs: dict[str, list[str]] = defaultdict(list)
    for t in ids:
        for p in preds[t]:
            succs[p].append(t)
    order = topological_order(inst)
    desc = _closure({t: succs[t] for t in ids}, order[::-1])
    anc = _closure(preds, order)
    head = heads(inst)
    tail: dict[str, int] = {}
    for t in reversed(order):
        tail[t] = max((shortest[s] + tail[s] for s in succs[t]), default=0)

    def need(group: frozenset[str]) -> int:
        """Least time the group needs on its busiest pool."""
        return max((-(-sum(e.get(u, 0) for u in group) // cap) for cap, e in pools), default=0)

    tails = []
    starts = []
    for t in ids:
        if desc[t] and (value := need(desc[t])) > tail[t]:
            tails.append((t, value))
        if anc[t]:
            value = min(head[u] for u in anc[t]) + need(anc[t])
            if value > head[t]:
                starts.append((t, value))
    everything = frozenset(ids)
    lb = max(
        min(head.values()) + need(everything),
        max(head[t] + shortest[t] + tail[t] for t in ids),
        max((head[t] + shortest[t] + value for t, value in tails), default=0),
    )
    return EnergyBounds(tuple(tails), tuple(starts), lb)
