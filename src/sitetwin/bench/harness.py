"""Run cases through one or two solvers in worker processes and check every plan.

The harness knows nothing about where cases come from: a source gives ``Case`` objects,
``RunConfig`` names the solve functions and the check. An instance fails when its problem
cannot be built, a solver raises, a plan breaks a rule, a feasible-by-construction problem
comes back infeasible, or (with a second solver) the two solvers contradict each other.
Running out of time is not a failure: it shows up as a status other than ``optimal``.
"""

from __future__ import annotations

import multiprocessing
import time
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from typing import Any

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from sitetwin.bench.cases import Case, Problem
from sitetwin.bench.records import Artifacts, Figures, Record
from sitetwin.bench.solvers import SolveFn, pooled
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
        result = solver.fn(
            problem.project, config.options, previous=problem.previous, at_hours=problem.at_hours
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


def _contradictions(a: Figures, b: Figures) -> list[str]:
    """Two solvers of one problem disagree: different optima, or a plan below a proven bound."""
    if a.optimal and b.optimal and a.objective is not None and b.objective is not None:
        if not _close(a.objective, b.objective):
            return [
                f"optimal objectives differ: {a.solver} {a.objective} vs {b.solver} {b.objective}"
            ]
        return []
    out = []
    for x, y in ((a, b), (b, a)):
        if x.objective is None or y.bound is None:
            continue
        if x.objective < y.bound and not _close(x.objective, y.bound):
            out.append(f"{x.solver} objective {x.objective} is below {y.solver}'s bound {y.bound}")
    return out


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
    ratio = agree = None
    if main is not None and other is not None:
        failures += _contradictions(main, other)
        if main.wall_s > 0:
            ratio = other.wall_s / main.wall_s
        if main.optimal and other.optimal and main.objective is not None:
            agree = other.objective is not None and _close(main.objective, other.objective)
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

        if config.jobs <= 1:
            for i, case in enumerate(cases):
                done(i, run_case(case, config))
        else:
            spawn = multiprocessing.get_context("spawn")
            with ProcessPoolExecutor(max_workers=config.jobs, mp_context=spawn) as pool:
                futures: dict[Future[Record], int] = {
                    pool.submit(run_case, case, config): i for i, case in enumerate(cases)
                }
                try:
                    for future in as_completed(futures):
                        done(futures[future], future.result())
                except BaseException:
                    pool.shutdown(wait=False, cancel_futures=True)
                    raise
    return Outcome([r for r in records if r is not None], time.monotonic() - clock)
