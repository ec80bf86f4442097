"""A project turned into integer data for a CP-SAT model: modes, windows, frozen work, capacities.

Both encodings (pooled and big-M) read this, so they solve exactly the same problem.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cached_property
from itertools import product

from sitetwin.domain.coverage import team_covers
from sitetwin.domain.models import Plan, Project, Task
from sitetwin.errors import SolverError
from sitetwin.plan.frozen import frozen_tasks
from sitetwin.solver.options import SolveOptions

__all__ = [
    "FrozenTask",
    "Instance",
    "Mode",
    "TaskData",
    "build_instance",
    "coarsened",
    "minimal_teams",
    "time_grid",
    "topological_order",
]

MAX_MODES = 256


@dataclass(frozen=True)
class Mode:
    """One way to staff a task: how many robots of each type, and how long it then takes."""

    team: tuple[tuple[str, int], ...]
    duration: int

    @property
    def size(self) -> int:
        return sum(n for _, n in self.team)

    def uses(self, robot_type: str) -> int:
        return dict(self.team).get(robot_type, 0)


@dataclass(frozen=True)
class TaskData:
    id: str
    modes: tuple[Mode, ...]
    release: int
    deadline: int | None
    after: tuple[str, ...]


@dataclass(frozen=True)
class FrozenTask:
    """Work that already started before the replanning time: fixed times and robots."""

    id: str
    start: int
    end: int
    robots: tuple[str, ...]
    after: tuple[str, ...]


@dataclass(frozen=True)
class Previous:
    """The old plan's times and robots for a task that may still move (for the penalty)."""

    start: int
    end: int
    robots: tuple[str, ...]


@dataclass
class Instance:
    project: Project
    options: SolveOptions
    tasks: dict[str, TaskData]
    frozen: dict[str, FrozenTask]
    capacity: dict[str, int]
    """Robots up per type."""
    robots_of: dict[str, list[str]]
    """Robot ids that are up, per type."""
    conflicts: list[tuple[str, str]]
    horizon: int
    at: int = 0
    previous: dict[str, Previous] = field(default_factory=dict)
    assignment: bool = False
    """Robots are chosen one by one (``one_per_robot`` projects): each task then has one
    pseudo-mode with an empty team, and the model assigns robots to capability units."""

    def to_hours(self, units: int) -> float:
        return units * self.options.time_unit_hours

    @cached_property
    def up(self) -> frozenset[str]:
        """Every robot that is up."""
        return frozenset(r for robots in self.robots_of.values() for r in robots)


def units_up(hours: float, unit: float) -> int:
    return math.ceil(hours / unit - 1e-9)


def _units_down(hours: float, unit: float) -> int:
    return math.floor(hours / unit + 1e-9)


def minimal_teams(task: Task, project: Project, available: dict[str, int]) -> list[dict[str, int]]:
    """Inclusion-minimal multisets of robot types (within availability) covering ``task``.

    Extra robots never shorten a task, so minimal teams keep every optimum. Capabilities
    that no robot type shares are independent: each such component is enumerated on its own
    and the teams are their products (an RCPSP task with four resources has one team, not
    the product of four demand ranges).
    """
    caps = {t: rt.capabilities for t, rt in project.robot_types.items()}
    per_component = [
        _component_teams({c: task.requires[c] for c in comp_caps}, comp_types, caps, available)
        for comp_caps, comp_types in _components(task.requires, caps, available)
    ]
    teams: list[dict[str, int]] = []
    for parts in product(*per_component):
        teams.append({t: n for part in parts for t, n in part.items()})
        if len(teams) > MAX_MODES:
            break
    return teams


def _components(
    need: dict[str, int], caps: dict[str, dict[str, int]], available: dict[str, int]
) -> list[tuple[list[str], list[str]]]:
    """Connected components of the needed-capability / useful-type graph."""
    useful = {
        t: [c for c in need if caps[t].get(c, 0) > 0] for t in caps if available.get(t, 0) > 0
    }
    useful = {t: cs for t, cs in useful.items() if cs}
    left = list(need)
    out: list[tuple[list[str], list[str]]] = []
    while left:
        comp_caps, comp_types, frontier = {left[0]}, set(), [left[0]]
        while frontier:
            c = frontier.pop()
            for t, cs in useful.items():
                if c in cs and t not in comp_types:
                    comp_types.add(t)
                    new = set(cs) - comp_caps
                    comp_caps |= new
                    frontier.extend(new)
        left = [c for c in left if c not in comp_caps]
        out.append((sorted(comp_caps), sorted(comp_types)))
    return out


def _component_teams(
    need: dict[str, int],
    types: list[str],
    caps: dict[str, dict[str, int]],
    available: dict[str, int],
) -> list[dict[str, int]]:
    bounds = []
    for t in types:
        most = max(math.ceil(need[c] / caps[t][c]) for c in need if caps[t].get(c, 0) > 0)
        bounds.append(range(min(most, available[t]) + 1))
    teams: list[dict[str, int]] = []
    for combo in product(*bounds):
        counts = {t: n for t, n in zip(types, combo, strict=True) if n}
        if not counts or not team_covers(need, counts, caps):
            continue
        if all(not team_covers(need, {**counts, t: counts[t] - 1}, caps) for t in counts):
            teams.append(counts)
            if len(teams) > MAX_MODES:
                break
    return teams


def _keeping_old_robots(
    teams: list[dict[str, int]], old: tuple[str, ...], project: Project, available: dict[str, int]
) -> list[dict[str, int]]:
    """Minimal teams plus their supersets that keep robots of the old team.

    When changing a robot costs more than an extra team member (C_x > C_r), keeping an old
    robot the task no longer needs can be optimal; other extra robots never are.
    """
    kept: dict[str, int] = {}
    for r in old:
        if (robot := project.robot_by_id.get(r)) and r not in project.robots_down:
            kept[robot.type] = kept.get(robot.type, 0) + 1
    out: dict[tuple[tuple[str, int], ...], dict[str, int]] = {}
    for team in teams:
        types = sorted(set(team) | set(kept))
        ranges = [
            range(team.get(t, 0), min(max(team.get(t, 0), kept.get(t, 0)), available[t]) + 1)
            for t in types
        ]
        for combo in product(*ranges):
            bigger = {t: n for t, n in zip(types, combo, strict=True) if n}
            out.setdefault(tuple(sorted(bigger.items())), bigger)
    return list(out.values())


def build_instance(
    project: Project,
    options: SolveOptions,
    *,
    previous: Plan | None = None,
    at_hours: float | None = None,
) -> Instance:
    """Integer data for the models; with ``previous`` and ``at_hours``, a replanning instance."""
    unit = options.time_unit_hours
    down = set(project.robots_down)
    robots_of: dict[str, list[str]] = {t: [] for t in project.robot_types}
    for r in project.robots:
        if r.id not in down:
            robots_of[r.type].append(r.id)
    capacity = {t: len(ids) for t, ids in robots_of.items()}

    at = 0
    frozen: dict[str, FrozenTask] = {}
    prev: dict[str, Previous] = {}
    if previous is not None:
        at = _units_down(at_hours or 0.0, unit)
        keep = frozen_tasks(project, previous, at_hours or 0.0)
        for a in previous.tasks:
            if a.id not in project.tasks:
                continue
            start, end = round(a.start_hours / unit), round(a.end_hours / unit)
            if a.id in keep:
                after = tuple(project.tasks[a.id].after)
                frozen[a.id] = FrozenTask(a.id, start, end, tuple(a.robots), after)
            else:
                prev[a.id] = Previous(start, end, tuple(a.robots))

    assignment = project.capability_mode == "one_per_robot"
    tasks: dict[str, TaskData] = {}
    for tid, task in project.tasks.items():
        if tid in frozen:
            continue
        if assignment:
            caps = {t: rt.capabilities for t, rt in project.robot_types.items()}
            coverable = team_covers(task.requires, capacity, caps, project.capability_mode)
            modes: tuple[Mode, ...] = ()
            if coverable:
                modes = (Mode((), units_up(task.duration_hours, unit)),)
        else:
            teams = minimal_teams(task, project, capacity)
            w = options.weights
            if tid in prev and w.assignment_change > w.team_size:
                teams = _keeping_old_robots(teams, prev[tid].robots, project, capacity)
            modes = tuple(
                Mode(
                    team=tuple(sorted(team.items())),
                    duration=units_up(task.duration_for(set(team)), unit),
                )
                for team in teams
            )
            if len(modes) > MAX_MODES:
                raise SolverError(
                    f"task {tid} can be staffed by more than {MAX_MODES} different teams; "
                    "split its requirements or use capability_mode one_per_robot"
                )
        deadline = None
        if task.deadline_hours is not None:
            deadline = _units_down(task.deadline_hours, unit)
        tasks[tid] = TaskData(
            id=tid,
            modes=modes,
            release=max(units_up(task.release_hours, unit), at),
            deadline=deadline,
            after=tuple(task.after),
        )

    longest = sum(max((m.duration for m in t.modes), default=0) for t in tasks.values())
    latest = max(
        [at, *(t.release for t in tasks.values()), *(f.end for f in frozen.values())], default=0
    )
    return Instance(
        project=project,
        options=options,
        tasks=tasks,
        frozen=frozen,
        capacity=capacity,
        robots_of=robots_of,
        conflicts=[(a, b) for a, b in project.conflicts],
        horizon=latest + longest,
        at=at,
        previous=prev,
        assignment=assignment,
    )


def time_grid(inst: Instance) -> int:
    """The largest step (in units, dividing an hour) that every time of the instance is on."""
    values = [inst.options.units_per_hour, inst.at, inst.horizon]
    for t in inst.tasks.values():
        values += [m.duration for m in t.modes]
        values += [t.release, t.deadline or 0]
    for f in inst.frozen.values():
        values += [f.start, f.end]
    for p in inst.previous.values():
        values += [p.start, p.end]
    return math.gcd(*values)


def coarsened(inst: Instance) -> Instance:
    """The same instance in units of ``time_grid``: far fewer time points to search.

    Exact: with every duration, window, frozen time and old plan time on a grid of step g,
    some optimal plan has all its times on that grid too. Fix an optimum's modes, robots
    and the order of every pair of tasks that do not overlap; what is left is a system of
    difference constraints with constants on the grid, and the objective is separable,
    convex and piecewise linear with breakpoints on the grid. Rounding every time down to
    the grid after adding one common offset keeps every difference constraint (and every
    such order, so no robot or pool is over-used), and averaged over the offset it keeps
    the objective: some offset gives an optimum on the grid.
    """
    g = time_grid(inst)
    if g == 1:
        return inst

    def mode(m: Mode) -> Mode:
        return Mode(m.team, m.duration // g)

    tasks = {
        tid: replace(
            t,
            modes=tuple(mode(m) for m in t.modes),
            release=t.release // g,
            deadline=None if t.deadline is None else t.deadline // g,
        )
        for tid, t in inst.tasks.items()
    }
    return replace(
        inst,
        options=inst.options.model_copy(
            update={"time_unit_hours": 1 / (inst.options.units_per_hour // g)}
        ),
        tasks=tasks,
        frozen={k: replace(f, start=f.start // g, end=f.end // g) for k, f in inst.frozen.items()},
        previous={
            k: replace(p, start=p.start // g, end=p.end // g) for k, p in inst.previous.items()
        },
        horizon=inst.horizon // g,
        at=inst.at // g,
    )


def topological_order(inst: Instance) -> list[str]:
    """The free tasks, each after its free predecessors (Kahn's algorithm, project order)."""
    waiting = {t: sum(1 for p in d.after if p in inst.tasks) for t, d in inst.tasks.items()}
    succs: dict[str, list[str]] = {t: [] for t in inst.tasks}
    for d in inst.tasks.values():
        for p in d.after:
            if p in inst.tasks:
                succs[p].append(d.id)
    order = [t for t, n in waiting.items() if n == 0]
    for t in order:  # grows while it is read
        for s in succs[t]:
            waiting[s] -= 1
            if waiting[s] == 0:
                order.append(s)
    return order
