"""Classes of message the h corpus showed the rules missing, in phrasings of our own.

A robot sent off for repair, returned to the depot or out of use goes; one lent to us,
sourced or secured comes,
and a log's "+1" on a robot is one more of it. A maintenance said done ("battery swap done")
is no fault. A robot named before a colon with only its state after it ("Camera bot: lens
cracked") is that robot; a robot named by its id and said down twice in a log is down once.
A robot the writer asks about ("let me know when it might be back") stays down. An order
lifted as "can go ahead without / in parallel with", "no longer has to be done before",
"whether or not"; minutes' proposals turned down ("- not approved", "declined") are no
change, while what the same line says after the refusal still counts. A set said between a
thing and its verb ("the 2nd frame set install", "Frames set 1: install 50 min", "the
fitting on the first set of windows") is that copy's work; a shift note's "06:30 start"
says when hour 0 is. A client's "would it be possible to ..." asks for the change; "by hour 6
or painting won't happen" is a deadline, not a plan called off; "the deadline ... is no
longer needed" lifts it and "can go back to the original two hours" is a length. A client
"asking for" or who "would like" an order demands it; "..., and the second set by hour 6"
is the change before, for that set. In a chat, a line that only agrees on an amount ("ok 1 hr
then", "1.5 max") is what the thread settles on, for the last length or delay said or the
one last asked about. A task said to take longer, and the amount given in the next sentence
without naming it ("Let's allow an extra half hour"), is that length. A delivery that names
no thing, in a sentence that named one ("the supplier of the duct framing steel ... their
delivery"), is the move that thing's work waits on. A later line "it's the windows not the
frames" moves the change said of the frames to the windows, same copy, same kind of work.
None of
these texts is in the corpora: they test the class, not the corpus message it came from.
"""

from __future__ import annotations

import pytest
from nl_catalogues import case_study
from nl_changes import assert_reads

from sitetwin.changes import (
    AddConflict,
    AddDependency,
    Change,
    RemoveDependency,
    RobotCount,
    RobotDown,
    SetDeadline,
    SetDuration,
    SetEarliestStart,
    ShiftStart,
    apply,
)
from sitetwin.nl import interpret

ROBOTS: list[tuple[str, list[Change]]] = [
    ("the second cargo robot got sent off for repairs", [RobotCount(robot_type="R1", delta=-1)]),
    (
        "one of the heavy precise arms was returned to the yard this morning",
        [RobotCount(robot_type="R2", delta=-1)],
    ),
    ("sprayer is out of use until the pump arrives", [RobotDown(robot="R6-1")]),
    (
        "the Eastgate crew is lending us a spare sprayer for two days",
        [RobotCount(robot_type="R6", delta=1)],
    ),
    ("- cargo bots +1 (hired)", [RobotCount(robot_type="R1", delta=1)]),
    ("we sourced another sprayer from the depot", [RobotCount(robot_type="R6", delta=1)]),
    (
        "good news, we have secured one more cargo robot for the rest of the week",
        [RobotCount(robot_type="R1", delta=1)],
    ),
    ("Camera bot: lens cracked, not usable", [RobotDown(robot="R7-1")]),
    ("Sprayer: nozzle faulty", [RobotDown(robot="R6-1")]),
    (
        "09:40 R3-1 vacuum pump failed\n11:00 R3-1 still out, waiting on parts",
        [RobotDown(robot="R3-1")],
    ),
    (
        "the sprayer died at lunch. can you tell me when it might be back?",
        [RobotDown(robot="R6-1")],
    ),
]


@pytest.mark.parametrize(("text", "expected"), ROBOTS)
def test_a_robot_going_or_coming(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


AS_PLANNED: list[str] = [
    "camera bot battery swap done, all good",
    "sprayer service completed this morning",
    "R1-2 tyre replacement finished",
    # a lift named before the robot's state: the robot heads a line that says a length
    "- Window move by cargo robot: now 30 mins (lift out of service)",
]


@pytest.mark.parametrize("text", AS_PLANNED[:3])
def test_a_maintenance_done_is_no_fault(text: str) -> None:
    result = interpret(text, case_study())
    assert not any(isinstance(c, RobotDown | RobotCount) for c in result.change_list), (
        result.change_list
    )


def test_a_robot_heading_a_length_is_not_down() -> None:
    result = interpret(AS_PLANNED[3], case_study())
    assert not any(isinstance(c, RobotDown | RobotCount) for c in result.change_list), (
        result.change_list
    )


LIFTED: list[tuple[str, list[Change]]] = [
    (
        "conduit install can go ahead without the conduit move being done, the lads carried it up",
        [RemoveDependency(task="T1", successor="T7")],
    ),
    (
        "framing no longer has to be done before the duct install",
        [RemoveDependency(task="T10", successor="T11")],
    ),
    (
        "ok for the duct install to start regardless of whether the duct framing is finished",
        [RemoveDependency(task="T10", successor="T11")],
    ),
    (
        "Wiring can run alongside the conduit install now",
        [RemoveDependency(task="T7", successor="T12")],
    ),
]


@pytest.mark.parametrize(("text", "expected"), LIFTED)
def test_an_order_lifted(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


DECIDED: list[tuple[str, list[Change]]] = [
    ("Item 3: proposal to make painting 2 hours - not approved, stays at 1h.", []),
    ("3.2 Request from the sparks to push wiring back an hour - turned down by the PM.", []),
    ("4. Extra sprayer for next week - declined, budget.", []),
    (
        "5. Clash rule between drilling and painting - rejected.\n6. Drilling 1 hr later.",
        [ShiftStart(task="T6", hours=1)],
    ),
    (
        "the frames were rejected by QA, so the window frame install is 1h late",
        [ShiftStart(task="T8", hours=1)],
    ),
    ("drilling and inspection can't overlap - agreed.", [AddConflict(tasks=("T6", "T14"))]),
]


@pytest.mark.parametrize(("text", "expected"), DECIDED)
def test_only_what_the_meeting_agreed(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


SETS_AND_CLOCKS: list[tuple[str, list[Change]]] = [
    ("the 2nd frame set install will take 90 min", [SetDuration(task="T8.2", hours=1.5)]),
    ("Frames set 1: install 50 min", [SetDuration(task="T8", hours=50 / 60)]),
    (
        "the fitting on the first set of windows must be done by hour 4",
        [SetDeadline(task="T9", hours=4)],
    ),
    (
        "Day shift: 06:30 start\n- painting not before 08:00\n- wiring done by 11:30",
        [SetEarliestStart(task="T13", hours=1.5), SetDeadline(task="T12", hours=5)],
    ),
]


@pytest.mark.parametrize(("text", "expected"), SETS_AND_CLOCKS)
def test_a_set_or_a_shift_start_said_in_a_note(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


def test_a_task_start_is_not_the_shift_start() -> None:
    result = interpret("painting: 10:00 start", case_study())
    assert not any(isinstance(c, SetEarliestStart | SetDeadline) for c in result.change_list)


REQUESTS: list[tuple[str, list[Change]]] = [
    (
        "Would it be possible to push the painting back by half an hour? Many thanks",
        [ShiftStart(task="T13", hours=0.5)],
    ),
    (
        "the conduit install has to be done by hour 4 or the sparks can't start wiring",
        [SetDeadline(task="T7", hours=4)],
    ),
]


@pytest.mark.parametrize(("text", "expected"), REQUESTS)
def test_a_request_said_politely_or_with_its_stakes(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


def test_would_it_matter_still_supposes() -> None:
    result = interpret("would it matter if painting took 2h?", case_study())
    assert result.change_list == []


def test_a_deadline_no_longer_needed_is_lifted() -> None:
    project = apply(case_study(), [SetDeadline(task="T14", hours=3)])
    result = interpret("the inspection deadline is no longer needed, the visit is off", project)
    assert result.change_list == [SetDeadline(task="T14", hours=None)], result.questions


def test_back_to_the_original_length() -> None:
    project = apply(case_study(), [SetDuration(task="T12", hours=3)])
    result = interpret("the wiring can go back to the original two hours", project)
    assert result.change_list == [SetDuration(task="T12", hours=2)], result.questions


ASKED_FOR_AND_SETS: list[tuple[str, list[Change]]] = [
    (
        "the owner would like the first set of frames installed only after the drilling is done",
        [AddDependency(task="T6", successor="T8")],
    ),
    (
        "site manager is asking for the drilling to be done before the painting and before "
        "the inspection",
        [AddDependency(task="T6", successor="T13"), AddDependency(task="T6", successor="T14")],
    ),
    (
        "the window frame install for set 1 takes 50 min, and set 2 70 min",
        [SetDuration(task="T8", hours=50 / 60), SetDuration(task="T8.2", hours=70 / 60)],
    ),
    (
        "the first set of windows must be in by hour 3, and the painting by hour 6.",
        [SetDeadline(task="T9", hours=3), SetDeadline(task="T13", hours=6)],
    ),
]


@pytest.mark.parametrize(("text", "expected"), ASKED_FOR_AND_SETS)
def test_asked_for_and_the_other_set(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


CHATS: list[tuple[str, list[Change]]] = [
    (
        "Ana: drilling will take 45 min today\nJoe: 45? I'd say an hour\nAna: ok 1 hr then",
        [SetDuration(task="T6", hours=1)],
    ),
    (
        "Ravi (site eng): can we push painting 2 hrs?\nLee (PM): 2 is a lot. 1.5 max\n"
        "Ravi (site eng): fine 1.5 then",
        [ShiftStart(task="T13", hours=1.5)],
    ),
    ("Ravi: can we push painting 2 hrs?\nLee: no, not today", []),
    # not a chat: a bare "2 hours then" after a statement is no settled amount
    ("the painting is 1h late. 2 hours then", [ShiftStart(task="T13", hours=1)]),
]


@pytest.mark.parametrize(("text", "expected"), CHATS)
def test_the_amount_a_chat_settles_on(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


VAGUE_THEN_AMOUNT: list[tuple[str, list[Change]]] = [
    (
        "the client is fine with the drilling taking longer. Please allow an extra 20 minutes.",
        [SetDuration(task="T6", hours=0.5 + 1 / 3)],
    ),
    ("please allow 3 hours for the wiring", [SetDuration(task="T12", hours=3)]),
]


@pytest.mark.parametrize(("text", "expected"), VAGUE_THEN_AMOUNT)
def test_a_length_given_after_it_was_said_to_grow(text: str, expected: list[Change]) -> None:
    result = assert_reads(text, expected)
    assert result.questions == []


def test_a_vague_length_with_no_amount_after_is_asked() -> None:
    result = interpret("the drilling will take longer today. Crew is on it.", case_study())
    assert result.change_list == [] and result.questions


DELIVERIES: list[tuple[str, list[Change]]] = [
    (
        "the window frame supplier rang: their delivery slips 45 min",
        [ShiftStart(task="T2", hours=0.75)],
    ),
    (
        "Conduit install update - the delivery will be 30 min late",
        [ShiftStart(task="T1", hours=0.5)],
    ),
]


@pytest.mark.parametrize(("text", "expected"), DELIVERIES)
def test_a_delivery_of_the_thing_just_named(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


def test_a_delivery_after_the_sentence_ends_is_asked() -> None:
    result = interpret("the painting is on time. the delivery is 1h late", case_study())
    assert result.change_list == [] and result.questions


TASK_FIXED: list[tuple[str, list[Change]]] = [
    (
        "Jo: window frames set 2 are 30 min late\nSam: it's the windows not the frames\n"
        "Jo: yeah windows",
        [ShiftStart(task="T3.2", hours=0.5)],
    ),
    (
        "the duct move is 1h late. sorry, the duct framing materials, not the duct",
        [ShiftStart(task="T4", hours=1)],
    ),
    # "not" between two tasks in a clause that gives a change is no fix of the one before
    ("the painting is 1h late, not the wiring", [ShiftStart(task="T13", hours=1)]),
]


@pytest.mark.parametrize(("text", "expected"), TASK_FIXED)
def test_the_task_a_later_line_puts_right(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)
