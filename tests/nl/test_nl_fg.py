"""Classes of message the f and g corpora showed the rules missing, in phrasings of our own.

A robot named as the reason for work, not as a change to the fleet ("the sprayer is running
slow", "while the camera bot is out"); a speaker who gives up on a sentence ("never mind");
a conflict lifted again ("can run together again"), read on a project that has it. None of
these texts is in the corpora: they test the class, not the corpus message it came from.
"""

from __future__ import annotations

import pytest
from nl_catalogues import case_study

from sitetwin.changes import (
    AddConflict,
    Change,
    RemoveConflict,
    RobotCount,
    SetDuration,
    apply,
)
from sitetwin.domain import Project
from sitetwin.nl import interpret


def _conflicted() -> Project:
    """The case study with the conflicts a message may lift again."""
    return apply(
        case_study(),
        [AddConflict(tasks=("T6", "T13")), AddConflict(tasks=("T11", "T12"))],
    )


def _rounded(changes: list[Change]) -> list[dict[str, object]]:
    out = []
    for c in changes:
        d = c.model_dump()
        if isinstance(d.get("hours"), float):
            d["hours"] = round(d["hours"], 4)
        if "tasks" in d:
            d["tasks"] = sorted(d["tasks"])
        out.append(d)
    return sorted(out, key=repr)


ROBOT_AS_REASON: list[tuple[str, list[Change]]] = [
    (
        "the paint robot is running slower with the new primer, so painting needs 75 minutes",
        [SetDuration(task="T13", hours=1.25)],
    ),
    (
        "sprayer is getting about half the pressure, painting will take twice as long",
        [SetDuration(task="T13", hours=2)],
    ),
    (
        "one wheel on the suction arm is squeaking but it's still working, window install "
        "for set 2 is 40 min",
        [SetDuration(task="T9.2", hours=2 / 3)],
    ),
    (
        "no drilling while the camera bot is out on its round please",
        [AddConflict(tasks=("T6", "T14"))],
    ),
    ("we got two new sprayers on site this morning", [RobotCount(robot_type="R6", delta=2)]),
    ("got another cargo bot from the yard", [RobotCount(robot_type="R1", delta=1)]),
]


@pytest.mark.parametrize(("text", "expected"), ROBOT_AS_REASON)
def test_a_robot_said_as_a_reason(text: str, expected: list[Change]) -> None:
    result = interpret(text, case_study())
    assert _rounded(result.change_list) == _rounded(expected), result.questions


NOTHING: list[str] = [
    "the inspection robot carried out its morning scan, all good",
    "sprayer was cleaned out overnight, ready as planned",
    "the camera bot can't get under the scaffold so it went round the other way",
    "the cargo bot, the one that, uh - never mind, I'll call you back",
    "both carts get a software update tonight, back before start, no downtime",
    "the supplier is changing their delivery slot for the skip, nothing to do with us",
]


@pytest.mark.parametrize("text", NOTHING)
def test_nothing_changes(text: str) -> None:
    result = interpret(text, case_study())
    assert result.change_list == [], result.change_list


LIFTED: list[tuple[str, list[Change]]] = [
    (
        "good news, drilling and painting can run at the same time again",
        [RemoveConflict(tasks=("T6", "T13"))],
    ),
    (
        "wiring can go alongside the HVAC duct install again, they've split the ceiling",
        [RemoveConflict(tasks=("T11", "T12"))],
    ),
    (
        "please cancel the conflict between drilling and painting, the extractor is fixed",
        [RemoveConflict(tasks=("T6", "T13"))],
    ),
]


@pytest.mark.parametrize(("text", "expected"), LIFTED)
def test_a_conflict_lifted_where_there_is_one(text: str, expected: list[Change]) -> None:
    result = interpret(text, _conflicted())
    assert _rounded(result.change_list) == _rounded(expected), result.questions


def test_a_conflict_lifted_where_there_is_none_changes_nothing() -> None:
    """The case study has no conflicts: lifting one is no change to ask or apply."""
    result = interpret("drilling and painting can run together again", case_study())
    assert result.change_list == []
