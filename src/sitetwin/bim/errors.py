"""Errors of the BIM bridge; all are ``InputError``s, so the CLI prints one line and exits 2.

    FileFormatError (sitetwin.errors)
    ├── IfcFileError              not an IFC file, unreadable, or missing
    │   └── UnsupportedSchemaError  an IFC schema sitetwin does not read (or cannot write into)
    ├── ScheduleError             an IfcWorkSchedule that cannot become a project (names #id)
    │   └── ScheduleCycleError      IfcRelSequence precedences that loop
    ├── UnmappedElementError      model elements whose class no mapping rule covers
    └── LinkError                 a task-to-product link file that does not fit the model
    UnknownIdError (sitetwin.errors)
    ├── PlanMismatchError         a plan made for another project
    └── TaskNotInModelError       as-built write-back for a task the model has no IfcTask for
    InputError (sitetwin.errors)
    └── RevisionConflictError     write-back against a model revision that is no longer current

Messages name the file first, then the IFC entity (``#42 IfcTask 'T8'``) or class.
"""

from __future__ import annotations

from sitetwin.errors import FileFormatError, InputError, UnknownIdError

__all__ = [
    "IfcFileError",
    "LinkError",
    "PlanMismatchError",
    "RevisionConflictError",
    "ScheduleCycleError",
    "ScheduleError",
    "TaskNotInModelError",
    "UnmappedElementError",
    "UnsupportedSchemaError",
]


class IfcFileError(FileFormatError):
    """A file that ifcopenshell cannot open as IFC."""


class UnsupportedSchemaError(IfcFileError):
    """An IFC schema outside IFC2X3 / IFC4 / IFC4X3 (or IFC2X3 where IFC4 entities are needed)."""


class ScheduleError(FileFormatError):
    """Schedule content that sitetwin cannot plan: no duration, unsupported sequence, …"""


class ScheduleCycleError(ScheduleError):
    """Precedences in the schedule that form a cycle; ``cycle`` lists task ids, first repeated."""

    def __init__(self, message: str, *, path: str, cycle: list[str]) -> None:
        self.cycle = cycle
        super().__init__(message, path=path)


class UnmappedElementError(FileFormatError):
    """Elements of a class (or type) that no rule of the mapping file covers."""

    def __init__(self, message: str, *, path: str, ifc_class: str) -> None:
        self.ifc_class = ifc_class
        super().__init__(message, path=path)


class LinkError(FileFormatError):
    """A link file whose products are not in the model it is used with."""


class PlanMismatchError(UnknownIdError):
    """A plan whose tasks or robots are not those of the project it is exported with."""


class TaskNotInModelError(UnknownIdError):
    """A task id with no IfcTask (Identification) in the model's sitetwin schedule."""


class RevisionConflictError(InputError):
    """The model changed since the revision the caller expected (optimistic concurrency)."""
