"""Typed changes to a project, how to apply them, and the paper's JSON change format."""

from sitetwin.changes.apply import apply, apply_one, describe
from sitetwin.changes.paper_format import (
    from_paper,
    load_changes,
    paper_view,
    parse_changes,
    to_paper,
)
from sitetwin.changes.vocabulary import (
    AddConflict,
    AddDependency,
    Change,
    ChangeList,
    RemoveConflict,
    RemoveDependency,
    RobotCount,
    RobotDown,
    RobotUp,
    SetDeadline,
    SetDuration,
    SetEarliestStart,
    ShiftStart,
)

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
    "apply",
    "apply_one",
    "describe",
    "from_paper",
    "load_changes",
    "paper_view",
    "parse_changes",
    "to_paper",
]
