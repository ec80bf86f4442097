"""The paper's big-M formulation in CP-SAT: the reference the pooled model is checked against.

One Boolean ``x_ir`` per (task, robot); task times ``t^s_i``/``t^e_i``; per-robot times
``t^s_ir``/``t^e_ir`` tied to the task's by big-M (``T_large`` = the instance horizon); robot
no-overlap with ``y_ijr`` and big-M; conflicts with ``y_ij`` and big-M. It reads the same
integer data as the pooled model (``build_instance``: time units, releases including the
replanning time, deadlines, frozen work, robots that are up, the previous plan), so the two
solve exactly the same problem and their optima must agree. It is slow by design (weak
linear relaxation, robot symmetry): use ``sitetwin.solver.solve`` for real work.

Deviations from the paper, none of which changes an optimum:

- ``x_ir`` exists only for robots that are up and have at least one capability the task
  needs; any other robot adds cost and occupancy and covers nothing.
- Per-robot-type durations: the team's duration is its slowest member's (``d_i`` below).
- Replanning ``T_-`` (frozen work) are constants: their ends count in ``sum(end)`` and
  their robots in the team size, as in the pooled model, and they hold their robots from
  ``max(start, T_R)`` to their end.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ortools.sat.python import cp_model

from sitetwin.domain.models import Assignment, Plan, Project
from sitetwin.errors import InputError, SolverError
from sitetwin.solver.instance import Instance, units_up
from sitetwin.solver.objective import (
    STATUS,
    Clock,
    IntegerObjective,
    deviation,
    make_result,
    new_solver,
    sorted_plan,
)
from sitetwin.solver.options import SolveOptions
from sitetwin.solver.result import Result, Status
from sitetwin.solver.solve import prepare

__all__ = ["BigMModel", "replan_bigm", "solve_bigm"]

LinearExpr = cp_model.LinearExpr


@dataclass
class _TaskVars:
    """A task's variables; frozen tasks have constant times and no ``x_ir``."""

    start: cp_model.IntVar | int
    end: cp_model.IntVar | int
    duration: cp_model.IntVar | int = 0
    x: dict[str, cp_model.IntVar] = field(default_factory=dict)
    """x_ir per candidate robot, in fleet order."""
    robot_start: dict[str, cp_model.IntVar] = field(default_factory=dict)
    robot_end: dict[str, cp_model.IntVar] = field(default_factory=dict)
    type_duration: dict[str, int] = field(default_factory=dict)
    """Duration in time units if a robot of this type is in the team (per candidate type)."""


class BigMModel:
    """Builds the paper's model; each equation family is one small method."""

    def __init__(self, inst: Instance) -> None:
        self.inst = inst
        self.model = cp_model.CpModel()
        self.big = inst.horizon
        """T_large: every time lies in [0, horizon], so no difference of two exceeds it."""
        self.robot_type = {r.id: r.type for r in inst.project.robots}
        self.vars: dict[str, _TaskVars] = {}
        self.makespan = self.model.new_int_var(0, inst.horizon, "makespan")
        self._add_variables()
        self._add_frozen_tasks()
        self._add_durations()
        self._add_robot_times()
        self._add_capabilities()
        self._add_precedences()
        self._add_windows()
        self._add_robot_schedules()
        self._add_conflicts()
        self._add_makespan()

    # -- variables -------------------------------------------------------------------------

    def _candidates(self, tid: str) -> list[str]:
        """Robots that are up and have some capability ``tid`` needs, in fleet order."""
        project = self.inst.project
        need = project.tasks[tid].requires
        return [
            r
            for t, rt in project.robot_types.items()
            if any(rt.capabilities.get(c, 0) > 0 for c in need)
            for r in self.inst.robots_of[t]
        ]

    def _add_variables(self) -> None:
        """x_ir Boolean, 0 <= t^s_i, t^e_i, t^s_ir, t^e_ir <= horizon (eqs. assignment/time)."""
        m, h, unit = self.model, self.inst.horizon, self.inst.options.time_unit_hours
        for tid in self.inst.tasks:
            task = self.inst.project.tasks[tid]
            tv = _TaskVars(m.new_int_var(0, h, f"ts[{tid}]"), m.new_int_var(0, h, f"te[{tid}]"))
            for r in self._candidates(tid):
                rtype = self.robot_type[r]
                tv.type_duration[rtype] = units_up(task.duration_for({rtype}), unit)
                tv.x[r] = m.new_bool_var(f"x[{tid},{r}]")
                tv.robot_start[r] = m.new_int_var(0, h, f"ts[{tid},{r}]")
                tv.robot_end[r] = m.new_int_var(0, h, f"te[{tid},{r}]")
                m.add(tv.robot_end[r] >= tv.robot_start[r])
            self.vars[tid] = tv

    def _add_frozen_tasks(self) -> None:
        """Started work (T_-) is constant: t^s_i = 0t^s_i, t^e_i = 0t^e_i, x_ir = 0x_ir."""
        for f in self.inst.frozen.values():
            self.vars[f.id] = _TaskVars(f.start, f.end, f.end - f.start)

    # -- constraints -----------------------------------------------------------------------

    def _add_durations(self) -> None:
        """t^e_i = t^s_i + d_i with d_i the slowest chosen robot type's duration, exactly.

        d_i >= dur(r) x_ir makes d_i at least the slowest member's duration. That alone would
        be exact under minimisation of makespan and sum(end) (a longer task never helps them),
        but not with the replanning term |t^e_i - 0t^e_i|, which can reward a late end. So
        d_i is also capped: for each duration level D below the top one,
        d_i <= D + (D_max - D) * sum(x_ir : dur(r) > D), i.e. no slower robot means d_i <= D.
        """
        m = self.model
        for tid in self.inst.tasks:
            tv = self.vars[tid]
            levels = sorted(set(tv.type_duration.values()))
            if len(levels) == 1:
                tv.duration = levels[0]
            else:
                d = m.new_int_var(levels[0], levels[-1], f"d[{tid}]")
                for r, x in tv.x.items():
                    m.add(d >= tv.type_duration[self.robot_type[r]] * x)
                for level in levels[:-1]:
                    slower = [x for r, x in tv.x.items() if self._dur(tv, r) > level]
                    m.add(d <= level + (levels[-1] - level) * LinearExpr.sum(slower))
                tv.duration = d
            m.add(tv.end == tv.start + tv.duration)

    def _dur(self, tv: _TaskVars, robot: str) -> int:
        return tv.type_duration[self.robot_type[robot]]

    def _add_robot_times(self) -> None:
        """A team member's start and end equal the task's (the paper's four big-M rows)."""
        m, big = self.model, self.big
        for tid in self.inst.tasks:
            tv = self.vars[tid]
            for r, x in tv.x.items():
                ts, te = tv.robot_start[r], tv.robot_end[r]
                m.add(tv.start <= ts + big * (1 - x))
                m.add(tv.start >= ts - big * (1 - x))
                m.add(tv.end <= te + big * (1 - x))
                m.add(tv.end >= te - big * (1 - x))

    def _add_capabilities(self) -> None:
        """sum_r a_kr x_ir >= b_ki for every capability k the task needs."""
        types = self.inst.project.robot_types
        for tid in self.inst.tasks:
            tv = self.vars[tid]
            for cap, amount in self.inst.project.tasks[tid].requires.items():
                robots = list(tv.x)
                have = [types[self.robot_type[r]].capabilities.get(cap, 0) for r in robots]
                self.model.add(LinearExpr.weighted_sum([tv.x[r] for r in robots], have) >= amount)

    def _add_precedences(self) -> None:
        """t^s_i >= t^e_j for every predecessor j of i."""
        for t in self.inst.tasks.values():
            for pred in t.after:
                self.model.add(self.vars[t.id].start >= self.vars[pred].end)

    def _add_windows(self) -> None:
        """T^s_i <= t^s_i and t^e_i <= T^e_i (the release includes the replanning time)."""
        for t in self.inst.tasks.values():
            tv = self.vars[t.id]
            if t.release > 0:
                self.model.add(tv.start >= t.release)
            if t.deadline is not None:
                self.model.add(tv.end <= t.deadline)

    def _add_robot_schedules(self) -> None:
        """One robot, one task at a time: y_ijr orders each pair (eqs. robot_schedule1/2).

        Frozen work holds its robots from max(start, T_R) to its end, as a constant block.
        """
        m, big, inst = self.model, self.big, self.inst
        ids = list(inst.tasks)
        for a, i in enumerate(ids):
            vi = self.vars[i]
            for j in ids[a + 1 :]:
                vj = self.vars[j]
                for r in vi.x.keys() & vj.x.keys():
                    y = m.new_bool_var(f"y[{i},{j},{r}]")
                    m.add(vi.robot_end[r] <= vj.robot_start[r] + big * (1 - y))
                    m.add(vj.robot_end[r] <= vi.robot_start[r] + big * y)
        for f in inst.frozen.values():
            if f.end <= inst.at:
                continue
            lo = max(f.start, inst.at)
            for i in ids:
                vi = self.vars[i]
                for r in f.robots:
                    if r in vi.x:
                        y = m.new_bool_var(f"y[{i},{f.id},{r}]")
                        m.add(vi.robot_end[r] <= lo + big * (1 - y))
                        m.add(f.end <= vi.robot_start[r] + big * y)

    def _add_conflicts(self) -> None:
        """Conflicting tasks never overlap: y_ij orders each pair (eqs. task_conflict1-3)."""
        m, big = self.model, self.big
        seen: set[frozenset[str]] = set()
        for i, j in self.inst.conflicts:
            if frozenset((i, j)) in seen:
                continue
            seen.add(frozenset((i, j)))
            vi, vj = self.vars[i], self.vars[j]
            y = m.new_bool_var(f"y[{i},{j}]")
            m.add(vi.end <= vj.start + big * (1 - y))
            m.add(vj.end <= vi.start + big * y)

    def _add_makespan(self) -> None:
        for tv in self.vars.values():
            self.model.add(self.makespan >= tv.end)

    # -- objective -------------------------------------------------------------------------

    def team_size(self) -> LinearExpr:
        """sum_i sum_r x_ir, frozen teams included as constants (as in the pooled model)."""
        frozen = sum(len(f.robots) for f in self.inst.frozen.values())
        return LinearExpr.sum([frozen, *(x for tv in self.vars.values() for x in tv.x.values())])

    def sum_end(self) -> LinearExpr:
        return LinearExpr.sum([tv.end for tv in self.vars.values()])

    def deviation(self) -> tuple[LinearExpr, LinearExpr]:
        """Delta x = sum_{T_+} sum_r |x_ir - 0x_ir|, Delta t = sum_{T_+} |dt^s| + |dt^e|."""
        times = {tid: (self.vars[tid].start, self.vars[tid].end) for tid in self.inst.previous}
        chosen = {tid: self.vars[tid].x for tid in self.inst.previous}
        return deviation(self.model, self.inst, times, chosen)


def solve_bigm(
    project: Project,
    options: SolveOptions | None = None,
    *,
    previous: Plan | None = None,
    at_hours: float | None = None,
) -> Result:
    """Solve ``project`` with the paper's big-M model (same contract as ``solver.solve``)."""
    options = options or SolveOptions()
    if project.capability_mode != "amounts":
        raise InputError(
            "the big-M reference model implements the paper's additive capabilities only",
            field="capability_mode",
        )
    prepared = prepare(project, options, previous, at_hours)
    if isinstance(prepared, Result):
        return prepared
    return _Solve(*prepared).run()


def replan_bigm(
    project: Project, previous: Plan, at_hours: float, options: SolveOptions | None = None
) -> Result:
    """Replan at ``at_hours`` with the big-M model (same contract as ``solver.replan``)."""
    return solve_bigm(project, options, previous=previous, at_hours=at_hours)


class _Solve:
    """Phases and read-out of the big-M model, with the pooled model's objective scaling."""

    def __init__(self, inst: Instance, clock: Clock) -> None:
        self.inst = inst
        self.opt = inst.options
        self.clock = clock
        self.objective = IntegerObjective(self.opt)

    def _solve(self, bm: BigMModel) -> tuple[cp_model.CpSolver, cp_model.CpSolverStatus]:
        s = new_solver(self.opt, self.clock.left(), tasks=len(self.inst.tasks))
        status = s.solve(bm.model)
        if status == cp_model.MODEL_INVALID:
            raise SolverError(f"internal: invalid big-M model: {bm.model.validate()}")
        return s, status

    def run(self) -> Result:
        lex_proven = True
        makespan_cap: int | None = None
        if self.opt.lexicographic:
            first = BigMModel(self.inst)
            first.model.minimize(first.makespan)
            self._hint_previous(first)
            s1, st1 = self._solve(first)
            if st1 not in STATUS or st1 == cp_model.INFEASIBLE:
                return self._no_plan(first, st1)
            lex_proven = st1 == cp_model.OPTIMAL
            makespan_cap = int(s1.value(first.makespan))
        bm = BigMModel(self.inst)
        if makespan_cap is not None:
            bm.model.add(bm.makespan <= makespan_cap)
        bm.model.minimize(self._objective(bm))
        self._hint_previous(bm)
        s, st = self._solve(bm)
        if st not in STATUS or st == cp_model.INFEASIBLE:
            return self._no_plan(bm, st)
        status = Status.OPTIMAL if st == cp_model.OPTIMAL and lex_proven else Status.FEASIBLE
        return self._finish(bm, s, status)

    def _objective(self, bm: BigMModel) -> LinearExpr:
        """C_m makespan + C_s sum(end) + C_r sum(x) [+ C_x dx + C_t dt], in units x scale."""
        dx, dt = bm.deviation()
        return self.objective.expression(
            makespan=bm.makespan,
            sum_end=bm.sum_end(),
            team_size=bm.team_size(),
            robot_changes=dx,
            time_changes=dt,
        )

    def _hint_previous(self, bm: BigMModel) -> None:
        """The old plan as a starting point for a replan: its starts and robots."""
        for tid, old in self.inst.previous.items():
            tv = bm.vars[tid]
            if isinstance(tv.start, cp_model.IntVar):
                bm.model.add_hint(tv.start, max(old.start, self.inst.tasks[tid].release))
            for r, x in tv.x.items():
                bm.model.add_hint(x, r in old.robots)

    def _finish(self, bm: BigMModel, s: cp_model.CpSolver, status: Status) -> Result:
        """The plan read off x_ir; each end recomputed from the team and checked against t^e_i."""
        inst, h = self.inst, self.inst.to_hours
        rows: list[Assignment] = []
        for tid in inst.tasks:
            tv = bm.vars[tid]
            team = [r for r, x in tv.x.items() if s.boolean_value(x)]
            start, end = int(s.value(tv.start)), int(s.value(tv.end))
            types = {bm.robot_type[r] for r in team}
            task = inst.project.tasks[tid]
            expected = start + units_up(task.duration_for(types), inst.options.time_unit_hours)
            if end != expected:
                raise SolverError(
                    f"internal: big-M end of {tid} is {end}, its team {team} implies {expected}"
                )
            rows.append(Assignment(id=tid, start_hours=h(start), end_hours=h(end), robots=team))
        values = (
            self.objective.hours(s.objective_value),
            self.objective.hours(s.best_objective_bound),
        )
        return make_result(bm.model, self.clock, status, sorted_plan(inst, rows), values)

    def _no_plan(self, bm: BigMModel, status: cp_model.CpSolverStatus) -> Result:
        if status == cp_model.INFEASIBLE:
            msg = "the windows, precedences, conflicts, started work and fleet leave no plan"
            return make_result(bm.model, self.clock, Status.INFEASIBLE, message=msg)
        msg = "no plan found in the time limit"
        return make_result(bm.model, self.clock, Status.UNKNOWN, message=msg)
