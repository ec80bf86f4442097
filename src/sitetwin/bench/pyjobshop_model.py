"""The same problems as PyJobShop models, solved by PyJobShop's OR-Tools backend.

An independent encoding to compare the pooled model with: each robot type is a renewable
resource of capacity = robots up; a task has one PyJobShop mode per team of
``build_instance`` (the inclusion-minimal teams), demanding the team's robots per type;
precedences are end-before-start, release times and deadlines bound the task's window,
and each clique of conflicting tasks shares a machine (PyJobShop's no-overlap resource).
Started work of a replan is a fixed task. PyJobShop minimises makespan: the objective and
bound reported are makespans in hours, not the paper's weighted objective. Its solution is
turned into a sitetwin ``Plan`` (robots by the same sweep as ours) so ``plan.check`` sees it.

``pyjobshop_file`` reads a PSPLIB or FJSPLIB file with PyJobShop's own reader and model.
PyJobShop is imported on first use, so the CLI does not pay for it.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sitetwin.domain.models import Assignment, Plan, Project
from sitetwin.errors import SolverError
from sitetwin.solver import ModelSize, Result, SolveOptions, Status
from sitetwin.solver.assign import Scheduled, assign_robots
from sitetwin.solver.instance import Instance, Mode, build_instance
from sitetwin.solver.objective import sorted_plan
from sitetwin.solver.solve import prepare

__all__ = ["FORMATS", "conflict_cliques", "pyjobshop_file", "pyjobshop_solve"]

_STATUS = {"Optimal": Status.OPTIMAL, "Feasible": Status.FEASIBLE, "Infeasible": Status.INFEASIBLE}


def conflict_cliques(pairs: Sequence[tuple[str, str]]) -> list[list[str]]:
    """Cliques of the conflict graph covering every pair (greedy; the paper's set is one).

    Two tasks of a clique never overlap, so one machine per clique states every pair.
    """
    adj: dict[str, set[str]] = {}
    for a, b in pairs:
        if a != b:
            adj.setdefault(a, set()).add(b)
            adj.setdefault(b, set()).add(a)
    uncovered = {frozenset(p) for p in pairs if p[0] != p[1]}
    cliques: list[list[str]] = []
    for edge in sorted(uncovered, key=sorted):
        if edge not in uncovered:
            continue
        clique = sorted(edge)
        for v in sorted(set.intersection(*(adj[u] for u in clique))):
            if all(v in adj[u] for u in clique):
                clique.append(v)
        for i, u in enumerate(clique):
            for v in clique[i + 1 :]:
                uncovered.discard(frozenset((u, v)))
        cliques.append(clique)
    return cliques


@dataclass(frozen=True)
class _Built:
    model: Any
    """``pyjobshop.Model``."""
    task_ids: list[str]
    modes: list[Mode | None]
    """Per PyJobShop mode: the sitetwin mode it stands for (None for fixed work)."""


def _model(inst: Instance) -> _Built:
    import pyjobshop

    if inst.assignment:
        raise SolverError("the PyJobShop comparison needs robot teams (capability_mode amounts)")
    m = pyjobshop.Model()
    res = {t: m.add_renewable(capacity=c, name=t) for t, c in inst.capacity.items() if c > 0}
    machines: dict[str, list[Any]] = {}
    for k, clique in enumerate(conflict_cliques(inst.conflicts)):
        machine = m.add_machine(name=f"conflict {k + 1}")
        for tid in clique:
            machines.setdefault(tid, []).append(machine)
    tasks: dict[str, Any] = {}
    modes: list[Mode | None] = []
    robot_type = {r.id: r.type for r in inst.project.robots}
    for f in inst.frozen.values():
        tasks[f.id] = m.add_task(earliest_start=f.start, latest_start=f.start, name=f.id)
        up = [rt for r in f.robots if (rt := robot_type.get(r)) and r in inst.robots_of.get(rt, [])]
        team = {t: up.count(t) for t in sorted(set(up))}
        _add_mode(m, tasks[f.id], res, machines.get(f.id, []), team, f.end - f.start)
        modes.append(None)
    for t in inst.tasks.values():
        latest_end = t.deadline if t.deadline is not None else pyjobshop.MAX_VALUE
        tasks[t.id] = m.add_task(earliest_start=t.release, latest_end=latest_end, name=t.id)
        for mode in t.modes:
            _add_mode(m, tasks[t.id], res, machines.get(t.id, []), dict(mode.team), mode.duration)
            modes.append(mode)
    for tid, task in inst.project.tasks.items():
        for before in task.after:
            m.add_end_before_start(tasks[before], tasks[tid])
    m.set_objective(weight_makespan=1)
    return _Built(m, list(tasks), modes)


def _add_mode(
    m: Any, task: Any, res: dict[str, Any], machines: list[Any], team: dict[str, int], dur: int
) -> None:
    used = [t for t in team if team[t] > 0]
    m.add_mode(
        task,
        [res[t] for t in used] + machines,
        dur,
        [team[t] for t in used] + [0] * len(machines),  # a machine takes no demand
    )


def _solve_data(data: Any, options: SolveOptions, time_limit: float) -> tuple[Any, ModelSize]:
    """PyJobShop's OR-Tools backend with our time limit, workers and seed."""
    from pyjobshop.solvers.ortools import CPModel

    cp = CPModel(data)
    proto = cp.model.proto
    size = ModelSize(variables=len(proto.variables), constraints=len(proto.constraints))
    result = cp.solve(
        time_limit=max(time_limit, 0.05),
        display=False,
        num_workers=options.workers,
        random_seed=options.seed,
        catch_sigint_signal=False,
    )
    return result, size


def _result(
    inst: Instance, found: Any, size: ModelSize, started: float, rows: list[Scheduled] | None
) -> Result:
    status = _STATUS.get(found.status.value, Status.UNKNOWN)
    plan: Plan | None = None
    objective = bound = None
    if rows is not None and status in (Status.OPTIMAL, Status.FEASIBLE):
        robots = assign_robots(inst, rows)
        plan = sorted_plan(inst, [_assignment(inst, s, robots[s.id]) for s in rows])
        objective = inst.to_hours(round(found.objective))
        bound = inst.to_hours(found.lower_bound)
    return Result(
        status=status,
        plan=plan,
        objective=objective,
        bound=bound,
        wall_s=time.monotonic() - started,
        size=size,
        message=f"PyJobShop {found.status.value}",
    )


def _assignment(inst: Instance, s: Scheduled, robots: tuple[str, ...]) -> Assignment:
    h = inst.to_hours
    return Assignment(id=s.id, start_hours=h(s.start), end_hours=h(s.end), robots=list(robots))


def pyjobshop_solve(
    project: Project,
    options: SolveOptions | None = None,
    *,
    previous: Plan | None = None,
    at_hours: float | None = None,
) -> Result:
    """Minimum makespan by PyJobShop's multi-mode model (a ``SolveFn``)."""
    started = time.monotonic()
    options = options or SolveOptions()
    prepared = prepare(project, options, previous, at_hours)
    if isinstance(prepared, Result):
        return prepared
    inst, _clock = prepared
    built = _model(inst)
    data = built.model.data()
    found, size = _solve_data(data, options, options.time_limit_s - (time.monotonic() - started))
    rows: list[Scheduled] = []
    for tid, st in zip(built.task_ids, found.best.tasks, strict=False):
        mode = built.modes[st.mode]
        if mode is not None:
            rows.append(Scheduled(tid, st.start, st.end, mode))
    return _result(inst, found, size, started, rows if found.best.tasks else None)


FORMATS = {".sm": "psplib", ".fjs": "fjsplib"}
"""PyJobShop's reader for each instance file type we load."""


def _task_ids(fmt: str, n: int, project: Project) -> list[str | None]:
    """Our task id of each PyJobShop task (None: a dummy our loader drops)."""
    if fmt == "psplib":
        return [f"J{k + 1}" if f"J{k + 1}" in project.tasks else None for k in range(n)]
    ids: list[str | None] = list(project.tasks)  # J1.1, J1.2, ..., J2.1: the file's order
    if len(ids) != n:
        raise SolverError(f"PyJobShop read {n} operations, our loader {len(ids)}")
    return ids


def _mode(inst: Instance, tid: str, resources: Sequence[int], fmt: str) -> Mode:
    """Our mode of the team PyJobShop chose (psplib: the one mode; fjsplib: its machine)."""
    modes = inst.tasks[tid].modes
    if fmt == "psplib":
        (only,) = modes
        return only
    team = {f"M{r + 1}" for r in resources}
    for mode in modes:
        if {t for t, _ in mode.team} == team:
            return mode
    raise SolverError(f"PyJobShop put {tid} on {sorted(team)}, which cannot do it")


def pyjobshop_file(source: str, project: Project, options: SolveOptions) -> Result:
    """An instance file read and modelled by PyJobShop itself (``pyjobshop.read``).

    PSPLIB: activity ``k`` (from 0) is job ``k + 1``, task ``J{k+1}`` of ``load_sm``'s project
    (the dummy source and sink are left out of the plan). FJSPLIB: the operations in file
    order are ``load_fjs``'s tasks, machine ``k`` (from 0) is robot type ``M{k+1}``.
    """
    import pyjobshop

    started = time.monotonic()
    fmt = FORMATS.get(Path(source).suffix)
    if fmt is None:
        raise SolverError(f"PyJobShop comparison: no reader for {Path(source).name}")
    inst = build_instance(project, options)
    data = pyjobshop.read(source, instance_format=fmt)
    found, size = _solve_data(data, options, options.time_limit_s - (time.monotonic() - started))
    rows = []
    ids = _task_ids(fmt, data.num_tasks, project)
    for tid, st in zip(ids, found.best.tasks, strict=False):
        if tid is not None:
            rows.append(Scheduled(tid, st.start, st.end, _mode(inst, tid, st.resources, fmt)))
    return _result(inst, found, size, started, rows if found.best.tasks else None)
