"""The greedy fallback replan is feasible: it passes the same checker as solver plans."""

from __future__ import annotations

from itertools import combinations

import pytest

from sitetwin.changes import AddConflict, RobotDown, SetDeadline, apply
from sitetwin.domain import paper_case_study
from sitetwin.domain.catalogue import PAPER_CONFLICT_SET
from sitetwin.plan.check import check
from sitetwin.solver import SolveOptions, solve
from sitetwin.twin.repair import greedy_replan

OPTIONS = SolveOptions(workers=1)


@pytest.mark.parametrize("at", [0.0, 0.6, 1.3, 3.0])
def test_greedy_replans_pass_the_checker(at: float) -> None:
    site = paper_case_study()
    conflicts = [
        AddConflict(tasks=(a, b))
        for a, b in combinations(PAPER_CONFLICT_SET, 2)
        if a in site.tasks and b in site.tasks
    ]
    site = apply(site, conflicts)
    before = solve(site, OPTIONS).plan
    assert before is not None
    broken = apply(site, [RobotDown(robot="R2-1")])
    plan = greedy_replan(broken, OPTIONS, before, at)
    assert plan is not None
    assert check(broken, plan, previous=before, at_hours=at) == []
    assert all("R2-1" not in a.robots for a in plan.tasks if a.start_hours >= at)


def test_no_greedy_plan_when_no_robot_can_do_a_task() -> None:
    site = paper_case_study()
    before = solve(site, OPTIONS).plan
    assert before is not None
    no_painter = apply(site, [RobotDown(robot="R6-1")])
    assert greedy_replan(no_painter, OPTIONS, before, 0.5) is None


def test_a_greedy_plan_can_miss_a_deadline_and_the_checker_says_so() -> None:
    site = apply(paper_case_study(), [SetDeadline(task="T11", hours=5.25)])
    before = solve(site, OPTIONS).plan
    assert before is not None
    slow = apply(site, [RobotDown(robot="R2-1")])  # one heavy robot left for 6.5 h of work
    plan = greedy_replan(slow, OPTIONS, before, 0.5)
    assert plan is not None
    found = check(slow, plan, previous=before, at_hours=0.5)
    assert [v.kind.value for v in found] == ["deadline"] and found[0].tasks == ("T11",)
