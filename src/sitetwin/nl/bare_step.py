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

__all__ = ["named_before", "step_of_named", "verb_of_thing"]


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


def verb_of_thing(
    tasks: Sequence[TaskMention],
    verbs: frozenset[str],
    copy_of: Callable[[str, int], str | None],
) -> list[TaskMention]:
    """ "The frames for set 1, the installation is 0,75 h": a bare verb and a bare thing in
    one clause, each open, that fit exactly one task together are that task (the copy the
    clause's set names, ``copy_of(task, end)``), said once, at the verb."""
    things = [m for m in tasks if m.ambiguous and m.words and not m.words <= verbs]
    bare = [m for m in tasks if m.ambiguous and m.words and m.words <= verbs]
    if not things or len(bare) != 1 or len(things) + 1 != len(tasks):
        return list(tasks)
    if len({m.candidates for m in things}) != 1:  # "the frames ..., the frames are lighter"
        return list(tasks)
    thing, verb = things[0], bare[0]
    both = [c for c in verb.candidates if c in thing.candidates]
    if len(both) != 1:
        return list(tasks)
    target = copy_of(both[0], max(thing.end, verb.end)) or both[0]
    settled = replace(verb, candidates=(both[0],), targets=(target,), confidence=0.8)
    return [settled]


def named_before(
    tasks: Sequence[TaskMention],
    history: Sequence[TaskMention],
    verbs: frozenset[str],
    members: Callable[[str], list[str]],
) -> list[TaskMention]:
    """ "Owen: frames is 1.25h, not 1.5": an open thing a later line names is the task of
    that thing said before in the thread, when exactly one such task (and copy) was; a bare
    verb ("our delivery") is left to the rules for deliveries."""
    said = list(dict.fromkeys(t for h in history for t in h.targets))
    out: list[TaskMention] = []
    for m in tasks:
        if not (m.ambiguous and m.words) or m.words <= verbs:
            out.append(m)
            continue
        fits = [t for t in said if members(t)[0] in m.candidates or t in m.candidates]
        if len(fits) != 1:
            out.append(m)
            continue
        first = members(fits[0])[0]
        out.append(replace(m, candidates=(first,), targets=(fits[0],), confidence=0.8))
    return out
