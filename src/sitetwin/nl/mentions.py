"""What linking finds: stretches of text that name tasks, robots or robot types."""

from __future__ import annotations

from dataclasses import dataclass

from sitetwin.nl.numbers import Count

__all__ = ["RobotMention", "TaskMention"]


@dataclass(frozen=True, slots=True)
class TaskMention:
    """A stretch of text naming a task: what it may mean and what it is taken to mean."""

    start: int
    end: int
    candidates: tuple[str, ...]
    """Task ids that fit, best first (copies are represented by their original)."""
    targets: tuple[str, ...]
    """The task ids meant; empty when the mention is ambiguous."""
    confidence: float
    modifier: bool = False
    """Follows a preposition ("materials *for the duct installation*"): rarely the subject."""
    words: frozenset[str] = frozenset()
    """The catalogue words it was linked from (empty for a literal id)."""
    default: bool = False
    """Several tasks fit and the work was taken ("the windows are in" is the install, not the
    move): a late thing may still mean its delivery (``rules``)."""

    @property
    def ambiguous(self) -> bool:
        return not self.targets


@dataclass(frozen=True, slots=True)
class RobotMention:
    """A stretch of text naming a robot, a robot type, or robots described by capability."""

    start: int
    end: int
    robot: str | None
    robot_type: str | None
    candidates: tuple[str, ...]
    """Robot type ids that fit when the type is not clear."""
    count: Count | None
    addition: bool
    """Said to come on top: "two *more*", "a *new*", "another"."""
    plural: bool
    confidence: float
