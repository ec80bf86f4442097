"""Hall-type skill pools of robot-by-robot (MSPSP-like) instances: valid, and strong.

The pools are redundant: every plan must satisfy them (checked on solved plans, time
point by time point) and removing them must not change an optimum. On a hand-made
instance the pair of scarce skills must give the bound that single skills miss.
"""

from __future__ import annotations

import importlib

import pytest

from sitetwin.domain.models import Plan, Project, RobotType, Task
from sitetwin.plan.check import assert_valid
from sitetwin.solver import Status, solve
from sitetwin.solver.energy import energy_bounds
from sitetwin.solver.instance import build_instance
from sitetwin.solver.skills import skill_pools
from solver_cases import MAKESPAN, random_mspsp

pooled = importlib.import_module("sitetwin.solver.pooled")
energy = importlib.import_module("sitetwin.solver.energy")


def _scarce_pair() -> Project:
    """W0 has a, W1 has b, W2 has both, W3 and W4 have c; four tasks need one a and one b.

    Single skills: a has 2 holders and energy 4 x 2 = 8, bound 4 (b alike); {a, b} has 3
    holders and energy 16, bound ceil(16 / 3) = 6. No two such tasks fit side by side
    (4 robots of 3), so the optimum is 8.
    """
    workers = {"W0": ["a"], "W1": ["b"], "W2": ["a", "b"], "W3": ["c"], "W4": ["c"]}
    return Project(
        name="scarce-pair",
        robot_types={
            w: RobotType(name=w, capabilities=dict.fromkeys(skills, 1), count=1)
            for w, skills in workers.items()
        },
        tasks={
            **{f"T{k}": Task(duration_hours=2, requires={"a": 1, "b": 1}) for k in range(4)},
            "C": Task(duration_hours=1, requires={"c": 2}),
        },
        capability_mode="one_per_robot",
    )


def test_the_scarce_pair_is_a_pool_and_lifts_the_energy_bound() -> None:
    inst = build_instance(_scarce_pair(), MAKESPAN)
    pools = {p.skills: p for p in skill_pools(inst)}
    pair = pools[frozenset({"a", "b"})]
    assert pair.holders == 3
    assert pair.demand == {f"T{k}": 2 for k in range(4)}
    assert energy_bounds(inst).makespan_lb == 6
    result = solve(_scarce_pair(), MAKESPAN)
    assert result.status is Status.OPTIMAL and result.objective == 8


def test_pools_are_closed_sets() -> None:
    """No pool misses a capability whose holders it already counts (it would be dominated)."""
    for seed in range(10):
        project = random_mspsp(seed, n=10, workers=6, skills=4, needs=3)
        inst = build_instance(project, MAKESPAN)
        caps = {r.id: project.robot_types[r.type].capabilities for r in project.robots}
        every = {c for t in project.tasks.values() for c in t.requires}
        for pool in skill_pools(inst):
            holders = {r for r, c in caps.items() if any(c.get(s, 0) > 0 for s in pool.skills)}
            assert pool.holders == len(holders)
            for c in every - pool.skills:
                assert any(caps[r].get(c, 0) > 0 for r in set(caps) - holders), (seed, c)


def _peak_overload(project: Project, plan: Plan) -> list[str]:
    """Pools whose units exceed their holders at some time point of the plan."""
    inst = build_instance(project, MAKESPAN)
    bad = []
    for pool in skill_pools(inst):
        for a in plan.tasks:
            t = a.start_hours
            load = sum(
                q
                for b in plan.tasks
                if (q := pool.demand.get(b.id, 0)) and b.start_hours <= t < b.end_hours
            )
            if load > pool.holders:
                bad.append(f"{sorted(pool.skills)} at {t}")
    return bad


@pytest.mark.parametrize("seed", range(8))
def test_pools_keep_the_optimum(seed: int, monkeypatch: pytest.MonkeyPatch) -> None:
    project = random_mspsp(seed, n=9, workers=5, skills=4, needs=3)
    with_pools = solve(project, MAKESPAN)
    assert with_pools.status is Status.OPTIMAL and with_pools.plan is not None
    assert_valid(project, with_pools.plan)
    monkeypatch.setattr(pooled, "skill_pools", lambda _inst: [])
    monkeypatch.setattr(energy, "skill_pools", lambda _inst: [])
    plain = solve(project, MAKESPAN)
    assert plain.status is Status.OPTIMAL and plain.plan is not None
    assert plain.objective == with_pools.objective
    # The plain model knows nothing of the pools, yet its plan satisfies them.
    assert _peak_overload(project, plain.plan) == []
