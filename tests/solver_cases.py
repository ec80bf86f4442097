"""Makespan-only solve options and random small RCPSPs, for the solver's hint/bound tests."""

from __future__ import annotations

import random

from sitetwin.domain.models import Project, RobotType, Task
from sitetwin.solver import SolveOptions, Weights

MAKESPAN = SolveOptions(
    weights=Weights(makespan=1.0, sum_end=0.0, team_size=0.0),
    time_unit_hours=1,
    time_limit_s=20,
    workers=2,
)


def random_rcpsp(seed: int, n: int = 9, resources: int = 2) -> Project:
    """Pools of 1-4 robots, tasks needing some of them, random precedences."""
    rng = random.Random(seed)
    caps = [rng.randint(1, 4) for _ in range(resources)]
    tasks: dict[str, Task] = {}
    for j in range(n):
        after = [f"J{p}" for p in range(j) if rng.random() < 0.25]
        needs = {f"R{k}": rng.randint(1, caps[k]) for k in range(resources) if rng.random() < 0.7}
        tasks[f"J{j}"] = Task(duration_hours=rng.randint(1, 6), requires=needs, after=after)
    return Project(
        name=f"rcpsp{seed}",
        robot_types={
            f"R{k}": RobotType(name=f"R{k}", capabilities={f"R{k}": 1}, count=c)
            for k, c in enumerate(caps)
        },
        tasks=tasks,
    )
