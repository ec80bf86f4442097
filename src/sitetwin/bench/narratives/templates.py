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

__all__ = ["HELD_OUT", "HELD_OUT_2", "TEMPLATE_SETS", "TUNED", "TemplateSet"]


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
    names: str = ""
    """Which extra task references and robot descriptions it also uses (``phrases``):
    "" none, "held-out" or "held-out-2"."""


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
    names="",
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
    names="held-out",
)

HELD_OUT_2 = TemplateSet(
    name="held-out-2",
    dependency_add=(
        "{succ} has to come after {pred} now",
        "nobody starts {succ} before {pred} is signed off",
        "{pred} needs to be out of the way before {succ}",
        "!put {pred} before {succ} in the sequence",
        "{succ} depends on {pred} from now on",
    ),
    dependency_remove=(
        "{succ} and {pred} are no longer linked",
        "{succ} may now go ahead before {pred} is complete",
    ),
    duration=(
        "{task} is now estimated at {hours}",
        "{task} will run for {hours} this time",
        "!plan on {hours} for {task}",
        "the {worker} expects {task} to need {hours}",
        "{task} has been re-estimated: {hours}",
        "because of the extra checks, {task} will need {hours}",
    ),
    shift_later=(
        "{task} is running {hours} late",
        "!hold {task} for {hours}",
        "the start of {task} has moved {hours} later",
        "the {worker} phoned to say they are {hours} behind",
        "{task} cannot begin for another {hours}",
    ),
    shift_earlier=(
        "{task} may begin {hours} ahead of plan",
        "we can kick off {task} {hours} sooner",
    ),
    robots_fewer_one=(
        "{robot} is out of commission",
        "we had to send {robot} back to the depot",
    ),
    robots_fewer_many=(
        "{n} {robots} are out of commission",
        "{n} {robots} went back to the depot",
        "we have {n} fewer {robots} today",
    ),
    robots_more_one=(
        "an extra {robot_bare} is now on site",
        "one additional {robot_bare} was brought in",
    ),
    robots_more_many=(
        "{n} extra {robots} are now on site",
        "we brought in {n} more {robots}",
    ),
    conflict=(
        "{a} and {b} must be kept apart in time",
        "{a} may not overlap with {b}",
        "there is only one crew for {a} and {b}, so they can't run together",
    ),
    fillers=(
        "just a heads-up,",
        "for the record,",
        "as discussed at the stand-up,",
        "the foreman reports that",
        "quick note from the site office:",
    ),
    connectors=(". Next, ", "; also, ", ". Plus, ", ". One more thing: ", ". And "),
    distractors=(
        "The scaffold passed its weekly check.",
        "Visitors must sign in at the gate.",
        "The forecast says light rain after lunch.",
    ),
    hour_styles=("digits", "short", "minute-words"),
    count_styles=("words", "digits"),
    names="held-out-2",
)
"""Written before the rules were tuned on ``held-out`` (round 2) and never tuned on."""

TEMPLATE_SETS: dict[str, TemplateSet] = {t.name: t for t in (TUNED, HELD_OUT, HELD_OUT_2)}
