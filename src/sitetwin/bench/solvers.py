"""Solve functions a bench can run, by name; all share ``solver.solve``'s contract.

They are module-level functions so worker processes can receive them by reference.
"""

from __future__ import annotations

from typing import Literal, Protocol

from sitetwin.domain.models import Plan, Project
from sitetwin.solver import Result, SolveOptions, solve

__all__ = ["MEASURES", "SOLVERS", "Measure", "SolveFn", "SourceSolveFn", "pooled", "solve_with"]

Measure = Literal["objective", "makespan"]
"""What a solver's objective and bound are: the paper's weighted objective, or makespan."""


class SolveFn(Protocol):
    """``solver.solve``'s signature: a project, options, and optionally a replan point."""

    def __call__(
        self,
        project: Project,
        options: SolveOptions | None = None,
        *,
        previous: Plan | None = None,
        at_hours: float | None = None,
    ) -> Result: ...


class SourceSolveFn(Protocol):
    """A solver with its own reader: the instance file, our project of it, options."""

    def __call__(self, source: str, project: Project, options: SolveOptions) -> Result: ...


def pooled(
    project: Project,
    options: SolveOptions | None = None,
    *,
    previous: Plan | None = None,
    at_hours: float | None = None,
) -> Result:
    """The product's planner (pooled CP-SAT model)."""
    return solve(project, options, previous=previous, at_hours=at_hours)


def bigm(
    project: Project,
    options: SolveOptions | None = None,
    *,
    previous: Plan | None = None,
    at_hours: float | None = None,
) -> Result:
    """The paper's big-M formulation, the reference the pooled model must beat."""
    from sitetwin.solver.bigm import solve_bigm

    return solve_bigm(project, options, previous=previous, at_hours=at_hours)


def pyjobshop(
    project: Project,
    options: SolveOptions | None = None,
    *,
    previous: Plan | None = None,
    at_hours: float | None = None,
) -> Result:
    """PyJobShop's multi-mode model on its OR-Tools backend; minimises makespan only."""
    from sitetwin.bench.pyjobshop_model import pyjobshop_solve

    return pyjobshop_solve(project, options, previous=previous, at_hours=at_hours)


def pyjobshop_file(source: str, project: Project, options: SolveOptions) -> Result:
    """PyJobShop's own reader and model of a PSPLIB or FJSPLIB file."""
    from sitetwin.bench.pyjobshop_model import pyjobshop_file as solve_file

    return solve_file(source, project, options)


SOLVERS: dict[str, SolveFn] = {"pooled": pooled, "bigm": bigm, "pyjobshop": pyjobshop}
MEASURES: dict[str, Measure] = {"pyjobshop": "makespan"}
"""Solvers whose objective is not the project's weighted one (default ``objective``)."""


def solve_with(name: str) -> SolveFn:
    """The registered solve function ``name`` (looked up at call time, so tests can swap it)."""
    return SOLVERS[name]
