"""Classes of message the j corpus showed the rules missing, in phrasings of our own.

A scheduler writes plan hours as "h7" ("ES h2" is an earliest start, "earliest h3" and
"earliest start on X: h1.5" too, "must finish by h8" a deadline); "should not commence
before hour 1" is an earliest start. A "noise window" or "delivery window" is a slot of
time, not the window task. Logic notation: "Logic: A → B" and "A FS B" add a finish-to-start
link; "remove logic A → B", "drop A → B", "remove the FS between A and B", "remove the
dependency of A on B" lift it, and "A need not await B" lifts it too. A heading's reason
after a colon ("Remove logic A → B: frames were staged yesterday") is no past report.
An integrator's ops log: a robot e-stopped, locked out, bricked, unusable, parked after a
fault, pulled for cleaning, off or going in for a part swap, returned to the vendor is down;
one that landed or was commissioned is new; a "unit" is a robot after what it does ("the
vacuum-head unit"); a fault reset on the spot ("rebooted, back 10:09") changes nothing, and
a list's "no downtime" is only its own line's. A minus sign ("start minus-sign 1h") is a minus; a
"conduit run" is conduit put in; a deadline "no longer required" is lifted even where the
plan never had it (an earlier change set it). "1h 15m" is an hour and a quarter.
A formal letter's "Accordingly, X should be postponed by 1 h" follows from the delay before
and says it once; "X likewise" repeats the change before for X. A BIM clash report and its
agreed resolution are one conflict; a clash that "clears" with "No constraint needed" is
none. A clause naming only a verb of work ("installation will take an hour") does it to the
thing the clause before named ("the glazing units for set 2 are heavier; ..."). A fleet
total said after robots came or went in the same message is where the fleet ends, with them
in it; after an order and its colon, a shared hoist is the order's reason, not a conflict.
"That's superseded" / "that is now obsolete" takes back what was said before it.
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
    RobotUp,
    SetDeadline,
    SetDuration,
    SetEarliestStart,
    ShiftStart,
)

PLAN_HOURS: list[tuple[str, list[Change]]] = [
    ("• T12 wiring: ES h3", [SetEarliestStart(task="T12", hours=3)]),
    (
        "Painting T13 - earliest h4.5, paint delivery then",
        [SetEarliestStart(task="T13", hours=4.5)],
    ),
    ("T9 window install must be done by h6", [SetDeadline(task="T9", hours=6)]),
    (
        "Kindly note the wall painting should not commence before hour 2.",
        [SetEarliestStart(task="T13", hours=2)],
    ),
    (
        "Inspection T14: earliest start h1, and must be finished by h4 (access window).",
        [SetEarliestStart(task="T14", hours=1), SetDeadline(task="T14", hours=4)],
    ),
]


@pytest.mark.parametrize(("text", "expected"), PLAN_HOURS)
def test_plan_hours_written_h(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


LOGIC: list[tuple[str, list[Change]]] = [
    ("Logic: Install Wiring → Move Window.", [AddDependency(task="T12", successor="T3")]),
    ("New tie: Drill Wall FS Move Window Frame", [AddDependency(task="T6", successor="T2")]),
    (
        "Remove logic T12 → T13: paint goes on a separate lining, fixed last week.",
        [RemoveDependency(task="T12", successor="T13")],
    ),
    (
        "Drop T3 → T9, glass is lifted in from outside.",
        [RemoveDependency(task="T3", successor="T9")],
    ),
    (
        "Please remove the FS between conduit install and wiring.",
        [RemoveDependency(task="T7", successor="T12")],
    ),
    (
        "Remove the dependency of the window install on moving the window.",
        [RemoveDependency(task="T3", successor="T9")],
    ),
    (
        "The window frame install need not await the frame move any longer.",
        [RemoveDependency(task="T2", successor="T8")],
    ),
]


@pytest.mark.parametrize(("text", "expected"), LOGIC)
def test_scheduler_logic_notation(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


OPS: list[tuple[str, list[Change]]] = [
    (
        "R7-1 e-stopped at the stair core, locked out until the safety check",
        [RobotDown(robot="R7-1")],
    ),
    (
        "the suction unit is bricked after the update, unusable today",
        [RobotCount(robot_type="R3", delta=-1)],
    ),
    ("R6-1: controller flagged a pump fault, so it's parked", [RobotDown(robot="R6-1")]),
    ("pulled the sprayer for nozzle cleaning + recal", [RobotCount(robot_type="R6", delta=-1)]),
    ("R1-1 going in for a wheel change this afternoon", [RobotDown(robot="R1-1")]),
    (
        "sending the inspection bot back to the vendor, lease is up",
        [RobotCount(robot_type="R7", delta=-1)],
    ),
    (
        "one extra sprayer landed this morning, mapped and ready",
        [RobotCount(robot_type="R6", delta=1)],
    ),
    (
        "Fleet 10:00\n- R3-1 back from the shop\n- R1-2 down, drive fault\n"
        "- R7-1 recal done, no downtime",
        [RobotUp(robot="R3-1"), RobotDown(robot="R1-2")],
    ),
    ("R1-2 lost its map at 09:02, rebooted, back 09:06 and running", []),
]


@pytest.mark.parametrize(("text", "expected"), OPS)
def test_an_ops_log(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


WORDING: list[tuple[str, list[Change]]] = [
    (
        "• T9 window install: start \u22120.5h (glass on site early)",
        [ShiftStart(task="T9", hours=-0.5)],
    ),
    ("The conduit runs on level 2 will take 1.5 hours.", [SetDuration(task="T7", hours=1.5)]),
    ("Conduit run start slips 20 min.", [ShiftStart(task="T7", hours=1 / 3)]),
    ("The client no longer requires the painting deadline.", [SetDeadline(task="T13", hours=None)]),
]


@pytest.mark.parametrize(("text", "expected"), WORDING)
def test_site_wording(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


LETTERS: list[tuple[str, list[Change]]] = [
    (
        "The frames for the first set arrive 30 min late. Accordingly, the frame move should be "
        "postponed by 30 minutes.",
        [ShiftStart(task="T2", hours=0.5)],
    ),
    (
        "Please bring the wiring forward by 1 hour. The wall painting likewise.",
        [ShiftStart(task="T12", hours=-1), ShiftStart(task="T13", hours=-1)],
    ),
    (
        "Clash run 3: hard clash between the drilling and the conduit install. Resolution: drill "
        "wall and conduit install are not to run at the same time.",
        [AddConflict(tasks=("T6", "T7"))],
    ),
    (
        "A clash between the painting and the inspection was raised, but the new route avoids "
        "it. No constraint needed.",
        [],
    ),
    ("Drill wall now takes 1h 15m.", [SetDuration(task="T6", hours=1.25)]),
    (
        "The duct sections for zone A are heavier; installation will take 2.5 hours.",
        [SetDuration(task="T11", hours=2.5)],
    ),
]


@pytest.mark.parametrize(("text", "expected"), LETTERS)
def test_letters_and_reports(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


FLEET: list[tuple[str, list[Change]]] = [
    (
        "Second inspection bot delivered and mapped. We now have two inspection robots.",
        [RobotCount(robot_type="R7", delta=1)],
    ),
    ("R6-1 is down, pump failure. We now have no sprayer.", [RobotDown(robot="R6-1")]),
    (
        "Also T14 to follow T6: ducts and glass share the one hoist and glass goes up first.",
        [AddDependency(task="T6", successor="T14")],
    ),
]


@pytest.mark.parametrize(("text", "expected"), FLEET)
def test_totals_and_reasons(text: str, expected: list[Change]) -> None:
    assert_reads(text, expected)


SUPERSEDED: list[str] = [
    "Wiring +30 min. That is now obsolete, wiring runs to plan.",
    "Drill wall takes 2h. That's superseded, the old bit is back in stock.",
]


@pytest.mark.parametrize("text", SUPERSEDED)
def test_a_note_superseded(text: str) -> None:
    assert_reads(text, [])
