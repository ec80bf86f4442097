"""An independent plan checker: every plan the product emits is verified here, never trusted.

The checker reads only the domain model (no solver import), so a solver bug cannot hide
itself. ``check`` returns every violation found, ordered deterministically; ``assert_valid``
raises ``PlanViolationError`` instead, for tests and benchmarks.

Per-entry rules (team, coverage, duration, windows, down robots) are applied to every plan
entry of a known task; rules between tasks (precedence, robot overlap, conflicts, replan)
use the first entry of each task id, so a duplicated entry is reported once, as a duplicate.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Sequence
from enum import StrEnum

from pydantic import BaseModel, ConfigDict

from sitetwin.domain.coverage import covered_units, team_covers
from sitetwin.domain.models import Assignment, Plan, Project
from sitetwin.errors import SiteTwinError
from sitetwin.plan.frozen import EPS, frozen_tasks

__all__ = ["PlanViolationError", "Violation", "ViolationKind", "assert_valid", "check"]


class ViolationKind(StrEnum):
    """What rule a plan breaks; the declaration order is the order of ``check``'s output."""

    MISSING_TASK = "missing_task"
    DUPLICATE_TASK = "duplicate_task"
    UNKNOWN_TASK = "unknown_task"
    EMPTY_TEAM = "empty_team"
    UNKNOWN_ROBOT = "unknown_robot"
    DUPLICATE_ROBOT = "duplicate_robot"
    COVERAGE = "coverage"
    DURATION = "duration"
    NEGATIVE_START = "negative_start"
    RELEASE = "release"
    DEADLINE = "deadline"
    PRECEDENCE = "precedence"
    ROBOT_OVERLAP = "robot_overlap"
    CONFLICT = "conflict"
    ROBOT_DOWN = "robot_down"
    FROZEN_CHANGED = "frozen_changed"
    BEFORE_REPLAN = "before_replan"


class Violation(BaseModel):
    """One broken rule: which tasks and robots it is about, and a one-line explanation."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    kind: ViolationKind
    tasks: tuple[str, ...] = ()
    robots: tuple[str, ...] = ()
    message: str

    def __str__(self) -> str:
        return self.message


class PlanViolationError(SiteTwinError):
    """A plan that breaks at least one rule; ``violations`` holds all of them."""

    def __init__(self, violations: Sequence[Violation]) -> None:
        self.violations = tuple(violations)
        n = len(self.violations)
        listing = "; ".join(f"[{v.kind}] {v.message}" for v in self.violations)
        super().__init__(f"plan breaks {n} rule{'s' if n != 1 else ''}: {listing}")


def _h(hours: float) -> str:
    """Hours for messages: short, and never ``-0``."""
    value = round(hours, 4)
    return f"{value if value != 0 else 0.0:g}"


def _span(a: Assignment) -> str:
    return f"{_h(a.start_hours)}-{_h(a.end_hours)} h"


def _team(robots: Iterable[str]) -> str:
    return ", ".join(robots) or "no robots"


def _overlap(a: Assignment, b: Assignment) -> bool:
    """Intervals share more than EPS hours (touching end == start is fine)."""
    return min(a.end_hours, b.end_hours) - max(a.start_hours, b.start_hours) > EPS


def check(
    project: Project,
    plan: Plan,
    *,
    previous: Plan | None = None,
    at_hours: float | None = None,
) -> list[Violation]:
    """Every rule ``plan`` breaks for ``project``; empty when the plan is valid.

    With ``previous`` and ``at_hours`` the plan is checked as a replan at ``at_hours``:
    tasks frozen in ``previous`` must be kept exactly and are exempt from coverage, duration,
    release, deadline and down-robot rules (they already happened, possibly under the old
    project: a change to a running task does not rewrite its past); every other task must
    start at or after
    ``at_hours``.
    """
    if (previous is None) != (at_hours is None):
        raise ValueError("give both previous and at_hours to check a replan, or neither")
    frozen: set[str] = set()
    if previous is not None and at_hours is not None:
        frozen = frozen_tasks(project, previous, at_hours)

    out: list[Violation] = []
    first = _check_ids(project, plan, out)
    for a in plan.tasks:
        if a.id in project.tasks:
            _check_entry(project, a, a.id in frozen, out)
    _check_precedence(project, first, out)
    _check_robot_overlap(project, first, out)
    _check_conflicts(project, first, out)
    if previous is not None and at_hours is not None:
        _check_replan(previous, at_hours, frozen, first, out)

    kind_rank = {k: i for i, k in enumerate(ViolationKind)}
    task_rank = {t: i for i, t in enumerate(project.tasks)}
    unknown_rank = len(task_rank)
    out.sort(
        key=lambda v: (
            kind_rank[v.kind],
            [(task_rank.get(t, unknown_rank), t) for t in v.tasks],
            v.robots,
            v.message,
        )
    )
    return out


def assert_valid(
    project: Project,
    plan: Plan,
    *,
    previous: Plan | None = None,
    at_hours: float | None = None,
) -> None:
    """Raise ``PlanViolationError`` listing every violation, or return if the plan is valid."""
    violations = check(project, plan, previous=previous, at_hours=at_hours)
    if violations:
        raise PlanViolationError(violations)


def _check_ids(project: Project, plan: Plan, out: list[Violation]) -> dict[str, Assignment]:
    """Each project task exactly once, nothing else; returns the first entry of each known task."""
    counts = Counter(a.id for a in plan.tasks)
    first: dict[str, Assignment] = {}
    for a in plan.tasks:
        if a.id in project.tasks:
            first.setdefault(a.id, a)
    for tid in project.tasks:
        if counts[tid] == 0:
            out.append(
                Violation(
                    kind=ViolationKind.MISSING_TASK,
                    tasks=(tid,),
                    message=f"task {tid} is not in the plan",
                )
            )
        elif counts[tid] > 1:
            out.append(
                Violation(
                    kind=ViolationKind.DUPLICATE_TASK,
                    tasks=(tid,),
                    message=f"task {tid} appears {counts[tid]} times in the plan",
                )
            )
    for tid in counts:
        if tid not in project.tasks:
            out.append(
                Violation(
                    kind=ViolationKind.UNKNOWN_TASK,
                    tasks=(tid,),
                    message=f"the plan has task {tid}, which the project does not define",
                )
            )
    return first


def _check_entry(project: Project, a: Assignment, frozen: bool, out: list[Violation]) -> None:
    """Team, coverage, duration and time-window rules of one plan entry."""
    task = project.tasks[a.id]
    robots = project.robot_by_id
    tid = a.id

    def add(kind: ViolationKind, message: str, robots: Iterable[str] = ()) -> None:
        out.append(Violation(kind=kind, tasks=(tid,), robots=tuple(robots), message=message))

    if not a.robots and task.requires:
        add(ViolationKind.EMPTY_TEAM, f"task {tid} has no robots")
    for rid, n in Counter(a.robots).items():
        if rid not in robots:
            add(
                ViolationKind.UNKNOWN_ROBOT,
                f"task {tid} uses robot {rid}, which is not in the fleet",
                [rid],
            )
        if n > 1:
            add(ViolationKind.DUPLICATE_ROBOT, f"task {tid} lists robot {rid} {n} times", [rid])

    team = [rid for rid in dict.fromkeys(a.robots) if rid in robots]
    types = {robots[rid].type for rid in team}
    if a.robots and not frozen:
        counts = Counter(robots[rid].type for rid in team)
        caps = {t: rt.capabilities for t, rt in project.robot_types.items()}
        mode = project.capability_mode
        if not team_covers(task.requires, counts, caps, mode):
            short = [
                f"{cap} x{need} (has {have})"
                for cap, need in task.requires.items()
                if (have := covered_units({cap: need}, counts, caps, mode)) < need
            ] or [f"{dict(task.requires)} at once, one unit per robot"]
            add(
                ViolationKind.COVERAGE,
                f"task {tid} lacks {', '.join(short)} with team {_team(team)}",
                team,
            )

    expected = task.duration_for(types)
    actual = a.end_hours - a.start_hours
    if not frozen and abs(actual - expected) > EPS:
        add(
            ViolationKind.DURATION,
            f"task {tid} runs {_h(actual)} h ({_span(a)}) but takes {_h(expected)} h "
            f"with team {_team(team)}",
            team,
        )

    if a.start_hours < -EPS:
        add(ViolationKind.NEGATIVE_START, f"task {tid} starts at {_h(a.start_hours)} h, before 0")
    elif not frozen and a.start_hours < task.release_hours - EPS:
        add(
            ViolationKind.RELEASE,
            f"task {tid} starts at {_h(a.start_hours)} h, "
            f"before its release at {_h(task.release_hours)} h",
        )
    deadline = task.deadline_hours
    if not frozen and deadline is not None and a.end_hours > deadline + EPS:
        add(
            ViolationKind.DEADLINE,
            f"task {tid} ends at {_h(a.end_hours)} h, after its deadline at {_h(deadline)} h",
        )

    if not frozen:
        down = set(project.robots_down)
        for rid in team:
            if rid in down:
                add(ViolationKind.ROBOT_DOWN, f"task {tid} uses robot {rid}, which is down", [rid])


def _check_precedence(project: Project, first: dict[str, Assignment], out: list[Violation]) -> None:
    """A task starts no earlier than each of its predecessors ends."""
    for tid, a in first.items():
        for pred in project.tasks[tid].after:
            p = first.get(pred)
            if p is not None and a.start_hours < p.end_hours - EPS:
                out.append(
                    Violation(
                        kind=ViolationKind.PRECEDENCE,
                        tasks=(pred, tid),
                        message=f"task {tid} starts at {_h(a.start_hours)} h, "
                        f"before its predecessor {pred} ends at {_h(p.end_hours)} h",
                    )
                )


def _check_robot_overlap(
    project: Project, first: dict[str, Assignment], out: list[Violation]
) -> None:
    """No robot does two things at once: a sweep per robot, one violation per task pair."""
    by_robot: dict[str, list[Assignment]] = {}
    for a in first.values():
        for rid in dict.fromkeys(a.robots):
            if rid in project.robot_by_id:
                by_robot.setdefault(rid, []).append(a)
    shared: dict[tuple[str, str], list[str]] = {}
    pairs: dict[tuple[str, str], tuple[Assignment, Assignment]] = {}
    for rid in project.robot_by_id:
        work = sorted(by_robot.get(rid, []), key=lambda a: (a.start_hours, a.end_hours, a.id))
        for i, a in enumerate(work):
            for b in work[i + 1 :]:
                if b.start_hours >= a.end_hours - EPS:
                    break
                if _overlap(a, b):
                    key = (a.id, b.id)
                    shared.setdefault(key, []).append(rid)
                    pairs[key] = (a, b)
    for key, rids in shared.items():
        a, b = pairs[key]
        out.append(
            Violation(
                kind=ViolationKind.ROBOT_OVERLAP,
                tasks=key,
                robots=tuple(rids),
                message=f"robot{'s' if len(rids) > 1 else ''} {_team(rids)} "
                f"work{'' if len(rids) > 1 else 's'} on {a.id} ({_span(a)}) "
                f"and {b.id} ({_span(b)}) at once",
            )
        )


def _check_conflicts(project: Project, first: dict[str, Assignment], out: list[Violation]) -> None:
    """Conflicting task pairs (shared worker, shared space) never run at the same time."""
    seen: set[frozenset[str]] = set()
    for x, y in project.conflicts:
        pair = frozenset((x, y))
        a, b = first.get(x), first.get(y)
        if pair in seen or a is None or b is None:
            continue
        seen.add(pair)
        if _overlap(a, b):
            out.append(
                Violation(
                    kind=ViolationKind.CONFLICT,
                    tasks=(x, y),
                    message=f"conflicting tasks {x} ({_span(a)}) and {y} ({_span(b)}) "
                    "overlap in time",
                )
            )


def _check_replan(
    previous: Plan,
    at_hours: float,
    frozen: set[str],
    first: dict[str, Assignment],
    out: list[Violation],
) -> None:
    """Frozen tasks are kept exactly; everything else starts at or after the replan time."""
    before = {a.id: a for a in reversed(previous.tasks)}  # first entry wins
    for tid, a in first.items():
        if tid in frozen:
            old = before[tid]
            same = (
                abs(a.start_hours - old.start_hours) <= EPS
                and abs(a.end_hours - old.end_hours) <= EPS
                and set(a.robots) == set(old.robots)
            )
            if not same:
                out.append(
                    Violation(
                        kind=ViolationKind.FROZEN_CHANGED,
                        tasks=(tid,),
                        robots=tuple(sorted(set(a.robots) ^ set(old.robots))),
                        message=f"frozen task {tid} changed: was {_span(old)} with "
                        f"{_team(old.robots)}, now {_span(a)} with {_team(a.robots)}",
                    )
                )
        elif a.start_hours < at_hours - EPS:
            out.append(
                Violation(
                    kind=ViolationKind.BEFORE_REPLAN,
                    tasks=(tid,),
                    message=f"task {tid} starts at {_h(a.start_hours)} h, "
                    f"before the replan time {_h(at_hours)} h",
                )
            )
