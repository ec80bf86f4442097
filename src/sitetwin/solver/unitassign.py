"""Robots for a robot-by-robot (``one_per_robot``) schedule whose times are already fixed.

The makespan of an MSPSP-like instance is searched first on its skill-set relaxation
(``PooledModel(units=False)``: the Hall-type cumulatives of ``solver.skills`` and no robot
literals), which CP-SAT solves like an RCPSP. At every time point those cumulatives are
exactly Hall's condition for matching the running tasks' units to robots, but a robot may
not switch tasks halfway through one, so the relaxed schedule still needs robots that stay
with a task from start to end. With the times fixed that is a small feasibility model:
one literal per (task, robot, capability), each robot covering at most one unit per task
and at most one of the tasks running at any one time.
"""

from __future__ import annotations

from collections.abc import Sequence

from ortools.sat.python import cp_model

from sitetwin.solver.instance import Instance
from sitetwin.solver.unitlist import UnitPlacement

__all__ = ["assign_units"]


def _running_sets(times: Sequence[tuple[str, int, int]]) -> list[list[str]]:
    """The tasks running at each start time: every set of pairwise overlapping tasks of an
    interval family lies within one of these (the maximal cliques among them)."""
    out = []
    for _, s, _ in times:
        running = [t for t, a, b in times if a <= s < b]
        if len(running) > 1:
            out.append(running)
    return out


def assign_units(
    inst: Instance, times: Sequence[tuple[str, int, int]], time_limit: float, workers: int = 1
) -> list[UnitPlacement] | None:
    """Each task's robots and the unit each covers, at the given (task, start, end), or
    None when no assignment exists (or none was found in ``time_limit``)."""
    project = inst.project
    caps = {
        r: project.robot_types[project.robot_by_id[r].type].capabilities for r in sorted(inst.up)
    }
    m = cp_model.CpModel()
    units: dict[tuple[str, str, str], cp_model.IntVar] = {}
    on: dict[tuple[str, str], list[cp_model.IntVar]] = {}
    for tid, _, _ in times:
        need = project.tasks[tid].requires
        for c, n in need.items():
            zs = []
            for r, has in caps.items():
                if has.get(c, 0) > 0:
                    z = m.new_bool_var(f"unit[{tid},{r},{c}]")
                    units[tid, r, c] = z
                    on.setdefault((tid, r), []).append(z)
                    zs.append(z)
            if len(zs) < n:
                return None
            m.add(cp_model.LinearExpr.sum(zs) == n)
    for zs in on.values():
        if len(zs) > 1:
            m.add_at_most_one(zs)
    for running in _running_sets(times):
        for r in caps:
            zs = [z for t in running for z in on.get((t, r), [])]
            if len(zs) > 1:
                m.add_at_most_one(zs)
    s = cp_model.CpSolver()
    s.parameters.max_time_in_seconds = max(time_limit, 0.01)
    s.parameters.num_workers = workers
    s.parameters.catch_sigint_signal = False
    if s.solve(m) not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        return None
    covered: dict[str, list[tuple[str, str]]] = {tid: [] for tid, _, _ in times}
    for (tid, r, c), z in units.items():
        if s.boolean_value(z):
            covered[tid].append((r, c))
    return [UnitPlacement(tid, a, b, tuple(covered[tid])) for tid, a, b in times]
