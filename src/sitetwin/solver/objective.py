"""What both encodings share: the integer objective, the replanning penalty, the CP-SAT setup.

Pooled and big-M models build their own variables but must minimise exactly the same
number, or the benchmark's "same optimum" comparison means nothing.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from fractions import Fraction
from math import lcm

from ortools.sat.python import cp_model

from sitetwin.domain.models import Assignment, Plan
from sitetwin.solver.instance import Instance
from sitetwin.solver.options import SolveOptions
from sitetwin.solver.result import ModelSize, Result, Status

__all__ = [
    "STATUS",
    "Clock",
    "IntegerObjective",
    "deviation",
    "make_result",
    "new_solver",
    "sorted_plan",
    "time_deviation",
]

STATUS = {
    cp_model.OPTIMAL: Status.OPTIMAL,
    cp_model.FEASIBLE: Status.FEASIBLE,
    cp_model.INFEASIBLE: Status.INFEASIBLE,
}


class IntegerObjective:
    """``C_m M + C_s sum(end) + C_r sum(team) + C_x dx + C_t dt`` with integral coefficients.

    Times are in model units and weights are per hour, so team and robot-change terms are
    multiplied by units per hour; all weights by the smallest scale that makes them whole.
    """

    def __init__(self, options: SolveOptions) -> None:
        w = options.weights
        coefs = [w.makespan, w.sum_end, w.team_size, w.assignment_change, w.time_change]
        self.scale = lcm(*(Fraction(str(c)).limit_denominator(10**6).denominator for c in coefs))
        self.makespan, self.sum_end, self.team, self.change, self.shift = (
            int(c * self.scale) for c in coefs
        )
        self.per_hour = options.units_per_hour

    def expression(
        self,
        *,
        makespan: cp_model.LinearExprT,
        sum_end: cp_model.LinearExprT,
        team_size: cp_model.LinearExprT,
        robot_changes: cp_model.LinearExprT,
        time_changes: cp_model.LinearExprT,
        with_makespan: bool = True,
    ) -> cp_model.LinearExpr:
        u = self.per_hour
        return cp_model.LinearExpr.weighted_sum(
            [sum_end, team_size, robot_changes, time_changes, makespan],
            [self.sum_end, self.team * u, self.change * u, self.shift,
             self.makespan if with_makespan else 0],
        )  # fmt: skip

    def hours(self, value: float) -> float:
        """An objective value of the model, in the paper's hour-based units."""
        return value / (self.scale * self.per_hour)


def deviation(
    model: cp_model.CpModel,
    inst: Instance,
    times: Mapping[str, tuple[cp_model.LinearExprT, cp_model.LinearExprT]],
    chosen: Mapping[str, Mapping[str, cp_model.LinearExprT]],
) -> tuple[cp_model.LinearExpr, cp_model.LinearExpr]:
    """The paper's replanning penalty over tasks that may still move.

    ``dx = sum_i sum_r |x_ir - x0_ir|`` from the robot choice literals ``chosen[task][robot]``
    (an old robot that can no longer be chosen counts as changed), and
    ``dt = sum_i |start - start0| + |end - end0|`` from ``times[task] = (start, end)``.
    """
    dx: list[cp_model.LinearExprT] = []
    for tid, old in inst.previous.items():
        picks = chosen.get(tid, {})
        dx += [y for r, y in picks.items() if r not in old.robots]
        dx += [1 - picks[r] if r in picks else 1 for r in old.robots]
    return cp_model.LinearExpr.sum(dx), time_deviation(model, inst, times)


def time_deviation(
    model: cp_model.CpModel,
    inst: Instance,
    times: Mapping[str, tuple[cp_model.LinearExprT, cp_model.LinearExprT]],
) -> cp_model.LinearExpr:
    """``sum_i |start - start0| + |end - end0|`` over the tasks that may still move."""
    dt: list[cp_model.LinearExprT] = []
    for tid, old in inst.previous.items():
        start, end = times[tid]
        for which, var, was in (("start", start, old.start), ("end", end, old.end)):
            d = model.new_int_var(0, inst.horizon + abs(was), f"d{which}[{tid}]")
            model.add(d >= var - was)
            model.add(d >= was - var)
            dt.append(d)
    return cp_model.LinearExpr.sum(dt)


class Clock:
    """Time left of the solve's budget, shared by its phases.

    A solve that runs to its limit still has to read its plan out and assign robots
    (20-50 ms at 300 tasks, and CP-SAT stops a little late): 5% of the limit, at most
    0.1 s, is kept for that, so a solve ends within its limit.
    """

    def __init__(self, limit_s: float) -> None:
        self.limit_s = limit_s
        self.reserve_s = min(0.05 * limit_s, 0.1)
        self.started = time.monotonic()

    def left(self) -> float:
        return max(self.limit_s - self.reserve_s - self.elapsed(), 0.05)

    def elapsed(self) -> float:
        return time.monotonic() - self.started


PROOF_SEARCH_MAX_TASKS = 40
"""Up to this size two complete searches beat CP-SAT's search + LNS default on 2 workers."""


def new_solver(
    options: SolveOptions,
    time_limit: float,
    *,
    tasks: int = 0,
    cliques: bool = False,
    makespan_only: bool = False,
    start_search: bool = False,
) -> cp_model.CpSolver:
    """A CP-SAT solver with the options' limits, workers and seed, tuned to the size.

    ``cliques``: the model has conflict cliques (NoOverlaps of three or more tasks).
    ``makespan_only``: nothing but the makespan is minimised (RCPSP-like benchmarks).
    ``start_search``: the model has the earliest-start strategy (robot-by-robot makespan).
    """
    s = cp_model.CpSolver()
    s.parameters.max_time_in_seconds = time_limit
    s.parameters.num_workers = options.workers
    s.parameters.random_seed = options.seed
    s.parameters.log_search_progress = options.log
    # CP-SAT's own SIGINT handler leaves SIGINT at SIG_DFL after a solve: a server (or any
    # caller) that solved once would then die on Ctrl-C without shutting down.
    s.parameters.catch_sigint_signal = False
    if options.workers == 2 and tasks <= PROOF_SEARCH_MAX_TASKS and not makespan_only:
        # Measured on the paper families: the optimum is usually found at once (hint, first
        # solution); what takes time is the proof. Two complete tree searches prove 5-10x
        # faster than CP-SAT's 2-worker default of one search plus LNS. On large instances
        # (FJSP mk08: 587 vs 523 at 30 s) the plan found matters more: keep LNS there.
        # With conflict cliques the stronger LP pays (paper conflict family, 120 instances:
        # 7% less CPU, slowest 0.79 -> 0.52 s CPU); without, it costs (+29% on easy ones).
        s.parameters.subsolvers.extend(["max_lp" if cliques else "default_lp", "pseudo_costs"])
        # Probing in presolve finds nothing on these small models and costs ~10% of CPU
        # (paper families: 3.18 -> 2.82 s CPU on 80 instances, 5.31 -> 4.79 s on the 12
        # slowest conflict instances).
        s.parameters.cp_model_probing_level = 0
        s.parameters.num_full_subsolvers = 2
    # Makespan alone (PSPLIB J30 / MSPSP-like: scarce pools, no sum of ends whose bound the
    # proof needs): finding the optimum is the hard part, and CP-SAT's default of one search
    # plus LNS finds it where two searches do not (J30, 11 hardest at 10 s: 7 vs 2 at the
    # optimum) and proves the mid-hard ones no slower (9 that take 1-7 s: 1.2 vs 2.0 s CPU).
    # With robots chosen one by one (MSPSP-like) the one search follows the model's
    # strategy (earliest start first, ``PooledModel.branch_on_starts``): with learned
    # clauses that is a schedule-building search, which proves where CP-SAT's own
    # heuristics wander among the robot literals. With the robot-by-robot hints, against
    # the default search without them (A/B side by side, 10 s): MSPSP 1a/2c, 46 hard
    # instances, 37 vs 33 at the optimum and 18 vs 11 proven. On pooled models it is no
    # gain: J30's 38 hardest level (34 vs 35 at the optimum, 24 vs 23 proven), the full
    # J30 469 proven against 472, Brandimarte at 30 s level; Luby restarts in this search
    # proved less (MSPSP, 3 vs 8 of 17).
    if options.workers == 2 and start_search:
        s.parameters.subsolvers.append("fixed")
        s.parameters.num_full_subsolvers = 1
    return s


def sorted_plan(inst: Instance, rows: Sequence[Assignment]) -> Plan:
    """A plan with the frozen tasks added, ordered by start time, then project order."""
    h = inst.to_hours
    frozen = [
        Assignment(id=f.id, start_hours=h(f.start), end_hours=h(f.end), robots=list(f.robots))
        for f in inst.frozen.values()
    ]
    order = {tid: k for k, tid in enumerate(inst.project.tasks)}
    return Plan(tasks=sorted([*rows, *frozen], key=lambda a: (a.start_hours, order[a.id])))


def make_result(
    model: cp_model.CpModel,
    clock: Clock,
    status: Status,
    plan: Plan | None = None,
    values: tuple[float, float] | None = None,
    message: str = "",
) -> Result:
    proto = model.proto
    return Result(
        status=status,
        plan=plan,
        objective=values[0] if values else None,
        bound=values[1] if values else None,
        wall_s=clock.elapsed(),
        size=ModelSize(variables=len(proto.variables), constraints=len(proto.constraints)),
        message=message,
    )
