"""Give each scheduled task specific robots: a sweep over start times.

With at most ``capacity`` tasks of a type running at any time (the cumulative constraint),
taking free robots in start order always succeeds; frozen tasks keep their robots and come
first because they started before anything else may.

When replanning, the sweep also keeps the old plan's robots where it can, and
``changes_lower_bound`` says how few robot changes a task's mode allows at all: when the
sweep reaches that number on every task, no robot-level model could do better.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

from sitetwin.errors import SolverError
from sitetwin.solver.instance import Instance, Mode

__all__ = ["Scheduled", "assign_robots", "changes_lower_bound", "robot_changes"]

NEVER = 1 << 62


@dataclass(frozen=True)
class Scheduled:
    id: str
    start: int
    end: int
    mode: Mode


def assign_robots(inst: Instance, scheduled: list[Scheduled]) -> dict[str, tuple[str, ...]]:
    """Robot ids per task; the old plan's robots are preferred where they are free.

    Among robots the task did not have, it takes those whose next old task starts last,
    so a robot stays free for the task that had it whenever that costs nothing.
    """
    free_at: dict[str, int] = {}
    teams: dict[str, tuple[str, ...]] = {}
    for f in inst.frozen.values():
        teams[f.id] = f.robots
        for r in f.robots:
            free_at[r] = max(free_at.get(r, 0), f.end)
    order = sorted(scheduled, key=lambda s: (s.start, s.end, s.id))
    wanted = _wanted_at(inst, order)
    for k, s in enumerate(order):
        old = inst.previous[s.id].robots if s.id in inst.previous else ()
        team: list[str] = []
        for rtype, n in s.mode.team:
            idle = [r for r in inst.robots_of[rtype] if free_at.get(r, 0) <= s.start]
            idle.sort(key=lambda r: (r not in old, -_next(wanted.get(r, []), k), r))
            if len(idle) < n:
                raise SolverError(f"internal: no free {rtype} robot for {s.id} at {s.start}")
            team += idle[:n]
        for r in team:
            free_at[r] = s.end
        teams[s.id] = tuple(team)
    return teams


def _wanted_at(inst: Instance, order: list[Scheduled]) -> dict[str, list[tuple[int, int]]]:
    """Per robot, (position in the sweep, start) of the tasks that had it, in sweep order."""
    wanted: dict[str, list[tuple[int, int]]] = {}
    for k, s in enumerate(order):
        if s.id in inst.previous:
            for r in inst.previous[s.id].robots:
                wanted.setdefault(r, []).append((k, s.start))
    return wanted


def _next(wants: list[tuple[int, int]], k: int) -> int:
    """Start of the first task after sweep position ``k`` that had this robot."""
    return next((start for pos, start in wants if pos > k), NEVER)


def changes_lower_bound(inst: Instance, tid: str, mode: Mode) -> int:
    """Fewest robot changes (old robots dropped + new ones added) ``mode`` allows for ``tid``.

    A team of ``n`` robots keeps at most ``min(n_t, old robots of type t still up)`` of each
    type t; with ``o`` old robots that is ``n + o - 2 kept`` of the paper's
    ``sum_r |x_ir - x0_ir|``.
    """
    if tid not in inst.previous:
        return 0
    known = inst.project.robot_by_id
    old = inst.previous[tid].robots
    still = Counter(known[r].type for r in old if r in known and r in inst.up)
    kept = sum(min(n, still[t]) for t, n in mode.team)
    return mode.size + len(set(old)) - 2 * kept


def robot_changes(inst: Instance, teams: dict[str, tuple[str, ...]]) -> int:
    """The paper's ``sum_i sum_r |x_ir - x0_ir|`` of these teams against the old plan."""
    return sum(
        len(set(teams[tid]) ^ set(old.robots)) for tid, old in inst.previous.items() if tid in teams
    )
