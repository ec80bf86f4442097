"""Scripted disruptions (and operator actions) for a simulated run, from code or a YAML file.

A scenario file::

    seed: 7
    disruptions:
      - {at: 1.0, kind: robot_breakdown, robot: R2-1}
      - {at: 2.5, kind: robot_repair, robot: R2-1}
      - {at: 0.5, kind: task_slow, task: T10, factor: 1.5}
      - {at: 0.0, kind: material_delay, material: M-T5, until: 1.5}
    operator:
      - {at: 1.0, text: "Installing the window frame will take 2 hours."}
      - {at: 2.0, changes: [{kind: duration, task: T13, hours: 1.5}]}

``disruptions`` happen to the simulated world (the fleet reports what it sees); ``operator``
actions are what a person tells the twin (text goes through the intervention flow and is
confirmed; typed changes are submitted as they are). Times are site-clock hours.
"""

from __future__ import annotations

from collections.abc import Collection
from pathlib import Path
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from sitetwin.changes import Change
from sitetwin.domain.io import parse_document, read_document, validate_document
from sitetwin.domain.models import Project
from sitetwin.errors import InvalidValueError, UnknownIdError

__all__ = [
    "Disruption",
    "MaterialDelay",
    "OperatorAction",
    "RobotBreakdown",
    "RobotRepair",
    "Scenario",
    "TaskSlow",
    "check_scenario",
    "load_scenario",
    "parse_scenario",
]

At = Annotated[float, Field(ge=0, allow_inf_nan=False)]


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class RobotBreakdown(_Frozen):
    """The robot stops in error; a task it works on fails."""

    kind: Literal["robot_breakdown"] = "robot_breakdown"
    at: At
    robot: str


class RobotRepair(_Frozen):
    """A broken robot is back in service."""

    kind: Literal["robot_repair"] = "robot_repair"
    at: At
    robot: str


class TaskSlow(_Frozen):
    """From ``at`` on, the task's remaining work takes ``factor`` times as long."""

    kind: Literal["task_slow"] = "task_slow"
    at: At
    task: str
    factor: Annotated[float, Field(gt=0, le=100)]


class MaterialDelay(_Frozen):
    """The material (not yet on site) arrives at ``until`` instead of when it was due."""

    kind: Literal["material_delay"] = "material_delay"
    at: At
    material: str
    until: At


Disruption = Annotated[
    RobotBreakdown | RobotRepair | TaskSlow | MaterialDelay, Field(discriminator="kind")
]


class OperatorAction(_Frozen):
    """At ``at``, a person tells the twin something: free ``text`` or typed ``changes``."""

    at: At
    text: str | None = None
    changes: list[Change] = []

    @model_validator(mode="after")
    def _one_of(self) -> OperatorAction:
        if (self.text is None) == (not self.changes):
            raise ValueError("give either text or changes")
        return self


class Scenario(_Frozen):
    """What happens during a run, in site-clock hours."""

    seed: int | None = None
    disruptions: list[Disruption] = []
    operator: list[OperatorAction] = []


def parse_scenario(text: str, source: str = "<scenario>") -> Scenario:
    """A scenario from YAML/JSON text; errors name the line and the field."""
    data = parse_document(text, source)
    if data is None:
        data = {}
    return validate_document(Scenario, data, text, source)


def load_scenario(path: str | Path) -> Scenario:
    """A scenario from a YAML or JSON file."""
    text, data = read_document(path)
    return validate_document(Scenario, data if data is not None else {}, text, str(path))


def check_scenario(scenario: Scenario, project: Project, materials: Collection[str]) -> None:
    """Raise a typed error naming the first disruption that refers to nothing in ``project``."""
    for i, d in enumerate(scenario.disruptions):
        where = f"disruptions[{i}]"
        match d:
            case RobotBreakdown(robot=rid) | RobotRepair(robot=rid):
                if rid not in project.robot_by_id:
                    raise UnknownIdError(f"unknown robot {rid!r}", field=f"{where}.robot")
            case TaskSlow(task=tid):
                if tid not in project.tasks:
                    raise UnknownIdError(f"unknown task {tid!r}", field=f"{where}.task")
            case MaterialDelay(material=mid, until=until, at=at):
                if mid not in materials:
                    known = ", ".join(sorted(materials)) or "none"
                    raise UnknownIdError(
                        f"unknown material {mid!r} (known: {known})", field=f"{where}.material"
                    )
                if until < at:
                    raise InvalidValueError(
                        f"arrives at {until:g} h, before the delay is known at {at:g} h",
                        field=f"{where}.until",
                    )
