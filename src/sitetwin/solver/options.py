"""Solver options: objective weights, limits, and the model's time unit."""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, model_validator

__all__ = ["SolveOptions", "Weights"]


class Weights(BaseModel):
    """Objective weights per hour (the paper's C_m >> C_s ~ C_r ~ C_x ~ C_t).

    objective = C_m * makespan + C_s * sum(end) + C_r * sum(team size)
                [+ C_x * robot-assignment changes + C_t * sum(|d start| + |d end|) when replanning]
    with times in hours; internally every term is scaled to integer time units.
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    makespan: Annotated[float, Field(ge=0)] = 1000.0
    sum_end: Annotated[float, Field(ge=0)] = 1.0
    team_size: Annotated[float, Field(ge=0)] = 1.0
    assignment_change: Annotated[float, Field(ge=0)] = 1.0
    time_change: Annotated[float, Field(ge=0)] = 1.0


class SolveOptions(BaseModel):
    """How to solve: limits, workers, seed, time unit, weighted or lexicographic objective."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    time_limit_s: Annotated[float, Field(gt=0)] = 60.0
    workers: Annotated[int, Field(ge=1)] = 2
    seed: Annotated[int, Field(ge=0)] = 0
    time_unit_hours: Annotated[float, Field(gt=0)] = 1 / 60
    """Length of one model time step; task times are rounded to it (default one minute)."""
    weights: Weights = Weights()
    lexicographic: bool = False
    """Minimise makespan first, then the rest of the objective with the makespan fixed."""
    log: bool = False

    @model_validator(mode="after")
    def _unit_divides_hour(self) -> SolveOptions:
        per_hour = 1 / self.time_unit_hours
        if abs(per_hour - round(per_hour)) > 1e-6:
            raise ValueError("time_unit_hours must divide an hour (1/60, 0.25, 1, ...)")
        return self

    @property
    def units_per_hour(self) -> int:
        """Model time steps per hour (60 for the default one-minute unit)."""
        return round(1 / self.time_unit_hours)
