"""The change vocabulary: typed, immutable edits to a project (a union on ``kind``)."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, TypeAdapter

__all__ = [
    "AddConflict",
    "AddDependency",
    "Change",
    "ChangeList",
    "RemoveConflict",
    "RemoveDependency",
    "RobotCount",
    "RobotDown",
    "RobotUp",
    "SetDeadline",
    "SetDuration",
    "SetEarliestStart",
    "ShiftStart",
    "change_list_adapter",
]

Hours = Annotated[float, Field(allow_inf_nan=False)]


class _Change(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class AddDependency(_Change):
    """``successor`` may start only after ``task`` has finished (paper type 1, ``+``)."""

    kind: Literal["add_dependency"] = "add_dependency"
    task: str
    successor: str


class RemoveDependency(_Change):
    """Drop the precedence ``task`` -> ``successor`` (paper type 1, ``-``)."""

    kind: Literal["remove_dependency"] = "remove_dependency"
    task: str
    successor: str


class SetDuration(_Change):
    """The task now takes ``hours`` (paper type 2)."""

    kind: Literal["duration"] = "duration"
    task: str
    hours: Annotated[Hours, Field(gt=0)]


class ShiftStart(_Change):
    """The task's earliest start moves by ``hours`` (+ later, - earlier; paper type 3)."""

    kind: Literal["start_shift"] = "start_shift"
    task: str
    hours: Hours


class SetEarliestStart(_Change):
    """The task may not start before ``hours`` (e.g. its material arrives then)."""

    kind: Literal["earliest_start"] = "earliest_start"
    task: str
    hours: Annotated[Hours, Field(ge=0)]


class RobotCount(_Change):
    """``delta`` more (or fewer) robots of a type (paper type 4)."""

    kind: Literal["robot_count"] = "robot_count"
    robot_type: str
    delta: int


class AddConflict(_Change):
    """The two tasks may not run at the same time (paper type 5)."""

    kind: Literal["add_conflict"] = "add_conflict"
    tasks: tuple[str, str]


class RemoveConflict(_Change):
    """The two tasks may run at the same time again."""

    kind: Literal["remove_conflict"] = "remove_conflict"
    tasks: tuple[str, str]


class RobotDown(_Change):
    """A specific robot is out of service."""

    kind: Literal["robot_down"] = "robot_down"
    robot: str


class RobotUp(_Change):
    """A robot that was down is back."""

    kind: Literal["robot_up"] = "robot_up"
    robot: str


class SetDeadline(_Change):
    """The task must finish by ``hours`` (None lifts the deadline)."""

    kind: Literal["deadline"] = "deadline"
    task: str
    hours: Annotated[Hours, Field(gt=0)] | None


Change = Annotated[
    AddDependency
    | RemoveDependency
    | SetDuration
    | ShiftStart
    | SetEarliestStart
    | RobotCount
    | AddConflict
    | RemoveConflict
    | RobotDown
    | RobotUp
    | SetDeadline,
    Field(discriminator="kind"),
]


class ChangeList(BaseModel):
    """Our own file format: ``{"changes": [{"kind": ..., ...}, ...]}``."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    changes: list[Change]


change_list_adapter: TypeAdapter[list[Change]] = TypeAdapter(list[Change])
