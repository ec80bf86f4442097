"""The project model: robot types, tasks, constraints, fleet, and the plans made for them.

A ``Project`` is immutable and always valid: constructing one runs every check in
``domain.validation`` and raises a typed ``InputError`` naming the culprit.
"""

from __future__ import annotations

import re
from functools import cached_property
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from sitetwin.domain.coverage import CapabilityMode

__all__ = ["Assignment", "Plan", "Project", "Robot", "RobotType", "Task", "robot_id"]

Hours = Annotated[float, Field(allow_inf_nan=False)]
Amounts = dict[str, Annotated[int, Field(ge=1)]]


def _capability_map(value: Any) -> Any:
    """Accept capabilities as a list (each amount 1) or as a map of amounts."""
    if isinstance(value, list | tuple):
        return dict.fromkeys(value, 1)
    return value


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


_SERIAL = re.compile(r"^[A-Za-z0-9_.:-]+$")
"""What VDA 5050 allows in a serial number (and so in a manufacturer: one MQTT topic level)."""


class VehicleIdentity(_Frozen):
    """Which VDA 5050 vehicles a type's robots are: ``R2-k`` is ``serial_numbers[k-1]`` of
    ``manufacturer``. Optional; a fleet file (``sitetwin.fleet.vda5050``) overrides it."""

    manufacturer: str | None = None
    serial_numbers: list[str] = []

    @field_validator("manufacturer")
    @classmethod
    def _manufacturer(cls, value: str | None) -> str | None:
        if value is not None and not _SERIAL.match(value):
            raise ValueError(f"manufacturer {value!r} may only use A-Z a-z 0-9 _ . : -")
        return value

    @field_validator("serial_numbers")
    @classmethod
    def _serials(cls, value: list[str]) -> list[str]:
        for s in value:
            if not _SERIAL.match(s):
                raise ValueError(f"serial number {s!r} may only use A-Z a-z 0-9 _ . : -")
        if len(set(value)) != len(value):
            raise ValueError("serial numbers repeat")
        return value


class RobotType(_Frozen):
    """A kind of robot; robots of one type are interchangeable."""

    name: str = ""
    description: str = ""
    capabilities: Amounts
    count: Annotated[int, Field(ge=0)] | None = None
    aliases: list[str] = []
    vda5050: VehicleIdentity | None = None
    """Its robots as VDA 5050 vehicles (for ``sitetwin serve --fleet vda5050``)."""

    _as_map = field_validator("capabilities", mode="before")(_capability_map)


class Task(_Frozen):
    """A unit of construction work done by one robot team without interruption."""

    name: str = ""
    description: str = ""
    duration_hours: Annotated[Hours, Field(gt=0)]
    duration_hours_by_type: dict[str, Annotated[Hours, Field(gt=0)]] = {}
    requires: Amounts
    after: list[str] = []
    release_hours: Annotated[Hours, Field(ge=0)] = 0.0
    deadline_hours: Annotated[Hours, Field(gt=0)] | None = None
    aliases: list[str] = []
    template: str | None = None
    """The catalogue task this one copies (``T8`` for ``T8.2``); None for an original."""

    _as_map = field_validator("requires", mode="before")(_capability_map)

    @property
    def label(self) -> str:
        return self.name or self.description

    def duration_for(self, robot_types: set[str] | frozenset[str]) -> float:
        """Duration with a team of these types: the slowest member sets the pace."""
        return max(
            (self.duration_hours_by_type.get(t, self.duration_hours) for t in robot_types),
            default=self.duration_hours,
        )


class Robot(_Frozen):
    """One robot of the fleet."""

    id: str
    type: str


def robot_id(robot_type: str, number: int) -> str:
    """The id of the ``number``-th robot (from 1) of a type, e.g. ``R1-2``."""
    return f"{robot_type}-{number}"


class Project(_Frozen):
    """Catalogue + fleet + constraints: everything the planner needs."""

    name: str = "unnamed project"
    capabilities: dict[str, str] = {}
    """Optional human descriptions of capability names (``cargo: Cargo container``)."""
    robot_types: dict[str, RobotType]
    tasks: dict[str, Task]
    conflicts: list[tuple[str, str]] = []
    fleet: dict[str, Annotated[int, Field(ge=0)]] | None = None
    """Robot counts per type; overrides ``RobotType.count`` when given."""
    robots_down: list[str] = []
    capability_mode: CapabilityMode = "amounts"
    """``amounts``: a robot brings all its capabilities; ``one_per_robot``: one unit of one
    capability per robot and task (the MSPSP rule). See ``domain.coverage``."""

    @model_validator(mode="after")
    def _validate(self) -> Project:
        from sitetwin.domain.validation import validate_project

        validate_project(self)
        return self

    @property
    def has_fleet(self) -> bool:
        return self.fleet is not None or any(
            rt.count is not None for rt in self.robot_types.values()
        )

    def count(self, robot_type: str) -> int:
        """Robots of a type in the fleet (down ones included)."""
        if self.fleet is not None:
            return self.fleet.get(robot_type, 0)
        return self.robot_types[robot_type].count or 0

    @cached_property
    def robots(self) -> tuple[Robot, ...]:
        """Every robot of the fleet, ids ``R1-1``, ``R1-2``, …"""
        return tuple(
            Robot(id=robot_id(t, k), type=t)
            for t in self.robot_types
            for k in range(1, self.count(t) + 1)
        )

    @cached_property
    def robot_by_id(self) -> dict[str, Robot]:
        return {r.id: r for r in self.robots}

    def available(self, robot_type: str) -> int:
        """Robots of a type that are up."""
        down = set(self.robots_down)
        return sum(1 for r in self.robots if r.type == robot_type and r.id not in down)

    def with_fleet(self, fleet: dict[str, int]) -> Project:
        """The same project with another fleet (robot counts per type); validated again."""
        return Project.model_validate({**self.model_dump(), "fleet": fleet, "robots_down": []})

    @cached_property
    def successors(self) -> dict[str, list[str]]:
        succ: dict[str, list[str]] = {t: [] for t in self.tasks}
        for tid, task in self.tasks.items():
            for pred in task.after:
                succ[pred].append(tid)
        return succ


class Assignment(BaseModel):
    """One task of a plan: when it runs and which robots do it."""

    model_config = ConfigDict(frozen=True, extra="ignore")

    id: str
    start_hours: Hours
    end_hours: Hours
    robots: list[str]


class Plan(BaseModel):
    """A schedule: every task with its start, end and robot team."""

    model_config = ConfigDict(frozen=True, extra="ignore")

    tasks: list[Assignment]

    @cached_property
    def by_id(self) -> dict[str, Assignment]:
        return {a.id: a for a in self.tasks}

    @property
    def makespan_hours(self) -> float:
        return max((a.end_hours for a in self.tasks), default=0.0)
