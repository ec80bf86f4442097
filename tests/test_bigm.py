"""The paper's big-M model: the case study and small hand-built projects, each checked.

Every plan goes through the independent checker, and every optimum is compared with the
pooled model's, since the big-M model exists to be the reference for it.
"""

from __future__ import annotations

import pytest

from sitetwin.domain import Assignment, Plan, Project, RobotType, Task, paper_case_study
from sitetwin.errors import InputError
from sitetwin.plan.check import assert_valid
from sitetwin.solver import Result, SolveOptions, Status, Weights, solve
from sitetwin.solver.bigm import replan_bigm, solve_bigm

OPTIONS = SolveOptions(time_limit_s=60, workers=2)


def both(
    project: Project,
    options: SolveOptions = OPTIONS,
    *,
    previous: Plan | None = None,
    at_hours: float | None = None,
) -> tuple[Result, Result]:
    """Solve with big-M and pooled; both optimal, equal objectives, both plans valid."""
    bigm = solve_bigm(project, options, previous=previous, at_hours=at_hours)
    pooled = solve(project, options, previous=previous, at_hours=at_hours)
    assert bigm.status == Status.OPTIMAL, bigm.message
    assert pooled.status == Status.OPTIMAL, pooled.message
    assert bigm.objective == pytest.approx(pooled.objective, abs=1e-6)
    assert bigm.bound == pytest.approx(bigm.objective, abs=1e-6)
    for r in (bigm, pooled):
        assert r.plan is not None
        assert_valid(project, r.plan, previous=previous, at_hours=at_hours)
    return bigm, pooled


def project(tasks: dict[str, Task], fleet: dict[str, int], **kw: object) -> Project:
    """Types A (cargo), B (arm, cargo), S (scan) with the given fleet."""
    types = {
        "A": RobotType(capabilities=["cargo"]),
        "B": RobotType(capabilities=["arm", "cargo"]),
        "S": RobotType(capabilities=["scan"]),
    }
    return Project.model_validate(
        {"name": "hand-built", "robot_types": types, "tasks": tasks, "fleet": fleet, **kw}
    )


def test_case_study_matches_pooled_optimum() -> None:
    """The paper's 18-task case study: 5.25 h, proven, same objective as the pooled model."""
    bigm, pooled = both(paper_case_study())
    assert bigm.makespan_hours == pytest.approx(5.25)
    assert pooled.makespan_hours == pytest.approx(5.25)
    assert bigm.size.variables > pooled.size.variables


def test_amounts_need_two_robots() -> None:
    """cargo x2 takes both A robots; the team is read straight off x_ir."""
    p = project({"t": Task(duration_hours=1.0, requires={"cargo": 2})}, {"A": 2})
    bigm, _ = both(p)
    assert bigm.plan is not None
    assert sorted(bigm.plan.by_id["t"].robots) == ["A-1", "A-2"]
    assert bigm.objective == pytest.approx(1000 * 1 + 1 + 2)


def test_windows_release_and_deadline() -> None:
    """A released task waits; a deadline pulls the other one in front of it."""
    p = project(
        {
            "late": Task(duration_hours=1.0, requires=["cargo"], release_hours=1.5),
            "due": Task(duration_hours=1.0, requires=["cargo"], deadline_hours=1.0),
            "free": Task(duration_hours=0.5, requires=["cargo"]),
        },
        {"A": 1},
    )
    bigm, _ = both(p)
    assert bigm.plan is not None
    by = bigm.plan.by_id
    assert by["late"].start_hours >= 1.5
    assert by["due"].end_hours <= 1.0
    assert bigm.makespan_hours == pytest.approx(2.5)


def test_conflicts_serialise_tasks_with_free_robots() -> None:
    """Two robots, but conflicting tasks still run one after the other."""
    p = project(
        {
            "a": Task(duration_hours=1.0, requires=["cargo"]),
            "b": Task(duration_hours=0.5, requires=["cargo"]),
            "c": Task(duration_hours=0.5, requires=["scan"]),
        },
        {"A": 2, "S": 1},
        conflicts=[("a", "b"), ("b", "c")],
    )
    bigm, _ = both(p)
    assert bigm.makespan_hours == pytest.approx(1.5)


def test_per_type_durations_pick_the_fast_type() -> None:
    """B does the job in half the time; the slow type A is left out of the team."""
    p = project(
        {"t": Task(duration_hours=2.0, duration_hours_by_type={"B": 1.0}, requires=["cargo"])},
        {"A": 1, "B": 1},
    )
    bigm, _ = both(p)
    assert bigm.plan is not None
    assert bigm.plan.by_id["t"].robots == ["B-1"]
    assert bigm.makespan_hours == pytest.approx(1.0)


def test_slowest_member_sets_the_duration() -> None:
    """A task needing arm and scan: the team B+S takes the slower of the two durations."""
    p = project(
        {
            "t": Task(
                duration_hours=1.0,
                duration_hours_by_type={"B": 0.5, "S": 1.5},
                requires=["arm", "scan"],
            ),
            "u": Task(duration_hours=0.25, requires=["cargo"], after=["t"]),
        },
        {"A": 1, "B": 1, "S": 1},
    )
    bigm, _ = both(p)
    assert bigm.plan is not None
    t = bigm.plan.by_id["t"]
    assert sorted(t.robots) == ["B-1", "S-1"]
    assert t.end_hours - t.start_hours == pytest.approx(1.5)


def test_robots_down_and_unstaffable() -> None:
    """A down robot is never used; with no robot left for a task the result is infeasible."""
    tasks = {"t": Task(duration_hours=1.0, requires=["cargo"])}
    bigm, _ = both(project(tasks, {"A": 2}, robots_down=["A-1"]))
    assert bigm.plan is not None
    assert bigm.plan.by_id["t"].robots == ["A-2"]
    none = solve_bigm(project(tasks, {"A": 1}, robots_down=["A-1"]), OPTIONS)
    assert none.status == Status.INFEASIBLE
    assert "t" in none.message
    assert none.plan is None


def test_infeasible_windows_and_conflict() -> None:
    """Each deadline holds alone, but the conflict cannot fit both before 1.5 h."""
    p = project(
        {
            "a": Task(duration_hours=1.0, requires=["cargo"], deadline_hours=1.5),
            "b": Task(duration_hours=1.0, requires=["cargo"], deadline_hours=1.5),
        },
        {"A": 2},
        conflicts=[("a", "b")],
    )
    bigm = solve_bigm(p, OPTIONS)
    assert bigm.status == Status.INFEASIBLE
    assert bigm.message
    assert solve(p, OPTIONS).status == Status.INFEASIBLE


def test_no_fleet_is_an_input_error() -> None:
    p = Project(
        robot_types={"A": RobotType(capabilities=["cargo"])},
        tasks={"t": Task(duration_hours=1.0, requires=["cargo"])},
    )
    with pytest.raises(InputError, match="fleet"):
        solve_bigm(p)


def test_lexicographic_matches_pooled() -> None:
    """Makespan first, then the rest: both models agree on the case study's smaller cousin."""
    p = project(
        {
            "a": Task(duration_hours=1.0, requires=["cargo"]),
            "b": Task(duration_hours=1.0, requires={"cargo": 2}, after=["a"]),
            "c": Task(duration_hours=0.5, requires=["arm"]),
            "d": Task(duration_hours=0.5, requires=["scan"], after=["c"]),
        },
        {"A": 1, "B": 1, "S": 1},
    )
    both(p, OPTIONS.model_copy(update={"lexicographic": True}))


REPLAN = project(
    {
        "t1": Task(duration_hours=1.0, requires=["cargo"]),
        "t2": Task(duration_hours=1.0, requires=["cargo"], after=["t1"]),
        "t3": Task(duration_hours=1.0, requires=["cargo"], release_hours=2.5),
    },
    {"A": 1},
)
OLD = Plan(
    tasks=[
        Assignment(id="t1", start_hours=0.0, end_hours=1.0, robots=["A-1"]),
        Assignment(id="t3", start_hours=1.0, end_hours=2.0, robots=["A-1"]),
        Assignment(id="t2", start_hours=2.0, end_hours=3.0, robots=["A-1"]),
    ]
)


def test_replan_keeps_frozen_task_and_moves_the_rest() -> None:
    """At 0.5 h t1 is running: it keeps its time and robot; t3 now waits for its release.

    t2 moves only half-way forward (1.5 h): that costs 0.5 h of sum(end) but saves 1 h of
    |d start| + |d end| against the old plan, and still clears the robot for t3 at 2.5 h.
    """
    bigm, _ = both(REPLAN, previous=OLD, at_hours=0.5)
    assert bigm.plan is not None
    by = bigm.plan.by_id
    assert by["t1"] == OLD.by_id["t1"]
    assert (by["t2"].start_hours, by["t3"].start_hours) == (1.5, 2.5)
    assert bigm.makespan_hours == pytest.approx(3.5)
    same = replan_bigm(REPLAN, OLD, 0.5, OPTIONS)
    assert same.objective == pytest.approx(bigm.objective)


def test_replan_with_robot_swap_penalty() -> None:
    """The old plan used A-2, now down: the team change is paid, started work is kept."""
    p = REPLAN.model_copy(update={"fleet": {"A": 2}})
    p = Project.model_validate({**p.model_dump(), "robots_down": ["A-2"]})
    old = Plan(
        tasks=[
            Assignment(id="t1", start_hours=0.0, end_hours=1.0, robots=["A-1"]),
            Assignment(id="t3", start_hours=2.5, end_hours=3.5, robots=["A-2"]),
            Assignment(id="t2", start_hours=1.0, end_hours=2.0, robots=["A-1"]),
        ]
    )
    bigm, _ = both(p, previous=old, at_hours=0.5)
    assert bigm.plan is not None
    assert bigm.plan.by_id["t3"].robots == ["A-1"]


def test_duration_is_exact_even_when_a_late_end_is_rewarded() -> None:
    """A strong |d end| penalty rewards stretching a task to its old end; the model must not.

    The old plan had A on t from 1 h to 3 h; A now takes 1 h, B still 2 h. Ending at 3 h with
    A would need a 2 h duration, which A's team does not take: the optimum switches to B
    (paying the robot change) rather than stretching A's task.
    """
    p = project(
        {
            "t0": Task(duration_hours=1.0, requires=["scan"]),
            "t": Task(
                duration_hours=1.0,
                duration_hours_by_type={"B": 2.0},
                requires=["cargo"],
                after=["t0"],
            ),
        },
        {"A": 1, "B": 1, "S": 1},
    )
    old = Plan(
        tasks=[
            Assignment(id="t0", start_hours=0.0, end_hours=1.0, robots=["S-1"]),
            Assignment(id="t", start_hours=1.0, end_hours=3.0, robots=["A-1"]),
        ]
    )
    weights = Weights(makespan=0.0, time_change=50.0, assignment_change=1.0)
    options = OPTIONS.model_copy(update={"weights": weights})
    bigm, _ = both(p, options, previous=old, at_hours=0.5)
    assert bigm.plan is not None
    t = bigm.plan.by_id["t"]
    assert t.robots == ["B-1"]
    assert (t.start_hours, t.end_hours) == (1.0, 3.0)
    assert bigm.objective == pytest.approx(1 + 3 + 2 + 2)


def test_bigm_refuses_one_unit_per_robot_projects() -> None:
    project = Project.model_validate(
        {
            "robot_types": {"A": {"capabilities": ["x", "y"], "count": 2}},
            "tasks": {"t": {"duration_hours": 1, "requires": ["x", "y"]}},
            "capability_mode": "one_per_robot",
        }
    )
    with pytest.raises(InputError, match="capability_mode"):
        solve_bigm(project)
