"""Classes of message the f and g corpora showed the rules missing, in phrasings of our own.

Robots called by what they are ("cart 2", "the suction lifter", "the big two-gripper arm",
"the light one with the fine gripper, no heavy lift"). A second-language engineer's grammar:
decimal commas, "until hour 6" for "by", "since hour 2" for "from", "series" for a set,
"1 hour and 15"; a shift start said as "we started at 7:00". Robots sent or given back, and a
voice transcript's fillers ("the, uh, the two R2s"). A forwarded or quoted message and its
summary are one change; "shaking" is no typo of "sharing". Spoken corrections ("three hours,
sorry, three and a half", "by hour nine. No - by hour eight"), a name started again ("the
conduit, the conduit install"), a fraction of hours in a list that gives hours.
A robot named as the reason for work, not as a change to the fleet ("the sprayer is running
slow", "while the camera bot is out"); a speaker who gives up on a sentence ("never mind");
a conflict lifted again ("can run together again"), read on a project that has it. None of
these texts is in the corpora: they test the class, not the corpus message it came from.
"""

from __future__ import annotations

from collections import Counter

import pytest
from nl_catalogues import case_study

from sitetwin.bench.narratives.messages import paper_keys
from sitetwin.changes import (
    AddConflict,
    AddDependency,
    Change,
    RemoveConflict,
    RemoveDependency,
    RobotCount,
    RobotDown,
    SetDeadline,
    SetDuration,
    SetEarliestStart,
    ShiftStart,
    apply,
)
from sitetwin.domain import Project
from sitetwin.nl import interpret
from sitetwin.nl.keys import slip
from sitetwin.nl.text import normalise


def _conflicted() -> Project:
    """The case study with the conflicts a message may lift again."""
    return apply(
        case_study(),
        [AddConflict(tasks=("T6", "T13")), AddConflict(tasks=("T11", "T12"))],
    )


def _same(got: list[Change], expected: list[Change], project: Project) -> bool:
    """Equal in the paper's form (a robot down is one fewer of its type; hours at 1e-6)."""

    def keys(changes: list[Change]) -> Counter[object]:
        pairs = [
            c.model_copy(update={"tasks": tuple(sorted(c.tasks))})
            if isinstance(c, AddConflict | RemoveConflict)
            else c
            for c in changes
        ]
        return Counter(paper_keys(pairs, project))

    return keys(got) == keys(expected)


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
    assert _same(result.change_list, expected, case_study()), (result.change_list, result.questions)


DESCRIBED: list[tuple[str, list[Change]]] = [
    ("trolley 1 is dead, the drive motor overheated", [RobotCount(robot_type="R1", delta=-1)]),
    ("both haulers are stuck behind the scaffold", [RobotCount(robot_type="R1", delta=-2)]),
    ("the suction lifter lost vacuum, it's down", [RobotDown(robot="R3-1")]),
    ("the big arm with two grippers broke down", [RobotCount(robot_type="R2", delta=-1)]),
    (
        "new machine arrived: the heavy one with a plain parallel gripper, no precise grip",
        [RobotCount(robot_type="R4", delta=1)],
    ),
    (
        "we're borrowing a small arm with a fine gripper from the other job",
        [RobotCount(robot_type="R5", delta=1)],
    ),
    ("renting one more carrier for the week", [RobotCount(robot_type="R1", delta=1)]),
    ("Bertha (the suction lifter) is down", [RobotDown(robot="R3-1")]),
    (
        "Trolley got delivered this morning, it's on charge. So one more cargo robot from today.",
        [RobotCount(robot_type="R1", delta=1)],
    ),
]


@pytest.mark.parametrize(("text", "expected"), DESCRIBED)
def test_a_robot_called_by_what_it_is(text: str, expected: list[Change]) -> None:
    result = interpret(text, case_study())
    assert _same(result.change_list, expected, case_study()), (result.change_list, result.questions)


SECOND_LANGUAGE: list[tuple[str, list[Change]]] = [
    (
        "The painting will need 2,5 hours for the second layer.",
        [SetDuration(task="T13", hours=2.5)],
    ),
    ("Drilling takes 1 hour and 15.", [SetDuration(task="T6", hours=1.25)]),
    (
        "The wiring must be finished until the hour 7.",
        [SetDeadline(task="T12", hours=7)],
    ),
    (
        "The mounting of the windows of the first series can start only since hour 3.",
        [SetEarliestStart(task="T9", hours=3)],
    ),
    (
        "For the second lot of windows, the glass move is 30 minutes late.",
        [ShiftStart(task="T3.2", hours=0.5)],
    ),
    (
        "Shift started 6:30. Inspection has to be done by 9:30, the client comes.",
        [SetDeadline(task="T14", hours=3)],
    ),
]


SECOND_LANGUAGE += [
    ("The painting can be anticipated of 15 minutes.", [ShiftStart(task="T13", hours=-0.25)]),
    (
        "The glass of the first series arrives with 20 minutes of retard.",
        [ShiftStart(task="T3", hours=1 / 3)],
    ),
    (
        "The move of the conduit can begin 30 minutes before than planned.",
        [ShiftStart(task="T1", hours=-0.5)],
    ),
    ("wiring has to be done b4 hr 6", [SetDeadline(task="T12", hours=6)]),
    ("pls push painting back by half hr if poss", [ShiftStart(task="T13", hours=0.5)]),
    (
        "glass for both sets 40 min late",
        [ShiftStart(task="T3", hours=2 / 3), ShiftStart(task="T3.2", hours=2 / 3)],
    ),
]


@pytest.mark.parametrize(("text", "expected"), SECOND_LANGUAGE)
def test_second_language_grammar(text: str, expected: list[Change]) -> None:
    result = interpret(text, case_study())
    assert _same(result.change_list, expected, case_study()), (result.change_list, result.questions)


GOING_AND_COMING: list[tuple[str, list[Change]]] = [
    (
        "we're sending one of the two cargo bots back to the hire firm",
        [RobotCount(robot_type="R1", delta=-1)],
    ),
    (
        "we have to give back one of the heavy precise arms tonight",
        [RobotCount(robot_type="R2", delta=-1)],
    ),
    (
        "so, um, we had to send one of the, uh, the two R2s back",
        [RobotCount(robot_type="R2", delta=-1)],
    ),
    ("the sprayer is en panne", [RobotDown(robot="R6-1")]),
    ("R1-2 is stopped, motor fault", [RobotDown(robot="R1-2")]),
    ("the paint bot nozzle jammed again", [RobotDown(robot="R6-1")]),
    ("both cargo robots, R1-1 and R1-2, are back online", [RobotCount(robot_type="R1", delta=2)]),
    (
        "now we have two sprayers, the new one came this morning",
        [RobotCount(robot_type="R6", delta=1)],
    ),
]


GOING_AND_COMING += [
    ("cargo bots x3 from monday", [RobotCount(robot_type="R1", delta=1)]),
    ("R2 x1 today, the other one is in the shop", [RobotCount(robot_type="R2", delta=-1)]),
]


@pytest.mark.parametrize(("text", "expected"), GOING_AND_COMING)
def test_a_robot_sent_away_or_back(text: str, expected: list[Change]) -> None:
    result = interpret(text, case_study())
    assert _same(result.change_list, expected, case_study()), (result.change_list, result.questions)


def test_fillers_and_stutters_are_blanked_in_place() -> None:
    """Offsets stay those of the original text."""
    text = "Uh, the, uh, the wiring is late"
    assert normalise(text) == "             the wiring is late"
    assert len(normalise(text)) == len(text)


QUOTED: list[tuple[str, list[Change]]] = [
    (
        "Fwd from the glazier:\n\n> Window frames for set 2 will be 30 min late.\n\n"
        "So the 2nd set frame move starts half an hour late.",
        [ShiftStart(task="T2.2", hours=0.5)],
    ),
    (
        "Summary: wiring now 2.5 hours (see below).\n\n---------- Forwarded message "
        "---------\nFrom: sparks@example.com\nWiring will take 2.5 hours tomorrow.",
        [SetDuration(task="T12", hours=2.5)],
    ),
    (
        "Driver says 'the duct delivery is an hour late' - so the duct move is an hour late.",
        [ShiftStart(task="T5", hours=1)],
    ),
    (
        "The painting, however, will need 90 minutes because of the second coat.",
        [SetDuration(task="T13", hours=1.5)],
    ),
    (
        "Drilling and wiring can't overlap; the drill rig is shaking the cables loose.",
        [AddConflict(tasks=("T6", "T12"))],
    ),
]


@pytest.mark.parametrize(("text", "expected"), QUOTED)
def test_a_change_quoted_and_summed_up_is_one(text: str, expected: list[Change]) -> None:
    result = interpret(text, case_study())
    assert _same(result.change_list, expected, case_study()), (result.change_list, result.questions)


def test_only_neighbouring_keys_are_slips() -> None:
    assert slip("delsyed", "delayed")  # s for a: neighbours
    assert slip("minuts", "minutes")  # a dropped letter
    assert not slip("shaking", "sharing")
    assert not slip("changing", "charging")


SPOKEN: list[tuple[str, list[Change]]] = [
    (
        "the painting, it's gonna be two hours, sorry, two and a half hours",
        [SetDuration(task="T13", hours=2.5)],
    ),
    (
        "so the duct move, they said twenty minutes late, actually no, forty. Forty minutes.",
        [ShiftStart(task="T5", hours=2 / 3)],
    ),
    (
        "wiring has to be done by hour seven. No - by hour six, sorry, six.",
        [SetDeadline(task="T12", hours=6)],
    ),
    (
        "um, the painting - scratch that - the drilling, the wall drilling, is gonna take an hour",
        [SetDuration(task="T6", hours=1)],
    ),
    (
        "hold on - ok - drilling 45 min, wiring three hours, painting 1.5",
        [
            SetDuration(task="T6", hours=0.75),
            SetDuration(task="T12", hours=3),
            SetDuration(task="T13", hours=1.5),
        ],
    ),
]


SPOKEN += [
    (
        "the wiring needs the conduit install and the drilling done first",
        [AddDependency(task="T6", successor="T12")],
    ),
    ("painting takes 1hr 15 tho", [SetDuration(task="T13", hours=1.25)]),
    (
        "for the night shift we add two robots sprayer",
        [RobotCount(robot_type="R6", delta=2)],
    ),
    (
        "We received one more sprayer today. Please add it to the fleet.",
        [RobotCount(robot_type="R6", delta=1)],
    ),
    (
        "both cargo bots died overnight, R1-1 and R1-2. They're both down.",
        [RobotCount(robot_type="R1", delta=-2)],
    ),
]


SPOKEN += [
    (
        "painting 75 min, plus it can't run during the drilling",
        [SetDuration(task="T13", hours=1.25), AddConflict(tasks=("T6", "T13"))],
    ),
    ("wiring and painting cant happen same time", [AddConflict(tasks=("T12", "T13"))]),
    (
        "the spare sprayer we got last week, we have to give it back, so minus one sprayer",
        [RobotCount(robot_type="R6", delta=-1)],
    ),
    ("wiring must be finished by, um, hour six", [SetDeadline(task="T12", hours=6)]),
    (
        "we're getting three more of the cargo robots, the R1s, and uh, one sprayer, an R6",
        [RobotCount(robot_type="R1", delta=3), RobotCount(robot_type="R6", delta=1)],
    ),
]


SPOKEN += [
    (
        "drilling 40 min. also it has to be done by hr 2 or the sparky cant start the conduit",
        [SetDuration(task="T6", hours=2 / 3), SetDeadline(task="T6", hours=2)],
    ),
]


SPOKEN += [
    ("the wiring will take longer, about 3 hours", [SetDuration(task="T12", hours=3)]),
    ("painting is going to run long, maybe 90 minutes", [SetDuration(task="T13", hours=1.5)]),
    ("wiring 30 min longer", [SetDuration(task="T12", hours=2.5)]),
]


@pytest.mark.parametrize(("text", "expected"), SPOKEN)
def test_spoken_corrections_and_lists(text: str, expected: list[Change]) -> None:
    result = interpret(text, case_study())
    assert _same(result.change_list, expected, case_study()), (result.change_list, result.questions)


EMAILS: list[tuple[str, list[Change]]] = [
    (
        "We're lending one of the two cargo bots to the Northside job tomorrow.",
        [RobotCount(robot_type="R1", delta=-1)],
    ),
    (
        "We will have an extra cargo robot on site from Monday, courtesy of the supplier.",
        [RobotCount(robot_type="R1", delta=1)],
    ),
    (
        "The client would prefer that drilling and painting are not happening together.",
        [AddConflict(tasks=("T6", "T13"))],
    ),
    (
        "Both sets of window frames take 75 minutes each to fit this time.",
        [SetDuration(task="T8", hours=1.25), SetDuration(task="T8.2", hours=1.25)],
    ),
    ("Wiring is now reckoned at 3 hours per the electrician.", [SetDuration(task="T12", hours=3)]),
]


EMAILS += [
    (
        "The sprayer tipped on the ramp. Nozzle bent. Out until further notice.",
        [RobotDown(robot="R6-1")],
    ),
    (
        "Our glass truck for set 2 can't be on site until 40 minutes past the agreed slot.",
        [ShiftStart(task="T3.2", hours=2 / 3)],
    ),
    (
        "We need the wiring (the cable pulls, not the conduit) finished by hour 6.",
        [SetDeadline(task="T12", hours=6)],
    ),
]


EMAILS += [
    (
        "Could someone tell the planner the camera bot should only go round after painting?",
        [AddDependency(task="T13", successor="T14")],
    ),
    (
        "Let's not have drilling going on while the inspection bot is scanning.",
        [AddConflict(tasks=("T6", "T14"))],
    ),
    (
        "The frames for the second set arrive at hour 2, and fitting those frames takes 90 min.",
        [SetEarliestStart(task="T2.2", hours=2), SetDuration(task="T8.2", hours=1.5)],
    ),
    ("the prayer robot has a clogged nozzle, it's down", [RobotDown(robot="R6-1")]),
]


EMAILS += [
    (
        "The wiring must be finished before the second windows go in - they share the lift.",
        [AddDependency(task="T12", successor="T9.2")],
    ),
    (
        "We don't need the painting waiting on the wiring anymore, it's a different floor.",
        [RemoveDependency(task="T12", successor="T13")],
    ),
]


EMAILS += [
    (  # said apart, as in the paper's narratives, both count
        "Drilling must not happen while the frame install is going on. Also, drilling cannot "
        "start until the window frame installation has been completed.",
        [AddConflict(tasks=("T6", "T8")), AddDependency(task="T8", successor="T6")],
    ),
]


@pytest.mark.parametrize(("text", "expected"), EMAILS)
def test_email_phrasings(text: str, expected: list[Change]) -> None:
    result = interpret(text, case_study())
    assert _same(result.change_list, expected, case_study()), (result.change_list, result.questions)


UNSURE: list[str] = [
    "Supplier says 'glass delayed 45 min' - no idea which delivery they mean, checking.",
    "The framers will be an hour late; not sure which one is meant, the duct or the windows.",
]


@pytest.mark.parametrize("text", UNSURE)
def test_a_writer_unsure_which_task_is_asked(text: str) -> None:
    result = interpret(text, case_study())
    assert result.change_list == []
    assert result.questions


def test_asking_about_something_else_is_not_unsure() -> None:
    text = "Painting takes 2 hours. They also asked about colours, which is not our call."
    assert _same(
        interpret(text, case_study()).change_list, [SetDuration(task="T13", hours=2)], case_study()
    )


NOTHING: list[str] = [
    "Charlie One, Base, copy that, out.",
    "the hoist is out so the carts have to go round by the ramp",
    "tyre change on both carts done, both at 100%",
    "Sprayer e-stop tripped at 9, reset it, running again in five minutes. No impact.",
    "copy, the camera bot is clear of the lift now. Out.",
    "the spare sprayer we got last week is fine, and the cargo robot is fine too",
    "painting 40 min in, about halfway",
    "Progress: the conduit was moved up this morning and the first window set is glazed.",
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
    assert _same(result.change_list, expected, _conflicted()), (
        result.change_list,
        result.questions,
    )


def test_a_conflict_lifted_where_there_is_none_changes_nothing() -> None:
    """The case study has no conflicts: lifting one is no change to ask or apply."""
    result = interpret("drilling and painting can run together again", case_study())
    assert result.change_list == []
