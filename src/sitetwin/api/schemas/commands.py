"""What operators send: interventions, typed changes, disruptions, replans."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from sitetwin.api.schemas.common import Create, Public
from sitetwin.api.schemas.plans import PlanVersionPublic
from sitetwin.changes import Change
from sitetwin.fleet.adapter import DisruptionKind
from sitetwin.twin.events import Preview

__all__ = [
    "ChangeResult",
    "ChangesCreate",
    "ConfirmResult",
    "DisruptionCreate",
    "DisruptionResult",
    "InterventionCreate",
    "InterventionPublic",
    "RejectCreate",
    "ReplanCreate",
]

Text = Annotated[str, Field(max_length=4000)]


class InterventionCreate(Create):
    """A site update in words (read by ``nl.interpret``), or typed changes to preview."""

    text: Text = ""
    changes: Annotated[list[Change], Field(default_factory=list, max_length=100)]

    @model_validator(mode="after")
    def _something(self) -> InterventionCreate:
        if not self.text.strip() and not self.changes:
            raise ValueError("give text or changes")
        return self


class InterventionPublic(Public):
    id: str
    text: str
    status: str
    """pending, confirmed or rejected."""
    preview: Preview
    """The changes read from the text, people's descriptions of them, where in the text
    each was read, questions about anything unclear, and why they cannot apply (if so)."""
    received_revision: int
    decided_revision: int | None
    reason: str
    applied: bool


class RejectCreate(Create):
    reason: Text = ""


class ConfirmResult(Public):
    intervention: InterventionPublic
    plan: PlanVersionPublic | None
    """The plan the confirmation adopted (None if it was confirmed before)."""


class ChangesCreate(Create):
    changes: Annotated[list[Change], Field(min_length=1, max_length=100)]


class ChangeResult(Public):
    plan: PlanVersionPublic
    duplicate: bool
    """The Idempotency-Key was seen before: nothing new was applied."""


class DisruptionCreate(Create):
    """Something happened on site. With a simulated fleet it happens to the simulation (the
    twin then sees it in the robots' reports); otherwise it is recorded and replanned."""

    kind: Literal[
        DisruptionKind.ROBOT_BREAKDOWN,
        DisruptionKind.ROBOT_REPAIRED,
        DisruptionKind.TASK_SLOW,
        DisruptionKind.MATERIAL_DELAYED,
    ]
    robot: str | None = None
    task: str | None = None
    material: str | None = None
    factor: Annotated[float, Field(gt=0, le=100)] | None = None
    """task_slow: the remaining work takes this many times as long."""
    until_hours: Annotated[float, Field(ge=0, allow_inf_nan=False)] | None = None
    """material_delayed: when it arrives (site-clock hours)."""
    detail: Text = ""


class DisruptionResult(Public):
    accepted_by: Literal["simulation", "twin"]
    plan: PlanVersionPublic | None
    """The plan adopted for it (twin); a simulation replans once the robots report it."""


class ReplanCreate(Create):
    reason: Annotated[str, Field(min_length=1, max_length=500)] = "operator request"
