"""Classes of message the corpora showed the rules missing, each in phrasings of our own.

Voice dictation (misheard words, run-on sentences, a thing taken back at once), formal
requests ("we would be grateful if ..."), clock times where the text says when hour 0 is,
corrections, robots added in passing or named for their work, amounts without a unit,
sets of copies said inside a name. None of these texts is in the corpora: they test the
class, not the corpus message it came from.
"""

from __future__ import annotations

import pytest
from nl_catalogues import case_study

from sitetwin.changes import (
    AddConflict,
    AddDependency,
    Change,
    RemoveDependency,
    RobotCount,
    RobotDown,
    RobotUp,
    SetDeadline,
    SetDuration,
    SetEarliestStart,
    ShiftStart,
)
from sitetwin.nl import interpret
from sitetwin.nl.clock import plan_hours
from sitetwin.nl.homophones import sound_alikes
from sitetwin.nl.units import implied_minutes

CASES: list[tuple[str, list[Change]]] = [
    # voice dictation: our/ours for hour(s), to/for for two/four
    ("the wiring is going to be half an our late", [ShiftStart(task="T12", hours=0.5)]),
    ("drilling takes three ours now", [SetDuration(task="T6", hours=3)]),
    ("the inspection cant start before our two", [SetEarliestStart(task="T14", hours=2)]),
    ("painting needs to ours more than planned", [SetDuration(task="T13", hours=3)]),
    ("so the painting is gonna be like won our late", [ShiftStart(task="T13", hours=1)]),
    ("drilling will take too ours", [SetDuration(task="T6", hours=2)]),
    ("the wiring has to be done by our ate", [SetDeadline(task="T12", hours=8)]),
    # a thing taken back at once
    (
        "the conduit delivery is two hours late no sorry thirty minutes late",
        [ShiftStart(task="T1", hours=0.5)],
    ),
    (
        "the inspection must wait for the drilling, sorry, for the wiring",
        [AddDependency(task="T12", successor="T14")],
    ),
    ("I said drilling takes 2 hours - it's 3 hours.", [SetDuration(task="T6", hours=3)]),
    (
        "Earlier I said drilling +1h. Just heard back: it's +15 min.",
        [ShiftStart(task="T6", hours=0.25)],
    ),
    (
        "I wrote that the wiring would be an hour late - it's actually the painting that is "
        "an hour late.",
        [ShiftStart(task="T13", hours=1)],
    ),
    # formal requests
    (
        "We would appreciate it if the wiring were completed no later than hour 7.",
        [SetDeadline(task="T12", hours=7)],
    ),
    (
        "We should be grateful if drilling could not start before hour 1, and if painting "
        "were finished by hour 9.",
        [SetEarliestStart(task="T6", hours=1), SetDeadline(task="T13", hours=9)],
    ),
    # clock times once hour 0 is said
    (
        "we start at six, the painting can't start before nine",
        [SetEarliestStart(task="T13", hours=3)],
    ),
    (
        "Hour 0 is 06:30. The drilling can't begin until half past eight.",
        [SetEarliestStart(task="T6", hours=2)],
    ),
    (
        "the wiring has to finish at hour 5, so painting cannot start before then",
        [SetDeadline(task="T12", hours=5), SetEarliestStart(task="T13", hours=5)],
    ),
    # robots added in passing, or named for their work
    ("we've got a 2nd sprayer on site now", [RobotCount(robot_type="R6", delta=1)]),
    (
        "a heavy lifter with a normal gripper showed up this morning",
        [RobotCount(robot_type="R4", delta=1)],
    ),
    ("we got an extra cargo robot from the yard", [RobotCount(robot_type="R1", delta=1)]),
    ("Cargo: two more cargo robots arrived", [RobotCount(robot_type="R1", delta=2)]),
    (
        "the cargo robot is back from repair, so we have one more cargo robot",
        [RobotCount(robot_type="R1", delta=1)],
    ),
    ("R7-1 is back, so we have our inspection robot again", [RobotUp(robot="R7-1")]),
    ("the inspection robot can't start before hour 2", [SetEarliestStart(task="T14", hours=2)]),
    # formal: the fleet changed "by one"
    (
        "The number of robots equipped with a spray gun has been reduced by one.",
        [RobotDown(robot="R6-1")],
    ),
    (
        "The robots capable of lifting heavy loads with a precise gripper have been increased "
        "by one unit.",
        [RobotCount(robot_type="R2", delta=1)],
    ),
    # non-native English about robots
    ("The robot which have the camera is broken since morning.", [RobotDown(robot="R7-1")]),
    ("We are have one cargo robot less today.", [RobotCount(robot_type="R1", delta=-1)]),
    (
        "The robot with fine movement and a precise gripper, which is also strong, is now offline.",
        [RobotCount(robot_type="R2", delta=-1)],
    ),
    (
        "Two robots that transport cargo are back in service after maintenance.",
        [RobotCount(robot_type="R1", delta=2)],
    ),
    (
        "don't run the sprayer at the same time as the drilling",
        [AddConflict(tasks=("T13", "T6"))],
    ),
    (
        "one of the cargo bots went to the workshop and the drilling takes an hour",
        [RobotCount(robot_type="R1", delta=-1), SetDuration(task="T6", hours=1)],
    ),
    # amounts without their unit, and other ways to say an amount
    (
        "drilling is behind by 45 and wiring behind by thirty too",
        [ShiftStart(task="T6", hours=0.75), ShiftStart(task="T12", hours=0.5)],
    ),
    ("the drilling takes 1.5 now", [SetDuration(task="T6", hours=1.5)]),
    ("glass delivry +45", [ShiftStart(task="T3", hours=0.75)]),
    # texting spellings
    ("drilling is 30min behnd", [ShiftStart(task="T6", hours=0.5)]),
    ("paintng cant start b4 hr 5", [SetEarliestStart(task="T13", hours=5)]),
    ("the wiring needs 2 hours 15 because of extra loops", [SetDuration(task="T12", hours=2.25)]),
    ("the inspection will need a full hour", [SetDuration(task="T14", hours=1)]),
    ("the wiring will take 1 hour and half", [SetDuration(task="T12", hours=1.5)]),
    ("drilling was quick - 20 min total", [SetDuration(task="T6", hours=1 / 3)]),
    ("new ETA for the window glass is hour 3", [SetEarliestStart(task="T3", hours=3)]),
    (
        "drilling crew says they need another 30 mins on the wall",
        [SetDuration(task="T6", hours=1)],
    ),
    # a verb said once for two changes
    (
        "heads up: framing for the ducts is delayed by 90 minutes and the hvac duct install "
        "by an hour",
        [ShiftStart(task="T10", hours=1.5), ShiftStart(task="T11", hours=1)],
    ),
    (
        "the drilling runs over by 20 min and the wiring by half an hour",
        [SetDuration(task="T6", hours=0.5 + 1 / 3), SetDuration(task="T12", hours=2.5)],
    ),
    # negations written without an apostrophe
    (
        "painting doesnt need to wait for wiring anymore",
        [RemoveDependency(task="T12", successor="T13")],
    ),
    # sets of copies said inside a name; a trade's word for its work
    ("the window install for the 2nd set is 30 min late", [ShiftStart(task="T9.2", hours=0.5)]),
    ("installation of the second-set windows takes an hour", [SetDuration(task="T9.2", hours=1)]),
    ("the glazing will take 45 minutes", [SetDuration(task="T9", hours=0.75)]),
]


def _rounded(changes: list[Change]) -> list[dict[str, object]]:
    out = []
    for c in changes:
        d = c.model_dump()
        if isinstance(d.get("hours"), float):
            d["hours"] = round(d["hours"], 4)
        out.append(d)
    return sorted(out, key=str)


@pytest.mark.parametrize(("text", "expected"), CASES)
def test_spoken_and_written(text: str, expected: list[Change]) -> None:
    result = interpret(text, case_study())
    assert _rounded(result.change_list) == _rounded(expected), result.questions


@pytest.mark.parametrize(
    "text",
    [
        "one of our two cargo robots is charged and ready",  # "our two" is not "hour two"
        "the concrete stuff is running late by about half an hour",  # which task?
        "everything is running to plan, robots charged, no delays from suppliers",
        "until further notice the site stays closed on sundays",
        "please keep the welfare cabin tidy - 15 people on site today",
        "we won the bid, too bad about the rain",
        "I ate lunch at our site office",
        "R2-1 firmware update at 10:00, back at 10:20, no impact.",
        "Drilling: 20 holes, each takes 2 minutes.",
        "the windows take 5 minutes per pane",
        "call me on +44 7700 900123",
    ],
)
def test_nothing_changes(text: str) -> None:
    assert interpret(text, case_study()).change_list == []


def test_a_delivery_is_not_the_install_of_the_same_thing() -> None:
    """ "The HVAC ducts' delivery": HVAC is only in the install's name, but a delivery is a
    move; asked rather than read as the install."""
    result = interpret(
        "The HVAC ducts' delivery is expected 2 hours behind schedule.", case_study()
    )
    assert result.change_list == []
    assert "T5" in result.questions[0].candidates


def test_sound_alikes_need_a_number_beside_them() -> None:
    assert sound_alikes("one of our two cranes") == []
    assert sound_alikes("it is ours") == []
    text = "an our late, by our ten, to ours"
    assert [text[s:e] + ">" + new for s, e, new in sound_alikes(text)] == [
        "our>hour",
        "our>hour",
        "to>two",
        "ours>hours",
    ]


def test_clock_times_only_once_hour_zero_is_said() -> None:
    assert plan_hours("painting can't start before 2pm") == []
    text = "Plan hour 0 = 8am. painting can't start before 2pm, drilling not before 09:30"
    assert [new for _, _, new in plan_hours(text)] == ["hour 6", "hour 1.5"]


def test_bare_minutes_need_ten_or_more() -> None:
    assert implied_minutes("the truck is 2 late") == []
    assert [new for _, _, new in implied_minutes("the truck is 20 late")] == [" min"]


def test_spans_stay_in_the_original_text() -> None:
    text = "the wiring is going to be half an our late"
    result = interpret(text, case_study())
    (change,) = result.changes
    assert text[change.span[0] : change.span[1]] == change.text
    assert change.text.endswith("our late")
