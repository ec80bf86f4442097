"""Makespan-only solve options and random small RCPSPs and MSPSPs, for the solver's hint and
bound tests."""

from __future__ import annotations

import random

from sitetwin.domain.coverage import team_covers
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


def random_mspsp(
    seed: int, n: int = 8, workers: int = 5, skills: int = 3, needs: int = 1
) -> Project:
    """Workers of one robot each with 1-2 skills; tasks needing 1-2 units of 1..``needs``
    skills (``one_per_robot``)."""
    rng = random.Random(seed)
    names = [f"s{k}" for k in range(skills)]
    robot_types = {}
    for w in range(workers):
        mine = rng.sample(names, rng.randint(1, 2))
        robot_types[f"W{w}"] = RobotType(name=f"W{w}", capabilities=dict.fromkeys(mine, 1), count=1)
    holders = {s: sum(1 for rt in robot_types.values() if s in rt.capabilities) for s in names}
    held = [s for s in names if holders[s]]
    caps = {w: rt.capabilities for w, rt in robot_types.items()}
    tasks: dict[str, Task] = {}
    for j in range(n):
        after = [f"A{p}" for p in range(j) if rng.random() < 0.2]
        k = rng.randint(1, min(needs, len(held))) if needs > 1 else 1
        need = {s: rng.randint(1, min(2, holders[s])) for s in rng.sample(held, k)}
        while not team_covers(need, dict.fromkeys(robot_types, 1), caps, "one_per_robot"):
            need.popitem()  # keep the task staffable by the whole fleet
        tasks[f"A{j}"] = Task(duration_hours=rng.randint(1, 5), requires=need, after=after)
    return Project(
        name=f"mspsp{seed}",
        robot_types=robot_types,
        tasks=tasks,
        capability_mode="one_per_robot",
    )
