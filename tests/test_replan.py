"""Replanning at T_R: frozen work, restarts on failed robots, the paper's late-materials example."""

from __future__ import annotations

import pytest

from sitetwin.changes import RobotDown, SetDeadline, SetEarliestStart, apply
from sitetwin.domain import Assignment, Plan, Project, paper_case_study
from sitetwin.plan.check import assert_valid, check
from sitetwin.plan.frozen import frozen_tasks
from sitetwin.solver import Result, SolveOptions, Status, replan, solve

DETERMINISTIC = SolveOptions(workers=1, seed=1)


@pytest.fixture(scope="module")
def original() -> Plan:
    """An optimal case-study plan that, as in the paper's figure, delivers T4 at 0.25 h, then T5.

    The case study has many optimal plans; pinning T4 picks the paper's one, and the
    assertion proves the pin costs nothing.
    """
    site = paper_case_study()
    best = solve(site, DETERMINISTIC)
    pinned = apply(
        site,
        [
            SetEarliestStart(task="T4", hours=0.25),
            SetDeadline(task="T4", hours=0.5),
            SetEarliestStart(task="T5", hours=0.5),
            SetDeadline(task="T5", hours=0.75),
        ],
    )
    result = solve(pinned, DETERMINISTIC)
    assert result.status is Status.OPTIMAL and result.plan is not None
    assert result.objective == pytest.approx(best.objective)
    assert_valid(site, result.plan)
    return result.plan


def penalised_cost(project: Project, plan: Plan, old: Plan, at: float) -> float:
    """The replanning objective, recomputed from the plans (weights 1000/1/1/1/1 per hour)."""
    frozen = frozen_tasks(project, old, at)
    prev = old.by_id
    cost = 1000 * plan.makespan_hours
    for a in plan.tasks:
        cost += a.end_hours + len(a.robots)
        if a.id in frozen or a.id not in prev:
            continue
        o = prev[a.id]
        cost += len(set(a.robots) ^ set(o.robots))
        cost += abs(a.start_hours - o.start_hours) + abs(a.end_hours - o.end_hours)
    return cost


def right_shift(project: Project, plan: Plan, at: float) -> Plan:
    """A simple repair: keep every robot and order, push tasks right until all rules hold."""
    rows = {a.id: a for a in plan.tasks}
    frozen = frozen_tasks(project, plan, at)
    by_robot: dict[str, list[str]] = {}
    for a in sorted(plan.tasks, key=lambda a: a.start_hours):
        for r in a.robots:
            by_robot.setdefault(r, []).append(a.id)
    for _ in range(len(rows)):
        for tid, a in list(rows.items()):
            if tid in frozen:
                continue
            earliest = max(
                [project.tasks[tid].release_hours, at]
                + [rows[p].end_hours for p in project.tasks[tid].after]
                + [rows[q[q.index(tid) - 1]].end_hours for r in a.robots
                   if (q := by_robot[r]).index(tid) > 0]
            )  # fmt: skip
            if earliest > a.start_hours:
                d = a.end_hours - a.start_hours
                rows[tid] = a.model_copy(
                    update={"start_hours": earliest, "end_hours": earliest + d}
                )
    return Plan(tasks=list(rows.values()))


def changed(old: Plan, new: Plan) -> set[str]:
    o = old.by_id
    return {
        a.id
        for a in new.tasks
        if (a.start_hours, a.end_hours, set(a.robots))
        != (o[a.id].start_hours, o[a.id].end_hours, set(o[a.id].robots))
    }


def test_paper_example_late_duct_materials(original: Plan) -> None:
    """At 0.2 h the HVAC duct framing materials are late until 0.5 h (T4 not before 0.5 h)."""
    at = 0.2
    assert at < original.by_id["T4"].start_hours < 0.5, "premise: T4 was planned in (0.2, 0.5)"
    project = apply(paper_case_study(), [SetEarliestStart(task="T4", hours=0.5)])
    result: Result = replan(project, original, at, DETERMINISTIC)
    assert result.status is Status.OPTIMAL and result.plan is not None
    new = result.plan
    assert_valid(project, new, previous=original, at_hours=at)
    for a in original.tasks:
        if a.start_hours <= at:
            assert new.by_id[a.id] == a, f"{a.id} started by 0.2 h and must not move"
    assert new.by_id["T4"].start_hours >= 0.5
    assert new.makespan_hours == pytest.approx(5.25)
    # No change the penalty does not justify: the optimum beats a simple right-shift repair,
    # and only the two swapped deliveries move (the paper: R1 does T5, then T4).
    repair = right_shift(project, original, at)
    assert check(project, repair, previous=original, at_hours=at) == []
    assert (
        penalised_cost(project, new, original, at)
        <= penalised_cost(project, repair, original, at) + 1e-6
    )
    moved = changed(original, new)
    assert "T4" in moved and len(moved) == 2, moved
    (other,) = moved - {"T4"}
    assert new.by_id[other].robots == new.by_id["T4"].robots == original.by_id["T4"].robots
    assert new.by_id[other].start_hours == original.by_id["T4"].start_hours, "a plain swap"
    assert other == "T5", "the paper's outcome: the R1 robot does T5, then T4"
    assert result.objective == pytest.approx(penalised_cost(project, new, original, at))


def test_an_ongoing_task_on_a_failed_robot_restarts(original: Plan) -> None:
    at = 0.6
    ongoing = next(
        a for a in original.tasks if a.start_hours < at < a.end_hours and a.id.startswith("T8")
    )
    robot = ongoing.robots[0]
    project = apply(paper_case_study(), [RobotDown(robot=robot)])
    result = replan(project, original, at, DETERMINISTIC)
    assert result.status is Status.OPTIMAL and result.plan is not None
    new = result.plan.by_id[ongoing.id]
    assert new.start_hours >= at and robot not in new.robots
    assert all(robot not in a.robots for a in result.plan.tasks if a.start_hours >= at)
    assert_valid(project, result.plan, previous=original, at_hours=at)


def test_replan_without_changes_keeps_the_plan(original: Plan) -> None:
    result = replan(paper_case_study(), original, 1.0, DETERMINISTIC)
    assert result.plan is not None
    assert changed(original, result.plan) == set()


def test_frozen_tasks_keep_times_even_if_a_new_window_contradicts_them(original: Plan) -> None:
    first = original.tasks[0]
    project = apply(paper_case_study(), [SetEarliestStart(task=first.id, hours=3)])
    result = replan(project, original, 0.1, DETERMINISTIC)
    assert result.plan is not None
    assert result.plan.by_id[first.id] == first
    assert_valid(project, result.plan, previous=original, at_hours=0.1)


def test_new_task_in_a_replan() -> None:
    base = paper_case_study()
    old = Plan(tasks=[Assignment(id="T1", start_hours=0, end_hours=0.25, robots=["R1-1"])])
    result = replan(base, old, 0.1, DETERMINISTIC)
    assert result.status is Status.OPTIMAL and result.plan is not None
    assert result.plan.by_id["T1"] == old.tasks[0]
    assert len(result.plan.tasks) == len(base.tasks)
    assert_valid(base, result.plan, previous=old, at_hours=0.1)
