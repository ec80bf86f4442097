"""Solve and replan with the pooled model: makespan phase, full objective, robots, result."""

from __future__ import annotations

from ortools.sat.python import cp_model

from sitetwin.domain.models import Assignment, Plan, Project
from sitetwin.errors import InputError
from sitetwin.solver.assign import Scheduled, assign_robots
from sitetwin.solver.instance import Instance, build_instance
from sitetwin.solver.objective import (
    STATUS,
    Clock,
    IntegerObjective,
    make_result,
    new_solver,
    sorted_plan,
)
from sitetwin.solver.options import SolveOptions
from sitetwin.solver.pooled import PooledModel
from sitetwin.solver.result import ModelSize, Result, Status

__all__ = ["evaluate", "prepare", "replan", "solve", "unstaffable"]


def solve(
    project: Project,
    options: SolveOptions | None = None,
    *,
    previous: Plan | None = None,
    at_hours: float | None = None,
) -> Result:
    """An optimal plan (or the best found in the time limit) for ``project``.

    With ``previous`` and ``at_hours`` this replans: work started by then is frozen and
    deviations from ``previous`` are penalised (see ``replan``).
    """
    prepared = prepare(project, options or SolveOptions(), previous, at_hours)
    if isinstance(prepared, Result):
        return prepared
    return _Solve(*prepared).run()


def prepare(
    project: Project, options: SolveOptions, previous: Plan | None, at_hours: float | None
) -> tuple[Instance, Clock] | Result:
    """The instance and the solve's clock, or the result when no model is needed."""
    if not project.has_fleet:
        raise InputError("the project has no fleet: give robot counts", field="fleet")
    clock = Clock(options.time_limit_s)
    inst = build_instance(project, options, previous=previous, at_hours=at_hours)
    if missing := unstaffable(inst):
        return Result(
            status=Status.INFEASIBLE,
            wall_s=clock.elapsed(),
            size=ModelSize(variables=0, constraints=0),
            message=missing,
        )
    return inst, clock


def replan(
    project: Project, previous: Plan, at_hours: float, options: SolveOptions | None = None
) -> Result:
    """Replan at ``at_hours``: tasks started by then keep times and robots (unless a robot of
    an unfinished one is down: it restarts); the rest may move at a cost ``C_x dx + C_t dt``."""
    return solve(project, options, previous=previous, at_hours=at_hours)


def unstaffable(inst: Instance) -> str:
    """A message for a task no team of available robots can do ('' if there is none)."""
    for tid, t in inst.tasks.items():
        if not t.modes:
            caps = ", ".join(sorted(inst.project.tasks[tid].requires))
            return (
                f"no available robots can do {tid} (needs {caps}): the robots that could are down"
            )
    return ""


def evaluate(inst: Instance, plan: Plan) -> float:
    """The full objective of a plan, in hours, computed from the plan itself."""
    w, h = inst.options.weights, inst.to_hours
    total = w.makespan * plan.makespan_hours
    for a in plan.tasks:
        total += w.sum_end * a.end_hours + w.team_size * len(a.robots)
        if old := inst.previous.get(a.id):
            total += w.assignment_change * len(set(a.robots) ^ set(old.robots))
            total += w.time_change * (
                abs(a.start_hours - h(old.start)) + abs(a.end_hours - h(old.end))
            )
    return total


class _Solve:
    def __init__(self, inst: Instance, clock: Clock) -> None:
        self.inst = inst
        self.opt = inst.options
        self.clock = clock
        self.objective = IntegerObjective(self.opt)

    def run(self) -> Result:
        # Phase 1: makespan alone. Fast, and its optimum is a valid bound for the full objective.
        first = PooledModel(self.inst)
        first.model.minimize(first.makespan)
        self._hint_previous(first)
        s1 = new_solver(self.opt, self.clock.left(), tasks=len(self.inst.tasks))
        st1 = s1.solve(first.model)
        if st1 == cp_model.INFEASIBLE:
            return self._infeasible(first)
        if st1 not in STATUS:
            return make_result(
                first.model, self.clock, Status.UNKNOWN, message="no plan found in the time limit"
            )
        best_makespan, makespan_bound = int(s1.value(first.makespan)), int(s1.best_objective_bound)
        # C_m x (makespan bound) is a valid bound on the full objective.
        bound = self.opt.weights.makespan * self.inst.to_hours(makespan_bound)
        if self._makespan_only():
            return self._finish(first, s1, STATUS[st1], bound=bound)

        second = PooledModel(self.inst)
        if self.opt.lexicographic:
            second.model.add(second.makespan <= best_makespan)
        second.model.add(second.makespan >= makespan_bound)
        second.model.minimize(self._objective(second))
        self._hint_from(second, first, s1)
        s2 = new_solver(self.opt, self.clock.left(), tasks=len(self.inst.tasks))
        st2 = s2.solve(second.model)
        if st2 not in STATUS or st2 == cp_model.INFEASIBLE:
            # Keep phase 1's plan: feasible, only not polished.
            msg = "second phase found no plan in time"
            return self._finish(first, s1, Status.FEASIBLE, msg, bound=bound)
        proven = st2 == cp_model.OPTIMAL and (st1 == cp_model.OPTIMAL or not self.opt.lexicographic)
        return self._finish(second, s2, Status.OPTIMAL if proven else Status.FEASIBLE)

    def _makespan_only(self) -> bool:
        """Nothing but the makespan counts (e.g. RCPSP benchmarks): one phase is enough."""
        w = self.opt.weights
        penalised = bool(self.inst.previous) and (w.assignment_change or w.time_change)
        return not (w.sum_end or w.team_size or penalised)

    def _objective(self, pm: PooledModel) -> cp_model.LinearExpr:
        dx, dt = pm.deviation()
        return self.objective.expression(
            makespan=pm.makespan,
            sum_end=pm.sum_end(),
            team_size=pm.team_size(),
            robot_changes=dx,
            time_changes=dt,
        )

    def _hint_previous(self, pm: PooledModel) -> None:
        """The old plan as a starting point for a replan."""
        for tid, old in self.inst.previous.items():
            tv = pm.vars[tid]
            if isinstance(tv.start, cp_model.IntVar):
                pm.model.add_hint(tv.start, max(old.start, self.inst.tasks[tid].release))

    def _hint_from(self, pm: PooledModel, src: PooledModel, s: cp_model.CpSolver) -> None:
        for tid, tv in pm.vars.items():
            sv = src.vars[tid]
            if isinstance(tv.start, cp_model.IntVar):
                pm.model.add_hint(tv.start, s.value(sv.start))
            for (_, _, x), (_, _, y) in zip(tv.modes, sv.modes, strict=True):
                if isinstance(x, cp_model.IntVar):
                    pm.model.add_hint(x, s.boolean_value(y))

    def _finish(
        self,
        pm: PooledModel,
        s: cp_model.CpSolver,
        status: Status,
        msg: str = "",
        *,
        bound: float | None = None,
    ) -> Result:
        """Read the plan out of a solved model.

        With ``bound`` the model solved another objective (phase 1): the plan's objective is
        then evaluated on the plan and ``bound`` reported instead of the solver's.
        """
        scheduled: list[Scheduled] = []
        for tid in self.inst.tasks:
            tv = pm.vars[tid]
            mode = next(m for m, _, x in tv.modes if isinstance(x, int) or s.boolean_value(x))
            scheduled.append(Scheduled(tid, int(s.value(tv.start)), int(s.value(tv.end)), mode))
        if pm.robot_choice:
            chosen = [key for key, y in pm.robot_choice.items() if s.boolean_value(y)]
            teams = {x.id: tuple(r for t, r in chosen if t == x.id) for x in scheduled}
        else:
            teams = assign_robots(self.inst, scheduled)
        h = self.inst.to_hours
        plan = sorted_plan(
            self.inst,
            [
                Assignment(
                    id=x.id, start_hours=h(x.start), end_hours=h(x.end), robots=list(teams[x.id])
                )
                for x in scheduled
            ],
        )
        if bound is not None:
            values = (evaluate(self.inst, plan), bound)
        else:
            values = (
                self.objective.hours(s.objective_value),
                self.objective.hours(s.best_objective_bound),
            )
        return make_result(pm.model, self.clock, status, plan, values, msg)

    def _infeasible(self, pm: PooledModel) -> Result:
        """Name a small set of windows / conflicts that cannot hold together."""
        soft = PooledModel(self.inst, soft=True)
        soft.model.add_assumptions(soft.assumption_literals)
        # Cores of assumptions come from a single sequential search.
        s = new_solver(self.opt.model_copy(update={"workers": 1}), min(self.clock.left(), 10.0))
        st = s.solve(soft.model)
        core = [soft.assumptions[i] for i in s.sufficient_assumptions_for_infeasibility()]
        if st == cp_model.INFEASIBLE and core:
            msg = "these cannot all hold: " + ", ".join(sorted(core))
        else:
            msg = "the precedences, started work and the fleet leave no feasible plan"
        return make_result(pm.model, self.clock, Status.INFEASIBLE, message=msg)
