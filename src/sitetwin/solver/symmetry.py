"""Find identical copies of task groups, whose order can be fixed without losing any optimum.

Two weakly connected components of the precedence graph are copies when a bijection maps
tasks to tasks with equal data (modes, windows), preserves precedences and leaves the set of
conflicts unchanged. Swapping such copies maps every schedule to one of equal cost, so one
representative task per copy may be ordered by start time. Any task may represent the copy;
the longest one prunes most.
"""

from __future__ import annotations

from collections import defaultdict

from sitetwin.solver.instance import Instance

__all__ = ["identical_copies"]


def _components(inst: Instance) -> list[list[str]]:
    ids = list(inst.tasks)
    parent = {t: t for t in ids}

    def find(t: str) -> str:
        while parent[t] != t:
            parent[t] = parent[parent[t]]
            t = parent[t]
        return t

    for data in inst.tasks.values():
        for p in data.after:
            if p in parent:
                parent[find(p)] = find(data.id)
    groups: dict[str, list[str]] = defaultdict(list)
    for t in ids:
        groups[find(t)].append(t)
    return list(groups.values())


def _labels(inst: Instance, rounds: int = 3) -> dict[str, str]:
    """Weisfeiler-Lehman colours over precedences (in both directions)."""
    succ: dict[str, list[str]] = defaultdict(list)
    for t in inst.tasks.values():
        for p in t.after:
            succ[p].append(t.id)
    needs = {tid: sorted(inst.project.tasks[tid].requires.items()) for tid in inst.tasks}
    label = {
        tid: repr((t.modes, needs[tid], t.release, t.deadline)) for tid, t in inst.tasks.items()
    }
    for _ in range(rounds):
        label = {
            tid: repr(
                (
                    label[tid],
                    sorted(label[p] for p in t.after if p in label),
                    sorted(label[s] for s in succ[tid]),
                )
            )
            for tid, t in inst.tasks.items()
        }
    return label


def identical_copies(inst: Instance) -> list[list[str]]:
    """Chains of representative task ids, one per identical copy, in id order.

    None in a replan: the old plan gives each copy its own times and robots to deviate from.
    """
    if inst.frozen or inst.previous:
        return []
    label = _labels(inst)
    conflicts = {frozenset(p) for p in inst.conflicts}
    in_conflict = {t for p in inst.conflicts for t in p}
    by_key: dict[tuple[str, ...], list[list[str]]] = defaultdict(list)
    for comp in _components(inst):
        by_key[tuple(sorted(label[t] for t in comp))].append(comp)
    chains: list[list[str]] = []
    for comps in by_key.values():
        if len(comps) < 2:
            continue
        if len({label[t] for t in comps[0]}) != len(comps[0]):
            continue  # not rigid: a bijection is not determined by labels alone
        first = {label[t]: t for t in comps[0]}
        maps = [{first[label[t]]: t for t in comp} for comp in comps]
        if all(_is_symmetry(inst, m, conflicts) for m in maps[1:]):
            rep = min(comps[0], key=lambda t: (*_weight(inst, t, in_conflict), label[t]))
            chains.append([m[rep] for m in maps])
    return chains


def _weight(inst: Instance, tid: str, in_conflict: set[str]) -> tuple[int, bool]:
    """Order copies by their longest task, a conflicting one first: ordering the tasks
    that weigh most on the objective prunes most (conflict family: 2.6x less CPU than
    ordering the copies' first delivery)."""
    return (-min(m.duration for m in inst.tasks[tid].modes), tid not in in_conflict)


def _is_symmetry(inst: Instance, mapping: dict[str, str], conflicts: set[frozenset[str]]) -> bool:
    """Swapping ``mapping``'s domain with its image preserves precedences and conflicts."""
    swap = {**mapping, **{v: k for k, v in mapping.items()}}
    for a, b in mapping.items():
        if {swap.get(p, p) for p in inst.tasks[a].after} != set(inst.tasks[b].after):
            return False
    return all(frozenset(swap.get(t, t) for t in pair) in conflicts for pair in conflicts)
