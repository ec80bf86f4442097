"""Give each scheduled task specific robots: a sweep over start times.

With at most ``capacity`` tasks of a type running at any time (the cumulative constraint),
taking free robots in start order always succeeds; frozen tasks keep their robots and come
first because they started before anything else may.
"""

from __future__ import annotations

from dataclasses import dataclass

from sitetwin.errors import SolverError
from sitetwin.solver.instance import Instance, Mode

__all__ = ["Scheduled", "assign_robots"]


@dataclass(frozen=True)
class Scheduled:
    id: str
    start: int
    end: int
    mode: Mode


def assign_robots(inst: Instance, scheduled: list[Scheduled]) -> dict[str, tuple[str, ...]]:
    """Robot ids per task; the old plan's robots are preferred where they are free."""
    free_at: dict[str, int] = {}
    teams: dict[str, tuple[str, ...]] = {}
    for f in inst.frozen.values():
        teams[f.id] = f.robots
        for r in f.robots:
            free_at[r] = max(free_at.get(r, 0), f.end)
    for s in sorted(scheduled, key=lambda s: (s.start, s.end, s.id)):
        old = inst.previous[s.id].robots if s.id in inst.previous else ()
        team: list[str] = []
        for rtype, n in s.mode.team:
            idle = [r for r in inst.robots_of[rtype] if free_at.get(r, 0) <= s.start]
            idle.sort(key=lambda r: (r not in old, r))
            if len(idle) < n:
                raise SolverError(f"internal: no free {rtype} robot for {s.id} at {s.start}")
            team += idle[:n]
        for r in team:
            free_at[r] = s.end
        teams[s.id] = tuple(team)
    return teams
