"""Solve and replan with the pooled model: makespan phase, full objective, robots, result."""

from __future__ import annotations

import math
import time
from fractions import Fraction

from ortools.sat.python import cp_model

from sitetwin.domain.models import Assignment, Plan, Project
from sitetwin.errors import InputError
from sitetwin.solver.assign import Scheduled, assign_robots
from sitetwin.solver.instance import Instance, build_instance
from sitetwin.solver.options import SolveOptions
from sitetwin.solver.pooled import PooledModel
from sitetwin.solver.result import ModelSize, Result, Status

__all__ = ["replan", "solve"]

_STATUS = {
    cp_model.OPTIMAL: Status.OPTIMAL,
    cp_model.FEASIBLE: Status.FEASIBLE,
    cp_model.INFEASIBLE: Status.INFEASIBLE,
}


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
    options = options or SolveOptions()
    if not project.has_fleet:
        raise InputError("the project has no fleet: give robot counts", field="fleet")
    clock = time.monotonic()
    inst = build_instance(project, options, previous=previous, at_hours=at_hours)
    if missing := _unstaffable(inst):
        return Result(
            status=Status.INFEASIBLE,
            wall_s=0.0,
            size=ModelSize(variables=0, constraints=0),
            message=missing,
        )
    return _Solve(inst, clock).run()


def replan(
    project: Project, previous: Plan, at_hours: float, options: SolveOptions | None = None
) -> Result:
    """Replan at ``at_hours``: tasks started by then keep times and robots (unless a robot of
    an unfinished one is down: it restarts); the rest may move at a cost ``C_x dx + C_t dt``."""
    return solve(project, options, previous=previous, at_hours=at_hours)


def _unstaffable(inst: Instance) -> str:
    """A message for tasks no team of available robots can do ('' if there are none)."""
    for tid, t in inst.tasks.items():
        if not t.modes:
            task = inst.project.tasks[tid]
            caps = ", ".join(sorted(task.requires))
            return (
                f"no available robots can do {tid} (needs {caps}): the robots that could are down"
            )
    return ""


class _Solve:
    def __init__(self, inst: Instance, clock: float) -> None:
        self.inst = inst
        self.opt = inst.options
        self.clock = clock
        w = self.opt.weights
        coefs = [w.makespan, w.sum_end, w.team_size, w.assignment_change, w.time_change]
        self.scale = _common_denominator(coefs)
        self.w = [int(c * self.scale) for c in coefs]

    def _left(self) -> float:
        return max(self.opt.time_limit_s - (time.monotonic() - self.clock), 0.05)

    def _solver(self, time_limit: float) -> cp_model.CpSolver:
        s = cp_model.CpSolver()
        s.parameters.max_time_in_seconds = time_limit
        s.parameters.num_workers = self.opt.workers
        s.parameters.random_seed = self.opt.seed
        s.parameters.log_search_progress = self.opt.log
        if self.opt.workers == 2:
            # Measured on the paper families: the optimum is usually found at once (hint,
            # first solution); what takes time is the proof. Two complete tree searches
            # prove 5-10x faster than CP-SAT's 2-worker default of one search plus LNS.
            s.parameters.subsolvers.extend(["default_lp", "pseudo_costs"])
            s.parameters.num_full_subsolvers = 2
        return s

    def run(self) -> Result:
        # Phase 1: makespan alone. Fast, and its optimum is a valid bound for the full objective.
        first = PooledModel(self.inst)
        first.model.minimize(first.makespan)
        self._hint_previous(first)
        s1 = self._solver(self._left())
        st1 = s1.solve(first.model)
        if st1 == cp_model.INFEASIBLE:
            return self._infeasible(first)
        if st1 not in _STATUS:
            return self._result(
                first, Status.UNKNOWN, None, None, "no plan found in the time limit"
            )
        best_makespan, makespan_bound = int(s1.value(first.makespan)), int(s1.best_objective_bound)
        if self._makespan_only():
            # Phase 1 solved the whole problem; its objective is C_m x makespan (in hours).
            c_m, h = self.opt.weights.makespan, self.inst.to_hours
            status = _STATUS[st1]
            bound = c_m * h(makespan_bound)
            return self._finish(first, s1, status, "", bound=bound)

        second = PooledModel(self.inst)
        proven = st1 == cp_model.OPTIMAL
        if self.opt.lexicographic:
            second.model.add(second.makespan <= best_makespan)
        second.model.add(second.makespan >= makespan_bound)
        second.model.minimize(self._objective(second, with_makespan=True))
        self._hint_from(second, first, s1)
        s2 = self._solver(self._left())
        st2 = s2.solve(second.model)
        if st2 not in _STATUS or st2 == cp_model.INFEASIBLE:
            # Keep phase 1's plan: it is feasible, only not polished. Its objective is
            # evaluated on the plan; C_m x (makespan bound) is a valid bound.
            w = self.opt.weights
            bound = w.makespan * self.inst.to_hours(makespan_bound)
            return self._finish(
                first, s1, Status.FEASIBLE, "second phase found no plan in time", bound=bound
            )
        status = Status.OPTIMAL if st2 == cp_model.OPTIMAL else Status.FEASIBLE
        if self.opt.lexicographic and not proven:
            status = Status.FEASIBLE
        return self._finish(second, s2, status, "")

    def _makespan_only(self) -> bool:
        """Nothing but the makespan counts (e.g. RCPSP benchmarks): one phase is enough."""
        w = self.opt.weights
        penalised = bool(self.inst.previous) and (w.assignment_change or w.time_change)
        return not (w.sum_end or w.team_size or penalised)

    def _objective(self, pm: PooledModel, *, with_makespan: bool) -> cp_model.LinearExpr:
        wm, ws, wr, wx, wt = self.w
        u = self.opt.units_per_hour
        dx, dt = pm.deviation()
        terms = [pm.sum_end(), pm.team_size(), dx, dt, pm.makespan]
        coefs = [ws, wr * u, wx * u, wt, wm if with_makespan else 0]
        return cp_model.LinearExpr.weighted_sum(terms, coefs)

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
        msg: str,
        *,
        bound: float | None = None,
    ) -> Result:
        """Read the plan out of a solved model; ``bound`` overrides the solver's own."""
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
        rows = [
            Assignment(
                id=x.id, start_hours=h(x.start), end_hours=h(x.end), robots=list(teams[x.id])
            )
            for x in scheduled
        ]
        rows += [
            Assignment(id=f.id, start_hours=h(f.start), end_hours=h(f.end), robots=list(f.robots))
            for f in self.inst.frozen.values()
        ]
        order = {tid: k for k, tid in enumerate(self.inst.project.tasks)}
        plan = Plan(tasks=sorted(rows, key=lambda a: (a.start_hours, order[a.id])))
        if bound is not None:
            return self._result(pm, status, plan, (self._evaluate(plan), bound), msg)
        norm = self.scale * self.opt.units_per_hour
        values = (s.objective_value / norm, s.best_objective_bound / norm)
        return self._result(pm, status, plan, values, msg)

    def _evaluate(self, plan: Plan) -> float:
        """The full objective of a plan, in hours, computed from the plan itself."""
        w, h = self.opt.weights, self.inst.to_hours
        total = w.makespan * plan.makespan_hours
        for a in plan.tasks:
            total += w.sum_end * a.end_hours + w.team_size * len(a.robots)
            if old := self.inst.previous.get(a.id):
                total += w.assignment_change * len(set(a.robots) ^ set(old.robots))
                total += w.time_change * (
                    abs(a.start_hours - h(old.start)) + abs(a.end_hours - h(old.end))
                )
        return total

    def _result(
        self,
        pm: PooledModel,
        status: Status,
        plan: Plan | None,
        values: tuple[float, float] | None,
        message: str,
    ) -> Result:
        proto = pm.model.proto
        return Result(
            status=status,
            plan=plan,
            objective=values[0] if values else None,
            bound=values[1] if values else None,
            wall_s=time.monotonic() - self.clock,
            size=ModelSize(variables=len(proto.variables), constraints=len(proto.constraints)),
            message=message,
        )

    def _infeasible(self, pm: PooledModel) -> Result:
        """Name a small set of windows / conflicts that cannot hold together."""
        soft = PooledModel(self.inst, soft=True)
        soft.model.add_assumptions(soft.assumption_literals)
        s = self._solver(min(self._left(), 10.0))
        s.parameters.num_workers = 1
        st = s.solve(soft.model)
        core = [soft.assumptions[i] for i in s.sufficient_assumptions_for_infeasibility()]
        if st == cp_model.INFEASIBLE and core:
            msg = "these cannot all hold: " + ", ".join(sorted(core))
        else:
            msg = "the precedences, started work and the fleet leave no feasible plan"
        return self._result(pm, Status.INFEASIBLE, None, None, msg)


def _common_denominator(values: list[float]) -> int:
    """Smallest integer scale that makes all weights integral (weights as written decimals)."""
    return math.lcm(*(Fraction(str(v)).limit_denominator(10**6).denominator for v in values))
