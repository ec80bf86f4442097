"""Two disjoint sets of phrasings for the narrative generator: ``tuned`` and ``held-out``.

The rules were improved by looking at their misses on narratives from the ``tuned`` set.
The ``held-out`` set was written at the same time, before any such tuning, and its misses
were never used to change the rules: its score is the honest one. The tuned set contains
the paper's own example phrasings (which the rules' tests use too); the held-out set
avoids the phrasings of the rules' tests (tests/nl).

Slots: ``{pred}`` ``{succ}`` ``{a}`` ``{b}`` ``{task}`` (task references), ``{verb}`` (what
the task does, "install the HVAC duct"), ``{worker}`` (who does it), ``{hours}``, ``{old}``
(the planned duration), ``{n}`` (a count), ``{robots}`` (plural robot description),
``{robot}`` (singular, with its article), ``{robot_bare}`` (singular, no article).
A template starting with ``!`` is an order and takes no filler before it.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["HELD_OUT", "TEMPLATE_SETS", "TUNED", "TemplateSet"]


@dataclass(frozen=True)
class TemplateSet:
    """Everything the generator may say, for one set."""

    name: str
    dependency_add: tuple[str, ...]
    dependency_remove: tuple[str, ...]
    duration: tuple[str, ...]
    shift_later: tuple[str, ...]
    shift_earlier: tuple[str, ...]
    robots_fewer_one: tuple[str, ...]
    robots_fewer_many: tuple[str, ...]
    robots_more_one: tuple[str, ...]
    robots_more_many: tuple[str, ...]
    conflict: tuple[str, ...]
    fillers: tuple[str, ...]
    connectors: tuple[str, ...]
    distractors: tuple[str, ...]
    hour_styles: tuple[str, ...]
    count_styles: tuple[str, ...]
    held_out_names: bool
    """Also use the held-out task references and robot descriptions (``phrases``)."""


TUNED = TemplateSet(
    name="tuned",
    dependency_add=(
        "the owner has requested that {pred} be completed before {succ}",
        "{succ} will now have to wait until {pred} is finished",
        "{succ} cannot start until {pred} has been completed",
        "{pred} must be done prior to {succ}",
        "the structural engineer wants {pred} finished before {succ} begins",
    ),
    dependency_remove=(
        "{succ} no longer depends on {pred}",
        "{succ} can go ahead without waiting for {pred}",
    ),
    duration=(
        "{task} takes {hours} instead of {old}",
        "{task} is expected to take {hours}",
        "{task} will now require {hours}",
        "the estimate for {task} has been revised to {hours}",
        "the {worker} reports that {task} is going to last {hours}",
        "the crew had to switch to manual tools for {task}, so the work will be slower. "
        "The task is expected to take {hours}",
    ),
    shift_later=(
        "our {worker} will be arriving {hours} late",
        "a specialist required for {task} calls in sick, preventing work from starting for {hours}",
        "the original worker assigned to {verb} is no longer available; however, we have "
        "secured another worker who can arrive in {hours}",
        "{task} has been postponed by {hours}",
        "{task} will start {hours} later than planned",
    ),
    shift_earlier=(
        "{task} can begin {hours} earlier than scheduled",
        "{task} is running {hours} ahead of schedule",
    ),
    robots_fewer_one=(
        "one of the {robots} is currently out of service due to a mechanical failure",
        "{robot} broke down this morning",
        "{robot} was not charged and has run out of power",
    ),
    robots_fewer_many=(
        "{n} {robots} were not charged, and have now run out of power",
        "{n} {robots} broke down this morning",
        "we lost {n} {robots} to another site",
    ),
    robots_more_one=(
        "an additional {robot_bare} has arrived on site",
        "one more {robot_bare} has joined the fleet",
    ),
    robots_more_many=(
        "{n} more {robots} have arrived on site",
        "{n} additional {robots} have been delivered",
    ),
    conflict=(
        "{a} and {b} cannot be performed at the same time",
        "{a} and {b} share the same worker, so they cannot overlap",
        "{a} must not happen while {b} is in progress",
    ),
    fillers=(
        "due to how things are unfolding on-site, it's understood that",
        "in light of recent discussions, after coordinating with field staff, it seems that",
        "recent developments suggest that",
        "a revised understanding across teams indicates that",
        "in light of recent adjustments,",
        "according to the latest site report,",
    ),
    connectors=(", and ", ". Additionally, ", "; however, ", ". Moreover, ", ". Furthermore, "),
    distractors=(
        "Task dependencies have shifted.",
        "The weather forecast for the afternoon remains clear.",
        "Safety checks were completed this morning.",
    ),
    hour_styles=("digits", "words", "minutes"),
    count_styles=("words",),
    held_out_names=False,
)

HELD_OUT = TemplateSet(
    name="held-out",
    dependency_add=(
        "the client now insists that {succ} only begins after {pred} wraps up",
        "!please sequence {pred} ahead of {succ}",
        "{pred} has become a prerequisite of {succ}",
        "!make sure {pred} is wrapped up before anyone starts on {succ}",
        "{succ} is now blocked until {pred} is done",
    ),
    dependency_remove=(
        "the link between {pred} and {succ} has been dropped",
        "{succ} is free to start regardless of {pred}",
    ),
    duration=(
        "{task} will need a full {hours} rather than the scheduled {old}",
        "!allow {hours} for {task} from now on",
        "{task} now runs to {hours}",
        "!budget {hours} for {task}",
        "the {worker} says {task} should be planned at {hours}",
        "{task} ran into unexpected rebar, which means it will take {hours} in total",
    ),
    shift_later=(
        "kick-off of {task} slips by {hours}",
        "the materials needed for {task} are held at the gate, so expect a delay of {hours}",
        "{task} won't get going for another {hours}",
        "!start {task} {hours} later than planned",
        "the {worker} missed the early bus and won't be on site for {hours}",
    ),
    shift_earlier=(
        "{task} can be pulled forward by {hours}",
        "the team for {task} is ready {hours} early",
    ),
    robots_fewer_one=(
        "{robot} has been pulled for maintenance",
        "{robot} has been out of action since the firmware crash",
    ),
    robots_fewer_many=(
        "{n} of our {robots} have been pulled for maintenance",
        "{n} {robots} have been out of action since the firmware crash",
        "we are short {n} {robots} today",
    ),
    robots_more_one=(
        "the rental company dropped off one extra {robot_bare}",
        "we have been lent another {robot_bare}",
    ),
    robots_more_many=(
        "the rental company dropped off {n} extra {robots}",
        "we took delivery of {n} {robots}",
    ),
    conflict=(
        "only one of {a} and {b} can be on the go at any time",
        "!never schedule {a} in parallel with {b}",
        "{a} and {b} use the same scaffold, so keep them apart",
    ),
    fillers=(
        "following this morning's coordination meeting,",
        "as flagged by the site foreman,",
        "per the updated site log,",
        "after a walk-through with the subcontractors, we found that",
        "word from the site office is that",
    ),
    connectors=(
        ". On a separate note, ",
        ". Also, ",
        " - and ",
        ". Separately, ",
        ". In other news, ",
    ),
    distractors=(
        "Everyone attended the toolbox talk.",
        "The site office printer is broken again.",
        "Lunch will be served at noon in the canteen.",
    ),
    hour_styles=("minute-words", "short", "words"),
    count_styles=("digits", "words"),
    held_out_names=True,
)

TEMPLATE_SETS: dict[str, TemplateSet] = {t.name: t for t in (TUNED, HELD_OUT)}
