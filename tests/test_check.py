"""The plan checker: a valid hand-made plan passes, and each rule is caught on its own."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import dataclass
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sitetwin.domain import Assignment, Plan, Project, RobotType, Task, paper_case_study
from sitetwin.domain.validation import topological_order
from sitetwin.errors import SiteTwinError
from sitetwin.plan import (
    PlanViolationError,
    Violation,
    ViolationKind,
    assert_valid,
    check,
)

K = ViolationKind


def small_project(**update: Any) -> Project:
    """Four robots (A-1, A-2, B-1, S-1), six tasks exercising amounts, windows and a conflict."""
    base = Project(
        name="small",
        robot_types={
            "A": RobotType(capabilities=["lift"]),
            "B": RobotType(capabilities=["lift", "weld"]),
            "S": RobotType(capabilities=["scan"]),
        },
        tasks={
            "t1": Task(duration_hours=1.0, requires=["lift"]),
            "t2": Task(duration_hours=2.0, requires={"lift": 2}, after=["t1"]),
            "t3": Task(duration_hours=1.0, duration_hours_by_type={"B": 1.5}, requires=["weld"]),
            "t4": Task(duration_hours=0.5, requires=["scan"], after=["t3"]),
            "t5": Task(
                duration_hours=1.0, requires=["scan"], release_hours=2.5, deadline_hours=4.0
            ),
            "t6": Task(duration_hours=0.5, requires=["lift"]),
        },
        conflicts=[("t6", "t5")],
        fleet={"A": 2, "B": 1, "S": 1},
    )
    if not update:
        return base
    data = base.model_dump()
    data.update(update)
    return Project.model_validate(data)


def with_task(project: Project, tid: str, **update: Any) -> Project:
    """The project with one task's fields replaced (validated again)."""
    tasks = dict(project.tasks)
    tasks[tid] = Task.model_validate({**tasks[tid].model_dump(), **update})
    return small_project(tasks={t: task.model_dump() for t, task in tasks.items()})


def a(tid: str, start: float, end: float, *robots: str) -> Assignment:
    return Assignment(id=tid, start_hours=start, end_hours=end, robots=list(robots))


VALID = Plan(
    tasks=[
        a("t1", 0.0, 1.0, "A-1"),
        a("t2", 1.0, 3.0, "A-1", "A-2"),
        a("t3", 0.0, 1.5, "B-1"),
        a("t4", 2.0, 2.5, "S-1"),
        a("t5", 2.5, 3.5, "S-1"),
        a("t6", 1.5, 2.0, "B-1"),
    ]
)


def replaced(plan: Plan, *entries: Assignment) -> Plan:
    """``plan`` with the entries of the same ids replaced, order kept."""
    new = {e.id: e for e in entries}
    return Plan(tasks=[new.get(x.id, x) for x in plan.tasks])


def without(plan: Plan, tid: str) -> Plan:
    return Plan(tasks=[x for x in plan.tasks if x.id != tid])


def plus(plan: Plan, *entries: Assignment) -> Plan:
    return Plan(tasks=[*plan.tasks, *entries])


def greedy_plan(project: Project) -> Plan:
    """A valid but naive plan: topological order, one robot whose type covers the task alone."""
    free = {r.id: 0.0 for r in project.robots}
    done: dict[str, Assignment] = {}
    order = topological_order({t: task.after for t, task in project.tasks.items()})
    for tid in order:
        task = project.tasks[tid]
        able = [
            r
            for r in project.robots
            if all(
                project.robot_types[r.type].capabilities.get(c, 0) >= n
                for c, n in task.requires.items()
            )
        ]
        robot = min(able, key=lambda r: (free[r.id], r.id))
        ready = max([task.release_hours, *(done[p].end_hours for p in task.after)])
        start = max(ready, free[robot.id])
        end = start + task.duration_for({robot.type})
        free[robot.id] = end
        done[tid] = a(tid, start, end, robot.id)
    return Plan(tasks=[done[t] for t in project.tasks])


PAPER = paper_case_study()
PAPER_PLAN = greedy_plan(PAPER)


# --- valid plans -------------------------------------------------------------------------------


def test_hand_made_plan_is_valid() -> None:
    assert check(small_project(), VALID) == []
    assert_valid(small_project(), VALID)


def test_touching_intervals_are_fine() -> None:
    """End == start is no overlap, for robots and conflicts alike (t6 ends as t5 starts)."""
    plan = replaced(VALID, a("t6", 2.0, 2.5, "B-1"))
    assert check(small_project(), plan) == []


def test_bigger_team_than_needed_is_valid() -> None:
    plan = replaced(VALID, a("t1", 0.0, 1.0, "A-1", "A-2"))
    assert check(small_project(), plan) == []


def test_greedy_paper_plan_is_valid() -> None:
    assert len(PAPER_PLAN.tasks) == len(PAPER.tasks) == 18
    assert check(PAPER, PAPER_PLAN) == []


def test_paper_plan_serial_on_one_robot_is_caught() -> None:
    """Moving every cargo task onto R1-1 at time 0 makes it overlap with itself."""
    cargo = [x.id for x in PAPER_PLAN.tasks if "cargo" in PAPER.tasks[x.id].requires]
    plan = replaced(PAPER_PLAN, *(a(t, 0.0, 0.25, "R1-1") for t in cargo))
    kinds = {v.kind for v in check(PAPER, plan)}
    assert K.ROBOT_OVERLAP in kinds


# --- one broken rule at a time ----------------------------------------------------------------


@dataclass(frozen=True)
class Case:
    name: str
    plan: Plan
    kind: ViolationKind
    tasks: tuple[str, ...]
    robots: tuple[str, ...] = ()
    project: Project | None = None


CASES = [
    Case("missing", without(VALID, "t6"), K.MISSING_TASK, ("t6",)),
    Case("duplicate", plus(VALID, a("t6", 1.5, 2.0, "B-1")), K.DUPLICATE_TASK, ("t6",)),
    Case("unknown task", plus(VALID, a("t9", 10.0, 11.0, "S-1")), K.UNKNOWN_TASK, ("t9",)),
    Case("empty team", replaced(VALID, a("t4", 2.0, 2.5)), K.EMPTY_TEAM, ("t4",)),
    Case(
        "unknown robot",
        replaced(VALID, a("t4", 2.0, 2.5, "S-1", "X-9")),
        K.UNKNOWN_ROBOT,
        ("t4",),
        ("X-9",),
    ),
    Case(
        "robot twice",
        replaced(VALID, a("t4", 2.0, 2.5, "S-1", "S-1")),
        K.DUPLICATE_ROBOT,
        ("t4",),
        ("S-1",),
    ),
    Case("coverage", replaced(VALID, a("t2", 1.0, 3.0, "A-1")), K.COVERAGE, ("t2",), ("A-1",)),
    Case(
        "duration by slowest type",
        replaced(VALID, a("t3", 0.0, 1.0, "B-1")),
        K.DURATION,
        ("t3",),
        ("B-1",),
    ),
    Case(
        "duration too long",
        replaced(VALID, a("t4", 2.0, 2.4, "S-1")),
        K.DURATION,
        ("t4",),
        ("S-1",),
    ),
    Case("negative start", replaced(VALID, a("t3", -0.5, 1.0, "B-1")), K.NEGATIVE_START, ("t3",)),
    Case("release", replaced(VALID, a("t5", 0.5, 1.5, "S-1")), K.RELEASE, ("t5",)),
    Case("deadline", replaced(VALID, a("t5", 3.2, 4.2, "S-1")), K.DEADLINE, ("t5",)),
    Case("precedence", replaced(VALID, a("t4", 1.2, 1.7, "S-1")), K.PRECEDENCE, ("t3", "t4")),
    Case(
        "robot overlap",
        replaced(VALID, a("t4", 2.2, 2.7, "S-1")),
        K.ROBOT_OVERLAP,
        ("t4", "t5"),
        ("S-1",),
    ),
    Case("conflict", replaced(VALID, a("t6", 2.6, 3.1, "B-1")), K.CONFLICT, ("t6", "t5")),
    Case(
        "robot down",
        VALID,
        K.ROBOT_DOWN,
        ("t2",),
        ("A-2",),
        project=small_project(robots_down=["A-2"]),
    ),
]


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_each_rule_alone(case: Case) -> None:
    found = check(case.project or small_project(), case.plan)
    assert [(v.kind, v.tasks, v.robots) for v in found] == [(case.kind, case.tasks, case.robots)]
    (v,) = found
    assert "\n" not in v.message
    for tid in case.tasks:
        assert tid in v.message
    for rid in case.robots:
        assert rid in v.message


def test_two_robots_overlapping_on_one_task_pair_is_one_violation() -> None:
    plan = replaced(VALID, a("t6", 2.0, 2.5, "A-1", "A-2"))
    (v,) = check(small_project(), plan)
    assert (v.kind, v.tasks, v.robots) == (K.ROBOT_OVERLAP, ("t2", "t6"), ("A-1", "A-2"))


def test_messages_name_times_in_hours() -> None:
    (v,) = check(small_project(), replaced(VALID, a("t4", 1.2, 1.7, "S-1")))
    assert v.message == "task t4 starts at 1.2 h, before its predecessor t3 ends at 1.5 h"
    (v,) = check(small_project(), replaced(VALID, a("t2", 1.0, 3.0, "A-1")))
    assert v.message == "task t2 lacks lift x2 (has 1) with team A-1"


def test_missing_capability_is_named() -> None:
    plan = replaced(VALID, a("t3", 0.0, 1.0, "A-2"))  # A-2 is free then but cannot weld
    found = check(small_project(), plan)
    coverage = [v for v in found if v.kind == K.COVERAGE]
    assert [v.tasks for v in coverage] == [("t3",)]
    assert "weld" in coverage[0].message


def test_everything_broken_at_once_is_reported_in_kind_order() -> None:
    plan = Plan(tasks=[a("t1", -1.0, 5.0, "A-1", "A-1", "Q-1"), a("zz", 0.0, 1.0)])
    kinds = [v.kind for v in check(small_project(), plan)]
    assert kinds == sorted(kinds, key=list(ViolationKind).index)
    assert {K.MISSING_TASK, K.UNKNOWN_TASK, K.DUPLICATE_ROBOT, K.UNKNOWN_ROBOT} <= set(kinds)
    assert {K.DURATION, K.NEGATIVE_START} <= set(kinds)


# --- replanning ---------------------------------------------------------------------------------


def test_replan_keeping_everything_is_valid() -> None:
    assert check(small_project(), VALID, previous=VALID, at_hours=1.2) == []


def test_frozen_task_moved_is_caught() -> None:
    plan = replaced(VALID, a("t2", 1.1, 3.1, "A-1", "A-2"))
    assert check(small_project(), plan) == []  # fine as a fresh plan
    (v,) = check(small_project(), plan, previous=VALID, at_hours=1.2)
    assert (v.kind, v.tasks) == (K.FROZEN_CHANGED, ("t2",))
    assert "was 1-3 h" in v.message
    assert "now 1.1-3.1 h" in v.message


def test_frozen_task_with_other_robots_is_caught() -> None:
    plan = replaced(VALID, a("t1", 0.0, 1.0, "A-2"))
    assert check(small_project(), plan) == []
    (v,) = check(small_project(), plan, previous=VALID, at_hours=1.2)
    assert (v.kind, v.tasks, v.robots) == (K.FROZEN_CHANGED, ("t1",), ("A-1", "A-2"))


def test_unfrozen_task_before_replan_time_is_caught() -> None:
    previous = replaced(VALID, a("t4", 3.5, 4.0, "S-1"))
    plan = replaced(VALID, a("t4", 1.6, 2.1, "S-1"))
    assert check(small_project(), plan) == []
    (v,) = check(small_project(), plan, previous=previous, at_hours=1.8)
    assert (v.kind, v.tasks) == (K.BEFORE_REPLAN, ("t4",))


def test_finished_task_on_a_robot_now_down_is_a_fact() -> None:
    """t1 finished on A-1 before A-1 broke: fine. Ongoing t2 on A-1 restarts, so it is not."""
    project = small_project(robots_down=["A-1"])
    found = check(project, VALID, previous=VALID, at_hours=1.2)
    assert [(v.kind, v.tasks) for v in found] == [
        (K.ROBOT_DOWN, ("t2",)),
        (K.BEFORE_REPLAN, ("t2",)),
    ]


@pytest.mark.parametrize(
    ("update", "kind"),
    [({"release_hours": 0.5}, K.RELEASE), ({"deadline_hours": 1.2}, K.DEADLINE)],
)
def test_frozen_task_skips_windows(update: dict[str, float], kind: ViolationKind) -> None:
    project = with_task(small_project(), "t3", **update)
    assert [(v.kind, v.tasks) for v in check(project, VALID)] == [(kind, ("t3",))]
    assert check(project, VALID, previous=VALID, at_hours=1.2) == []


def test_frozen_tasks_still_count_for_precedence_and_overlap() -> None:
    plan = replaced(VALID, a("t4", 1.3, 1.8, "S-1"))
    (v,) = check(small_project(), plan, previous=VALID, at_hours=1.2)
    assert (v.kind, v.tasks) == (K.PRECEDENCE, ("t3", "t4"))
    plan = replaced(VALID, a("t6", 1.3, 1.8, "B-1"))
    (v,) = check(small_project(), plan, previous=VALID, at_hours=1.2)
    assert (v.kind, v.tasks, v.robots) == (K.ROBOT_OVERLAP, ("t3", "t6"), ("B-1",))


def test_replan_needs_both_previous_and_time() -> None:
    with pytest.raises(ValueError, match="both"):
        check(small_project(), VALID, previous=VALID)
    with pytest.raises(ValueError, match="both"):
        check(small_project(), VALID, at_hours=1.0)


# --- every kind is exercised, errors, model --------------------------------------------------


def test_every_kind_has_a_test() -> None:
    covered = {c.kind for c in CASES} | {K.FROZEN_CHANGED, K.BEFORE_REPLAN}
    assert covered == set(ViolationKind)


def test_assert_valid_raises_listing_every_violation() -> None:
    plan = replaced(VALID, a("t4", 1.2, 1.7, "S-1"), a("t5", 3.2, 4.2, "S-1"))
    with pytest.raises(PlanViolationError) as info:
        assert_valid(small_project(), plan)
    err = info.value
    assert isinstance(err, SiteTwinError)
    assert [v.kind for v in err.violations] == [K.DEADLINE, K.PRECEDENCE]
    text = str(err)
    assert text.startswith("plan breaks 2 rules: ")
    assert "[deadline] task t5 ends at 4.2 h" in text
    assert "[precedence] task t4" in text
    assert "\n" not in text


def test_assert_valid_checks_replans_too() -> None:
    plan = replaced(VALID, a("t2", 1.1, 3.1, "A-1", "A-2"))
    assert_valid(small_project(), plan)
    with pytest.raises(PlanViolationError, match="frozen task t2 changed"):
        assert_valid(small_project(), plan, previous=VALID, at_hours=1.2)


def test_violation_is_frozen_and_serialisable() -> None:
    v = Violation(kind=K.MISSING_TASK, tasks=("t1",), message="task t1 is not in the plan")
    with pytest.raises(ValueError, match="frozen"):
        v.message = "x"  # type: ignore[misc]
    assert str(v) == v.message
    data = v.model_dump(mode="json")
    assert data == {
        "kind": "missing_task",
        "tasks": ["t1"],
        "robots": [],
        "message": "task t1 is not in the plan",
    }
    assert Violation.model_validate(data) == v


def test_checker_does_not_import_the_solver() -> None:
    code = (
        "import sys, sitetwin.plan; "
        "print(sorted(m for m in sys.modules if m.startswith('sitetwin.solver')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


# --- properties ---------------------------------------------------------------------------------


def shifted(plan: Plan, delta: float, only: set[str] | None = None) -> Plan:
    return Plan(
        tasks=[
            x.model_copy(
                update={"start_hours": x.start_hours + delta, "end_hours": x.end_hours + delta}
            )
            if only is None or x.id in only
            else x
            for x in plan.tasks
        ]
    )


SINKS = sorted(t for t, succ in PAPER.successors.items() if not succ)
WITH_PREDECESSORS = sorted(t for t, task in PAPER.tasks.items() if task.after)


@settings(max_examples=60, deadline=None)
@given(delta=st.floats(min_value=0.0, max_value=100.0))
def test_shifting_everything_later_keeps_a_plan_valid(delta: float) -> None:
    assert check(PAPER, shifted(PAPER_PLAN, delta)) == []
    assert check(small_project(), shifted(VALID, delta % 0.5)) == []  # t5 has 0.5 h slack


@settings(max_examples=60, deadline=None)
@given(task=st.sampled_from(SINKS), gap=st.floats(min_value=0.0, max_value=50.0))
def test_moving_a_sink_after_the_end_keeps_a_plan_valid(task: str, gap: float) -> None:
    old = PAPER_PLAN.by_id[task]
    delta = PAPER_PLAN.makespan_hours + gap - old.start_hours
    assert check(PAPER, shifted(PAPER_PLAN, delta, only={task})) == []


@settings(max_examples=80, deadline=None)
@given(
    task=st.sampled_from(sorted(PAPER.tasks)),
    delta=st.floats(min_value=0.01, max_value=5.0),
    sign=st.sampled_from([-1.0, 1.0]),
)
def test_moving_only_a_start_breaks_the_duration(task: str, delta: float, sign: float) -> None:
    old = PAPER_PLAN.by_id[task]
    plan = replaced(
        PAPER_PLAN, old.model_copy(update={"start_hours": old.start_hours + sign * delta})
    )
    found = check(PAPER, plan)
    assert (K.DURATION, (task,)) in [(v.kind, v.tasks) for v in found]
    assert {v.kind for v in found} <= {K.DURATION, K.NEGATIVE_START, K.PRECEDENCE, K.ROBOT_OVERLAP}


@settings(max_examples=80, deadline=None)
@given(task=st.sampled_from(WITH_PREDECESSORS), early=st.floats(min_value=0.01, max_value=3.0))
def test_starting_before_a_predecessor_ends_is_caught(task: str, early: float) -> None:
    pred = max(PAPER.tasks[task].after, key=lambda p: PAPER_PLAN.by_id[p].end_hours)
    old = PAPER_PLAN.by_id[task]
    start = PAPER_PLAN.by_id[pred].end_hours - early
    plan = shifted(PAPER_PLAN, start - old.start_hours, only={task})
    found = check(PAPER, plan)
    assert (K.PRECEDENCE, (pred, task)) in [(v.kind, v.tasks) for v in found]
    assert {v.kind for v in found} <= {K.PRECEDENCE, K.NEGATIVE_START, K.ROBOT_OVERLAP}


@settings(max_examples=40, deadline=None)
@given(order=st.permutations(range(len(VALID.tasks))), delta=st.floats(-1.0, 1.0))
def test_result_does_not_depend_on_plan_order(order: list[int], delta: float) -> None:
    broken = shifted(VALID, delta, only={"t4", "t6"})
    permuted = Plan(tasks=[broken.tasks[i] for i in order])
    assert check(small_project(), permuted) == check(small_project(), broken)


def test_tolerance_absorbs_float_noise() -> None:
    """Hours summed in floating point (0.1 + 0.2 ...) must not trip the checker."""
    start = sum([0.1] * 30)  # 3.0000000000000013
    assert start != 3.0
    plan = replaced(VALID, a("t5", start - 0.5, start + 0.5, "S-1"))
    assert check(small_project(), plan) == []
