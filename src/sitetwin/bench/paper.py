"""The paper's scenario generator ("Optimization results"), seeded and reproducible.

Instance ``k`` of a run with seed ``S`` draws from ``random.Random("sitetwin-paper:S:k")``,
so it does not depend on ``--n``, on the other families or on the order of solving, and
instance ``k`` of every family shares one fleet and one set of task copies:

- fleet: robots per type uniform in the robot table's ranges (R1 1-4, R2-R6 1-2, R7 1);
- tasks: one or two copies of each group {T1,T6,T7,T12,T13}, {T2,T3,T8,T9},
  {T4,T5,T10,T11} and T14 once (14-27 tasks, 7-15 robots);
- ``window``: 1-3 random tasks may not start before 2, 3 or 4 h (a draw per task);
- ``conflict``: no two tasks of {T6,T7,T8,T9,T12,T13}, copies included, run at once;
- ``replan``: the ``original`` instance is solved, then windows as in ``window`` arrive at
  T_R = 0 and the plan is replanned with the deviation penalty. The paper's frozen set is
  T_- = {i : start_i <= T_R}, so work the original plan starts at 0 counts as started; the
  windows are drawn among the other tasks (T_+), where they can bind. The draw uses its
  own stream of the instance seed; its pool depends on the original plan, which the
  report records with the windows.
"""

from __future__ import annotations

import random
from collections.abc import Iterable, Sequence
from functools import partial
from itertools import combinations

from sitetwin.bench.cases import Case, Problem
from sitetwin.bench.report import Reference
from sitetwin.changes import AddConflict, SetEarliestStart, apply
from sitetwin.domain.catalogue import (
    PAPER_CONFLICT_SET,
    PAPER_GROUPS,
    copy_groups,
    paper_catalogue,
)
from sitetwin.domain.models import Project
from sitetwin.plan.check import check
from sitetwin.plan.frozen import EPS
from sitetwin.solver import SolveOptions, solve

__all__ = [
    "FAMILIES",
    "PAPER_RESULTS",
    "REPLAN_AT_HOURS",
    "ROBOT_RANGES",
    "WINDOW_HOURS",
    "WINDOW_TASKS",
    "build_problem",
    "conflict_pairs",
    "draw_copies",
    "draw_fleet",
    "draw_windows",
    "instance_rng",
    "original_project",
    "paper_cases",
    "scenario_project",
    "with_windows",
]

FAMILIES: tuple[str, ...] = ("original", "window", "conflict", "replan")
ROBOT_RANGES: dict[str, tuple[int, int]] = {
    "R1": (1, 4),
    "R2": (1, 2),
    "R3": (1, 2),
    "R4": (1, 2),
    "R5": (1, 2),
    "R6": (1, 2),
    "R7": (1, 1),
}
"""The robot table's "Number" row."""
COPIED_GROUPS = PAPER_GROUPS[:3]
WINDOW_TASKS: tuple[int, int] = (1, 3)
WINDOW_HOURS: tuple[float, ...] = (2.0, 3.0, 4.0)
REPLAN_AT_HOURS = 0.0

PAPER_RESULTS: dict[str, Reference] = {
    "original": Reference("Original", "14-27", "15", 345, 377, 3.40, 0.13),
    "window": Reference("Time window", "14-27", "15", 345, 379, 1.26, 0.05),
    "conflict": Reference("Task conflicts", "14-27", "15", 345, 378, 23.76, 0.48),
    "replan": Reference("Replanning", "14-27", "15", 372, 406, 0.08, 0.02),
}
"""The paper's results table ("Evaluation of the task allocation algorithm")."""


def instance_rng(seed: int, k: int, stream: str = "") -> random.Random:
    """The generator of instance ``k``; ``stream`` separates family-specific draws."""
    return random.Random(f"sitetwin-paper:{seed}:{k}" + (f":{stream}" if stream else ""))


def draw_fleet(rng: random.Random) -> dict[str, int]:
    return {t: rng.randint(lo, hi) for t, (lo, hi) in ROBOT_RANGES.items()}


def draw_copies(rng: random.Random) -> tuple[int, ...]:
    """Copies of each group of ``PAPER_GROUPS``: 1 or 2 of the first three, T14 once."""
    return (*(rng.randint(1, 2) for _ in COPIED_GROUPS), 1)


def original_project(seed: int, k: int) -> Project:
    rng = instance_rng(seed, k)
    fleet = draw_fleet(rng)
    copies = draw_copies(rng)
    return copy_groups(paper_catalogue(), PAPER_GROUPS, copies, fleet, name=f"paper {seed}:{k}")


def draw_windows(rng: random.Random, pool: Sequence[str]) -> dict[str, float]:
    """1-3 distinct tasks of ``pool`` (in its order), each with its own earliest start."""
    lo, hi = WINDOW_TASKS
    chosen = rng.sample(list(pool), min(rng.randint(lo, hi), len(pool)))
    return {tid: rng.choice(WINDOW_HOURS) for tid in chosen}


def with_windows(project: Project, windows: dict[str, float]) -> Project:
    return apply(project, [SetEarliestStart(task=t, hours=h) for t, h in windows.items()])


def conflict_pairs(project: Project) -> list[tuple[str, str]]:
    """Every pair of tasks whose catalogue task is in the paper's conflict set."""
    members = [
        tid for tid, task in project.tasks.items() if (task.template or tid) in PAPER_CONFLICT_SET
    ]
    return list(combinations(members, 2))


def scenario_project(family: str, seed: int, k: int) -> Project:
    """The project of a family that needs no solve (``original``, ``window``, ``conflict``)."""
    project = original_project(seed, k)
    if family == "original":
        return project
    if family == "window":
        windows = draw_windows(instance_rng(seed, k, "window"), list(project.tasks))
        return with_windows(project, windows)
    if family == "conflict":
        return apply(project, [AddConflict(tasks=p) for p in conflict_pairs(project)])
    raise ValueError(f"no static project for family {family!r}")


def _replan_problem(seed: int, k: int, options: SolveOptions) -> Problem:
    project = original_project(seed, k)
    first = solve(project, options)
    if first.plan is None:
        raise RuntimeError(f"the original plan could not be made ({first.status.value})")
    if violations := check(project, first.plan):
        raise RuntimeError(f"the original plan breaks a rule: {violations[0]}")
    starts = {a.id: a.start_hours for a in first.plan.tasks}
    pool = [t for t in project.tasks if starts[t] > REPLAN_AT_HOURS + EPS]
    windows = draw_windows(instance_rng(seed, k, "replan"), pool)
    return Problem(
        project=with_windows(project, windows),
        previous=first.plan,
        at_hours=REPLAN_AT_HOURS,
        meta={
            "windows": windows,
            "replan_at_hours": REPLAN_AT_HOURS,
            "original_status": first.status.value,
            "original_objective": first.objective,
            "original_wall_s": first.wall_s,
        },
    )


def build_problem(family: str, seed: int, k: int, options: SolveOptions) -> Problem:
    """Instance ``k`` of ``family`` (the ``Builder`` of paper cases)."""
    if family == "replan":
        return _replan_problem(seed, k, options)
    project = scenario_project(family, seed, k)
    meta: dict[str, object] = {}
    if family == "window":
        meta["windows"] = {t: x.release_hours for t, x in project.tasks.items() if x.release_hours}
    return Problem(project=project, meta=meta)


def paper_cases(families: Iterable[str], n: int, seed: int) -> list[Case]:
    """``n`` instances of each family, named ``family-0000`` ..."""
    cases = []
    for family in families:
        if family not in FAMILIES:
            raise ValueError(f"unknown paper family {family!r}")
        cases += [
            Case(f"{family}-{k:04d}", family, partial(build_problem, family, seed, k))
            for k in range(n)
        ]
    return cases
