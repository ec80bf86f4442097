"""Makespan-only (RCPSP-like) solves: precedence-energy bounds and list-schedule hints.

The bounds are redundant, so they must never cut an optimum: random small RCPSPs are solved
to optimality with and without them (and checked against a brute-force bound where the
instance is small enough to reason about by hand). The list schedules are hints, so they
must be feasible schedules.
"""

from __future__ import annotations

import importlib

import pytest

from sitetwin.domain.models import Project, RobotType, Task
from sitetwin.plan.check import assert_valid
from sitetwin.solver import Status, solve
from sitetwin.solver.energy import EnergyBounds, energy_bounds
from sitetwin.solver.instance import build_instance, topological_order
from sitetwin.solver.warmstart import best_list_schedule
from solver_cases import MAKESPAN, random_rcpsp

pooled = importlib.import_module("sitetwin.solver.pooled")


def test_a_chain_into_a_bottleneck_bounds_the_makespan_by_energy() -> None:
    """A (1 h) precedes B, C, D (3 h each, the single R0 robot): the descendants of A need
    9 h of R0 after A ends, which the critical path (1 + 3) does not see."""
    project = Project(
        name="bottleneck",
        robot_types={"R0": RobotType(name="R0", capabilities={"R0": 1}, count=1)},
        tasks={
            "A": Task(duration_hours=1, requires={}, after=[]),
            **{t: Task(duration_hours=3, requires={"R0": 1}, after=["A"]) for t in "BCD"},
        },
    )
    inst = build_instance(project, MAKESPAN)
    bounds = energy_bounds(inst)
    assert bounds.tails == (("A", 9),)
    assert bounds.makespan_lb == 10
    result = solve(project, MAKESPAN)
    assert result.status is Status.OPTIMAL and result.objective == 10


@pytest.mark.parametrize("seed", range(12))
def test_energy_bounds_and_hints_keep_the_optimum(
    seed: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    project = random_rcpsp(seed)
    with_bounds = solve(project, MAKESPAN)
    assert with_bounds.status is Status.OPTIMAL and with_bounds.plan is not None
    assert_valid(project, with_bounds.plan)
    monkeypatch.setattr(pooled, "energy_bounds", lambda _inst: EnergyBounds())
    solve_module = importlib.import_module("sitetwin.solver.solve")
    monkeypatch.setattr(solve_module, "best_list_schedule", lambda _inst: None)
    without = solve(project, MAKESPAN)
    assert without.status is Status.OPTIMAL
    assert with_bounds.objective == without.objective


@pytest.mark.parametrize("seed", range(12))
def test_energy_bounds_hold_on_an_optimal_plan(seed: int) -> None:
    project = random_rcpsp(seed)
    inst = build_instance(project, MAKESPAN)
    result = solve(project, MAKESPAN)
    assert result.plan is not None and result.objective is not None
    at = {a.id: a for a in result.plan.tasks}
    bounds = energy_bounds(inst)
    assert bounds.makespan_lb <= result.objective
    for tid, tail in bounds.tails:
        assert at[tid].end_hours + tail <= result.objective
    for tid, value in bounds.starts:
        assert at[tid].start_hours >= value


@pytest.mark.parametrize("seed", range(12))
def test_list_schedules_are_feasible(seed: int) -> None:
    project = random_rcpsp(seed, n=14, resources=3)
    inst = build_instance(project, MAKESPAN)
    plan = best_list_schedule(inst)
    assert plan is not None and len(plan) == len(inst.tasks)
    end = {x.id: x.end for x in plan}
    for x in plan:
        assert x.end - x.start == x.mode.duration
        assert all(x.start >= end[p] for p in inst.tasks[x.id].after)
    for rtype, cap in inst.capacity.items():
        for t in range(max(end.values())):
            assert sum(x.mode.uses(rtype) for x in plan if x.start <= t < x.end) <= cap


def test_topological_order_puts_predecessors_first() -> None:
    inst = build_instance(random_rcpsp(3, n=20), MAKESPAN)
    order = topological_order(inst)
    assert sorted(order) == sorted(inst.tasks)
    pos = {t: k for k, t in enumerate(order)}
    assert all(pos[p] < pos[t] for t, d in inst.tasks.items() for p in d.after)
