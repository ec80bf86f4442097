"""The paper's generator follows its protocol: counts, task groups, windows, conflicts, seeds."""

from __future__ import annotations

from collections import Counter
from itertools import combinations

import pytest

from sitetwin.bench.paper import (
    FAMILIES,
    REPLAN_AT_HOURS,
    ROBOT_RANGES,
    WINDOW_HOURS,
    build_problem,
    conflict_pairs,
    draw_windows,
    instance_rng,
    original_project,
    paper_cases,
    scenario_project,
    with_windows,
)
from sitetwin.domain.catalogue import PAPER_CONFLICT_SET, PAPER_GROUPS
from sitetwin.domain.models import Project
from sitetwin.plan.check import check
from sitetwin.solver import SolveOptions

N = 300


def _copies(project: Project, group: tuple[str, ...]) -> int:
    """How many copies of a group the project has, asserting each copy is whole."""
    counts = {t: sum((x.template or tid) == t for tid, x in project.tasks.items()) for t in group}
    assert len(set(counts.values())) == 1, counts
    return next(iter(counts.values()))


@pytest.fixture(scope="module")
def originals() -> list[Project]:
    return [original_project(0, k) for k in range(N)]


def test_robot_counts_cover_the_robot_table_ranges(originals: list[Project]) -> None:
    seen: dict[str, Counter[int]] = {t: Counter() for t in ROBOT_RANGES}
    for p in originals:
        for t, (lo, hi) in ROBOT_RANGES.items():
            assert lo <= p.count(t) <= hi
            seen[t][p.count(t)] += 1
        assert 7 <= len(p.robots) <= 15
    for t, (lo, hi) in ROBOT_RANGES.items():
        assert set(seen[t]) == set(range(lo, hi + 1)), t


def test_whole_task_groups_once_or_twice_and_t14_once(originals: list[Project]) -> None:
    sizes = Counter[int]()
    for p in originals:
        copies = [_copies(p, g) for g in PAPER_GROUPS]
        assert all(c in (1, 2) for c in copies[:3])
        assert copies[3] == 1
        assert len(p.tasks) == sum(c * len(g) for c, g in zip(copies, PAPER_GROUPS, strict=True))
        sizes[len(p.tasks)] += 1
    assert min(sizes) == 14
    assert max(sizes) == 27
    assert set(sizes) == {14, 18, 19, 22, 23, 27}


def test_copies_keep_their_dependencies_inside_the_copy(originals: list[Project]) -> None:
    big = next(p for p in originals if len(p.tasks) == 27)
    assert big.tasks["T7.2"].after == ["T1.2", "T6.2"]
    assert big.tasks["T7"].after == ["T1", "T6"]


def test_window_family_releases_one_to_three_tasks_at_2_3_or_4_hours(
    originals: list[Project],
) -> None:
    counts, hours = Counter[int](), Counter[float]()
    for k, base in enumerate(originals[:150]):
        p = scenario_project("window", 0, k)
        released = {t: x.release_hours for t, x in p.tasks.items() if x.release_hours}
        assert 1 <= len(released) <= 3
        counts[len(released)] += 1
        hours.update(released.values())
        assert with_windows(base, released) == p
    assert set(counts) == {1, 2, 3}
    assert set(hours) == set(WINDOW_HOURS)


def test_conflict_family_forbids_every_pair_of_the_conflict_set(originals: list[Project]) -> None:
    for k, base in enumerate(originals[:40]):
        p = scenario_project("conflict", 0, k)
        members = [t for t, x in p.tasks.items() if (x.template or t) in PAPER_CONFLICT_SET]
        a, b = _copies(p, PAPER_GROUPS[0]), _copies(p, PAPER_GROUPS[1])
        assert len(members) == 4 * a + 2 * b
        assert {frozenset(c) for c in p.conflicts} == {
            frozenset(c) for c in combinations(members, 2)
        }
        assert len(p.conflicts) == len(members) * (len(members) - 1) // 2
        assert p.model_copy(update={"conflicts": []}) == base
        assert conflict_pairs(base) == [tuple(c) for c in p.conflicts]


def test_same_seed_same_instances_and_k_does_not_depend_on_n() -> None:
    options = SolveOptions()
    few = paper_cases(["original", "window", "conflict"], 3, seed=7)
    more = paper_cases(["conflict"], 6, seed=7)
    assert [c.name for c in few[:3]] == ["original-0000", "original-0001", "original-0002"]
    assert few[6].build(options) == more[0].build(options)
    again = paper_cases(["original", "window", "conflict"], 3, seed=7)
    assert [c.build(options) for c in few] == [c.build(options) for c in again]
    other_seed = paper_cases(["original"], 3, seed=8)
    assert [c.build(options) for c in few[:3]] != [c.build(options) for c in other_seed]


def test_families_of_one_instance_share_fleet_and_tasks() -> None:
    projects = [scenario_project(f, 3, 5) for f in ("original", "window", "conflict")]
    assert len({tuple(p.tasks) for p in projects}) == 1
    assert len({tuple(sorted((p.fleet or {}).items())) for p in projects}) == 1


def test_window_draw_is_deterministic_and_stays_in_its_pool() -> None:
    pool = ["T3", "T8", "T9", "T12"]
    first = draw_windows(instance_rng(1, 2, "replan"), pool)
    assert first == draw_windows(instance_rng(1, 2, "replan"), pool)
    assert set(first) <= set(pool)
    assert draw_windows(instance_rng(1, 2, "replan"), ["T9"]).keys() == {"T9"}


def test_replan_family_windows_hit_unstarted_work_of_a_checked_original_plan() -> None:
    options = SolveOptions(time_limit_s=10, workers=1)
    for k in range(3):
        problem = build_problem("replan", 0, k, options)
        base = original_project(0, k)
        assert problem.previous is not None
        assert problem.at_hours == REPLAN_AT_HOURS == 0.0
        assert check(base, problem.previous) == []
        windows = problem.meta["windows"]
        assert 1 <= len(windows) <= 3
        assert set(windows.values()) <= set(WINDOW_HOURS)
        started = {a.id for a in problem.previous.tasks if a.start_hours <= REPLAN_AT_HOURS}
        assert started.isdisjoint(windows)
        assert problem.project == with_windows(base, windows)


def test_unknown_family_is_rejected() -> None:
    assert FAMILIES == ("original", "window", "conflict", "replan")
    with pytest.raises(ValueError, match="unknown paper family"):
        paper_cases(["nope"], 1, 0)
