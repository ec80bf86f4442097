"""Property: the pooled model and the paper's big-M model have the same optimum.

The pooled model leans on claims (minimal teams keep every optimum, robots of a type are
interchangeable, identical copies may be ordered); the big-M model makes none of them.
On random small projects both must be proven optimal with equal objectives, or both
infeasible, and every plan must pass the independent checker.
"""

from __future__ import annotations

from typing import Any

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from sitetwin.domain import Plan, Project
from sitetwin.errors import InputError
from sitetwin.plan.check import assert_valid
from sitetwin.solver import Result, SolveOptions, Status, Weights, solve
from sitetwin.solver.bigm import solve_bigm

OPTIONS = SolveOptions(time_limit_s=20, workers=2, time_unit_hours=0.25)
"""Quarter-hour units: every drawn time is on that grid, and the models stay small."""

SETTINGS = settings(
    max_examples=200,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)

CAPABILITIES = ("c0", "c1", "c2")


def quarters(lo: int, hi: int) -> st.SearchStrategy[float]:
    return st.integers(lo, hi).map(lambda q: q / 4)


@st.composite
def projects(draw: st.DrawFn) -> Project:
    """2-6 tasks, 1-3 robot types (amounts 1-2, counts 1-2), a random DAG and windows."""
    n_types = draw(st.integers(1, 3))
    types: dict[str, Any] = {}
    fleet: dict[str, int] = {}
    for k in range(n_types):
        caps = draw(st.lists(st.sampled_from(CAPABILITIES), min_size=1, max_size=2, unique=True))
        types[f"R{k}"] = {"capabilities": {c: draw(st.integers(1, 2)) for c in caps}}
        fleet[f"R{k}"] = draw(st.integers(1, 2))
    offered = sorted({c for t in types.values() for c in t["capabilities"]})
    n_tasks = draw(st.integers(2, 6))
    ids = [f"T{i}" for i in range(n_tasks)]
    tasks: dict[str, Any] = {}
    for i, tid in enumerate(ids):
        needs = draw(st.lists(st.sampled_from(offered), min_size=1, max_size=2, unique=True))
        task: dict[str, Any] = {
            "duration_hours": draw(quarters(1, 8)),
            "requires": {c: draw(st.integers(1, 2)) for c in needs},
            "after": draw(st.lists(st.sampled_from(ids[:i]), unique=True, max_size=2)) if i else [],
        }
        if draw(st.booleans()):
            by_type = draw(st.lists(st.sampled_from(sorted(types)), unique=True, max_size=2))
            task["duration_hours_by_type"] = {t: draw(quarters(1, 8)) for t in by_type}
        if draw(st.booleans()):
            task["release_hours"] = draw(quarters(0, 8))
        if draw(st.integers(0, 3)) == 0:
            task["deadline_hours"] = draw(quarters(4, 24))
        tasks[tid] = task
    conflicts = draw(
        st.lists(
            st.lists(st.sampled_from(ids), min_size=2, max_size=2, unique=True).map(tuple),
            max_size=3,
        )
    )
    try:
        return Project.model_validate(
            {"robot_types": types, "tasks": tasks, "fleet": fleet, "conflicts": conflicts}
        )
    except InputError:
        assume(False)
        raise  # pragma: no cover - assume(False) never returns


def compare(
    project: Project, *, previous: Plan | None = None, at_hours: float | None = None
) -> tuple[Result, Result]:
    """Both models on one instance: equal proven optima (or both infeasible), valid plans."""
    bigm = solve_bigm(project, OPTIONS, previous=previous, at_hours=at_hours)
    pooled = solve(project, OPTIONS, previous=previous, at_hours=at_hours)
    if bigm.status == Status.INFEASIBLE or pooled.status == Status.INFEASIBLE:
        assert (bigm.status, pooled.status) == (Status.INFEASIBLE, Status.INFEASIBLE)
        return bigm, pooled
    assert (bigm.status, pooled.status) == (Status.OPTIMAL, Status.OPTIMAL)
    assert bigm.objective == pytest.approx(pooled.objective, abs=1e-6)
    for r in (bigm, pooled):
        assert r.plan is not None
        assert_valid(project, r.plan, previous=previous, at_hours=at_hours)
    return bigm, pooled


@SETTINGS
@given(projects())
def test_same_optimum(project: Project) -> None:
    compare(project)


@SETTINGS
@given(projects(), st.data())
def test_same_optimum_after_replanning(project: Project, data: st.DataObject) -> None:
    """Solve, move one task's release, replan at a random time: both models agree again."""
    first = solve(project, OPTIONS)
    assume(first.status == Status.OPTIMAL)
    plan = first.plan
    assert plan is not None
    at = data.draw(quarters(0, int(plan.makespan_hours * 4)), label="at_hours")
    tid = data.draw(st.sampled_from(sorted(project.tasks)), label="task")
    release = data.draw(quarters(0, 16), label="release")
    changed = project.model_dump()
    changed["tasks"][tid]["release_hours"] = release
    try:
        new = Project.model_validate(changed)
    except InputError:
        assume(False)
        raise  # pragma: no cover
    compare(new, previous=plan, at_hours=at)


# -- disagreements found by this file, kept as reproducers ---------------------------------


def _optional_interval_case() -> Project:
    """Found by a wider random sweep: the pooled model's optimum is wrong (CP-SAT bug)."""
    return Project.model_validate(
        {
            "robot_types": {"R0": {"capabilities": {"c0": 1}}, "R1": {"capabilities": {"c0": 2}}},
            "tasks": {
                "T0": {
                    "duration_hours": 2.0,
                    "duration_hours_by_type": {"R1": 1.0, "R0": 0.75},
                    "requires": {"c0": 1},
                },
                "T1": {
                    "duration_hours": 0.75,
                    "duration_hours_by_type": {"R1": 0.25},
                    "requires": {"c0": 2},
                    "after": ["T0"],
                },
                "T2": {
                    "duration_hours": 1.0,
                    "duration_hours_by_type": {"R0": 1.25, "R1": 0.5},
                    "requires": {"c0": 2},
                    "after": ["T0"],
                },
            },
            "conflicts": [("T2", "T0"), ("T1", "T0")],
            "fleet": {"R0": 1, "R1": 1},
        }
    )


def test_optional_interval_case_bigm_optimum() -> None:
    """T0 on R0 (0.75 h), then T1 and T2 on R1: makespan 1.5 h, objective 1506.25."""
    bigm = solve_bigm(_optional_interval_case(), OPTIONS)
    assert bigm.status == Status.OPTIMAL
    assert bigm.objective == pytest.approx(1500 + (0.75 + 1.0 + 1.5) + 3)
    assert bigm.plan is not None
    assert_valid(_optional_interval_case(), bigm.plan)


def test_optional_interval_case_pooled_agrees() -> None:
    compare(_optional_interval_case())


def test_extra_old_robot_is_kept_when_changes_cost_more() -> None:
    """After a requirement drop, keeping the old second robot (C_r) beats a swap (C_x)."""
    project, previous, options = _extra_robot_case()
    bigm = solve_bigm(project, options, previous=previous, at_hours=0.5)
    assert bigm.status == Status.OPTIMAL
    assert bigm.plan is not None
    assert bigm.plan.by_id["t"].robots == ["A-1", "A-2"]
    assert bigm.objective == pytest.approx(2000 + (1 + 2) + 3)
    assert_valid(project, bigm.plan, previous=previous, at_hours=0.5)


def test_extra_old_robot_pooled_agrees() -> None:
    project, previous, options = _extra_robot_case()
    bigm = solve_bigm(project, options, previous=previous, at_hours=0.5)
    pooled = solve(project, options, previous=previous, at_hours=0.5)
    assert pooled.objective == pytest.approx(bigm.objective, abs=1e-6)


def _extra_robot_case() -> tuple[Project, Plan, SolveOptions]:
    """t needed cargo x2 when it was planned (A-1 + A-2); now it needs cargo x1."""
    project = Project.model_validate(
        {
            "robot_types": {"A": {"capabilities": ["cargo"]}},
            "tasks": {
                "t0": {"duration_hours": 1.0, "requires": ["cargo"]},
                "t": {"duration_hours": 1.0, "requires": ["cargo"], "after": ["t0"]},
            },
            "fleet": {"A": 2},
        }
    )
    previous = Plan.model_validate(
        {
            "tasks": [
                {"id": "t0", "start_hours": 0.0, "end_hours": 1.0, "robots": ["A-1"]},
                {"id": "t", "start_hours": 1.0, "end_hours": 2.0, "robots": ["A-1", "A-2"]},
            ]
        }
    )
    weights = Weights(assignment_change=5.0)
    return project, previous, OPTIONS.model_copy(update={"weights": weights})
