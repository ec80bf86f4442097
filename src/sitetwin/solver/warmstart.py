"""A feasible schedule to start a replan from: the old plan's order, list-scheduled again.

CP-SAT is handed the old plan as a hint, but after a change (a longer task, a robot down)
that plan is usually infeasible, and on a large site the solver may then need seconds to
find any plan. Placing the tasks one by one in the old plan's order, each at the earliest
time its pools, predecessors and conflicts allow, gives a complete feasible hint at once
(unless deadlines forbid it), whose makespan is close to the old one.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable

from sitetwin.solver.assign import Scheduled
from sitetwin.solver.instance import Instance, Mode
from sitetwin.solver.priorities import best_of, conflict_partners, serial_order, within_deadlines

__all__ = ["best_list_schedule", "list_schedule", "warm_start"]


class _Pools:
    """Robots in use per type and time unit, and the intervals each conflicting task holds."""

    def __init__(self, inst: Instance) -> None:
        self.capacity = inst.capacity
        self.used: dict[str, list[int]] = {t: [] for t in inst.capacity}
        self.held: dict[str, tuple[int, int]] = {}

    def _row(self, rtype: str, end: int) -> list[int]:
        row = self.used[rtype]
        if len(row) < end:
            row.extend([0] * (end - len(row)))
        return row

    def book(self, rtype: str, n: int, start: int, end: int) -> None:
        row = self._row(rtype, end)
        for k in range(start, end):
            row[k] += n

    def first_gap(self, mode: Mode, start: int) -> int:
        """The first time from ``start`` at which ``mode`` finds its robots free throughout."""
        t = start
        while True:
            blocked = self._blocked(mode, t)
            if blocked is None:
                return t
            t = blocked + 1

    def _blocked(self, mode: Mode, t: int) -> int | None:
        """The last busy time unit in ``[t, t + duration)`` for some type of ``mode``."""
        last: int | None = None
        for rtype, n in mode.team:
            row = self._row(rtype, t + mode.duration)
            cap = self.capacity[rtype] - n
            for k in range(t + mode.duration - 1, t - 1, -1):
                if row[k] > cap:
                    last = k if last is None else max(last, k)
                    break
        return last


def warm_start(inst: Instance) -> list[Scheduled]:
    """Every free task placed in the old plan's start order (new tasks by their id)."""
    rank = {tid: (p.start, tid) for tid, p in inst.previous.items()}
    return list_schedule(inst, lambda tid: rank.get(tid, (inst.at, tid)))


def list_schedule(inst: Instance, rank: Callable[[str], Hashable]) -> list[Scheduled]:
    """Serial list scheduling: of the tasks whose predecessors are placed, the one of least
    ``rank`` goes next, at the earliest time (and in the mode that ends earliest) its pools,
    predecessors and conflicts allow."""
    pools = _Pools(inst)
    ends: dict[str, int] = {}
    spans: dict[str, tuple[int, int]] = {}
    for f in inst.frozen.values():
        ends[f.id] = f.end
        spans[f.id] = (f.start, f.end)
        lo = max(f.start, inst.at)
        for r in f.robots:
            rtype = inst.project.robot_by_id[r].type if r in inst.up else None
            if rtype is not None and f.end > lo:
                pools.book(rtype, 1, lo, f.end)
    partners = conflict_partners(inst)
    out: list[Scheduled] = []
    for tid in serial_order(inst, rank):
        x = _place(inst, tid, pools, ends, spans, partners[tid])
        out.append(x)
        ends[tid] = x.end
        spans[tid] = (x.start, x.end)
        for rtype, n in x.mode.team:
            pools.book(rtype, n, x.start, x.end)
    return out


def best_list_schedule(inst: Instance) -> list[Scheduled] | None:
    """The shortest of several list schedules, as a hint for a makespan-only solve.

    Priority rules known to do well on RCPSP, each schedule improved forward-backward
    (``solver.priorities``). Deadlines are ignored: None when the best schedule misses one.
    """
    if inst.frozen or not inst.tasks:
        return None
    return within_deadlines(inst, best_of(inst, list_schedule))


def _place(
    inst: Instance,
    tid: str,
    pools: _Pools,
    ends: dict[str, int],
    spans: dict[str, tuple[int, int]],
    partners: set[str],
) -> Scheduled:
    """The mode and start that end ``tid`` earliest (the old team's types first on ties)."""
    task = inst.tasks[tid]
    earliest = max([task.release, *(ends[p] for p in task.after if p in ends)])
    old = inst.previous.get(tid)
    had = {inst.project.robot_by_id[r].type for r in old.robots if r in inst.up} if old else set()
    best: Scheduled | None = None
    for mode in sorted(task.modes, key=lambda m: (not {t for t, _ in m.team} <= had, m.size)):
        start = earliest
        while True:
            start = pools.first_gap(mode, start)
            clash = [
                e
                for s, e in (spans[p] for p in partners if p in spans)
                if s < start + mode.duration and start < e
            ]
            if not clash:
                break
            start = max(clash)
        if best is None or start + mode.duration < best.end:
            best = Scheduled(tid, start, start + mode.duration, mode)
    assert best is not None
    return best
