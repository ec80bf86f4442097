"""Tasks from elements: a model without a schedule plus a mapping gives one task group per element.

Elements are taken in file order; the first group made from a template keeps the template key
as task id (``T8``), later ones get ``T8.2``, ``T8.3``… with ``template`` pointing back, exactly
as ``domain.copy_groups`` names the copies of the paper's task groups.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field

from sitetwin.bim._ifc import Entity, describe, ifcopenshell
from sitetwin.bim.errors import UnmappedElementError
from sitetwin.bim.mapping import ElementRule, Mapping, Relation, split_ref
from sitetwin.domain.models import Task

__all__ = ["Generated", "generate_tasks", "matches"]

_NEVER_MAPPED = ("IfcFeatureElement", "IfcVirtualElement")
"""Openings, projections and virtual elements carry no robot work of their own."""


@dataclass
class Generated:
    """Tasks made from elements, with the products of each and the element behind each task."""

    tasks: dict[str, Task] = field(default_factory=dict)
    products: dict[str, list[str]] = field(default_factory=dict)
    element_of: dict[str, Entity] = field(default_factory=dict)


def matches(rule: ElementRule, element: Entity) -> bool:
    """Does an element (already of the rule's class) fit the rule's ``type``?"""
    if rule.type is None:
        return True
    wanted = rule.type.casefold()
    candidates = [
        ifcopenshell.util.element.get_predefined_type(element),
        getattr(element, "ObjectType", None),
    ]
    element_type: Entity = ifcopenshell.util.element.get_type(element)
    if element_type is not None:
        candidates += [element_type.Name, element_type.is_a()]
    return any(isinstance(c, str) and c.casefold() == wanted for c in candidates)


def _in_schema(model: Entity, ifc_class: str) -> bool:
    try:
        model.by_type(ifc_class)
    except RuntimeError:  # not an entity of this schema (IfcDuctSegment in IFC2X3)
        return False
    return True


def _assign_rules(model: Entity, mapping: Mapping, path: str) -> list[tuple[Entity, ElementRule]]:
    """Every element that needs work with the first rule that fits it, in file order."""
    chosen: dict[int, tuple[Entity, ElementRule]] = {}
    for rule in mapping.elements:
        if not _in_schema(model, rule.ifc_class):
            continue
        for element in model.by_type(rule.ifc_class):
            if element.id() not in chosen and matches(rule, element):
                chosen[element.id()] = (element, rule)
    skip = tuple(c for c in (*_NEVER_MAPPED, *mapping.ignore) if _in_schema(model, c))
    unmapped: dict[str, list[Entity]] = defaultdict(list)
    for element in model.by_type("IfcElement"):
        if element.id() not in chosen and not any(element.is_a(c) for c in skip):
            unmapped[element.is_a()].append(element)
    if unmapped:
        cls, items = max(unmapped.items(), key=lambda kv: len(kv[1]))
        others = sorted(set(unmapped) - {cls})
        more = f"; also unmapped: {', '.join(others)}" if others else ""
        raise UnmappedElementError(
            f"no mapping rule for {cls} ({len(items)} element{'s' if len(items) > 1 else ''}, "
            f"first {describe(items[0])}); add a rule or list it under ignore{more}",
            path=path,
            ifc_class=cls,
        )
    return sorted(chosen.values(), key=lambda pair: pair[0].id())


def _related(element: Entity, relation: Relation) -> list[Entity]:
    """Elements reached from ``element`` by one mapping relation."""
    if relation == "connected":
        out = [r.RelatedElement for r in getattr(element, "ConnectedTo", ()) or ()]
        out += [r.RelatingElement for r in getattr(element, "ConnectedFrom", ()) or ()]
        return out
    if relation == "host":
        out = []
        for fill in getattr(element, "FillsVoids", ()) or ():
            opening = fill.RelatingOpeningElement
            out += [v.RelatingBuildingElement for v in opening.VoidsElements or ()]
        return out
    out = []
    for void in getattr(element, "HasOpenings", ()) or ():
        out += [f.RelatedBuildingElement for f in void.RelatedOpeningElement.HasFillings or ()]
    return out


def _label(element: Entity) -> str:
    name = getattr(element, "Name", None)
    return f"{element.is_a()} {name}" if name else f"{element.is_a()} {element.GlobalId}"


def generate_tasks(model: Entity, mapping: Mapping, path: str) -> Generated:
    """One task group per mapped element, dependencies inside groups and along relations."""
    pairs = _assign_rules(model, mapping, path)
    counters: dict[str, int] = defaultdict(int)
    ids: dict[tuple[int, str], str] = {}
    for element, rule in pairs:
        for key in rule.tasks:
            counters[key] += 1
            ids[element.id(), key] = key if counters[key] == 1 else f"{key}.{counters[key]}"
    out = Generated()
    for element, rule in pairs:
        for key, refs in rule.tasks.items():
            tid = ids[element.id(), key]
            after: list[str] = []
            for ref in refs:
                relation, target = split_ref(ref)
                if relation is None:
                    after.append(ids[element.id(), target])
                    continue
                for other in sorted(_related(element, relation), key=lambda e: e.id()):
                    pred = ids.get((other.id(), target))
                    if pred is not None and pred not in after:
                        after.append(pred)
            template = mapping.templates[key]
            out.tasks[tid] = Task(
                name=template.name,
                description=_label(element),
                duration_hours=template.duration_hours,
                duration_hours_by_type=template.duration_hours_by_type,
                requires=template.requires,
                after=after,
                aliases=template.aliases,
                template=None if tid == key else key,
            )
            out.products[tid] = [element.GlobalId]
            out.element_of[tid] = element
    return out
