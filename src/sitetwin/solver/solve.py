"""Solve and replan with the pooled model: makespan phase, full objective, robots, result."""

from __future__ import annotations

from functools import cached_property

from ortools.sat.python import cp_model

from sitetwin.domain.models import Assignment, Plan, Project
from sitetwin.errors import InputError
from sitetwin.solver.assign import (
    Scheduled,
    assign_robots,
    changes_lower_bound,
    robot_changes,
)
from sitetwin.solver.bounds import conflict_cliques
from sitetwin.solver.instance import Instance, build_instance, coarsened
from sitetwin.solver.objective import (
    PROOF_SEARCH_MAX_TASKS,
    STATUS,
    Clock,
    IntegerObjective,
    make_result,
    new_solver,
    sorted_plan,
)
from sitetwin.solver.options import SolveOptions
from sitetwin.solver.pooled import PooledModel, Redundant
from sitetwin.solver.priorities import justified
from sitetwin.solver.result import ModelSize, Result, Status
from sitetwin.solver.unitassign import assign_units
from sitetwin.solver.unitlist import UnitPlacement, best_unit_schedule, unit_list_schedule
from sitetwin.solver.warmstart import best_list_schedule, warm_start

__all__ = ["evaluate", "prepare", "replan", "solve", "unstaffable"]

FIRST_PHASE_SHARE = 0.4
"""Of the time limit, what the makespan phase may use on instances above 40 tasks."""
RELAXATION_SHARE = 0.3
"""Of the time limit, what an MSPSP-like makespan may spend on its skill-set relaxation."""
RELAXATION_MIN_ROBOTS = 15
"""With fewer robots the robot-level search proves sooner on its own. MSPSP 1a/2c at 10 s,
relaxation first for all: of the 32 proofs lost against the run without it 31 had at most
10 resources, of the 20 gained 17 had 15 or more."""
UNIT_ASSIGN_LIMIT_S = 2.0
"""At most this long to find robots for the relaxation's plan (usually milliseconds)."""
EXACT_REPLAN_MAX_TASKS = 40
"""Up to this size a replan whose robots miss the relaxation's bound is solved again with
specific robots (exact); above, the relaxation's plan is kept (a replan must be quick)."""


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
    inst, clock = prepared
    return _Solve(coarsened(inst), clock).run()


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


class _Staffed(cp_model.CpSolverSolutionCallback):
    """Robots for each improving plan of the skill-set relaxation; keeps the best staffed."""

    def __init__(self, inst: Instance, pm: PooledModel, clock: Clock) -> None:
        super().__init__()
        self.inst, self.pm, self.clock = inst, pm, clock
        self.best: list[UnitPlacement] | None = None

    def on_solution_callback(self) -> None:
        times = [
            (tid, int(self.value(self.pm.vars[tid].start)), int(self.value(self.pm.vars[tid].end)))
            for tid in self.inst.tasks
        ]
        limit = min(self.clock.left(), UNIT_ASSIGN_LIMIT_S)
        placed = assign_units(self.inst, times, limit)
        if placed is None:
            # Robots would have to switch tasks: list-schedule robot by robot in the
            # relaxation's start order instead, packed forward-backward.
            start = {tid: (a, tid) for tid, a, _ in times}
            listed = unit_list_schedule(self.inst, start.__getitem__)
            if len(listed) == len(self.inst.tasks):
                placed = list(justified(self.inst, unit_list_schedule, listed))
        if placed and (self.best is None or _end(placed) < _end(self.best)):
            self.best = placed


def _end(plan: list[UnitPlacement]) -> int:
    return max((x.end for x in plan), default=0)


class _Solve:
    def __init__(self, inst: Instance, clock: Clock) -> None:
        self.inst = inst
        self.opt = inst.options
        self.clock = clock
        self.objective = IntegerObjective(self.opt)
        self.for_makespan = Redundant.of(inst, end_sums=False, energy=self._makespan_only())

    def run(self) -> Result:
        relaxed: tuple[list[UnitPlacement] | None, int] = (None, 0)
        if self._relaxation_first():
            outcome = self._relaxed_units()
            if isinstance(outcome, Result):
                return outcome
            relaxed = outcome
        # Phase 1: makespan alone. Fast, and its optimum is a valid bound for the full objective.
        first = PooledModel(self.inst, redundant=self.for_makespan)
        first.model.minimize(first.makespan)
        placed, at_least = relaxed
        if at_least:
            first.model.add(first.makespan >= at_least)
        if placed:
            first.hint_units(placed)
        else:
            self._hint_previous(first)
        if self._robot_by_robot_makespan():
            first.branch_on_starts()
        s1 = self._solver(self._first_phase_limit())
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

        second = self._full_model(best_makespan, makespan_bound)
        self._hint_from(second, first, s1)
        s2 = self._solver(self.clock.left())
        st2 = s2.solve(second.model)
        if st2 not in STATUS or st2 == cp_model.INFEASIBLE:
            # Keep phase 1's plan: feasible, only not polished.
            msg = "second phase found no plan in time"
            return self._finish(first, s1, Status.FEASIBLE, msg, bound=bound)
        proven = st2 == cp_model.OPTIMAL and (st1 == cp_model.OPTIMAL or not self.opt.lexicographic)
        status = Status.OPTIMAL if proven else Status.FEASIBLE
        if not self.inst.previous or self.inst.assignment:
            return self._finish(second, s2, status)
        return self._replanned(second, s2, status, (best_makespan, makespan_bound))

    @cached_property
    def _cliques(self) -> bool:
        return any(len(c) > 2 for c in conflict_cliques(self.inst.conflicts))

    def _solver(self, limit: float) -> cp_model.CpSolver:
        """A solver tuned to this instance's size and conflict cliques."""
        return new_solver(
            self.opt,
            limit,
            tasks=len(self.inst.tasks),
            cliques=self._cliques,
            makespan_only=self._makespan_only(),
            start_search=self._robot_by_robot_makespan(),
        )

    def _robot_by_robot_makespan(self) -> bool:
        """Makespan alone with robots chosen one by one (MSPSP-like): search on starts."""
        return self._makespan_only() and self.inst.assignment

    def _relaxation_first(self) -> bool:
        """MSPSP-like makespan without started work and with many robots: search the
        skill-set relaxation first."""
        return (
            self._robot_by_robot_makespan()
            and not self.inst.frozen
            and not self.inst.previous
            and len(self.inst.up) >= RELAXATION_MIN_ROBOTS
        )

    def _relaxed_units(self) -> Result | tuple[list[UnitPlacement] | None, int]:
        """The makespan on the skill-set relaxation (no robot literals), then robots for it.

        The relaxation's bound holds for the instance. When its plan gets robots that stay
        with each task throughout (``assign_units``) it is a plan of the instance: proven
        optimal if the relaxation was, else the hint of the robot-level search that gets
        the time left. Returns that plan's result, or (hint, makespan bound) for the search.
        """
        pm = PooledModel(self.inst, redundant=self.for_makespan, units=False)
        pm.model.minimize(pm.makespan)
        listed = best_unit_schedule(self.inst)
        if listed:
            pm.hint_units(listed)
        s = new_solver(
            self.opt,
            self.clock.left() * RELAXATION_SHARE,
            tasks=len(self.inst.tasks),
            makespan_only=True,
        )
        staffed = _Staffed(self.inst, pm, self.clock)
        st = s.solve(pm.model, staffed)
        if st not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
            return listed, 0  # the robot-level model finds what is wrong (or runs out of time)
        bound, placed = int(s.best_objective_bound), staffed.best
        if placed is None:
            return listed, bound
        if _end(placed) > bound or st != cp_model.OPTIMAL:
            return placed, bound
        modes = {tid: t.modes[0] for tid, t in self.inst.tasks.items()}
        scheduled = [Scheduled(x.id, x.start, x.end, modes[x.id]) for x in placed]
        plan = self._plan(scheduled, {x.id: tuple(r for r, _ in x.units) for x in placed})
        hours = self.opt.weights.makespan * self.inst.to_hours(bound)
        return make_result(
            pm.model, self.clock, Status.OPTIMAL, plan, (evaluate(self.inst, plan), hours)
        )

    @cached_property
    def redundant(self) -> Redundant:
        """The makespan phase's symmetry breaking plus the ``sum(end)`` bounds."""
        return self.for_makespan.with_end_sums(self.inst)

    def _first_phase_limit(self) -> float:
        """All the time on small instances (phase 1 proves in a blink); a share on large ones,
        where the makespan is rarely proven and the full objective needs time too."""
        if len(self.inst.tasks) <= PROOF_SEARCH_MAX_TASKS or self._makespan_only():
            return self.clock.left()
        return self.clock.left() * FIRST_PHASE_SHARE

    def _full_model(
        self, best_makespan: int, makespan_bound: int, *, robots: bool = False, at_least: int = 0
    ) -> PooledModel:
        """The full objective, with what phase 1 (and a relaxation) proved about it."""
        pm = PooledModel(self.inst, robots=robots, redundant=self.redundant)
        if self.opt.lexicographic:
            pm.model.add(pm.makespan <= best_makespan)
        pm.model.add(pm.makespan >= makespan_bound)
        objective = self._objective(pm)
        if at_least:
            pm.model.add(objective >= at_least)
        pm.model.minimize(objective)
        return pm

    def _replanned(
        self,
        relaxed: PooledModel,
        s: cp_model.CpSolver,
        status: Status,
        makespan: tuple[int, int],
    ) -> Result:
        """A replan solved without specific robots: exact if the robots meet its bound.

        The relaxation counts each mode's fewest robot changes. When the assignment after
        the solve keeps that many, the plan's true objective equals the relaxation's, so
        the relaxation's optimum is the replan's. Otherwise a small replan is solved again
        with specific robots (hinted with this plan); a large one keeps this plan, with the
        relaxation's bound, which is valid for the replan.
        """
        scheduled = self._scheduled(relaxed, s)
        teams = assign_robots(self.inst, scheduled)
        fewest = sum(changes_lower_bound(self.inst, x.id, x.mode) for x in scheduled)
        exact = robot_changes(self.inst, teams) == fewest
        plan = self._plan(scheduled, teams)
        objective = evaluate(self.inst, plan)
        bound = self.objective.hours(s.best_objective_bound)
        if exact:
            return make_result(relaxed.model, self.clock, status, plan, (objective, bound))
        if len(self.inst.tasks) <= EXACT_REPLAN_MAX_TASKS:
            full = self._full_model(*makespan, robots=True, at_least=int(s.best_objective_bound))
            self._hint_plan(full, scheduled, teams)
            s3 = self._solver(self.clock.left())
            st3 = s3.solve(full.model)
            if st3 in (cp_model.OPTIMAL, cp_model.FEASIBLE):
                proven = status is Status.OPTIMAL and st3 == cp_model.OPTIMAL
                return self._finish(full, s3, Status.OPTIMAL if proven else Status.FEASIBLE)
        return make_result(relaxed.model, self.clock, Status.FEASIBLE, plan, (objective, bound))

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
        """The old plan, list-scheduled again in its order, as a starting point for a replan;
        for a makespan-only plan (RCPSP-like) the best of a few list schedules, robot by
        robot on ``one_per_robot`` instances (MSPSP-like)."""
        if self.inst.previous:
            pm.hint(warm_start(self.inst))
        elif not self._makespan_only():
            return
        elif self.inst.assignment:  # robots are chosen in the model: hint them too
            if placements := best_unit_schedule(self.inst):
                pm.hint_units(placements)
        elif plan := best_list_schedule(self.inst):
            pm.hint(plan)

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
        scheduled = self._scheduled(pm, s)
        if pm.robot_choice:
            chosen = [key for key, y in pm.robot_choice.items() if s.boolean_value(y)]
            teams = {x.id: tuple(r for t, r in chosen if t == x.id) for x in scheduled}
        else:
            teams = assign_robots(self.inst, scheduled)
        plan = self._plan(scheduled, teams)
        if bound is not None:
            values = (evaluate(self.inst, plan), bound)
        else:
            values = (
                self.objective.hours(s.objective_value),
                self.objective.hours(s.best_objective_bound),
            )
        return make_result(pm.model, self.clock, status, plan, values, msg)

    def _scheduled(self, pm: PooledModel, s: cp_model.CpSolver) -> list[Scheduled]:
        """Each free task's start, end and mode in the solver's solution."""
        scheduled: list[Scheduled] = []
        for tid in self.inst.tasks:
            tv = pm.vars[tid]
            mode = next(m for m, _, x in tv.modes if isinstance(x, int) or s.boolean_value(x))
            scheduled.append(Scheduled(tid, int(s.value(tv.start)), int(s.value(tv.end)), mode))
        return scheduled

    def _plan(self, scheduled: list[Scheduled], teams: dict[str, tuple[str, ...]]) -> Plan:
        h = self.inst.to_hours
        rows = [
            Assignment(
                id=x.id, start_hours=h(x.start), end_hours=h(x.end), robots=list(teams[x.id])
            )
            for x in scheduled
        ]
        return sorted_plan(self.inst, rows)

    def _hint_plan(
        self, pm: PooledModel, scheduled: list[Scheduled], teams: dict[str, tuple[str, ...]]
    ) -> None:
        """A whole plan as the hint: starts, modes and robots."""
        for x in scheduled:
            tv = pm.vars[x.id]
            if isinstance(tv.start, cp_model.IntVar):
                pm.model.add_hint(tv.start, x.start)
            for mode, _, lit in tv.modes:
                if isinstance(lit, cp_model.IntVar):
                    pm.model.add_hint(lit, mode == x.mode)
        for (tid, r), y in pm.robot_choice.items():
            pm.model.add_hint(y, r in teams[tid])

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
