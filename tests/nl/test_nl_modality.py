"""Modality: a change stated only as possible, proposed, asked, past or taken back is none.

Sentences of our own (none from a corpus), each with the exact changes it states: negations
next to the change, conditionals and possibility ("if", "in case", "might", "could take",
"worst case"), questions, proposals ("I suggest", "how about", "we could", "to be
discussed"), plans that were ("was supposed to", "originally"), and retractions ("never
mind", "ignore that last bit", "disregard my previous message", "wrong site"). Controls
check that a polite request, a concessive "even if", a correction with a new amount and a
change said after a retraction still count.
"""

from __future__ import annotations

from collections import Counter

import pytest
from nl_catalogues import case_study
from nl_changes import conflict, count, dep, dur, shift

from sitetwin.bench.narratives.messages import paper_keys
from sitetwin.changes import Change, RobotDown, RobotUp, SetDeadline, SetEarliestStart
from sitetwin.nl import interpret

NONE: list[Change] = []


def dl(task: str, hours: float) -> SetDeadline:
    return SetDeadline(task=task, hours=hours)


def es(task: str, hours: float) -> SetEarliestStart:
    return SetEarliestStart(task=task, hours=hours)


CASES: list[tuple[str, list[Change]]] = [
    # negation
    ("the painting is not delayed, it starts on time", NONE),
    ("wiring won't take any longer than planned", NONE),
    ("no delay on the window frames today", NONE),
    ("the sprayer isn't down, it was just charging", NONE),
    ("drilling never needed 2 hours, the 30 minutes stand", NONE),
    ("the inspection doesn't have to wait for the painting", NONE),
    ("nothing is pushed today, the wiring stays where it is", NONE),
    # conditionals / hypotheticals
    ("if the frames are late we'll have to push glazing by an hour", NONE),
    ("in case the sprayer breaks down, painting would slip 2 hours", NONE),
    ("should the delivery be late, the duct install might take 3 hours", NONE),
    ("the wiring might take 3 hours, not sure yet", NONE),
    ("we may need to delay the painting by an hour, I'll confirm later", NONE),
    ("painting would be 2 hours longer if it rains", NONE),
    ("assuming the crane is free, the window install could start 1 hour earlier", NONE),
    ("the camera robot could be down tomorrow, we will see", NONE),
    ("worst case the drilling takes 2 hours", NONE),
    # questions
    ("can the wiring be done in 1.5 hours?", NONE),
    ("is the painting delayed by an hour?", NONE),
    ("will the inspection be pushed to hour 6?", NONE),
    ("does the duct install have to wait for the framing?", NONE),
    # proposals not decided
    ("can we push the painting by an hour?", NONE),
    ("what if we moved the inspection 2 hours later?", NONE),
    ("I suggest delaying the wiring by an hour, thoughts?", NONE),
    ("how about letting the drilling take 1 hour", NONE),
    ("proposal: shift the window install 30 min later - to be discussed", NONE),
    ("maybe we should give the painting an extra hour, let's decide tomorrow", NONE),
    # reported past plans / quotes
    ("yesterday's plan had the wiring at 3 hours but that's no longer the case", NONE),
    ("last week the painting was delayed by 2 hours, today it's fine", NONE),
    ("originally the drilling was supposed to take 1 hour", NONE),
    # retractions
    ("the wiring takes 3 hours. scrap that, it's 2h as planned", NONE),
    ("painting delayed by an hour. never mind, it's on time after all", NONE),
    ("ignore what I said about the drilling, it's 30 min as planned", NONE),
    ("forget my last message about the inspection delay", NONE),
    ("the painting is back to the original plan", NONE),
    ("wiring pushed 2 hours - sorry, wrong site, disregard", NONE),
    ("cancel the delay on the window frames, they arrived", NONE),
    # permissions for overlaps never forbidden / neutral statements
    ("the drilling and the wiring can happen at the same time, no problem", NONE),
    ("it's fine if painting and inspection overlap", NONE),
    ("everything's on schedule, no changes", NONE),
    ("just confirming the wiring still takes 2 hours", NONE),
    ("as planned, the painting starts after the wiring", NONE),
    # positive controls: still changes
    ("the wiring is delayed by 2 hours, not 1", [shift("T12", 2)]),
    ("the painting will take 2 hours, I'm sure", [dur("T13", 2)]),
    ("if I'm honest, the drilling takes 1 hour now", [dur("T6", 1)]),
    ("painting delayed by an hour. scrap that, 2 hours", [shift("T13", 2)]),
    ("we can't start the painting until the inspection is done", [dep("T14", "T13")]),
    ("the drilling could take 2 hours, hard to say", NONE),
    ("could you push the painting back by an hour please", [shift("T13", 1)]),
    (
        "the painting takes 2 hours. the wiring is delayed an hour. ignore that last bit",
        [dur("T13", 2)],
    ),
    (
        "the wiring is delayed by an hour.\n"
        "disregard my previous message, the wiring takes 3 hours",
        [dur("T12", 3)],
    ),
    (
        "wiring delayed 1 hour, painting takes 2 hours. forget everything above, sent by mistake",
        NONE,
    ),
    ("the duct install was planned to take 2 hours, and it still does", NONE),
    ("even if it rains, the painting takes 2 hours now", [dur("T13", 2)]),
    ("we could run the drilling and the wiring at the same time", NONE),
]


@pytest.mark.parametrize(("text", "expected"), CASES)
def test_modality(text: str, expected: list[Change]) -> None:
    project = case_study()
    result = interpret(text, project)
    got = Counter(paper_keys(result.change_list, project))
    assert got == Counter(paper_keys(expected, project)), (result.change_list, result.questions)


MIXED: list[tuple[str, list[Change]]] = [
    (
        "Morning. Painting won't be delayed after all, but the wiring will take 3 hours.",
        [dur("T12", 3)],
    ),
    (
        "If the sprayer holds up we're fine. It's the camera robot that's down.",
        [RobotDown(robot="R7-1")],
    ),
    ("Quick update - no changes to painting. Drilling now needs 45 minutes.", [dur("T6", 0.75)]),
    ("We talked about delaying the wiring but decided against it.", NONE),
    ("Would it help to push the inspection? Probably not, leave it.", NONE),
    ("the wiring was going to be delayed, but the electrician turned up on time", NONE),
    ("I thought the drilling would take an hour but it's fine at 30 min", NONE),
    ("Don't worry about the painting, it's still 1 hour.", NONE),
    ("The painting might slip, the wiring definitely takes 3 hours.", [dur("T12", 3)]),
    ("no need to wait for the inspection before painting", NONE),
    ("The sprayer is not broken, just low on paint.", NONE),
    ("Plan B if it rains: paint later. For now, the inspection moves to hour 3.", [es("T14", 3)]),
    ("I'd like to suggest we bring the inspection forward. Thoughts?", NONE),
    ("Decision from the meeting: the painting is pushed by 2 hours.", [shift("T13", 2)]),
    ("Confirmed: duct framing takes 3 hours.", [dur("T10", 3)]),
    ("We were told the wiring might need 3 hours; it's now confirmed at 3 hours.", [dur("T12", 3)]),
    ("The drilling will be 2 hours, not 1 as I said earlier.", [dur("T6", 2)]),
    ("Any chance the painting could start an hour earlier?", NONE),
    ("Painting delayed 1h. Actually make that 90 min.", [shift("T13", 1.5)]),
    ("Electrician called: wiring done in 90 min instead of 2 hours.", [dur("T12", 1.5)]),
    ("The sprayer went down at 9 but it's back up now.", NONE),
    ("the camera robot is down, not the sprayer", [RobotDown(robot="R7-1")]),
    ("Nobody said the inspection had to wait for the painting.", NONE),
    ("Worst case we lose a cargo robot tomorrow.", NONE),
    ("The inspection has to be done by hour 4, the client was clear.", [dl("T14", 4)]),
    (
        "Hi team, painting will start 30 minutes late because the paint arrived late.",
        [shift("T13", 0.5)],
    ),
    ("Dave says the framing needs another hour. Not sure if he's right, will check.", NONE),
    ("The painting crew can't begin before hour 2.", [es("T13", 2)]),
]
"""Whole messages mixing a change with what is only denied, supposed or left open."""
NOT_YET: list[tuple[str, list[Change]]] = [
    ("The inspection isn't moving. The drilling is, by an hour.", [shift("T6", 1)]),
    (
        "Someone asked whether the painting could overlap the inspection. "
        "Answer: no, keep them apart.",
        [conflict("T13", "T14")],
    ),
]
"""Known misses: a verb left out after its subject ("The drilling is, by an hour") and a
pronoun for two tasks named in a skipped sentence ("keep them apart")."""

QUIET: list[tuple[str, list[Change]]] = [
    ("it's fine for the drilling and the wiring to run together", NONE),
    ("the painting took an hour, as planned", NONE),
    ("wiring on track, 2 hours as scheduled", NONE),
    ("next week the painting will take 3 hours on the other block", NONE),
    ("on the other block the drilling took 2 hours", NONE),
    ("thanks everyone, good progress today", NONE),
    ("the inspection went ahead at the planned time", NONE),
    ("no robots down today, all seven running", NONE),
    ("is the sprayer down?", NONE),
    ("did anyone say the wiring was delayed?", NONE),
    ("the painting can go ahead in parallel with the inspection, as always", NONE),
    ("the drilling wasn't delayed in the end", NONE),
    ("no need to push the painting, we caught up", NONE),
    ("let me know if the wiring needs more time", NONE),
    ("the electrician wondered whether the wiring could be done in 90 minutes", NONE),
    ("if it's no trouble, please push the inspection back an hour", [shift("T14", 1)]),
    ("we don't expect any delay on the painting", NONE),
    ("we had planned to delay the wiring, but that's off now", NONE),
    ("the painting delay I mentioned yesterday is resolved", NONE),
    ("we were going to add a cargo robot but the rental fell through", NONE),
    ("the sprayer was down earlier but it's fixed now", NONE),
    ("I asked if the drilling could start an hour early, still waiting to hear", NONE),
    ("hopefully the wiring won't take longer than 2 hours", NONE),
    ("the inspection will probably not need to be moved", NONE),
    ("forecast says rain, so painting may be delayed", NONE),
]
"""Messages that change nothing: as planned, elsewhere or another week, asked, hoped,
planned once and dropped, permitted when never forbidden (and one polite request that does)."""

CAUSES: list[tuple[str, list[Change]]] = [
    ("since the paint arrived late, the painting starts an hour later", [shift("T13", 1)]),
    ("because of the rain the inspection is delayed by 30 minutes", [shift("T14", 0.5)]),
    ("as the drill bits are blunt, drilling will take an hour", [dur("T6", 1)]),
    ("R2-1 is down", [RobotDown(robot="R2-1")]),
    ("R3-1 is back in action", [RobotUp(robot="R3-1")]),
    ("add two heavy precise manipulators to the fleet", [count("R2", 2)]),
    ("we're getting one more inspection robot", [count("R7", 1)]),
    ("given the delay, wiring now takes 3 hours", [dur("T12", 3)]),
    ("now that the drilling is done early, nothing else changes", NONE),
    ("when the sprayer is fixed, painting can go ahead", NONE),
    ("once the inspection is done the painting may begin", [dep("T14", "T13")]),
    ("the wiring will be late by an hour unless the electrician finds the cable", NONE),
    ("should the sprayer fail, the painting would be delayed", NONE),
    ("in the event of rain, postpone the painting by 2 hours", NONE),
    (
        "the drilling was quick today, 20 minutes instead of 30, no changes needed for the plan",
        NONE,
    ),
]
"""A cause ("since", "because", "as", "given") states the change; a condition ("when",
"unless", "should X fail", "in the event of") does not, nor a report that ends "no changes
needed". Robots by id, counts added, orders after "once"."""

ROUTINE: list[tuple[str, list[Change]]] = [
    ("the sprayer is down at the east wall, ready to start", NONE),
    ("the cargo robot is down on level 1 waiting for the frames", NONE),
    ("the sprayer was serviced yesterday, all fine", NONE),
    ("R1-2 will charge at lunch as usual", NONE),
    ("the camera robot is taking photos of the wiring", NONE),
    ("sprayer running a bit low on paint but fine", NONE),
    ("the inspection robot had a glitch but rebooted itself, no downtime", NONE),
    ("is the second cargo robot still coming tomorrow?", NONE),
    ("the painting crew starts at hour 3 as usual", NONE),
    ("the drilling took 30 minutes, exactly as planned", NONE),
    ("wiring ongoing, should finish on time", NONE),
    ("two hours into the wiring and all good", NONE),
    ("the delivery driver was 10 minutes late but it didn't affect anything", NONE),
]
"""Robots and work going on as usual: "down at the east wall" (a place), "charges at lunch
as usual", serviced, rebooted with no downtime, on time."""


@pytest.mark.parametrize(("text", "expected"), MIXED)
def test_mixed_messages(text: str, expected: list[Change]) -> None:
    test_modality(text, expected)


@pytest.mark.xfail(strict=True, reason="not read right yet")
@pytest.mark.parametrize(("text", "expected"), NOT_YET)
def test_not_yet(text: str, expected: list[Change]) -> None:
    test_modality(text, expected)


@pytest.mark.parametrize(("text", "expected"), QUIET)
def test_quiet_messages(text: str, expected: list[Change]) -> None:
    test_modality(text, expected)


@pytest.mark.parametrize(("text", "expected"), CAUSES)
def test_causes_and_conditions(text: str, expected: list[Change]) -> None:
    test_modality(text, expected)


@pytest.mark.parametrize(("text", "expected"), ROUTINE)
def test_routine_is_no_change(text: str, expected: list[Change]) -> None:
    test_modality(text, expected)
