"""Where a fleet stood when the twin last heard from it: the starting point of a resumed sim.

After a restart the twin rebuilds this from its event log (see ``sitetwin.twin.resume``) and
the simulation continues from it, as real robots would carry on while the server was down.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

from sitetwin.fleet.adapter import MaterialStatus, RobotStatus, TaskOrder

__all__ = ["FleetSnapshot", "MaterialSnapshot", "RobotSnapshot", "RunningSnapshot"]

Hours = Annotated[float, Field(ge=0, allow_inf_nan=False)]


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class RobotSnapshot(_Frozen):
    id: str
    status: RobotStatus
    battery: Annotated[float, Field(ge=0, le=1)] = 1.0
    x: float = 0.0
    y: float = 0.0


class RunningSnapshot(_Frozen):
    """A task under way: its order, when the team started and the last progress heard."""

    order: TaskOrder
    started_hours: Hours
    fraction: Annotated[float, Field(ge=0, le=1)] = 0.0


class MaterialSnapshot(_Frozen):
    id: str
    status: MaterialStatus
    eta_hours: Hours | None = None


class FleetSnapshot(_Frozen):
    at_hours: Hours
    robots: list[RobotSnapshot] = []
    running: list[RunningSnapshot] = []
    materials: list[MaterialSnapshot] = []
    last_seq: Annotated[int, Field(ge=0)] = 0
