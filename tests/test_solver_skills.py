"""Hall-type skill pools of robot-by-robot (MSPSP-like) instances, and the relaxation
that keeps only them.

The pools are redundant: every plan must satisfy them (checked on solved plans, time
point by time point) and removing them must not change an optimum. On a hand-made
instance the pair of scarce skills must give the bound that single skills miss. The
relaxation lets robots switch tasks midway: its plans count only once robots that stay
are found, and solving it first must not change an optimum either.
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
from sitetwin.solver.unitassign import assign_units
from solver_cases import MAKESPAN, random_mspsp

pooled = importlib.import_module("sitetwin.solver.pooled")
energy = importlib.import_module("sitetwin.solver.energy")
solve_module = importlib.import_module("sitetwin.solver.solve")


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


def _pair_below_a_single() -> Project:
    """The workers of ``_scarce_pair``; four tasks need one a, one task an a and a b.

    {a} has 2 holders and energy 4 x 2 + 1 = 9, bound 4.5; {a, b} has 3 holders and energy
    8 + 2 = 10, bound 10 / 3: a closed set that can be overloaded (6 units, 3 holders) but
    lifts no bound above the single skill's.
    """
    workers = {"W0": ["a"], "W1": ["b"], "W2": ["a", "b"], "W3": ["c"], "W4": ["c"]}
    return Project(
        name="pair-below-a-single",
        robot_types={
            w: RobotType(name=w, capabilities=dict.fromkeys(skills, 1), count=1)
            for w, skills in workers.items()
        },
        tasks={
            **{f"T{k}": Task(duration_hours=2, requires={"a": 1}) for k in range(4)},
            "U": Task(duration_hours=1, requires={"a": 1, "b": 1}),
            "C": Task(duration_hours=1, requires={"c": 2}),
        },
        capability_mode="one_per_robot",
    )


def test_a_set_in_between_is_kept_only_if_it_beats_the_singletons_and_the_whole() -> None:
    kept = {p.skills for p in skill_pools(build_instance(_scarce_pair(), MAKESPAN))}
    assert frozenset({"a", "b"}) in kept  # bound 16 / 3 > 4 (a, b) and 20 / 5 (all)
    inst = build_instance(_pair_below_a_single(), MAKESPAN)
    pools = {p.skills: p for p in skill_pools(inst)}
    assert frozenset({"a", "b"}) not in pools  # bound 10 / 3 < 9 / 2 of {a}
    assert pools[frozenset({"a"})].holders == 2
    assert frozenset({"a", "b", "c"}) in pools
    assert energy_bounds(inst).makespan_lb == 5
    result = solve(_pair_below_a_single(), MAKESPAN)
    assert result.status is Status.OPTIMAL and result.plan is not None
    assert_valid(_pair_below_a_single(), result.plan)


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


def _robots_would_switch() -> Project:
    """X has a and b, Y has a and c, Z has b. A (a, 4 h), B (two b, 2 h), E (c, 2 h).

    At every time point of A [0, 4), B [0, 2), E [2, 4) the units can be matched (B takes X
    and Z, A takes Y; then E takes Y and A takes X), so the skill-set relaxation has
    makespan 4; but A keeps one robot throughout: with X it cannot overlap B, with Y it
    cannot overlap E, so the optimum is 6.
    """
    workers = {"X": ["a", "b"], "Y": ["a", "c"], "Z": ["b"]}
    return Project(
        name="switching",
        robot_types={
            w: RobotType(name=w, capabilities=dict.fromkeys(skills, 1), count=1)
            for w, skills in workers.items()
        },
        tasks={
            "A": Task(duration_hours=4, requires={"a": 1}),
            "B": Task(duration_hours=2, requires={"b": 2}),
            "E": Task(duration_hours=2, requires={"c": 1}),
        },
        capability_mode="one_per_robot",
    )


def test_relaxed_times_without_robots_that_stay_are_not_staffed() -> None:
    inst = build_instance(_robots_would_switch(), MAKESPAN)
    assert assign_units(inst, [("A", 0, 4), ("B", 0, 2), ("E", 2, 4)], 5.0) is None
    placed = assign_units(inst, [("A", 0, 4), ("B", 4, 6), ("E", 0, 2)], 5.0)
    assert placed is not None
    robots = {x.id: sorted(r for r, _ in x.units) for x in placed}
    assert robots == {"A": ["X-1"], "B": ["X-1", "Z-1"], "E": ["Y-1"]}


@pytest.fixture
def relax_small(monkeypatch: pytest.MonkeyPatch) -> None:
    """The relaxation first on these few-robot instances too."""
    monkeypatch.setattr(solve_module, "RELAXATION_MIN_ROBOTS", 1)


@pytest.mark.usefixtures("relax_small")
def test_an_unstaffable_relaxation_falls_back_to_the_robot_level_model() -> None:
    project = _robots_would_switch()
    result = solve(project, MAKESPAN)
    assert result.status is Status.OPTIMAL and result.plan is not None
    assert result.objective == 6
    assert_valid(project, result.plan)


@pytest.mark.usefixtures("relax_small")
@pytest.mark.parametrize("seed", range(8))
def test_the_relaxation_first_keeps_the_optimum(seed: int, monkeypatch: pytest.MonkeyPatch) -> None:
    project = random_mspsp(seed, n=10, workers=5, skills=4, needs=3)
    first = solve(project, MAKESPAN)
    assert first.status is Status.OPTIMAL and first.plan is not None
    assert_valid(project, first.plan)
    monkeypatch.setattr(solve_module._Solve, "_relaxation_first", lambda _self: False)
    robot_level = solve(project, MAKESPAN)
    assert robot_level.status is Status.OPTIMAL
    assert robot_level.objective == first.objective
