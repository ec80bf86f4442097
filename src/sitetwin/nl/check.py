"""The one check every backend's output goes through before anyone sees it.

Whatever read the text (rules, an LLM, both), its drafts are settled here against the
project: a change that restates the plan is dropped, an unsure one becomes a "did you
mean" question, one that would not apply (unknown id, a cycle, a count below zero, a
duration of zero) becomes a question saying why. What is left applies as a whole, in order.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass
from threading import Lock

from sitetwin.changes import (
    AddConflict,
    AddDependency,
    Change,
    RemoveConflict,
    RemoveDependency,
    RobotCount,
    RobotDown,
    RobotUp,
    SetDeadline,
    SetDuration,
    SetEarliestStart,
    ShiftStart,
    apply_one,
    describe,
)
from sitetwin.domain.models import Project
from sitetwin.errors import InputError
from sitetwin.nl.model import Clarification, Extracted, Interpretation

__all__ = ["MIN_CONFIDENCE", "Draft", "is_no_op", "problem", "settle"]

MIN_CONFIDENCE = 0.5
"""Below this a change is asked about instead of proposed."""


@dataclass(frozen=True, slots=True)
class Draft:
    """A change a backend read, not yet checked against the project."""

    change: Change
    span: tuple[int, int]
    confidence: float


def is_no_op(project: Project, change: Change) -> bool:
    """A change that states what the plan already assumes ("painting takes 1 hour")."""
    tasks = project.tasks
    match change:
        case AddDependency(task=p, successor=s) if s in tasks:
            return p in tasks[s].after
        case RemoveDependency(task=p, successor=s) if s in tasks:
            return p not in tasks[s].after
        case SetDuration(task=t, hours=h) if t in tasks:
            return tasks[t].duration_hours == h and not tasks[t].duration_hours_by_type
        case ShiftStart(hours=h):
            return h == 0
        case SetEarliestStart(task=t, hours=h) if t in tasks:
            return tasks[t].release_hours == h
        case SetDeadline(task=t, hours=h) if t in tasks:
            return tasks[t].deadline_hours == h
        case RobotCount(delta=d):
            return d == 0
        case AddConflict(tasks=pair):
            return any(set(pair) == set(c) for c in project.conflicts)
        case RemoveConflict(tasks=pair):
            return not any(set(pair) == set(c) for c in project.conflicts)
        case RobotDown(robot=r):
            return r in project.robots_down
        case RobotUp(robot=r):
            return r not in project.robots_down
    return False


def problem(project: Project, change: Change) -> str | None:
    """Why ``change`` cannot be applied to ``project`` (one line), or None if it can."""
    result = _applied(project, (), change, project)
    if isinstance(result, str):
        said = describe(change, project)
        return result.split(said, 1)[-1].lstrip(": ") or result
    return None


_APPLIED: OrderedDict[tuple[int, tuple[Change, ...]], tuple[Project, Project | str]] = OrderedDict()
_APPLIED_SIZE = 1024
_LOCK = Lock()


def _applied(
    base: Project, done: tuple[Change, ...], change: Change, running: Project
) -> Project | str:
    """``apply_one(running, change)`` or its error, where ``running`` is ``base`` with
    ``done`` applied; remembered, since validating a project is most of the time a read
    takes and the same project is read again and again (a session, a benchmark)."""
    key = (id(base), (*done, change))
    with _LOCK:
        hit = _APPLIED.get(key)
        if hit is not None and hit[0] is base:  # the id is held by the entry: never reused
            _APPLIED.move_to_end(key)
            return hit[1]
    result: Project | str
    try:
        result = apply_one(running, change)
    except InputError as e:
        result = str(e)
    with _LOCK:
        _APPLIED[key] = (base, result)
        while len(_APPLIED) > _APPLIED_SIZE:
            _APPLIED.popitem(last=False)
    return result


def _quote(text: str, span: tuple[int, int]) -> str:
    return text[span[0] : span[1]]


def settle(
    text: str,
    project: Project,
    backend: str,
    items: Sequence[Draft | Clarification],
    notes: Sequence[str] = (),
) -> Interpretation:
    """Drafts and questions in text order -> an interpretation whose changes apply together."""
    changes: list[Extracted] = []
    questions: list[Clarification] = []
    running = project
    done: tuple[Change, ...] = ()
    for item in items:
        if isinstance(item, Clarification):
            questions.append(item)
            continue
        lifted = isinstance(item.change, SetDeadline) and item.change.hours is None
        if is_no_op(project, item.change) and not isinstance(item.change, RobotUp) and not lifted:
            continue  # "R1-2 is back" though it was not down: the site counts it as one more;
            # a deadline lifted that the plan lacks was set by a change the plan has not seen
        quote = _quote(text, item.span)
        if item.confidence < MIN_CONFIDENCE:
            questions.append(
                Clarification(
                    question=f"Did you mean: {describe(item.change, project)}?",
                    span=item.span,
                    text=quote,
                    about="confirm",
                )
            )
            continue
        new = _applied(project, done, item.change, running)
        if isinstance(new, str):
            said = describe(item.change, running)
            reason = new.split(said, 1)[-1].lstrip(": ")
            questions.append(
                Clarification(
                    question=f"{said} cannot be applied ({reason}); what is meant?",
                    span=item.span,
                    text=quote,
                    about="invalid",
                )
            )
            continue
        running, done = new, (*done, item.change)
        changes.append(
            Extracted(change=item.change, span=item.span, text=quote, confidence=item.confidence)
        )
    return Interpretation(
        text=text, backend=backend, changes=changes, questions=questions, notes=list(notes)
    )
