"""Makespan-only hints and search: robot-by-robot list schedules, forward-backward passes.

The hints and the branching order only steer the search, so they must never change an
optimum; the schedules handed over as hints must be feasible, or CP-SAT would drop them.
"""

from __future__ import annotations

import importlib
from itertools import pairwise

import pytest

from sitetwin.domain.models import Project, RobotType, Task
from sitetwin.plan.check import assert_valid
from sitetwin.solver import Status, solve
from sitetwin.solver.instance import build_instance
from sitetwin.solver.objective import new_solver
from sitetwin.solver.priorities import best_of, priority_rules, reversed_instance
from sitetwin.solver.unitlist import UnitPlacement, best_unit_schedule, unit_list_schedule
from sitetwin.solver.warmstart import list_schedule
from solver_cases import MAKESPAN, random_mspsp, random_rcpsp

solve_module = importlib.import_module("sitetwin.solver.solve")
pooled = importlib.import_module("sitetwin.solver.pooled")


def _check_units(project: Project, placements: list[UnitPlacement]) -> None:
    """Each robot covers one unit of a skill it has, needs met, no robot in two places."""
    at = {x.id: x for x in placements}
    assert sorted(at) == sorted(project.tasks)
    for x in placements:
        task = project.tasks[x.id]
        assert x.end - x.start == task.duration_hours
        assert all(x.start >= at[p].end for p in task.after)
        robots = [r for r, _ in x.units]
        assert len(set(robots)) == len(robots)
        for r, skill in x.units:
            assert project.robot_types[project.robot_by_id[r].type].capabilities.get(skill, 0) > 0
        covered = {s: sum(1 for _, c in x.units if c == s) for s in task.requires}
        assert covered == dict(task.requires)
    spans: dict[str, list[tuple[int, int]]] = {}
    for x in placements:
        for r, _ in x.units:
            spans.setdefault(r, []).append((x.start, x.end))
    for busy in spans.values():
        busy.sort()
        assert all(a_end <= b_start for (_, a_end), (b_start, _) in pairwise(busy))


@pytest.mark.parametrize("seed", range(10))
def test_unit_list_schedules_are_feasible(seed: int) -> None:
    project = random_mspsp(seed, n=12)
    inst = build_instance(project, MAKESPAN)
    for rule in priority_rules(inst)[:3]:
        _check_units(project, unit_list_schedule(inst, rule.__getitem__))
    best = best_unit_schedule(inst)
    assert best is not None
    _check_units(project, best)


def test_a_unit_schedule_keeps_the_versatile_worker_free() -> None:
    """W0 has only s0, W1 has s0 and s1: a task needing s0 takes W0, so a parallel task
    needing s1 can start at once on W1."""
    project = Project(
        name="versatile",
        robot_types={
            "W0": RobotType(name="W0", capabilities={"s0": 1}, count=1),
            "W1": RobotType(name="W1", capabilities={"s0": 1, "s1": 1}, count=1),
        },
        tasks={
            "A": Task(duration_hours=3, requires={"s0": 1}, after=[]),
            "B": Task(duration_hours=3, requires={"s1": 1}, after=[]),
        },
        capability_mode="one_per_robot",
    )
    inst = build_instance(project, MAKESPAN)
    plan = unit_list_schedule(inst, lambda t: t)
    assert [(x.id, x.start, x.units) for x in plan] == [
        ("A", 0, (("W0-1", "s0"),)),
        ("B", 0, (("W1-1", "s1"),)),
    ]


@pytest.mark.parametrize("seed", range(8))
def test_unit_hints_and_start_branching_keep_the_optimum(
    seed: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    project = random_mspsp(seed)
    hinted = solve(project, MAKESPAN)
    assert hinted.status is Status.OPTIMAL and hinted.plan is not None
    assert_valid(project, hinted.plan)
    monkeypatch.setattr(solve_module, "best_unit_schedule", lambda _inst: None)
    monkeypatch.setattr(pooled.PooledModel, "branch_on_starts", lambda _self: None)
    plain = solve(project, MAKESPAN)
    assert plain.status is Status.OPTIMAL
    assert plain.objective == hinted.objective


@pytest.mark.parametrize("seed", range(10))
def test_forward_backward_never_lengthens_a_list_schedule(seed: int) -> None:
    inst = build_instance(random_rcpsp(seed, n=16, resources=3), MAKESPAN)
    plain = min(
        max(x.end for x in list_schedule(inst, r.__getitem__)) for r in priority_rules(inst)
    )
    best = best_of(inst, list_schedule)
    assert best is not None and len(best) == len(inst.tasks)
    assert max(x.end for x in best) <= plain
    end = {x.id: x.end for x in best}
    assert all(x.start >= end[p] for x in best for p in inst.tasks[x.id].after)
    for rtype, cap in inst.capacity.items():
        for t in range(max(end.values())):
            assert sum(x.mode.uses(rtype) for x in best if x.start <= t < x.end) <= cap


def test_forward_backward_shortens_some_list_schedules() -> None:
    """Without the backward passes every rule's schedule would be at least as long."""
    shortened = 0
    for seed in range(30):
        inst = build_instance(random_rcpsp(seed, n=16, resources=3), MAKESPAN)
        plain = min(
            max(x.end for x in list_schedule(inst, r.__getitem__)) for r in priority_rules(inst)
        )
        best = best_of(inst, list_schedule)
        assert best is not None
        shortened += max(x.end for x in best) < plain
    assert shortened > 0


def test_reversed_instance_turns_precedences_around() -> None:
    inst = build_instance(random_rcpsp(4, n=12, resources=2), MAKESPAN)
    back = reversed_instance(inst)
    forward = {(p, t) for t, d in inst.tasks.items() for p in d.after}
    assert {(t, p) for t, d in back.tasks.items() for p in d.after} == forward
    assert all(d.release == 0 and d.deadline is None for d in back.tasks.values())


def test_the_earliest_start_strategy_reaches_the_solver() -> None:
    """The model carries the start-time strategy and the solver's one full search uses it."""
    inst = build_instance(random_rcpsp(2, n=8, resources=2), MAKESPAN)
    pm = pooled.PooledModel(inst)
    pm.branch_on_starts()
    (strategy,) = pm.model.proto.search_strategy
    starts = {pm.vars[t].start.index for t in inst.tasks}
    assert {e.vars[0] for e in strategy.exprs} == starts
    s = new_solver(MAKESPAN, 1.0, tasks=8, makespan_only=True, start_search=True)
    assert list(s.parameters.subsolvers) == ["fixed"] and s.parameters.num_full_subsolvers == 1
    pooled_only = new_solver(MAKESPAN, 1.0, tasks=8, makespan_only=True)
    assert "fixed" not in list(pooled_only.parameters.subsolvers)


def test_only_robot_by_robot_makespan_solves_branch_on_starts(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """MSPSP-like solves add the strategy; RCPSP-like (pooled) ones keep CP-SAT's search."""
    calls: list[bool] = []
    monkeypatch.setattr(
        pooled.PooledModel, "branch_on_starts", lambda self: calls.append(self.inst.assignment)
    )
    # The skill-set relaxation alone proves small MSPSPs: keep the robot-level search.
    monkeypatch.setattr(solve_module._Solve, "_relaxation_first", lambda _self: False)
    solve(random_mspsp(1), MAKESPAN)
    solve(random_rcpsp(1, n=8, resources=2), MAKESPAN)
    assert calls == [True]
