"""Pooled CP-SAT solver: proven optima against independent results, windows, conflicts, errors."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import pytest

from sitetwin.changes import AddConflict, RobotDown, SetDeadline, apply
from sitetwin.domain import Project, load_project, paper_case_study, paper_catalogue
from sitetwin.domain.coverage import team_covers
from sitetwin.errors import InputError, UncoverableTaskError
from sitetwin.plan.check import assert_valid, check
from sitetwin.solver import SolveOptions, Status, Weights, solve

SCENARIOS = Path(__file__).parent / "data" / "paper-scenarios"
EXPECTED = list(csv.DictReader((SCENARIOS / "expected.csv").read_text().splitlines()))
MAKESPAN_ONLY = SolveOptions(weights=Weights(sum_end=0, team_size=0), time_limit_s=30)


def test_case_study_is_proven_optimal_at_5_25_hours() -> None:
    project = paper_case_study()
    result = solve(project)
    assert result.status is Status.OPTIMAL
    assert result.makespan_hours == pytest.approx(5.25)
    assert result.objective == pytest.approx(result.bound)
    assert result.gap == pytest.approx(0)
    assert result.plan is not None
    assert_valid(project, result.plan)
    assert result.size.variables > 0 and result.wall_s > 0


@pytest.mark.parametrize("row", EXPECTED, ids=[r["file"] for r in EXPECTED])
def test_minimum_makespan_matches_the_independent_model(row: dict[str, str]) -> None:
    project = load_project(SCENARIOS / row["file"])
    assert len(project.tasks) == int(row["tasks"])
    result = solve(project, MAKESPAN_ONLY)
    assert result.status is Status.OPTIMAL
    assert result.makespan_hours == pytest.approx(float(row["min_makespan_hours"]))
    assert result.objective == pytest.approx(1000 * float(row["min_makespan_hours"]))
    assert result.bound == pytest.approx(result.objective)
    assert result.plan is not None
    assert_valid(project, result.plan)


def test_lexicographic_keeps_the_minimum_makespan_and_is_no_worse_after_it() -> None:
    project = paper_case_study()
    weighted = solve(project)
    lexi = solve(project, SolveOptions(lexicographic=True))
    assert lexi.status is Status.OPTIMAL
    assert lexi.makespan_hours == pytest.approx(5.25)
    assert lexi.objective == pytest.approx(weighted.objective)


def test_coarser_time_unit_gives_the_same_plan_length() -> None:
    result = solve(paper_case_study(), SolveOptions(time_unit_hours=0.25))
    assert result.status is Status.OPTIMAL
    assert result.makespan_hours == pytest.approx(5.25)


def _project(**overrides: Any) -> Project:
    data: dict[str, Any] = {
        "robot_types": {
            "C": {"capabilities": {"cargo": 1}, "count": 2},
            "H": {"capabilities": {"lift": 1, "grip": 1}, "count": 1},
            "G": {"capabilities": {"grip": 1}, "count": 1},
        },
        "tasks": {
            "move": {"duration_hours": 0.5, "requires": {"cargo": 2}},
            "lift": {"duration_hours": 1, "requires": ["lift"], "after": ["move"]},
            "fix": {"duration_hours": 1, "requires": ["grip"], "duration_hours_by_type": {"H": 2}},
        },
    }
    data.update(overrides)
    return Project.model_validate(data)


def test_amounts_teams_and_per_type_durations() -> None:
    project = _project()
    result = solve(project)
    assert result.status is Status.OPTIMAL and result.plan is not None
    plan = result.plan.by_id
    assert sorted(plan["move"].robots) == ["C-1", "C-2"], "two cargo units need two robots"
    assert plan["fix"].robots == ["G-1"], "the faster gripper robot does it"
    assert result.makespan_hours == pytest.approx(1.5)
    assert_valid(project, result.plan)


def test_robot_down_moves_work_to_the_slower_robot() -> None:
    project = apply(_project(), [RobotDown(robot="G-1")])
    result = solve(project)
    assert result.plan is not None
    assert result.plan.by_id["fix"].robots == ["H-1"]
    assert result.plan.by_id["fix"].end_hours - result.plan.by_id["fix"].start_hours == 2
    assert_valid(project, result.plan)


def test_conflicts_serialise_tasks() -> None:
    project = _project(conflicts=[["move", "fix"]])
    result = solve(project)
    assert result.plan is not None
    move, fix = result.plan.by_id["move"], result.plan.by_id["fix"]
    assert move.end_hours <= fix.start_hours or fix.end_hours <= move.start_hours
    assert_valid(project, result.plan)


def test_infeasible_names_the_windows_and_conflicts_that_clash() -> None:
    project = apply(
        _project(),
        [SetDeadline(task="lift", hours=1.5), SetDeadline(task="fix", hours=1),
         AddConflict(tasks=("move", "fix"))],
    )  # fmt: skip
    result = solve(project)
    assert result.status is Status.INFEASIBLE and result.plan is None
    assert "conflict move/fix" in result.message
    assert "deadline of lift" in result.message or "deadline of fix" in result.message


def test_infeasible_when_every_capable_robot_is_down() -> None:
    project = apply(_project(), [RobotDown(robot="H-1")])
    result = solve(project)
    assert result.status is Status.INFEASIBLE
    assert "lift" in result.message and "down" in result.message


def test_a_task_needing_no_robot_just_takes_time() -> None:
    """E.g. concrete curing: it has a duration and precedences but no team."""
    project = _project(
        tasks={
            "pour": {"duration_hours": 1, "requires": ["lift"]},
            "cure": {"duration_hours": 2, "requires": {}, "after": ["pour"]},
            "strip": {"duration_hours": 0.5, "requires": ["lift"], "after": ["cure"]},
        }
    )
    result = solve(project)
    assert result.plan is not None
    assert result.plan.by_id["cure"].robots == []
    assert result.makespan_hours == pytest.approx(3.5)
    assert_valid(project, result.plan)


def test_a_catalogue_without_fleet_is_a_clear_input_error() -> None:
    with pytest.raises(InputError, match="fleet"):
        solve(paper_catalogue())


def _skills(mode: str) -> Project:
    return Project.model_validate(
        {
            "robot_types": {
                "A": {"capabilities": ["x", "y"], "count": 1},
                "B": {"capabilities": ["x"], "count": 1},
            },
            "tasks": {
                "both": {"duration_hours": 1, "requires": ["x", "y"]},
                "x2": {"duration_hours": 1, "requires": {"x": 2}, "after": ["both"]},
            },
            "capability_mode": mode,
        }
    )


def test_one_unit_per_robot_needs_a_robot_per_capability_unit() -> None:
    """The MSPSP rule: a robot with two skills still covers only one unit of a task."""
    amounts = solve(_skills("amounts"))
    assert amounts.plan is not None
    assert amounts.plan.by_id["both"].robots == ["A-1"]
    units_project = _skills("one_per_robot")
    units = solve(units_project)
    assert units.status is Status.OPTIMAL and units.plan is not None
    assert sorted(units.plan.by_id["both"].robots) == ["A-1", "B-1"]
    assert sorted(units.plan.by_id["x2"].robots) == ["A-1", "B-1"]
    assert_valid(units_project, units.plan)
    lone = units.plan.model_copy(
        update={"tasks": [a.model_copy(update={"robots": ["A-1"]}) if a.id == "both" else a
                          for a in units.plan.tasks]}
    )  # fmt: skip
    assert [v.kind.value for v in check(units_project, lone)] == ["coverage"]


def test_one_unit_per_robot_validation_counts_robots_not_amounts() -> None:
    with pytest.raises(UncoverableTaskError, match="one unit per robot"):
        Project.model_validate(
            {
                "robot_types": {"A": {"capabilities": ["x", "y"], "count": 1}},
                "tasks": {"t": {"duration_hours": 1, "requires": ["x", "y"]}},
                "capability_mode": "one_per_robot",
            }
        )


def test_team_covers_is_a_matching_under_one_unit_per_robot() -> None:
    caps = {"A": {"x": 1, "y": 1}, "B": {"x": 1}, "C": {"y": 1, "z": 1}}
    assert team_covers({"x": 1, "y": 1}, {"A": 1}, caps, "amounts")
    assert not team_covers({"x": 1, "y": 1}, {"A": 1}, caps, "one_per_robot")
    assert team_covers({"x": 1, "y": 1}, {"A": 1, "B": 1}, caps, "one_per_robot")
    assert team_covers({"x": 1, "y": 1, "z": 1}, {"A": 1, "B": 1, "C": 1}, caps, "one_per_robot")
    # B must take x so that A is free for y: needs re-routing, not a greedy pick.
    assert team_covers({"y": 1, "x": 1}, {"A": 1, "B": 1}, caps, "one_per_robot")
    assert not team_covers({"x": 2, "z": 1}, {"A": 1, "C": 1}, caps, "one_per_robot")
