"""The time grid: solving in units of the data's common step keeps every optimum.

``solver.solve`` runs the pooled model on ``coarsened(instance)``. These tests solve the
same instances with and without that step and demand equal proven optima (first solves
and replans, where the deviation penalty is not monotone in time), and check the grid
itself on hand-made data.
"""

from __future__ import annotations

import importlib
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sitetwin.domain import Plan, Project, load_project
from sitetwin.plan.check import assert_valid
from sitetwin.solver import Result, SolveOptions, Status
from sitetwin.solver.instance import build_instance, coarsened, time_grid
from sitetwin.solver.solve import prepare

_solve = importlib.import_module("sitetwin.solver.solve")

MINUTES = SolveOptions(time_limit_s=20, workers=2)
SCENARIOS = Path(__file__).parent / "data" / "paper-scenarios"


def _solve_on(project: Project, grid: bool, previous: Plan | None = None, at: float = 0) -> Result:
    """The pooled solve, on the coarse grid or in the options' own (minute) units."""
    prepared = prepare(project, MINUTES, previous, at if previous else None)
    assert not isinstance(prepared, Result)
    inst, clock = prepared
    result: Result = _solve._Solve(coarsened(inst) if grid else inst, clock).run()
    return result


def _site(durations: list[int], release: int = 0) -> Project:
    """Tasks of ``durations`` minutes on two robots of one type, a chain through the first."""
    tasks = {
        f"t{k}": {
            "duration_hours": d / 60,
            "requires": ["c"],
            "after": ["t0"] if k > 1 else [],
            "release_hours": release / 60 if k == 1 else 0.0,
        }
        for k, d in enumerate(durations)
    }
    return Project.model_validate(
        {"robot_types": {"A": {"capabilities": ["c"]}}, "tasks": tasks, "fleet": {"A": 2}}
    )


def test_the_grid_is_the_common_step_of_all_times_that_divides_an_hour() -> None:
    inst = build_instance(_site([30, 45, 15], release=60), MINUTES)
    assert time_grid(inst) == 15
    coarse = coarsened(inst)
    assert coarse.options.time_unit_hours == 0.25
    assert [m.duration for t in coarse.tasks.values() for m in t.modes] == [2, 3, 1]
    assert coarse.tasks["t1"].release == 4 and coarse.horizon * 15 == inst.horizon
    # 40 and 100 minutes share 20, which divides an hour; 7 minutes leaves minutes alone.
    assert time_grid(build_instance(_site([40, 100]), MINUTES)) == 20
    seven = build_instance(_site([40, 7]), MINUTES)
    assert time_grid(seven) == 1 and coarsened(seven) is seven


def test_the_replan_time_and_old_plan_are_on_the_grid_too() -> None:
    project = _site([30, 30])
    old = Plan.model_validate(
        {"tasks": [{"id": "t0", "start_hours": 0, "end_hours": 0.5, "robots": ["A-1"]},
                   {"id": "t1", "start_hours": 0.5, "end_hours": 1.0, "robots": ["A-1"]}]}
    )  # fmt: skip
    assert time_grid(build_instance(project, MINUTES, previous=old, at_hours=0.5)) == 30
    assert time_grid(build_instance(project, MINUTES, previous=old, at_hours=0.25)) == 15
    late = old.model_copy(
        update={"tasks": [old.tasks[0], old.tasks[1].model_copy(update={"start_hours": 37 / 60,
                                                                       "end_hours": 67 / 60})]}
    )  # fmt: skip
    assert time_grid(build_instance(project, MINUTES, previous=late, at_hours=0.25)) == 1


@pytest.mark.parametrize("name", ["window-03", "conflict-05", "original-07"])
def test_paper_scenarios_have_the_same_optimum_on_the_grid(name: str) -> None:
    project = load_project(SCENARIOS / f"{name}.json")
    fine, coarse = _solve_on(project, grid=False), _solve_on(project, grid=True)
    assert fine.status is coarse.status is Status.OPTIMAL
    assert coarse.objective == pytest.approx(fine.objective)
    assert coarse.plan is not None
    assert_valid(project, coarse.plan)


@st.composite
def _sites(draw: st.DrawFn) -> tuple[Project, float]:
    """3-6 tasks with 10-minute-step durations and releases, two robot types, a replan time."""
    n = draw(st.integers(3, 6))
    tasks = {}
    for k in range(n):
        tasks[f"t{k}"] = {
            "duration_hours": draw(st.integers(1, 9)) * 10 / 60,
            "requires": [draw(st.sampled_from(["a", "b"]))],
            "after": draw(st.lists(st.sampled_from([f"t{i}" for i in range(k)]), max_size=1))
            if k
            else [],
            "release_hours": draw(st.integers(0, 6)) * 10 / 60,
        }
    project = Project.model_validate(
        {
            "robot_types": {"A": {"capabilities": ["a"]}, "B": {"capabilities": ["a", "b"]}},
            "tasks": tasks,
            "fleet": {"A": draw(st.integers(1, 2)), "B": 1},
        }
    )
    return project, draw(st.integers(0, 6)) * 10 / 60


@settings(max_examples=25, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow])  # fmt: skip
@given(_sites(), st.integers(0, 5))
def test_random_sites_and_replans_have_the_same_optimum_on_the_grid(
    site: tuple[Project, float], delay: int
) -> None:
    project, at = site
    fine, coarse = _solve_on(project, grid=False), _solve_on(project, grid=True)
    assert fine.status is coarse.status is Status.OPTIMAL
    assert coarse.objective == pytest.approx(fine.objective)
    first = coarse.plan
    assert first is not None
    # Replan after a task got later: the penalty |start - start0| rewards staying put.
    tid = sorted(project.tasks)[-1]
    data = project.model_dump()
    data["tasks"][tid]["release_hours"] += delay * 10 / 60
    later = Project.model_validate(data)
    fine = _solve_on(later, grid=False, previous=first, at=at)
    coarse = _solve_on(later, grid=True, previous=first, at=at)
    assert fine.status is coarse.status is Status.OPTIMAL
    assert coarse.objective == pytest.approx(fine.objective)
    assert coarse.plan is not None
    assert_valid(later, coarse.plan, previous=first, at_hours=at)
