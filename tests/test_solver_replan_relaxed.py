"""Replans solved on the pools first: robot-change bound, exact fallback, warm start, scale.

A replan is first solved without specific robots, counting each mode's fewest robot
changes; the robots are assigned afterwards. When they meet that count the plan is optimal
for the real penalty; when not, small replans are solved again with specific robots. Both
routes must agree with the big-M model, and every plan must pass ``plan.check``.
"""

from __future__ import annotations

import pytest

from sitetwin.bench.twin import bench_project
from sitetwin.changes import RobotDown, SetDuration, apply
from sitetwin.domain import Plan, Project, paper_case_study
from sitetwin.plan.check import assert_valid, check
from sitetwin.solver import SolveOptions, Status, replan, solve
from sitetwin.solver.assign import Scheduled, assign_robots, changes_lower_bound, robot_changes
from sitetwin.solver.bigm import solve_bigm
from sitetwin.solver.instance import Mode, build_instance, coarsened
from sitetwin.solver.solve import evaluate
from sitetwin.solver.warmstart import warm_start

OPTIONS = SolveOptions(time_limit_s=20, workers=2, time_unit_hours=0.25)


def _pair() -> tuple[Project, Plan]:
    """Two one-hour tasks that were planned one after the other on A-1; A-2 was idle."""
    project = Project.model_validate(
        {
            "robot_types": {"A": {"capabilities": ["c"]}, "B": {"capabilities": ["c", "d"]}},
            "tasks": {
                "t1": {"duration_hours": 1, "requires": ["c"]},
                "t2": {"duration_hours": 1, "requires": ["c"]},
            },
            "fleet": {"A": 2, "B": 1},
        }
    )
    old = Plan.model_validate(
        {"tasks": [{"id": "t1", "start_hours": 0.5, "end_hours": 1.5, "robots": ["A-1"]},
                   {"id": "t2", "start_hours": 1.5, "end_hours": 2.5, "robots": ["A-1"]}]}
    )  # fmt: skip
    return project, old


def test_fewest_changes_per_mode() -> None:
    project, old = _pair()
    inst = build_instance(apply(project, [RobotDown(robot="A-2")]), OPTIONS, previous=old,
                          at_hours=0.0)  # fmt: skip
    assert changes_lower_bound(inst, "t1", Mode((("A", 1),), 4)) == 0
    assert changes_lower_bound(inst, "t1", Mode((("B", 1),), 4)) == 2, "drop A-1, add B-1"
    assert changes_lower_bound(inst, "t1", Mode((("A", 2),), 4)) == 1, "add one"
    down = build_instance(apply(project, [RobotDown(robot="A-1")]), OPTIONS, previous=old,
                          at_hours=0.0)  # fmt: skip
    assert changes_lower_bound(down, "t1", Mode((("A", 1),), 4)) == 2, "A-1 is down"


def test_a_relaxation_the_robots_cannot_meet_falls_back_to_specific_robots() -> None:
    """Both tasks now start at 0 and both 'keep' A-1 in the relaxation; one must change."""
    project, old = _pair()
    inst = coarsened(build_instance(project, OPTIONS, previous=old, at_hours=0.0))
    relaxed = warm_start(inst)
    assert [x.start for x in relaxed] == [0, 0]
    teams = assign_robots(inst, relaxed)
    assert (
        robot_changes(inst, teams)
        == 2
        > sum(changes_lower_bound(inst, x.id, x.mode) for x in relaxed)
    )
    pooled = replan(project, old, 0.0, OPTIONS)
    bigm = solve_bigm(project, OPTIONS, previous=old, at_hours=0.0)
    assert pooled.status is bigm.status is Status.OPTIMAL
    assert pooled.objective == pytest.approx(bigm.objective)
    assert pooled.plan is not None
    assert_valid(project, pooled.plan, previous=old, at_hours=0.0)


def test_the_assignment_keeps_a_robot_free_for_the_task_that_had_it() -> None:
    """t1 (new) starts first; taking A-1 for it would cost t2, which overlaps, its robot."""
    project, old = _pair()
    old = Plan(tasks=[old.tasks[1]])
    inst = build_instance(project, OPTIONS, previous=old, at_hours=0.0)
    one = Mode((("A", 1),), 4)
    teams = assign_robots(inst, [Scheduled("t1", 0, 4, one), Scheduled("t2", 2, 6, one)])
    assert teams == {"t1": ("A-2",), "t2": ("A-1",)}
    assert robot_changes(inst, teams) == 0


def test_warm_start_is_a_valid_plan_after_a_task_got_longer() -> None:
    site = paper_case_study()
    first = solve(site, OPTIONS)
    assert first.plan is not None
    at = 1.0
    later = sorted((a for a in first.plan.tasks if a.start_hours > at), key=lambda a: a.start_hours)
    project = apply(site, [SetDuration(task=later[0].id, hours=3.0)])
    inst = coarsened(build_instance(project, OPTIONS, previous=first.plan, at_hours=at))
    scheduled = warm_start(inst)
    teams = assign_robots(inst, scheduled)
    h = inst.to_hours
    rows = [
        {"id": x.id, "start_hours": h(x.start), "end_hours": h(x.end), "robots": list(teams[x.id])}
        for x in scheduled
    ]
    frozen = [a for a in first.plan.tasks if a.id in inst.frozen]
    plan = Plan.model_validate({"tasks": [*rows, *(a.model_dump() for a in frozen)]})
    assert check(project, plan, previous=first.plan, at_hours=at) == []


def test_a_large_replan_is_a_checked_plan_whose_objective_is_its_own() -> None:
    """~120 tasks, 20 robots, one task longer: the relaxation's plan, robots assigned after."""
    site = bench_project(120, 20)
    first = solve(site, SolveOptions(time_limit_s=5))
    assert first.plan is not None
    at = 1.0
    later = [a for a in first.plan.tasks if a.start_hours > at + 0.5 and a.id.startswith("T12")]
    project = apply(site, [SetDuration(task=later[0].id, hours=3.0)])
    result = replan(project, first.plan, at, SolveOptions(time_limit_s=3))
    assert result.status in (Status.OPTIMAL, Status.FEASIBLE) and result.plan is not None
    assert_valid(project, result.plan, previous=first.plan, at_hours=at)
    inst = build_instance(project, SolveOptions(), previous=first.plan, at_hours=at)
    assert result.objective is not None and result.bound is not None
    assert result.objective == pytest.approx(evaluate(inst, result.plan))
    assert result.bound <= result.objective + 1e-6
    assert result.wall_s < 3.5


def test_identical_copies_are_not_interchangeable_in_a_replan() -> None:
    """a.2 ran before a in the old plan; ordering the copies a first would cost deviation."""
    project = Project.model_validate(
        {
            "robot_types": {"A": {"capabilities": ["c"]}},
            "tasks": {
                "a": {"duration_hours": 1, "requires": ["c"]},
                "a.2": {"duration_hours": 1, "requires": ["c"], "template": "a"},
            },
            "fleet": {"A": 1},
        }
    )
    old = Plan.model_validate(
        {"tasks": [{"id": "a.2", "start_hours": 0.5, "end_hours": 1.5, "robots": ["A-1"]},
                   {"id": "a", "start_hours": 1.5, "end_hours": 2.5, "robots": ["A-1"]}]}
    )  # fmt: skip
    pooled = replan(project, old, 0.0, OPTIONS)
    bigm = solve_bigm(project, OPTIONS, previous=old, at_hours=0.0)
    assert pooled.status is bigm.status is Status.OPTIMAL and pooled.plan is not None
    assert pooled.objective == pytest.approx(bigm.objective)
    assert pooled.plan.by_id["a.2"].start_hours == 0.0, "a.2 stays first, moved forward"
