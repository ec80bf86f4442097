"""The pooled CP-SAT model: a task picks one minimal team (mode); each robot type is a pool.

Robots of one type are identical, so instead of one Boolean per (task, robot) each type is
a cumulative resource (NoOverlap when the pool has one robot). Specific robots are assigned
after solving (``solver.assign``).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from itertools import pairwise

from ortools.sat.python import cp_model

from sitetwin.solver.assign import Scheduled, changes_lower_bound
from sitetwin.solver.bounds import EndSumBound, conflict_cliques, end_sum_bounds
from sitetwin.solver.energy import EnergyBounds, energy_bounds
from sitetwin.solver.instance import Instance, Mode
from sitetwin.solver.objective import deviation, time_deviation
from sitetwin.solver.skills import skill_pools
from sitetwin.solver.symmetry import identical_copies
from sitetwin.solver.unitlist import UnitPlacement

__all__ = ["PooledModel", "Redundant"]

LinearExpr = cp_model.LinearExpr


class _Model(cp_model.CpModel):
    """A CpModel without the camel-case aliases OR-Tools adds to every new model (~1 ms)."""

    def _add_pre_pep8_methods(self) -> None:
        pass


@dataclass(frozen=True)
class Redundant:
    """Symmetry breaking and bounds that no plan needs but that speed up the proof.

    Computed once per solve and shared by its phases (the makespan phase needs no
    ``sum(end)`` bounds).
    """

    copies: tuple[tuple[str, ...], ...] = ()
    end_sums: tuple[EndSumBound, ...] = ()
    energy: EnergyBounds = field(default_factory=EnergyBounds)

    @classmethod
    def of(cls, inst: Instance, *, end_sums: bool = True, energy: bool = False) -> Redundant:
        return cls(
            copies=tuple(tuple(c) for c in identical_copies(inst)),
            end_sums=tuple(end_sum_bounds(inst)) if end_sums else (),
            energy=energy_bounds(inst) if energy else EnergyBounds(),
        )

    def with_end_sums(self, inst: Instance) -> Redundant:
        return Redundant(self.copies, tuple(end_sum_bounds(inst)), self.energy)


@dataclass
class _TaskVars:
    start: cp_model.IntVar | int
    end: cp_model.IntVar | int
    interval: cp_model.IntervalVar
    size: cp_model.IntVar | int
    modes: list[tuple[Mode, cp_model.IntervalVar, cp_model.IntVar | int]] = field(
        default_factory=list
    )
    mode_starts: list[cp_model.IntVar] = field(default_factory=list)
    """Each mode interval's own start (multi-mode tasks only)."""


class PooledModel:
    """Builds the model; each constraint family is one small method.

    With ``soft=True`` releases, deadlines and conflicts are enforced by assumption literals,
    so an infeasible instance can name a small set of them that cannot hold together.
    With ``robots=True`` a replan also picks specific robots, so that its penalty counts
    real robot changes; without, it counts the fewest changes each mode allows (a lower
    bound that the robot assignment after the solve usually meets). With ``units=False`` a
    ``one_per_robot`` model keeps only its skill-set cumulatives, no robot literals: a
    relaxation whose plans still need robots (``solver.unitassign``).
    """

    def __init__(
        self,
        inst: Instance,
        *,
        soft: bool = False,
        robots: bool = False,
        redundant: Redundant | None = None,
        units: bool = True,
    ) -> None:
        self.inst = inst
        self.soft = soft
        self.model: cp_model.CpModel = _Model()
        self.assumptions: dict[int, str] = {}
        self.assumption_literals: list[cp_model.IntVar] = []
        self.vars: dict[str, _TaskVars] = {}
        self.makespan = self.model.new_int_var(0, inst.horizon, "makespan")
        self._add_task_variables()
        self._add_frozen_tasks()
        self._add_precedences()
        self._add_windows()
        self._add_resource_pools()
        self._add_conflicts()
        self._add_makespan()
        self.robot_choice: dict[tuple[str, str], cp_model.IntVar] = {}
        self.unit_choice: dict[tuple[str, str, str], cp_model.IntVar] = {}
        """``one_per_robot`` only: (task, robot, capability) -> the robot covers that unit."""
        if inst.assignment and units:
            self._add_unit_assignment()
        elif inst.assignment:
            self._add_skill_pools()
        elif inst.previous and robots:
            self._add_robot_choice()
        # Redundant bounds hold for robot-by-robot models too (their pools are skill sets).
        if not soft and (inst.assignment or not (inst.previous and robots)):
            extra = redundant if redundant is not None else Redundant.of(inst)
            self._break_copy_symmetry(extra.copies)
            self._add_end_sum_bounds(extra.end_sums)
            self._add_energy_bounds(extra.energy)

    # -- variables -------------------------------------------------------------------------

    def _add_task_variables(self) -> None:
        """Start/end per task, one optional interval per mode, exactly one mode chosen."""
        m, h = self.model, self.inst.horizon
        for t in self.inst.tasks.values():
            lb = 0 if self.soft else t.release
            durations = sorted({mode.duration for mode in t.modes})
            start = m.new_int_var(lb, h, f"start[{t.id}]")
            end = m.new_int_var(lb + durations[0], h, f"end[{t.id}]")
            if len(t.modes) == 1:
                interval = m.new_interval_var(start, durations[0], end, f"task[{t.id}]")
                tv = _TaskVars(start, end, interval, durations[0], [(t.modes[0], interval, 1)])
            else:
                size = m.new_int_var_from_domain(
                    cp_model.Domain.from_values(durations), f"duration[{t.id}]"
                )
                interval = m.new_interval_var(start, size, end, f"task[{t.id}]")
                tv = _TaskVars(start, end, interval, size)
                chosen = []
                for k, mode in enumerate(t.modes):
                    # Each mode interval has its own start, tied to the task's only when the
                    # mode is chosen: CP-SAT 9.15 mis-propagates optional intervals of
                    # different sizes that share one start/end pair (wrong "optimum"; see
                    # tests/test_pooled_vs_bigm.py::test_optional_interval_case_pooled_agrees).
                    x = m.new_bool_var(f"mode[{t.id},{k}]")
                    own = m.new_int_var(lb, h, f"start[{t.id},{k}]")
                    iv = m.new_optional_fixed_size_interval_var(
                        own, mode.duration, x, f"task[{t.id},{k}]"
                    )
                    m.add(own == start).only_enforce_if(x)
                    m.add(size == mode.duration).only_enforce_if(x)
                    tv.modes.append((mode, iv, x))
                    tv.mode_starts.append(own)
                    chosen.append(x)
                m.add_exactly_one(chosen)
            self.vars[t.id] = tv

    def _add_frozen_tasks(self) -> None:
        """Started work is constant: it only blocks successors, robots and conflicts."""
        for f in self.inst.frozen.values():
            iv = self.model.new_fixed_size_interval_var(f.start, f.end - f.start, f"frozen[{f.id}]")
            self.vars[f.id] = _TaskVars(f.start, f.end, iv, f.end - f.start)

    # -- constraints -----------------------------------------------------------------------

    def _enforce(self, constraint: cp_model.Constraint, name: str) -> None:
        if self.soft:
            lit = self.model.new_bool_var(f"assume[{name}]")
            constraint.only_enforce_if(lit)
            self.assumptions[lit.index] = name
            self.assumption_literals.append(lit)

    def _add_precedences(self) -> None:
        """A task starts after each of its predecessors ends."""
        for t in self.inst.tasks.values():
            for pred in t.after:
                self.model.add(self.vars[t.id].start >= self.vars[pred].end)

    def _add_windows(self) -> None:
        """Release times and deadlines (as assumptions when diagnosing)."""
        for t in self.inst.tasks.values():
            tv = self.vars[t.id]
            if self.soft and t.release > 0:
                kind = "replanning time" if t.release == self.inst.at else "earliest start"
                self._enforce(self.model.add(tv.start >= t.release), f"{kind} of {t.id}")
            if t.deadline is not None:
                self._enforce(self.model.add(tv.end <= t.deadline), f"deadline of {t.id}")

    def _add_resource_pools(self) -> None:
        """Per robot type: a cumulative of the modes using it (NoOverlap for one robot)."""
        inst = self.inst
        for rtype, cap in inst.capacity.items():
            demands: list[tuple[cp_model.IntervalVar, int]] = []
            for tid in inst.tasks:
                for mode, iv, _ in self.vars[tid].modes:
                    if n := mode.uses(rtype):
                        demands.append((iv, n))
            up = set(inst.robots_of[rtype])
            for f in inst.frozen.values():
                n = sum(1 for r in f.robots if r in up)
                if n and f.end > inst.at:
                    lo = max(f.start, inst.at)
                    iv = self.model.new_fixed_size_interval_var(lo, f.end - lo, f"busy[{f.id}]")
                    demands.append((iv, n))
            if not demands or sum(n for _, n in demands) <= cap:
                continue
            if cap == 1:
                self.model.add_no_overlap([iv for iv, _ in demands])
            else:
                self.model.add_cumulative([iv for iv, _ in demands], [n for _, n in demands], cap)

    def _add_conflicts(self) -> None:
        """Conflicting tasks never overlap: one NoOverlap per clique of the conflict graph."""
        if self.soft:
            for a, b in self.inst.conflicts:
                va, vb = self.vars[a], self.vars[b]
                order = self.model.new_bool_var(f"order[{a},{b}]")
                lit = self.model.new_bool_var(f"assume[conflict {a}/{b}]")
                self.model.add(va.end <= vb.start).only_enforce_if([lit, order])
                self.model.add(vb.end <= va.start).only_enforce_if([lit, ~order])
                self.assumptions[lit.index] = f"conflict {a}/{b}"
                self.assumption_literals.append(lit)
            return
        for clique in conflict_cliques(self.inst.conflicts):
            self.model.add_no_overlap([self.vars[t].interval for t in clique])

    def _add_makespan(self) -> None:
        for tv in self.vars.values():
            self.model.add(self.makespan >= tv.end)

    def _add_robot_choice(self) -> None:
        """Replanning only: pick specific robots, so the penalty counts real robot swaps.

        Each robot is a NoOverlap of the tasks it may do (started work on it included).
        """
        m, inst = self.model, self.inst
        per_robot: dict[str, list[cp_model.IntervalVar]] = {}
        for tid in inst.tasks:
            tv = self.vars[tid]
            for rtype in {t for mode, _, _ in tv.modes for t, _ in mode.team}:
                need = sum(x * mode.uses(rtype) for mode, _, x in tv.modes)
                ys = []
                for r in inst.robots_of[rtype]:
                    y = m.new_bool_var(f"robot[{tid},{r}]")
                    iv = m.new_optional_interval_var(tv.start, tv.size, tv.end, y, f"on[{tid},{r}]")
                    per_robot.setdefault(r, []).append(iv)
                    self.robot_choice[tid, r] = y
                    ys.append(y)
                m.add(sum(ys) == need)
        for f in inst.frozen.values():
            for r in f.robots:
                if r in per_robot and f.end > inst.at:
                    lo = max(f.start, inst.at)
                    per_robot[r].append(
                        m.new_fixed_size_interval_var(lo, f.end - lo, f"held[{f.id},{r}]")
                    )
        for intervals in per_robot.values():
            if len(intervals) > 1:
                m.add_no_overlap(intervals)

    def _add_end_sum_bounds(self, bounds: Iterable[EndSumBound]) -> None:
        """Redundant machine-relaxation bounds on sums of ends (see ``solver.bounds``)."""
        for b in bounds:
            self.model.add(cp_model.LinearExpr.sum([self.vars[t].end for t in b.tasks]) >= b.value)

    def _add_energy_bounds(self, bounds: EnergyBounds) -> None:
        """Redundant precedence-energy bounds on the makespan and starts (``solver.energy``)."""
        m = self.model
        for tid, tail in bounds.tails:
            m.add(self.makespan >= self.vars[tid].end + tail)
        for tid, value in bounds.starts:
            m.add(self.vars[tid].start >= value)
        if bounds.makespan_lb:
            m.add(self.makespan >= bounds.makespan_lb)

    def _add_unit_assignment(self) -> None:
        """``one_per_robot`` projects: every robot of a task's team covers one capability unit.

        Per robot a NoOverlap of the tasks it may do; per Hall-type capability set a
        redundant cumulative (fixed demands, so it propagates well) over the robots that
        have one of its capabilities (``solver.skills``).
        """
        m, inst = self.model, self.inst
        caps = {t: rt.capabilities for t, rt in inst.project.robot_types.items()}
        per_robot: dict[str, list[cp_model.IntervalVar]] = {}
        for f in inst.frozen.values():
            for r in f.robots:
                if f.end > inst.at:
                    lo = max(f.start, inst.at)
                    iv = m.new_fixed_size_interval_var(lo, f.end - lo, f"held[{f.id},{r}]")
                    per_robot.setdefault(r, []).append(iv)
        for tid in inst.tasks:
            tv = self.vars[tid]
            need = inst.project.tasks[tid].requires
            units: dict[str, list[cp_model.IntVar]] = {c: [] for c in need}
            for rtype, robots in inst.robots_of.items():
                skills = [c for c in need if caps[rtype].get(c, 0) > 0]
                for r in robots if skills else ():
                    y = m.new_bool_var(f"robot[{tid},{r}]")
                    zs = [m.new_bool_var(f"unit[{tid},{r},{c}]") for c in skills]
                    for c, z in zip(skills, zs, strict=True):
                        units[c].append(z)
                        self.unit_choice[tid, r, c] = z
                    m.add(cp_model.LinearExpr.sum(zs) == y)
                    iv = m.new_optional_interval_var(tv.start, tv.size, tv.end, y, f"on[{tid},{r}]")
                    per_robot.setdefault(r, []).append(iv)
                    self.robot_choice[tid, r] = y
            for c, zs in units.items():
                m.add(cp_model.LinearExpr.sum(zs) == need[c])
        for intervals in per_robot.values():
            if len(intervals) > 1:
                m.add_no_overlap(intervals)
        self._add_skill_pools()

    def _add_skill_pools(self) -> None:
        """Per Hall-type capability set a cumulative over the robots having one of them."""
        for pool in skill_pools(self.inst):
            users = [(self.vars[tid].interval, q) for tid, q in pool.demand.items()]
            self.model.add_cumulative([iv for iv, _ in users], [q for _, q in users], pool.holders)

    def _break_copy_symmetry(self, chains: Iterable[Sequence[str]]) -> None:
        """Identical copies of a task group are interchangeable: order them by one task."""
        for chain in chains:
            for a, b in pairwise(chain):
                self.model.add(self.vars[a].start <= self.vars[b].start)

    def hint(self, scheduled: Iterable[Scheduled]) -> None:
        """A whole schedule as the solver's hint: starts, ends, modes, makespan."""
        m, latest = self.model, 0
        for x in scheduled:
            tv = self.vars[x.id]
            latest = max(latest, x.end)
            for var, value in ((tv.start, x.start), (tv.end, x.end), (tv.size, x.mode.duration)):
                if isinstance(var, cp_model.IntVar):
                    m.add_hint(var, value)
            for own in tv.mode_starts:
                m.add_hint(own, x.start)
            for mode, _, lit in tv.modes:
                if isinstance(lit, cp_model.IntVar):
                    m.add_hint(lit, mode == x.mode)
        frozen = [f.end for f in self.inst.frozen.values()]
        m.add_hint(self.makespan, max([latest, *frozen]))

    def branch_on_starts(self) -> None:
        """Search by fixing the task with the earliest possible start at that start first.

        A decision strategy only (no constraint): CP-SAT's ``fixed`` search follows it and
        branches on the rest as usual once every start is fixed.
        """
        starts = [tv.start for tid, tv in self.vars.items() if tid in self.inst.tasks]
        self.model.add_decision_strategy(
            [v for v in starts if isinstance(v, cp_model.IntVar)],
            cp_model.CHOOSE_LOWEST_MIN,
            cp_model.SELECT_MIN_VALUE,
        )

    def hint_units(self, placements: Iterable[UnitPlacement]) -> None:
        """A robot-by-robot schedule as the hint: times, robots and the unit each covers."""
        m, latest = self.model, 0
        covers: set[tuple[str, str, str]] = set()
        for x in placements:
            tv = self.vars[x.id]
            latest = max(latest, x.end)
            for var, value in ((tv.start, x.start), (tv.end, x.end)):
                if isinstance(var, cp_model.IntVar):
                    m.add_hint(var, value)
            covers |= {(x.id, r, c) for r, c in x.units}
        for (tid, r, c), z in self.unit_choice.items():
            m.add_hint(z, (tid, r, c) in covers)
        for (tid, r), y in self.robot_choice.items():
            m.add_hint(y, any((tid, r, c) in covers for c in self.inst.project.tasks[tid].requires))
        m.add_hint(self.makespan, latest)

    # -- objective -------------------------------------------------------------------------

    def team_size(self) -> LinearExpr:
        """Robots over all tasks (frozen ones count as constants, so objectives compare)."""
        frozen = sum(len(f.robots) for f in self.inst.frozen.values())
        if self.inst.assignment:
            return cp_model.LinearExpr.sum([frozen, *self.robot_choice.values()])
        terms = [x * m.size for tv in self.vars.values() for m, _, x in tv.modes]
        return cp_model.LinearExpr.sum([frozen, *terms])

    def sum_end(self) -> LinearExpr:
        return cp_model.LinearExpr.sum([tv.end for tv in self.vars.values()])

    def deviation(self) -> tuple[LinearExpr, LinearExpr]:
        """Paper's replanning penalty: (robot assignment changes, sum |d start| + |d end|).

        Without specific robots the first term is each chosen mode's fewest changes.
        """
        times = {tid: (self.vars[tid].start, self.vars[tid].end) for tid in self.inst.previous}
        if not self.robot_choice and not self.inst.assignment:
            fewest = [
                x * n
                for tid in self.inst.previous
                for mode, _, x in self.vars[tid].modes
                if (n := changes_lower_bound(self.inst, tid, mode))
            ]
            return LinearExpr.sum(fewest), time_deviation(self.model, self.inst, times)
        chosen: dict[str, dict[str, cp_model.IntVar]] = {}
        for (tid, r), y in self.robot_choice.items():
            chosen.setdefault(tid, {})[r] = y
        return deviation(self.model, self.inst, times, chosen)
