"""A last-resort replan when the solver finds no plan in its time limit: greedy list scheduling.

Large sites can leave CP-SAT without a first solution in the few seconds a live replan may
take. Rather than keep a plan that still uses a broken robot, the twin then schedules the
unfrozen tasks greedily: in the old plan's order (precedence first), each on the staffing mode
and free robots that finish it earliest, after T_R, its predecessors and any conflicting task
already placed. Frozen work is kept exactly. The result is far from optimal but feasible
unless deadlines forbid it, and it goes through the same ``plan.check`` as any other plan.
"""

from __future__ import annotations

from sitetwin.domain.models import Assignment, Plan, Project
from sitetwin.solver import SolveOptions
from sitetwin.solver.instance import Mode, build_instance

__all__ = ["greedy_replan"]


def greedy_replan(
    project: Project, options: SolveOptions, previous: Plan, at_hours: float
) -> Plan | None:
    """A feasible plan from ``previous`` at ``at_hours`` (None if no robots can do a task)."""
    inst = build_instance(project, options, previous=previous, at_hours=at_hours)
    if any(not t.modes for t in inst.tasks.values()):
        return None
    free_at = {r: inst.at for robots in inst.robots_of.values() for r in robots}
    placed: dict[str, tuple[int, int, tuple[str, ...]]] = {}
    for f in inst.frozen.values():
        placed[f.id] = (f.start, f.end, f.robots)
        for r in f.robots:
            if r in free_at:
                free_at[r] = max(free_at[r], f.end)
    partners: dict[str, set[str]] = {}
    for a, b in inst.conflicts:
        partners.setdefault(a, set()).add(b)
        partners.setdefault(b, set()).add(a)
    rank = {tid: inst.previous[tid].start if tid in inst.previous else 0 for tid in inst.tasks}
    pending = set(inst.tasks)
    while pending:
        ready = [t for t in pending if all(p in placed for p in inst.tasks[t].after)]
        if not ready:
            return None
        tid = min(ready, key=lambda t: (rank[t], t))
        task = inst.tasks[tid]
        earliest = max([task.release, *(placed[p][1] for p in task.after)])
        old = inst.previous[tid].robots if tid in inst.previous else ()
        best: tuple[int, int, tuple[str, ...]] | None = None
        for mode in task.modes:
            team = _team(mode, inst.robots_of, free_at, old)
            start = max([earliest, *(free_at[r] for r in team)])
            start = _after_conflicts(start, mode.duration, partners.get(tid, set()), placed)
            if best is None or (start + mode.duration, start) < (best[1], best[0]):
                best = (start, start + mode.duration, team)
        assert best is not None
        placed[tid] = best
        for r in best[2]:
            free_at[r] = best[1]
        pending.remove(tid)
    h = inst.to_hours
    order = {tid: k for k, tid in enumerate(project.tasks)}
    rows = [
        Assignment(id=tid, start_hours=h(s), end_hours=h(e), robots=list(team))
        for tid, (s, e, team) in placed.items()
    ]
    return Plan(tasks=sorted(rows, key=lambda a: (a.start_hours, order[a.id])))


def _team(
    mode: Mode,
    robots_of: dict[str, list[str]],
    free_at: dict[str, int],
    old: tuple[str, ...],
) -> tuple[str, ...]:
    """The earliest-free robots of each type in the mode, the old team's first on ties."""
    team: list[str] = []
    for rtype, n in mode.team:
        ranked = sorted(robots_of[rtype], key=lambda r: (free_at[r], r not in old, r))
        team += ranked[:n]
    return tuple(team)


def _after_conflicts(
    start: int,
    duration: int,
    partners: set[str],
    placed: dict[str, tuple[int, int, tuple[str, ...]]],
) -> int:
    """The first start at or after ``start`` that overlaps no conflicting task placed."""
    moved = True
    while moved:
        moved = False
        for other in partners:
            if other in placed:
                s, e, _ = placed[other]
                if start < e and s < start + duration:
                    start, moved = e, True
    return start
