"""The harness catches what it must: broken plans, raising solvers, solvers that disagree."""

from __future__ import annotations

import json
from functools import partial
from pathlib import Path

import pytest
from typer.testing import CliRunner

from sitetwin.bench import Case, Problem, RunConfig, run_cases
from sitetwin.bench import solvers as bench_solvers
from sitetwin.bench.harness import Solver, run_case
from sitetwin.bench.paper import build_problem
from sitetwin.bench.stats import percentile, summarize
from sitetwin.changes import RobotDown, apply
from sitetwin.cli import app
from sitetwin.domain import Assignment, Plan, Project, load_plan, load_project
from sitetwin.plan.check import check
from sitetwin.solver import Result, SolveOptions, solve

OPTIONS = SolveOptions(time_limit_s=10, workers=1)


def broken(
    project: Project,
    options: SolveOptions | None = None,
    *,
    previous: Plan | None = None,
    at_hours: float | None = None,
) -> Result:
    """A real plan with every task moved to time 0: precedences and robot overlaps break."""
    result = solve(project, options, previous=previous, at_hours=at_hours)
    assert result.plan is not None
    moved = [
        Assignment(id=a.id, start_hours=0.0, end_hours=a.end_hours - a.start_hours, robots=a.robots)
        for a in result.plan.tasks
    ]
    return result.model_copy(update={"plan": Plan(tasks=moved)})


def raising(
    project: Project,
    options: SolveOptions | None = None,  # noqa: ARG001 - the SolveFn signature
    *,
    previous: Plan | None = None,  # noqa: ARG001
    at_hours: float | None = None,  # noqa: ARG001
) -> Result:
    raise RuntimeError(f"solver exploded on {len(project.tasks)} tasks")


def cheating(
    project: Project,
    options: SolveOptions | None = None,
    *,
    previous: Plan | None = None,
    at_hours: float | None = None,
) -> Result:
    """Claims optimality with a better objective than the truth."""
    result = solve(project, options, previous=previous, at_hours=at_hours)
    assert result.objective is not None
    return result.model_copy(update={"objective": result.objective - 1, "bound": 0.0})


def _cases(n: int = 1) -> list[Case]:
    return [Case(f"o-{k}", "original", partial(build_problem, "original", 25, k)) for k in range(n)]


def test_a_good_run_passes_and_summarises() -> None:
    outcome = run_cases(_cases(2), RunConfig(options=OPTIONS))
    assert outcome.ok
    assert [r.name for r in outcome.records] == ["o-0", "o-1"]
    r = outcome.records[0]
    assert r.main is not None
    assert r.main.status == "optimal"
    assert r.main.violations == []
    assert r.tasks == 14
    assert r.artifacts is None
    (fam,) = summarize(outcome.records)
    assert fam.main is not None
    assert (fam.n, fam.failed, fam.main.optimal) == (2, 0, 2)
    assert fam.tasks == (14, 14)


def test_a_broken_plan_fails_the_run_and_keeps_the_evidence() -> None:
    outcome = run_cases(_cases(), RunConfig(options=OPTIONS, main=Solver("broken", broken)))
    assert not outcome.ok
    (r,) = outcome.failures
    assert r.main is not None
    assert r.main.violations
    assert any("[precedence]" in v for v in r.main.violations)
    assert "plan breaks" in r.failures[0]
    assert r.artifacts is not None
    assert check(r.artifacts.project, r.artifacts.plans["broken"])


def test_a_raising_solver_is_a_failure_not_a_crash() -> None:
    r = run_case(_cases()[0], RunConfig(options=OPTIONS, main=Solver("raising", raising)))
    assert r.failures == ["raising: raised RuntimeError: solver exploded on 14 tasks"]
    assert r.main is None


def test_a_build_error_is_a_failure() -> None:
    case = Case("bad", "replan", partial(build_problem, "nope", 0, 0))
    r = run_case(case, RunConfig(options=OPTIONS))
    assert r.failures == ["build: ValueError: no static project for family 'nope'"]


def test_two_solvers_that_disagree_fail() -> None:
    config = RunConfig(options=OPTIONS, other=Solver("cheating", cheating))
    r = run_case(_cases()[0], config)
    assert r.objectives_agree is False
    assert any("optimal objectives differ" in f for f in r.failures)
    assert r.time_ratio is not None


def test_an_infeasible_answer_to_a_feasible_problem_fails() -> None:
    def infeasible_case(options: SolveOptions) -> Problem:
        p = build_problem("original", 25, 0, options)
        return Problem(project=apply(p.project, [RobotDown(robot="R7-1")]), feasible=True)

    r = run_case(Case("x", "original", infeasible_case), RunConfig(options=OPTIONS))
    assert any("infeasible, but the problem is feasible" in f for f in r.failures)


def test_percentile_is_nearest_rank() -> None:
    values = [float(v) for v in range(1, 101)]
    assert percentile(values, 95) == 95.0
    assert percentile([3.0], 95) == 3.0
    assert percentile([1.0, 2.0], 50) == 1.0


def test_cli_exits_non_zero_when_a_plan_is_broken(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(bench_solvers.SOLVERS, "pooled", broken)
    out = tmp_path / "out"
    args = ["bench", "paper", "--family", "original", "--n", "1", "--seed", "25"]
    result = CliRunner().invoke(app, [*args, "--workers", "1", "--out", str(out)])
    assert result.exit_code == 1, result.output
    report = json.loads((out / "report.json").read_text())
    assert report["ok"] is False
    assert report["failed"] == ["original-0000"]
    (record,) = report["records"]
    assert record["violations"]
    assert "## Failures (1)" in (out / "report.md").read_text()
    saved = out / "plans" / "original-0000"
    assert check(load_project(saved / "project.json"), load_plan(saved / "plan-pooled.json"))


def test_cli_rejects_unknown_compare_solver(tmp_path: Path) -> None:
    args = ["bench", "paper", "--n", "1", "--compare", "nope", "--out", str(tmp_path)]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 2
    assert "unknown solver 'nope'" in result.output
