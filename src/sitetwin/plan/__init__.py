"""Plans after the solver: an independent checker, replan freezing and Gantt/timeline views.

Nothing here imports the solver: the checker must be able to catch its mistakes.
"""

from sitetwin.plan.check import (
    PlanViolationError,
    Violation,
    ViolationKind,
    assert_valid,
    check,
)
from sitetwin.plan.frozen import EPS, frozen_tasks
from sitetwin.plan.gantt import Bar, Lane, critical_path, lanes, svg_gantt, text_gantt

__all__ = [
    "EPS",
    "Bar",
    "Lane",
    "PlanViolationError",
    "Violation",
    "ViolationKind",
    "assert_valid",
    "check",
    "critical_path",
    "frozen_tasks",
    "lanes",
    "svg_gantt",
    "text_gantt",
]
