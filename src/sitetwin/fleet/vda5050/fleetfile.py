"""The fleet file: which VDA 5050 vehicle each robot is, and what its actions for a task are.

::

    interface_name: uagv          # first topic level (default uagv)
    protocol_version: 2.0.0       # what we send, unless a vehicle announces another 2.x
    manufacturer: sitetwin        # default manufacturer of every type
    map_id: site
    locations: {storage: [0, 10]} # metres; other places get a fixed spot from their name
    types:
      R1:
        manufacturer: vda5050-lib # R1-1, R1-2 are uagv/v2/vda5050-lib/R1-1/…
        count: 2
        serial_numbers: [R1-1, R1-2]   # default: the robot ids
        emulated: false           # run by something else than `sitetwin robot-emulator`
        legacy_instant_actions: true
        actions:                  # tried in order, then the built-in defaults
          - when: delivery        # any | delivery | work | a task id (copies T8.2 match T8)
            do:
              - {type: pick, at: pickup, parameters: {stationType: floor, loadType: EPAL,
                 duration: "{duration_s}"}}
              - {type: drop, at: destination, parameters: {…}}

Robot ``R2-3`` is the third of type ``R2``; robots of types the file does not list are
vehicles of the default manufacturer with their robot id as serial number.

The project file may say the same per robot type (``robot_types: {R1: {vda5050:
{manufacturer: …, serial_numbers: […]}}}``); ``FleetFile.for_project`` takes those in, and
what the fleet file gives for a type (its manufacturer, its serial numbers) wins.
"""

from __future__ import annotations

import string
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from sitetwin.domain.io import read_document, validate_document
from sitetwin.domain.models import Project, robot_id
from sitetwin.errors import InvalidValueError
from sitetwin.fleet.sim import task_location
from sitetwin.fleet.vda5050.schema import schema_version
from sitetwin.fleet.vda5050.topics import DEFAULT_INTERFACE, VehicleId, check_level

__all__ = [
    "PAPER_FLEET",
    "PLACEHOLDERS",
    "ActionRule",
    "ActionSpec",
    "FleetFile",
    "Vehicle",
    "VehicleType",
    "load_fleet_file",
    "robot_type_of",
]

PLACEHOLDERS = frozenset(
    {"task", "order", "robot", "team", "material", "destination", "description"}
    | {"duration_s", "duration_h"}
)
"""What ``{…}`` may name in an action parameter or description."""

ParamValue = str | int | float | bool

PAPER_FLEET = Path(__file__).parent / "examples" / "paper-fleet.yaml"
"""A fleet file for the paper case study (every robot emulated)."""


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


def _check_template(text: str) -> str:
    for _, name, _, _ in string.Formatter().parse(text):
        if name is not None and name not in PLACEHOLDERS:
            known = ", ".join(sorted(PLACEHOLDERS))
            raise ValueError(f"unknown placeholder {{{name}}} (known: {known})")
    return text


class ActionSpec(_Frozen):
    """One VDA 5050 action of a task, at one of its places."""

    type: Annotated[str, Field(min_length=1)]
    at: Literal["work", "pickup", "destination"] = "work"
    """Where: the task's work place, the pickup (storage) or the delivery's destination."""
    blocking: Literal["NONE", "SOFT", "HARD"] = "HARD"
    share: Annotated[float, Field(gt=0, le=1)] | None = None
    """Part of the task's planned time ``{duration_s}`` stands for (default: an equal split)."""
    description: str | None = None
    parameters: dict[str, ParamValue] = {}

    @field_validator("parameters")
    @classmethod
    def _templates(cls, value: dict[str, ParamValue]) -> dict[str, ParamValue]:
        for v in value.values():
            if isinstance(v, str):
                _check_template(v)
        return value

    @field_validator("description")
    @classmethod
    def _description(cls, value: str | None) -> str | None:
        return _check_template(value) if value is not None else None


class ActionRule(_Frozen):
    """Which actions a task becomes: the first rule that matches (and the vehicle supports)."""

    when: Annotated[str, Field(min_length=1)] = "any"
    do: tuple[ActionSpec, ...] = Field(min_length=1)


class VehicleType(_Frozen):
    """The vehicles of one robot type."""

    manufacturer: str | None = None
    count: Annotated[int, Field(ge=0)] | None = None
    serial_numbers: list[str] = []
    emulated: bool = True
    """Run by ``sitetwin robot-emulator`` (false: the vehicles come from elsewhere)."""
    protocol_version: str | None = None
    legacy_instant_actions: bool = False
    """Also send instant actions under ``instantActions``, the VDA 5050 1.1 key that some
    2.0 implementations (vda-5050-lib 1.4) still read instead of ``actions``."""
    actions: list[ActionRule] = []

    @field_validator("serial_numbers")
    @classmethod
    def _serials(cls, value: list[str]) -> list[str]:
        for i, s in enumerate(value):
            try:
                check_level(s, f"serial_numbers[{i}]", serial=True)
            except InvalidValueError as e:
                raise ValueError(str(e)) from None
        if len(set(value)) != len(value):
            raise ValueError("serial numbers repeat")
        return value


@dataclass(frozen=True)
class Vehicle:
    """One robot as a VDA 5050 vehicle."""

    robot: str
    robot_type: str
    id: VehicleId
    index: int
    """Position in the fleet (0, 1, …): where its dock is."""
    emulated: bool


def robot_type_of(robot: str) -> str:
    """``R2`` for ``R2-3`` (robot ids are ``{type}-{number}``)."""
    head, sep, tail = robot.rpartition("-")
    return head if sep and tail.isdigit() else robot


def _version(value: str) -> str:
    if schema_version(value) is None:
        raise ValueError(f"{value!r} is not a VDA 5050 version we have schemas for (2.0.x, 2.1.x)")
    return value


class FleetFile(_Frozen):
    """A fleet file (see the module docstring)."""

    interface_name: str = DEFAULT_INTERFACE
    protocol_version: str = "2.0.0"
    manufacturer: str = "sitetwin"
    map_id: str = "site"
    locations: dict[str, tuple[float, float]] = {}
    types: dict[str, VehicleType] = {}

    @field_validator("interface_name", "manufacturer")
    @classmethod
    def _level(cls, value: str) -> str:
        try:
            return check_level(value, "name")
        except InvalidValueError as e:
            raise ValueError(str(e).removeprefix("name: ")) from None

    @field_validator("protocol_version")
    @classmethod
    def _protocol(cls, value: str) -> str:
        return _version(value)

    @model_validator(mode="after")
    def _types(self) -> FleetFile:
        for name, t in self.types.items():
            if t.manufacturer is not None:
                try:
                    check_level(t.manufacturer, f"types.{name}.manufacturer")
                except InvalidValueError as e:
                    raise ValueError(str(e)) from None
            if t.protocol_version is not None:
                _version(t.protocol_version)
            if t.count is not None and len(t.serial_numbers) > t.count:
                raise ValueError(f"types.{name}: more serial numbers than count")
        seen: dict[VehicleId, str] = {}
        for v in self.vehicles():
            if v.id in seen:
                raise ValueError(f"robots {seen[v.id]} and {v.robot} are both vehicle {v.id}")
            seen[v.id] = v.robot
        return self

    def for_project(self, project: Project | None) -> FleetFile:
        """This file with the project's vehicle identities where it names none (see above)."""
        if project is None:
            return self
        types = dict(self.types)
        for name, rt in project.robot_types.items():
            ident = rt.vda5050
            if ident is None:
                continue
            spec = types.get(name) or VehicleType()
            types[name] = spec.model_copy(
                update={
                    "manufacturer": spec.manufacturer or ident.manufacturer,
                    "serial_numbers": spec.serial_numbers or list(ident.serial_numbers),
                }
            )
        try:
            return FleetFile.model_validate({**self.model_dump(), "types": types})
        except ValidationError as e:  # the two files together name one vehicle twice
            first = str(e.errors()[0]["msg"]).removeprefix("Value error, ")
            raise InvalidValueError(
                f"project and fleet file together: {first}", field="vda5050"
            ) from None

    # -- lookups -------------------------------------------------------------------------------

    def type_spec(self, robot_type: str) -> VehicleType:
        return self.types.get(robot_type) or VehicleType()

    def vehicle_id(self, robot: str) -> VehicleId:
        """The vehicle a robot is (robots the file does not know get their id as serial)."""
        rtype = robot_type_of(robot)
        spec = self.type_spec(rtype)
        number = robot.rpartition("-")[2]
        serial = robot
        if number.isdigit() and 1 <= int(number) <= len(spec.serial_numbers):
            serial = spec.serial_numbers[int(number) - 1]
        return VehicleId(spec.manufacturer or self.manufacturer, serial)

    def version_for(self, robot: str) -> str:
        return self.type_spec(robot_type_of(robot)).protocol_version or self.protocol_version

    def vehicles(self, project: Project | None = None) -> list[Vehicle]:
        """Every vehicle of the fleet: the project's robots, or the counts of this file."""
        if project is not None:
            robots = [(r.id, r.type) for r in project.robots]
        else:
            robots = [
                (robot_id(name, k), name)
                for name, t in self.types.items()
                for k in range(1, (t.count if t.count is not None else len(t.serial_numbers)) + 1)
            ]
        return [
            Vehicle(
                robot=rid,
                robot_type=rtype,
                id=self.vehicle_id(rid),
                index=i,
                emulated=self.type_spec(rtype).emulated,
            )
            for i, (rid, rtype) in enumerate(robots)
        ]

    def position(self, place: str) -> tuple[float, float]:
        """Where a named place is, in metres on ``map_id``."""
        if place in self.locations:
            return self.locations[place]
        return task_location(place)


def load_fleet_file(path: str | Path) -> FleetFile:
    """A fleet file from YAML or JSON; errors name the file, line and field."""
    text, data = read_document(path)
    return validate_document(FleetFile, data if data is not None else {}, text, str(path))
