"""A bare step named beside the work that waits on it: "the window install no longer needs
*the move*" is the window move, the one step of that kind the install waits on.

A verb said alone ("the move", "the delivery") fits every task of that verb; next to a task
named in full whose catalogue predecessors hold exactly one of them, it is that one.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace

from sitetwin.domain.models import Project
from sitetwin.nl.mentions import TaskMention

__all__ = ["step_of_named"]


def step_of_named(
    project: Project,
    tasks: Sequence[TaskMention],
    verbs: frozenset[str],
    members: Callable[[str], list[str]],
) -> list[TaskMention]:
    """``tasks`` with each bare-verb mention settled by a named task's predecessors."""
    named = [m for m in tasks if not m.ambiguous and len(m.targets) == 1]
    out: list[TaskMention] = []
    for m in tasks:
        if not (m.ambiguous and m.words and m.words <= verbs) or len(named) != 1:
            out.append(m)
            continue
        task = project.tasks.get(named[0].targets[0])
        preds = [] if task is None else list(task.after)
        fits = [p for p in preds if members(p)[0] in m.candidates or p in m.candidates]
        if len(fits) != 1:
            out.append(m)
            continue
        first = members(fits[0])[0]
        out.append(
            replace(m, candidates=(first,), targets=(fits[0],), confidence=named[0].confidence)
        )
    return out
