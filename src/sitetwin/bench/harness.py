"""Run cases through one or two solvers (in worker processes or on Ray) and check every plan.

The harness knows nothing about where cases come from: a source gives ``Case`` objects,
``RunConfig`` names the solve functions and the check. An instance fails when its problem
cannot be built, a solver raises, a plan breaks a rule, a feasible-by-construction problem
comes back infeasible, or (with a second solver) the two solvers contradict each other.
Running out of time is not a failure: it shows up as a status other than ``optimal``.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from sitetwin.bench.cases import Case, Problem
from sitetwin.bench.executors import run_in_processes
from sitetwin.bench.records import Artifacts, Figures, Record
from sitetwin.bench.solvers import Measure, SolveFn, SourceSolveFn, pooled
from sitetwin.domain.models import Plan
from sitetwin.plan.check import check
from sitetwin.solver import SolveOptions

__all__ = ["CheckFn", "Outcome", "RunConfig", "Solver", "check_problem", "run_case", "run_cases"]

CheckFn = Callable[[Problem, Plan], list[str]]
"""Every rule a plan breaks for a problem, as one-line messages (empty when valid)."""

REL_TOL = 1e-6
"""Objectives agree when they differ by at most this much relative to their size."""


def check_problem(problem: Problem, plan: Plan) -> list[str]:
    """``plan.check`` for the problem, as a replan when the problem is one."""
    found = check(problem.project, plan, previous=problem.previous, at_hours=problem.at_hours)
    return [f"[{v.kind.value}] {v.message}" for v in found]


@dataclass(frozen=True)
class Solver:
    """A named solve function (module-level, so that it can be sent to a worker)."""

    name: str
    fn: SolveFn
    measures: Measure = "objective"
    """Solvers measuring different things are compared on makespan (see ``_compare``)."""
    from_source: SourceSolveFn | None = None
    """Solve from the problem's ``source`` file instead (a solver with its own reader)."""


@dataclass(frozen=True)
class RunConfig:
    options: SolveOptions = field(default_factory=SolveOptions)
    main: Solver = field(default_factory=lambda: Solver("pooled", pooled))
    other: Solver | None = None
    """A second solver run on the same problems, for time ratios and agreement."""
    check: CheckFn = check_problem
    jobs: int = 1
    """Worker processes; 1 solves in this process."""
    keep_plans: bool = False
    """Return every instance's problem and plans (failed ones always come back with them)."""
    executor: Literal["process", "ray"] = "process"
    """``process``: ``jobs`` worker processes here; ``ray``: ``jobs`` Ray tasks at a time."""
    ray_address: str | None = None
    """The Ray cluster to connect to (None: start a local one for the run)."""


@dataclass(frozen=True)
class Outcome:
    records: list[Record]
    wall_s: float

    @property
    def failures(self) -> list[Record]:
        return [r for r in self.records if r.failed]

    @property
    def ok(self) -> bool:
        return not self.failures


@dataclass
class _Solved:
    figures: Figures | None
    plan: Plan | None
    failures: list[str]
    meta: dict[str, Any] = field(default_factory=dict)
    """Measurements a solve function adds to its result's ``meta`` (e.g. the scale bench)."""


def _solve(solver: Solver, problem: Problem, config: RunConfig) -> _Solved:
    """Run and check one solver; the failures it causes, named after the solver."""
    try:
        if solver.from_source is not None:
            if problem.source is None:
                raise ValueError("this solver reads the instance file, and the problem has none")
            result = solver.from_source(problem.source, problem.project, config.options)
        else:
            result = solver.fn(
                problem.project,
                config.options,
                previous=problem.previous,
                at_hours=problem.at_hours,
            )
    except Exception as e:
        return _Solved(None, None, [f"{solver.name}: raised {type(e).__name__}: {e}"])
    try:
        violations = config.check(problem, result.plan) if result.plan is not None else []
    except Exception as e:
        violations = [f"[check] the checker raised {type(e).__name__}: {e}"]
    fig = Figures.of(solver.name, result, violations)
    extra = getattr(result, "meta", None)
    meta = dict(extra) if isinstance(extra, dict) else {}
    failures = []
    if violations:
        failures.append(f"{solver.name}: plan breaks {len(violations)} rule(s): {violations[0]}")
    if problem.feasible and fig.status == "infeasible":
        failures.append(f"{solver.name}: infeasible, but the problem is feasible: {fig.message}")
    return _Solved(fig, result.plan, failures, meta)


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= REL_TOL * max(1.0, abs(a), abs(b))


@dataclass(frozen=True)
class _Side:
    """One solver's figures on the compared scale; ``proven`` only if the scale is its own."""

    name: str
    value: float | None
    bound: float | None
    proven: bool


def _side(fig: Figures, solver: Solver, on: Measure) -> _Side:
    if on == "objective":
        return _Side(fig.solver, fig.objective, fig.bound, fig.optimal)
    own = solver.measures == "makespan"
    return _Side(fig.solver, fig.makespan, fig.bound if own else None, own and fig.optimal)


def _contradictions(a: _Side, b: _Side, on: Measure) -> list[str]:
    """Two solvers of one problem disagree: different optima, or a plan below a proven bound."""
    if a.proven and b.proven and a.value is not None and b.value is not None:
        if not _close(a.value, b.value):
            return [f"optimal {on}s differ: {a.name} {a.value} vs {b.name} {b.value}"]
        return []
    out = []
    for x, y in ((a, b), (b, a)):
        if x.value is None or y.bound is None:
            continue
        if x.value < y.bound and not _close(x.value, y.bound):
            out.append(f"{x.name} {on} {x.value} is below {y.name}'s bound {y.bound}")
    return out


def _compare(
    main: Figures, other: Figures, config: RunConfig
) -> tuple[Measure, bool | None, list[str]]:
    """The scale compared on, whether both optimal agree on it, and contradictions.

    Solvers with the same measure compare objectives. Otherwise (ours with the paper's
    weighted objective against PyJobShop's makespan) they compare makespans: both optimal
    and equal agree; a plan below the other's proven makespan bound is a contradiction.
    """
    assert config.other is not None
    on: Measure = "objective" if config.main.measures == config.other.measures else "makespan"
    a, b = _side(main, config.main, on), _side(other, config.other, on)
    agree = None
    if main.optimal and other.optimal and a.value is not None:
        agree = b.value is not None and _close(a.value, b.value)
    return on, agree, _contradictions(a, b, on)


def run_case(case: Case, config: RunConfig) -> Record:
    """Build, solve (with one or two solvers) and check one case; never raises."""
    try:
        problem = case.build(config.options)
    except Exception as e:
        return Record(
            name=case.name, family=case.family, failures=[f"build: {type(e).__name__}: {e}"]
        )
    solved = [_solve(config.main, problem, config)]
    if config.other is not None:
        solved.append(_solve(config.other, problem, config))
    main = solved[0].figures
    other = solved[1].figures if len(solved) > 1 else None
    failures = [msg for s in solved for msg in s.failures]
    ratio = agree = on = None
    if main is not None and other is not None:
        on, agree, contradictions = _compare(main, other, config)
        failures += contradictions
        if main.wall_s > 0:
            ratio = other.wall_s / main.wall_s
    known = problem.known_objective
    gap_to_known = None
    if known is not None and main is not None and main.objective is not None:
        gap_to_known = (main.objective - known) / max(abs(known), 1e-9)
    return Record(
        name=case.name,
        family=case.family,
        tasks=len(problem.project.tasks),
        robots=len(problem.project.robots),
        main=main,
        other=other,
        time_ratio=ratio,
        objectives_agree=agree,
        compared_on=on,
        known_objective=known,
        gap_to_known=gap_to_known,
        failures=failures,
        meta={**problem.meta, **{k: v for s in solved for k, v in s.meta.items()}},
        artifacts=_artifacts(problem, config, solved) if failures or config.keep_plans else None,
    )


def _artifacts(problem: Problem, config: RunConfig, solved: list[_Solved]) -> Artifacts:
    names = [config.main.name] + ([config.other.name] if config.other else [])
    return Artifacts(
        project=problem.project,
        previous=problem.previous,
        at_hours=problem.at_hours,
        plans={n: s.plan for n, s in zip(names, solved, strict=True) if s.plan is not None},
    )


def _progress(console: Console | None, total: int) -> Progress:
    return Progress(
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.fields[failed]} failed"),
        TimeElapsedColumn(),
        console=console or Console(stderr=True),
        disable=total == 0,
    )


def run_cases(
    cases: Sequence[Case],
    config: RunConfig,
    *,
    console: Console | None = None,
    description: str = "bench",
) -> Outcome:
    """Run every case (``config.jobs`` at a time) with a progress bar; records in case order."""
    clock = time.monotonic()
    records: list[Record | None] = [None] * len(cases)
    failed = finished = 0
    step = max(len(cases) // 20, 1)
    with _progress(console, len(cases)) as progress:
        bar = progress.add_task(description, total=len(cases), failed=0)
        plain = not progress.console.is_terminal

        def done(i: int, record: Record) -> None:
            nonlocal failed, finished
            records[i] = record
            failed += record.failed
            finished += 1
            progress.update(bar, advance=1, failed=failed)
            if plain and (finished % step == 0 or finished == len(cases)):
                # A log (not a terminal) gets no live bar: a line every 5% instead.
                elapsed = time.monotonic() - clock
                progress.console.print(
                    f"{description}: {finished}/{len(cases)} done, {failed} failed, "
                    f"{elapsed:.0f} s",
                    markup=False,
                    highlight=False,
                )

        if config.executor == "ray":
            from sitetwin.bench.executors import run_on_ray

            run_on_ray(cases, config, run_case, done)
        elif config.jobs <= 1:
            for i, case in enumerate(cases):
                done(i, run_case(case, config))
        else:
            run_in_processes(cases, config, run_case, done)
    return Outcome([r for r in records if r is not None], time.monotonic() - clock)
