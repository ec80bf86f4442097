"""Serial list schedules for robot-by-robot (``one_per_robot``, MSPSP-like) instances.

There the model picks each task's robots itself, one capability unit per robot, and the
pool list schedule of ``warmstart`` does not apply. Here a task is placed at the earliest
time at which the robots free throughout its duration can cover its needs, one unit each:
a bipartite matching of needed units to free robots. Robots with fewer skills are tried
first, so that versatile robots stay free for the tasks only they can serve. The result
is a complete hint (times, robots, units) for a makespan-only solve.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from dataclasses import dataclass

from sitetwin.solver.instance import Instance
from sitetwin.solver.priorities import best_of, conflict_partners, serial_order, within_deadlines

__all__ = ["UnitPlacement", "best_unit_schedule", "unit_list_schedule"]


@dataclass(frozen=True)
class UnitPlacement:
    """A task's times and, per robot of its team, the capability unit it covers."""

    id: str
    start: int
    end: int
    units: tuple[tuple[str, str], ...]
    """(robot, capability) pairs."""


def _match(units: list[str], robots: list[str], skills: dict[str, frozenset[str]]) -> list[int]:
    """Kuhn's augmenting paths: ``owner[k]`` = index in ``units`` of robot k's unit, or -1."""
    owner = [-1] * len(robots)

    def augment(u: int, seen: list[bool]) -> bool:
        for k, r in enumerate(robots):
            if not seen[k] and units[u] in skills[r]:
                seen[k] = True
                if owner[k] < 0 or augment(owner[k], seen):
                    owner[k] = u
                    return True
        return False

    for u in range(len(units)):
        if not augment(u, [False] * len(robots)):
            return []
    return owner


class _Robots:
    """Busy intervals per robot, and each robot's skills."""

    def __init__(self, inst: Instance) -> None:
        caps = {t: rt.capabilities for t, rt in inst.project.robot_types.items()}
        self.skills = {
            r: frozenset(c for c, n in caps[t].items() if n > 0)
            for t, robots in inst.robots_of.items()
            for r in robots
        }
        # Fewest skills first: the matching then leaves versatile robots unused.
        self.order = sorted(self.skills, key=lambda r: (len(self.skills[r]), r))
        self.busy: dict[str, list[tuple[int, int]]] = {r: [] for r in self.skills}

    def free(self, start: int, end: int) -> list[str]:
        return [r for r in self.order if all(e <= start or end <= s for s, e in self.busy[r])]

    def next_end(self, t: int) -> int | None:
        ends = [e for spans in self.busy.values() for _, e in spans if e > t]
        return min(ends, default=None)


def unit_list_schedule(inst: Instance, rank: Callable[[str], Hashable]) -> list[UnitPlacement]:
    """Serial list scheduling in ``rank`` order (see the module docstring); [] when some
    task's needs exceed the robots that are up (no plan at all)."""
    robots = _Robots(inst)
    partners = conflict_partners(inst)
    ends: dict[str, int] = {}
    spans: dict[str, tuple[int, int]] = {}
    out: list[UnitPlacement] = []
    for tid in serial_order(inst, rank):
        task = inst.tasks[tid]
        duration = min(m.duration for m in task.modes)
        units = [c for c, n in sorted(inst.project.tasks[tid].requires.items()) for _ in range(n)]
        t = max([task.release, *(ends[p] for p in task.after if p in ends)])
        while True:
            clash = [e for s, e in (spans[p] for p in partners[tid] if p in spans)
                     if s < t + duration and t < e]  # fmt: skip
            if clash:
                t = max(clash)
                continue
            free = robots.free(t, t + duration)
            owner = _match(units, free, robots.skills)
            if owner or not units:
                break
            nxt = robots.next_end(t)
            if nxt is None:
                return []
            t = nxt
        team = tuple((r, units[u]) for r, u in zip(free, owner, strict=True) if u >= 0)
        for r, _ in team:
            robots.busy[r].append((t, t + duration))
        out.append(UnitPlacement(tid, t, t + duration, team))
        ends[tid] = t + duration
        spans[tid] = (t, t + duration)
    return out


def best_unit_schedule(inst: Instance) -> list[UnitPlacement] | None:
    """The shortest robot-by-robot list schedule over the priority rules, improved
    forward-backward; None with started work or when a deadline is missed."""
    if inst.frozen or not inst.tasks:
        return None
    return within_deadlines(inst, best_of(inst, unit_list_schedule))
