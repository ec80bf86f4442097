"""Disruptions for the emulator: the simulated fleet's breakdown, repair and slow task, plus
going silent (a vehicle that drops off the bus, or stays connected and says nothing)::

    disruptions:
      - {at: 1.0, kind: robot_breakdown, robot: R2-1}
      - {at: 2.0, kind: robot_repair, robot: R2-1}
      - {at: 0.5, kind: task_slow, task: T10, factor: 1.5}
      - {at: 1.5, kind: robot_silent, robot: R3-1, mode: drop, for_hours: 0.5}
      - {kind: robot_silent, robot: R2-2, mode: mute, after_work_hours: 0.1}

Times are site hours from the emulator's epoch. ``after_work_hours`` ties going silent to the
work instead: that long after the robot (from ``at`` on) begins an action of an order — what a
test needs when the order's send time is not known in advance.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field

from sitetwin.domain.io import read_document, validate_document
from sitetwin.fleet.scenario import RobotBreakdown, RobotRepair, TaskSlow

__all__ = ["EmulatorDisruption", "EmulatorScenario", "RobotSilent", "load_emulator_scenario"]


class RobotSilent(BaseModel):
    """From ``at`` the robot stops talking: ``drop`` its connection (the broker publishes its
    last will) or ``mute`` (connected, but no more messages); back after ``for_hours``."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    kind: Literal["robot_silent"] = "robot_silent"
    at: Annotated[float, Field(ge=0, allow_inf_nan=False)] = 0.0
    robot: str
    mode: Literal["drop", "mute"] = "drop"
    for_hours: Annotated[float, Field(gt=0, allow_inf_nan=False)] | None = None
    after_work_hours: Annotated[float, Field(ge=0, allow_inf_nan=False)] | None = None
    """Wait (after ``at``) until the robot begins an order's action, then this long."""


EmulatorDisruption = Annotated[
    RobotBreakdown | RobotRepair | TaskSlow | RobotSilent, Field(discriminator="kind")
]


class EmulatorScenario(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    seed: int | None = None
    disruptions: list[EmulatorDisruption] = []


def load_emulator_scenario(path: str | Path) -> EmulatorScenario:
    text, data = read_document(path)
    return validate_document(EmulatorScenario, data if data is not None else {}, text, str(path))
