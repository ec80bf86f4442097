"""What a bench runs: named cases whose problems are built inside the worker process.

A case carries only a picklable builder so that the main process stays light and a
problem that needs work to set up (a replan needs the original plan) is prepared where
it is solved, outside the timed solve.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from sitetwin.domain.models import Plan, Project
from sitetwin.solver.options import SolveOptions

__all__ = ["Builder", "Case", "Problem"]


@dataclass(frozen=True)
class Problem:
    """One solver input: a project, and for a replan the plan being executed and T_R."""

    project: Project
    previous: Plan | None = None
    at_hours: float | None = None
    meta: dict[str, Any] = field(default_factory=dict)
    """Facts about how the problem was made (windows, T_R, preparation time) for the report."""
    known_objective: float | None = None
    """A known optimum or best known value to report the gap to (external sets)."""
    feasible: bool = True
    """Known to have a plan: an ``infeasible`` answer is then a solver bug."""
    source: str | None = None
    """The file the problem was loaded from, for a solver with its own reader."""


Builder = Callable[[SolveOptions], Problem]
"""Makes the problem in the worker; gets the run's solve options for any preparation."""


@dataclass(frozen=True)
class Case:
    """A named bench instance of a family; ``build`` must be picklable (module-level)."""

    name: str
    family: str
    build: Builder
