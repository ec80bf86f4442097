"""One line of a bench report per instance: sizes, each solver's figures, and what failed."""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict

from sitetwin.domain.models import Plan, Project
from sitetwin.solver.result import Result

__all__ = ["Artifacts", "Figures", "Record"]


class Figures(BaseModel):
    """What one solver did on one instance; ``violations`` come from ``plan.check``."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    solver: str
    status: str
    objective: float | None = None
    bound: float | None = None
    gap: float | None = None
    makespan: float | None = None
    wall_s: float
    variables: int
    constraints: int
    violations: list[str] = []
    message: str = ""

    @classmethod
    def of(cls, solver: str, result: Result, violations: list[str]) -> Figures:
        return cls(
            solver=solver,
            status=result.status.value,
            objective=result.objective,
            bound=result.bound,
            gap=result.gap,
            makespan=result.makespan_hours,
            wall_s=result.wall_s,
            variables=result.size.variables,
            constraints=result.size.constraints,
            violations=violations,
            message=result.message,
        )

    @property
    def optimal(self) -> bool:
        return self.status == "optimal"


class Artifacts(BaseModel):
    """Enough to re-check an instance by hand: the problem and every solver's plan."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    project: Project
    previous: Plan | None = None
    at_hours: float | None = None
    plans: dict[str, Plan] = {}


class Record(BaseModel):
    """An instance's outcome. ``failures`` empty means it passed; ``other`` is set by compare."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    name: str
    family: str
    tasks: int = 0
    robots: int = 0
    main: Figures | None = None
    other: Figures | None = None
    time_ratio: float | None = None
    """other.wall_s / main.wall_s: how many times faster the main solver was."""
    objectives_agree: bool | None = None
    """Both optimal and equal objectives (None unless both proved optimality)."""
    compared_on: str | None = None
    """``objective``, or ``makespan`` when the two solvers minimise different things."""
    known_objective: float | None = None
    gap_to_known: float | None = None
    failures: list[str] = []
    meta: dict[str, Any] = {}
    artifacts: Artifacts | None = None
    """Kept for failed instances, or for all with ``RunConfig.keep_plans``."""

    @property
    def failed(self) -> bool:
        return bool(self.failures)

    def flat(self) -> dict[str, Any]:
        """The record as one flat row (``main`` figures at top level, ``other_`` prefixed)."""
        row: dict[str, Any] = {"name": self.name, "family": self.family}
        row |= {"tasks": self.tasks, "robots": self.robots}
        for prefix, fig in (("", self.main), ("other_", self.other)):
            if fig is not None:
                row |= {f"{prefix}{k}": v for k, v in fig.model_dump().items()}
        row |= {
            "time_ratio": self.time_ratio,
            "objectives_agree": self.objectives_agree,
            "compared_on": self.compared_on,
            "known_objective": self.known_objective,
            "gap_to_known": self.gap_to_known,
            "failures": self.failures,
            "meta": self.meta,
        }
        return row
