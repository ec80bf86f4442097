"""The mapping file: which robot work each kind of IFC element needs.

A model without a schedule says *what* is to be built (walls, windows, ducts); the mapping says
*how*: per IFC class (optionally narrowed by type) the task templates an element of that class
needs, with dependencies inside the element's group. An ``after`` entry ``T6`` points to this
element's own T6; ``connected:T6`` points to the T6 of every element joined to this one by an
IfcRelConnectsElements (``host:`` / ``hosted:`` follow openings filled by windows and doors).

    name: Demo building
    robot_types: {R1: {name: Cargo robot, capabilities: [cargo]}}
    fleet: {R1: 2}
    templates:
      T2: {name: Move Window Frame, duration_hours: 0.25, requires: [cargo]}
    elements:
      - class: IfcWindow
        tasks: {T2: [], T3: [], T8: [T2], T9: [T3, T8]}
    ignore: [IfcSlab]

The same templates give requirements to the IfcTasks of a schedule that carries none itself,
matched by Identification (``T8``, ``T8.2``) or by name.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from sitetwin.domain.io import read_document, validate_document
from sitetwin.domain.models import RobotType
from sitetwin.errors import InvalidValueError, UnknownIdError

__all__ = ["RELATIONS", "ElementRule", "Mapping", "TaskTemplate", "load_mapping", "split_ref"]

Relation = Literal["connected", "host", "hosted"]
RELATIONS: tuple[Relation, ...] = ("connected", "host", "hosted")
"""How an ``after`` entry reaches another element: IfcRelConnectsElements either way; the
element whose opening this one fills; the elements filling this one's openings."""

Hours = Annotated[float, Field(gt=0, allow_inf_nan=False)]


def _as_amounts(value: Any) -> Any:
    """Requirements as a list (each amount 1) or as a map of amounts, as in project files."""
    if isinstance(value, list | tuple):
        return dict.fromkeys(value, 1)
    return value


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid", populate_by_name=True)


class TaskTemplate(_Frozen):
    """What one kind of task costs: the fields a generated ``Task`` copies."""

    name: str
    description: str = ""
    duration_hours: Hours
    duration_hours_by_type: dict[str, Hours] = {}
    requires: dict[str, Annotated[int, Field(ge=1)]]
    aliases: list[str] = []

    _amounts = field_validator("requires", mode="before")(_as_amounts)


def split_ref(ref: str) -> tuple[Relation | None, str]:
    """``connected:T6`` -> ("connected", "T6"); ``T6`` -> (None, "T6"); ValueError otherwise."""
    rel, sep, key = ref.partition(":")
    if not sep:
        return None, ref
    for known in RELATIONS:
        if rel == known:
            return known, key
    raise ValueError(f"unknown relation {rel!r} in {ref!r} (use {', '.join(RELATIONS)})")


class ElementRule(_Frozen):
    """Elements of ``ifc_class`` (and subclasses), optionally of one ``type``, need ``tasks``.

    ``type`` matches the element's PredefinedType, ObjectType, or its type object's name or
    class. ``tasks`` maps template keys, in order, to what each waits for.
    """

    ifc_class: str = Field(alias="class", pattern=r"^Ifc[A-Za-z0-9]+$")
    type: str | None = None
    tasks: dict[str, list[str]] = Field(min_length=1)


class Mapping(_Frozen):
    """Task templates, robot types and the element rules that use them."""

    name: str | None = None
    capabilities: dict[str, str] = {}
    robot_types: dict[str, RobotType] = {}
    fleet: dict[str, Annotated[int, Field(ge=0)]] | None = None
    templates: dict[str, TaskTemplate] = {}
    elements: list[ElementRule] = []
    ignore: list[Annotated[str, Field(pattern=r"^Ifc[A-Za-z0-9]+$")]] = []
    """IFC classes whose elements need no robot work (never reported as unmapped)."""

    @model_validator(mode="after")
    def _known_templates(self) -> Mapping:
        for key in self.templates:
            if ":" in key or "." in key:
                raise InvalidValueError(
                    "template keys cannot contain ':' or '.'", field=f"templates.{key}"
                )
        for r, rule in enumerate(self.elements):
            for key, after in rule.tasks.items():
                if key not in self.templates:
                    raise UnknownIdError(
                        f"unknown template {key!r}", field=f"elements[{r}].tasks.{key}"
                    )
                for i, ref in enumerate(after):
                    field = f"elements[{r}].tasks.{key}[{i}]"
                    try:
                        rel, target = split_ref(ref)
                    except ValueError as e:
                        raise InvalidValueError(str(e), field=field) from None
                    if target not in self.templates:
                        raise UnknownIdError(f"unknown template {target!r}", field=field)
                    if rel is None and target not in rule.tasks:
                        raise UnknownIdError(f"{target!r} is not a task of this rule", field=field)
        for key, template in self.templates.items():
            for rt in template.duration_hours_by_type:
                if self.robot_types and rt not in self.robot_types:
                    raise UnknownIdError(
                        f"unknown robot type {rt!r}",
                        field=f"templates.{key}.duration_hours_by_type.{rt}",
                    )
        for rt in self.fleet or {}:
            if rt not in self.robot_types:
                raise UnknownIdError(f"unknown robot type {rt!r}", field=f"fleet.{rt}")
        return self

    def template_for(self, identification: str | None, name: str | None) -> str | None:
        """The template of an IfcTask: its Identification (``T8``, ``T8.2``) or its name."""
        if identification:
            if identification in self.templates:
                return identification
            base = identification.rsplit(".", 1)[0]
            if base in self.templates and identification[len(base) + 1 :].isdigit():
                return base
        if name:
            folded = name.strip().casefold()
            for key, template in self.templates.items():
                names = [template.name, *template.aliases]
                if any(n.strip().casefold() == folded for n in names):
                    return key
        return None


def load_mapping(path: str | Path) -> Mapping:
    """A mapping from YAML or JSON; errors name the file, line and field."""
    text, data = read_document(path)
    return validate_document(Mapping, data, text, str(path))
