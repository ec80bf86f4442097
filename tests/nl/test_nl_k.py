"""Classes of message the k corpus showed the rules missing, in phrasings of our own.

Night-shift shorthand is written out before the cues are read: vowel-less words ("drll",
"cndt", "wrng", "glz", "frm", "insp", "crgo", "wndw", "dwn", "dly"), *h5* for hour 5,
*b4* for before, *dl* for deadline, *set2* for set 2, and a bare number after a delay word
("dly 30") is minutes; "ok again" of a robot is the robot back, and "+1 crgo bot" opening a
note is one more of it. A terse length may say *dur* ("insp dur 1h") and be followed by its
reason in brackets. A decimal comma after *hour* ("from the hour 2,5") is a point.
A dictation's misheard names are written back ("age vac duck", "are too one", "hour too");
a robot type with a fleet number after it ("cargo one") is that robot, a robot said fine
after its down was said is not down, and "level three" is a place, not a count. A thread
pasted newest first is read oldest first, and the plan hour a chat line agrees on ("ok go
with hour 8 then", "make it hour 2") moves the deadline or earliest start said before.
Second-language words: "eventually" with "I will tell you later" leaves the length open,
"before the plan" is earlier, "we have only one X" is the total left; a request reported as
refused ("and i said no") is no change; "... and its going to be 3 hours" is a length.
A thread that asks "which set?" of work done per set and gets no answer leaves it open; a
robot said down by a loose name ("one precise robot") for a type the site has none of is
the site's type that fits; a note's "dl h6" after an item is that item's deadline. An order
is lifted by "no longer needs X" and "without waiting for X"; "not happy with that" turns
the proposal before down; a chat line with its agreeing word first ("ok 1h", "right, 2.5")
settles the amount asked about. "set 1 and set 2" is both copies; a terse "is 2.5h now,
right?" is a length asked about; a reply that puts another hour ("we'll put hour 6") to a
quoted question ("can the painting be done by hour 4?") is that task's deadline. "both
window sets are installed" names the install of both copies, and a bare step in an order
("no longer needs *the move*") is the one step of that kind the named work waits on. A
topic said first ("The frames for set 2 the installation is 40 minutes") and the bare
verb after it are one task; in a thread, a bare thing a later line corrects ("frames is
1.25h") is the task of that thing said before. A "done by hour N" listed with another
bound of the same task ("not b4 h2, done by h6") is a deadline, not a report.
None of these texts is in the corpora: they test the class, not the corpus message it came
from.
"""

from __future__ import annotations

import pytest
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
)

SHORTHAND: list[tuple[str, list[Change]]] = [
    ("wrng dly 20 (crew late)", [ShiftStart(task="T12", hours=20 / 60)]),
    ("cndt inst 1h45", [SetDuration(task="T7", hours=1.75)]),
    ("R6 dwn since 02:30 (pump)", [RobotDown(robot="R6-1")]),
    ("R7 ok again 04:10", [RobotCount(robot_type="R7", delta=1)]),
    ("+1 crgo bot from the depot", [RobotCount(robot_type="R1", delta=1)]),
    ("drll not b4 h3", [SetEarliestStart(task="T6", hours=3)]),
    ("wrng done by h8", [SetDeadline(task="T12", hours=8)]),
    ("insp dl h6", [SetDeadline(task="T14", hours=6)]),
    ("no glz set2 during paint", [AddConflict(tasks=("T9.2", "T13"))]),
    ("frm set2 inst 50m", [SetDuration(task="T8.2", hours=50 / 60)]),
    (
        "paint dur 1h30 (2nd coat), drll 45m",
        [
            SetDuration(task="T13", hours=1.5),
            SetDuration(task="T6", hours=0.75),
        ],
    ),
    (
        "Wiring is possible only from the hour 2,5, before that the room is closed.",
        [SetEarliestStart(task="T12", hours=2.5)],
    ),
]


@pytest.mark.parametrize(("text", "expected"), SHORTHAND)
def test_night_shift_shorthand(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


HEARD: list[tuple[str, list[Change]]] = [
    (
        "the age vac duck install is going to start an hour late",
        [ShiftStart(task="T11", hours=1)],
    ),
    ("are too one is down the suction cup split", [RobotDown(robot="R2-1")]),
    ("the duct materials cannot go up before hour too", [SetEarliestStart(task="T4", hours=2)]),
    ("there are two cargo robots on site and all is well", []),
]


@pytest.mark.parametrize(("text", "expected"), HEARD)
def test_names_a_dictation_misheard(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


ROBOT_IDS: list[tuple[str, list[Change]]] = [
    (
        "cargo one and cargo two both went down at the lift",
        [RobotCount(robot_type="R1", delta=-2)],
    ),
    ("sprayer one is down, nozzle blocked", [RobotDown(robot="R6-1")]),
    (
        "r one dash one is down no correction r one dash two is down r one dash one is fine",
        [RobotDown(robot="R1-2")],
    ),
    ("on floor two the sprayer is back online", [RobotCount(robot_type="R6", delta=1)]),
]


@pytest.mark.parametrize(("text", "expected"), ROBOT_IDS)
def test_a_robot_by_its_number(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


THREADS: list[tuple[str, list[Change]]] = [
    (
        "[Slack, newest first]\nPM: ok go with hour 8 then\n"
        "Sparks: hour 7 is tight, hour 8 is doable\nPM: wiring must be done by hour 7",
        [SetDeadline(task="T12", hours=8)],
    ),
    (
        "[Teams, newest first]\nAli: fine, 20 min late then\n"
        "Bo: the conduit delivery is 10 min late\nAli: the driver says more like 20",
        [ShiftStart(task="T1", hours=20 / 60)],
    ),
    (
        "Jo: drilling can't start before hour 3\nPM: make it hour 2, the room is free by then\n"
        "Jo: ok",
        [SetEarliestStart(task="T6", hours=2)],
    ),
]


@pytest.mark.parametrize(("text", "expected"), THREADS)
def test_what_a_thread_settles_on(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


SECOND_LANGUAGE: list[tuple[str, list[Change]]] = [
    (
        "The wiring eventually needs more time, maybe 2,5 hours, I will tell you later.",
        [],
    ),
    (
        "Painting we can start 15 minutes before the plan, the sprayer is ready.",
        [ShiftStart(task="T13", hours=-0.25)],
    ),
    (
        "From tomorrow we have only one cargo robot, the other goes to the depot.",
        [RobotCount(robot_type="R1", delta=-1)],
    ),
    (
        "she asked can we move the drilling an hour later and i said no, it stays",
        [],
    ),
    (
        "the wiring is starting half an hour late and its going to be three hours",
        [ShiftStart(task="T12", hours=0.5), SetDuration(task="T12", hours=3)],
    ),
]


@pytest.mark.parametrize(("text", "expected"), SECOND_LANGUAGE)
def test_a_second_language_and_a_spoken_report(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


OPEN_OR_FITTED: list[tuple[str, list[Change]]] = [
    (
        "Ben: the glass install is running 20 min over\nPM: which set?\nBen: will ask the crew",
        [],
    ),
    (
        "[Teams, newest first]\nPM: which one, set 1 or set 2?\nAl: frame install 20 min longer",
        [],
    ),
    ("Sir, one precise robot is out of order.", [RobotCount(robot_type="R2", delta=-1)]),
    ("we got a precise manipulator from the depot", [RobotCount(robot_type="R5", delta=1)]),
    (
        "wrng not b4 h2. dl h6",
        [SetEarliestStart(task="T12", hours=2), SetDeadline(task="T12", hours=6)],
    ),
]


@pytest.mark.parametrize(("text", "expected"), OPEN_OR_FITTED)
def test_a_set_left_open_or_a_robot_fitted_to_the_site(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


ORDERS_AND_AMOUNTS: list[tuple[str, list[Change]]] = [
    (
        "we started the set 2 frame install without waiting for the set 2 frame move",
        [RemoveDependency(task="T2.2", successor="T8.2")],
    ),
    (
        "the wiring no longer needs the conduit install, it runs in surface trunking",
        [RemoveDependency(task="T7", successor="T12")],
    ),
    (
        "Sam: we can paint without waiting for the wiring\nPM: not happy with that, keep it",
        [],
    ),
    (
        "Ada: drilling 45 min?\nPM: the crew says 1h\nAda: ok 1h",
        [SetDuration(task="T6", hours=1)],
    ),
]


@pytest.mark.parametrize(("text", "expected"), ORDERS_AND_AMOUNTS)
def test_an_order_lifted_or_an_amount_agreed(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


BOTH_SETS_AND_ASKED: list[tuple[str, list[Change]]] = [
    (
        "the frame install for set 1 and set 2 will be 50 minutes each",
        [SetDuration(task="T8", hours=50 / 60), SetDuration(task="T8.2", hours=50 / 60)],
    ),
    (
        "Lea: and the wiring is 2.5h now, right?\nPM: right, 2.5",
        [SetDuration(task="T12", hours=2.5)],
    ),
    (
        "[Email, newest first]\nPM: hour 4 is too early, we'll put hour 6.\n\n"
        "> Client: can the painting be done by hour 4?",
        [SetDeadline(task="T13", hours=6)],
    ),
]


@pytest.mark.parametrize(("text", "expected"), BOTH_SETS_AND_ASKED)
def test_both_sets_or_the_hour_a_reply_puts(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


STEPS_AND_SETS: list[tuple[str, list[Change]]] = [
    (
        "painting only after both window sets are installed",
        [AddDependency(task="T9", successor="T13"), AddDependency(task="T9.2", successor="T13")],
    ),
    (
        "the set 1 frame install no longer needs the move, the frames are upstairs",
        [RemoveDependency(task="T2", successor="T8")],
    ),
    (
        "the duct framing can start without waiting for the delivery",
        [RemoveDependency(task="T4", successor="T10")],
    ),
]


@pytest.mark.parametrize(("text", "expected"), STEPS_AND_SETS)
def test_a_bare_step_or_both_sets_in_an_order(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


TOPIC_AND_THREAD: list[tuple[str, list[Change]]] = [
    (
        "The frames for set 2 the installation is 40 minutes, the frames are light.",
        [SetDuration(task="T8.2", hours=40 / 60)],
    ),
    (
        "Ina: duct install set 1 2.5h, drilling 45 min\nOla: drilling is 1h, not 45\nIna: ok",
        [SetDuration(task="T11", hours=2.5), SetDuration(task="T6", hours=1)],
    ),
    (
        "Ina: frames set 2 install 1.5h\nOla: frames is 1.25h, the jig is here\nIna: ok",
        [SetDuration(task="T8.2", hours=1.25)],
    ),
]


@pytest.mark.parametrize(("text", "expected"), TOPIC_AND_THREAD)
def test_a_topic_said_first_or_a_thing_said_before(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


LISTED_BOUNDS: list[tuple[str, list[Change]]] = [
    (
        "wrng not b4 h2, done by h6 (owner)",
        [SetEarliestStart(task="T12", hours=2), SetDeadline(task="T12", hours=6)],
    ),
    (
        "drilling no earlier than hour 1, finished by hour 3",
        [SetEarliestStart(task="T6", hours=1), SetDeadline(task="T6", hours=3)],
    ),
    ("the drilling was done by hour 3 yesterday", []),
]


@pytest.mark.parametrize(("text", "expected"), LISTED_BOUNDS)
def test_a_done_by_listed_with_another_bound(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)
