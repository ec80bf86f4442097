"""BIM bridge (ifcopenshell, the ``bim`` extra): IFC in, 4D schedules out, as-built back.

    importer   IFC work schedule, or elements + mapping  ->  Project + BimLink
    export     Project + Plan  ->  IfcWorkSchedule (tasks, times, sequences, products, robots)
    asbuilt    a finished task  ->  IfcTask status / actual times, element Pset_SiteTwinStatus
    geometry   element footprints and boxes for the site view (cached by file hash)
    mapping    the mapping file; links: the task -> product side table

Names are loaded on first use, so ``import sitetwin.bim`` (and the CLI) stays cheap and works
without ifcopenshell until IFC is actually touched.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from sitetwin.bim.asbuilt import (
        ModelSnapshot,
        WriteBack,
        current_model,
        element_states,
        mark_as_built,
        mark_started,
        model_revision,
        schedule_start,
    )
    from sitetwin.bim.errors import (
        IfcFileError,
        LinkError,
        PlanMismatchError,
        RevisionConflictError,
        ScheduleCycleError,
        ScheduleError,
        TaskNotInModelError,
        UnmappedElementError,
        UnsupportedSchemaError,
    )
    from sitetwin.bim.export import ExportSummary, export_schedule, write_schedule
    from sitetwin.bim.geometry import BBox, ElementGeometry, element_geometry
    from sitetwin.bim.importer import ImportResult, import_model
    from sitetwin.bim.links import BimLink, ElementRef, links_path, load_links
    from sitetwin.bim.mapping import ElementRule, Mapping, TaskTemplate, load_mapping

_WHERE = {
    "ModelSnapshot": "asbuilt",
    "WriteBack": "asbuilt",
    "current_model": "asbuilt",
    "element_states": "asbuilt",
    "mark_as_built": "asbuilt",
    "mark_started": "asbuilt",
    "model_revision": "asbuilt",
    "schedule_start": "asbuilt",
    "IfcFileError": "errors",
    "LinkError": "errors",
    "PlanMismatchError": "errors",
    "RevisionConflictError": "errors",
    "ScheduleCycleError": "errors",
    "ScheduleError": "errors",
    "TaskNotInModelError": "errors",
    "UnmappedElementError": "errors",
    "UnsupportedSchemaError": "errors",
    "ExportSummary": "export",
    "export_schedule": "export",
    "write_schedule": "export",
    "BBox": "geometry",
    "ElementGeometry": "geometry",
    "element_geometry": "geometry",
    "ImportResult": "importer",
    "import_model": "importer",
    "BimLink": "links",
    "ElementRef": "links",
    "links_path": "links",
    "load_links": "links",
    "ElementRule": "mapping",
    "Mapping": "mapping",
    "TaskTemplate": "mapping",
    "load_mapping": "mapping",
}

__all__ = [
    "BBox",
    "BimLink",
    "ElementGeometry",
    "ElementRef",
    "ElementRule",
    "ExportSummary",
    "IfcFileError",
    "ImportResult",
    "LinkError",
    "Mapping",
    "ModelSnapshot",
    "PlanMismatchError",
    "RevisionConflictError",
    "ScheduleCycleError",
    "ScheduleError",
    "TaskNotInModelError",
    "TaskTemplate",
    "UnmappedElementError",
    "UnsupportedSchemaError",
    "WriteBack",
    "current_model",
    "element_geometry",
    "element_states",
    "export_schedule",
    "import_model",
    "links_path",
    "load_links",
    "load_mapping",
    "mark_as_built",
    "mark_started",
    "model_revision",
    "schedule_start",
    "write_schedule",
]


def __getattr__(name: str) -> Any:
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module 'sitetwin.bim' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"sitetwin.bim.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return __all__
