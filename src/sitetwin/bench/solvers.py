"""Solve functions a bench can run, by name; all share ``solver.solve``'s contract.

They are module-level functions so worker processes can receive them by reference.
"""

from __future__ import annotations

from typing import Protocol

from sitetwin.domain.models import Plan, Project
from sitetwin.solver import Result, SolveOptions, solve

__all__ = ["SOLVERS", "SolveFn", "pooled", "solve_with"]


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


SOLVERS: dict[str, SolveFn] = {"pooled": pooled, "bigm": bigm}


def solve_with(name: str) -> SolveFn:
    """The registered solve function ``name`` (looked up at call time, so tests can swap it)."""
    return SOLVERS[name]
