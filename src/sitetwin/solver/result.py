"""What a solve returns: status, plan, objective, bound, gap, time and model size."""

from __future__ import annotations

from enum import StrEnum
from typing import Any

from pydantic import BaseModel, ConfigDict

from sitetwin.domain.models import Plan

__all__ = ["ModelSize", "Result", "Status"]


class Status(StrEnum):
    OPTIMAL = "optimal"
    FEASIBLE = "feasible"
    INFEASIBLE = "infeasible"
    UNKNOWN = "unknown"


class ModelSize(BaseModel):
    model_config = ConfigDict(frozen=True)

    variables: int
    constraints: int


class Result(BaseModel):
    """Outcome of a solve. ``plan`` is None unless a solution was found.

    ``objective`` and ``bound`` are in the objective's hour-scaled units; ``gap`` is relative.
    """

    model_config = ConfigDict(frozen=True)

    status: Status
    plan: Plan | None = None
    objective: float | None = None
    bound: float | None = None
    wall_s: float
    size: ModelSize
    message: str = ""

    @property
    def gap(self) -> float | None:
        if self.objective is None or self.bound is None:
            return None
        if self.objective == 0:
            return 0.0
        return abs(self.objective - self.bound) / abs(self.objective)

    @property
    def makespan_hours(self) -> float | None:
        return self.plan.makespan_hours if self.plan else None

    def to_json(self) -> dict[str, Any]:
        """The ``--json`` output: status, figures and one row per task, ordered by start."""
        return {
            "status": self.status.value,
            "makespan_hours": self.makespan_hours,
            "objective": self.objective,
            "bound": self.bound,
            "gap": self.gap,
            "wall_s": round(self.wall_s, 4),
            "variables": self.size.variables,
            "constraints": self.size.constraints,
            "message": self.message,
            "tasks": [a.model_dump() for a in self.plan.tasks] if self.plan else [],
        }
