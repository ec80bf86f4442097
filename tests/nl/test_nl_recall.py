"""Recall: each change kind in phrasings of our own, as foremen, planners, emails and voice
transcripts put them (none from a corpus), each with the exact changes it states.

Lengths ("now 3h", "instead of", "extend by", "needs an extra", "more like three hours"),
shifts ("pushed", "slipped", "bumped back", "slid", "brought forward", "starts late"),
orders ("has to wait for", "Y before X", "don't start X till Y is done", "X needs Y
finished"), clashes ("not at the same time", "can't overlap", "keep apart", "kept
separate", "one at a time"), deadlines ("no later than", "latest by"), earliest starts
("not before", "from hour 3", "hold X until hour 5") and robots down, up, more or fewer.
"""

from __future__ import annotations

from collections import Counter

import pytest
from nl_catalogues import case_study
from nl_changes import conflict, count, dep, dur, shift, undep

from sitetwin.bench.narratives.messages import paper_keys
from sitetwin.changes import Change, RobotDown, RobotUp, SetDeadline, SetEarliestStart
from sitetwin.nl import interpret


def dl(task: str, hours: float) -> SetDeadline:
    return SetDeadline(task=task, hours=hours)


def es(task: str, hours: float) -> SetEarliestStart:
    return SetEarliestStart(task=task, hours=hours)


CASES: list[tuple[str, list[Change]]] = [
    # durations
    ("wiring is now 3h", [dur("T12", 3)]),
    ("the drilling takes 2 hours instead of 30 minutes", [dur("T6", 2)]),
    ("extend the painting by an hour", [dur("T13", 2)]),
    ("the duct framing needs an extra hour", [dur("T10", 3)]),
    ("painting will need another 30 minutes", [dur("T13", 1.5)]),
    ("the inspection only needs 15 minutes today", [dur("T14", 0.25)]),
    ("wiring's gonna run about an hour over", [dur("T12", 3)]),
    ("add 45 min to the drilling", [dur("T6", 1.25)]),
    ("the HVAC duct install will be done in an hour and a half", [dur("T11", 1.5)]),
    ("cut the painting down to 45 minutes", [dur("T13", 0.75)]),
    ("the wiring job has grown to 4 hours", [dur("T12", 4)]),
    ("drilling's going to be twice as long", [dur("T6", 1)]),
    ("allow 3 hours for the duct framing", [dur("T10", 3)]),
    ("the painting is a 2 hour job now", [dur("T13", 2)]),
    # shifts
    ("painting pushed by an hour", [shift("T13", 1)]),
    ("the wiring slipped 2 hours", [shift("T12", 2)]),
    ("bump the inspection back an hour", [shift("T14", 1)]),
    ("the drilling has been moved back 30 minutes", [shift("T6", 0.5)]),
    ("bring the inspection forward by an hour", [shift("T14", -1)]),
    ("the painting is postponed by 2 hours", [shift("T13", 2)]),
    ("the wiring starts an hour late", [shift("T12", 1)]),
    ("duct framing will kick off 90 minutes later than planned", [shift("T10", 1.5)]),
    ("the inspection got pulled forward half an hour", [shift("T14", -0.5)]),
    ("delay the drilling 45 mins", [shift("T6", 0.75)]),
    ("the painting crew is running 2 hours behind", [shift("T13", 2)]),
    ("push the HVAC duct install out by an hour", [shift("T11", 1)]),
    # dependencies
    ("the painting has to wait for the inspection", [dep("T14", "T13")]),
    ("inspection before painting", [dep("T14", "T13")]),
    ("don't start the painting till the inspection is done", [dep("T14", "T13")]),
    ("the painting needs the inspection finished", [dep("T14", "T13")]),
    ("the inspection must come before the drilling", [dep("T14", "T6")]),
    ("only start the wiring once the inspection is complete", [dep("T14", "T12")]),
    ("the drilling can't begin until the inspection has been done", [dep("T14", "T6")]),
    ("do the inspection first, then the painting", [dep("T14", "T13")]),
    ("painting comes after the inspection now", [dep("T14", "T13")]),
    # conflicts
    ("painting and inspection not at the same time", [conflict("T13", "T14")]),
    ("the drilling and the inspection can't overlap", [conflict("T6", "T14")]),
    ("keep the painting and the inspection apart", [conflict("T13", "T14")]),
    ("drilling and wiring one at a time please", [conflict("T6", "T12")]),
    ("no painting while the inspection is going on", [conflict("T13", "T14")]),
    ("the inspection and the drilling must not run together", [conflict("T6", "T14")]),
    ("don't let the painting overlap with the inspection", [conflict("T13", "T14")]),
    # deadlines
    ("the inspection must be done by hour 4", [dl("T14", 4)]),
    ("painting finished no later than hour 6", [dl("T13", 6)]),
    ("wiring latest by hour 5", [dl("T12", 5)]),
    ("we need the drilling wrapped up by hour 2", [dl("T6", 2)]),
    ("the inspection has to be complete before hour 3", [dl("T14", 3)]),
    ("the painting deadline is hour 7", [dl("T13", 7)]),
    # earliest starts
    ("the inspection not before hour 3", [es("T14", 3)]),
    ("painting no earlier than hour 4", [es("T13", 4)]),
    ("the wiring can start from hour 3", [es("T12", 3)]),
    ("the inspection can't start until hour 2", [es("T14", 2)]),
    ("hold the painting until hour 5", [es("T13", 5)]),
    ("the drilling starts at hour 1 at the earliest", [es("T6", 1)]),
    # robots
    ("the sprayer is out of action", [RobotDown(robot="R6-1")]),
    ("the inspection robot has died", [RobotDown(robot="R7-1")]),
    ("sprayer's back up and running", [RobotUp(robot="R6-1")]),
    ("the camera robot is working again", [RobotUp(robot="R7-1")]),
    ("we lost one of the cargo robots", [count("R1", -1)]),
    ("we got another cargo robot", [count("R1", 1)]),
    ("two more cargo robots arrive today", [count("R1", 2)]),
    ("the suction arm is broken", [RobotDown(robot="R3-1")]),
    ("one cargo bot fewer today", [count("R1", -1)]),
    ("the sprayer is fixed", [RobotUp(robot="R6-1")]),
    ("so yeah the wiring's gonna be more like three hours", [dur("T12", 3)]),
    ("Hi all, quick one: painting now 90 mins.", [dur("T13", 1.5)]),
    ("drilling went from 30 min to an hour", [dur("T6", 1)]),
    ("the duct framing will overrun by 30 minutes", [dur("T10", 2.5)]),
    ("inspection: 45 min (was 30)", [dur("T14", 0.75)]),
    ("the wiring will take an extra hour on top", [dur("T12", 3)]),
    ("painting is looking like 2 hours rather than 1", [dur("T13", 2)]),
    ("the inspection got moved to hour 4", [es("T14", 4)]),
    ("wiring is running an hour late this morning", [shift("T12", 1)]),
    ("we're an hour behind on the painting", [shift("T13", 1)]),
    ("the drilling will now start 2 hours later", [shift("T6", 2)]),
    ("painting to start half an hour early", [shift("T13", -0.5)]),
    ("the inspection slid by an hour", [shift("T14", 1)]),
    ("the painting is on hold until hour 4", [es("T13", 4)]),
    ("the wiring can't go ahead before the inspection", [dep("T14", "T12")]),
    ("painting only after the inspection", [dep("T14", "T13")]),
    ("make sure the inspection happens before the painting", [dep("T14", "T13")]),
    ("the painting has to follow the inspection", [dep("T14", "T13")]),
    ("the conduit install is no longer waiting on the drilling", [undep("T6", "T7")]),
    ("the painting and the inspection need to be kept separate", [conflict("T13", "T14")]),
    ("never run painting and inspection together", [conflict("T13", "T14")]),
    ("painting and the inspection can now overlap", []),  # never forbidden: nothing to lift
    ("the inspection has a hard deadline of hour 5", [dl("T14", 5)]),
    ("painting needs to be finished before hour 6", [dl("T13", 6)]),
    ("the client wants the inspection wrapped by hour 3", [dl("T14", 3)]),
    ("the inspection can't happen before hour 2", [es("T14", 2)]),
    ("earliest we can start the painting is hour 3", [es("T13", 3)]),
    ("the sprayer's broken down", [RobotDown(robot="R6-1")]),
    ("sprayer is kaput", [RobotDown(robot="R6-1")]),
    ("the camera bot is offline", [RobotDown(robot="R7-1")]),
    ("the inspection robot is up again", [RobotUp(robot="R7-1")]),
    ("one of the two cargo robots has gone for service", [count("R1", -1)]),
    ("we've hired an extra sprayer", [count("R6", 1)]),
    ("we're down a cargo robot today", [count("R1", -1)]),
]

SPOKEN: list[tuple[str, list[Change]]] = [
    ("uh so the painting, it's gonna take like two and a half hours", [dur("T13", 2.5)]),
    ("wiring 1h15 now", [dur("T12", 1.25)]),
    ("the drilling's taking longer, call it an hour", [dur("T6", 1)]),
    ("inspection is going to be quicker, 20 mins", [dur("T14", 1 / 3)]),
    ("the duct install is gonna need three hours not two", [dur("T11", 3)]),
    ("we're now at 3 cargo robots", [count("R1", 1)]),
    ("we only have one cargo robot today", [count("R1", -1)]),
    ("the second cargo robot is off for maintenance", [count("R1", -1)]),
    ("sprayer back online", [RobotUp(robot="R6-1")]),
    ("the painting will be starting 40 minutes behind schedule", [shift("T13", 2 / 3)]),
    ("can't do the inspection till hour 3 at the earliest", [es("T14", 3)]),
    ("the inspection must be wrapped up no later than hour 5", [dl("T14", 5)]),
    ("drilling first, then the wiring", [dep("T6", "T12")]),
    ("the painting can't run alongside the inspection", [conflict("T13", "T14")]),
    ("the inspection needs to happen before the drilling starts", [dep("T14", "T6")]),
    ("the wiring's been put back by an hour", [shift("T12", 1)]),
    ("the painting is late by 20 minutes", [shift("T13", 1 / 3)]),
    ("the inspection's been brought forward an hour", [shift("T14", -1)]),
    ("please set the painting deadline to hour 8", [dl("T13", 8)]),
    ("the drilling is expected to run 15 minutes over", [dur("T6", 0.75)]),
    ("sprayer's out till further notice", [RobotDown(robot="R6-1")]),
    ("the camera robot is in the shop", [RobotDown(robot="R7-1")]),
    ("the HVAC duct install can only begin after hour 4", [es("T11", 4)]),
    ("painting takes 2 hrs, inspection 45 mins", [dur("T13", 2), dur("T14", 0.75)]),
    ("the painting starts an hour later and takes 2 hours", [shift("T13", 1), dur("T13", 2)]),
    (
        "both the painting and the inspection are delayed by an hour",
        [shift("T13", 1), shift("T14", 1)],
    ),
    ("the wiring is no longer needed before the painting", [undep("T12", "T13")]),
    ("the painting doesn't depend on the wiring any more", [undep("T12", "T13")]),
    ("the electrician's van broke down so the wiring starts 2h late", [shift("T12", 2)]),
]
"""Voice and chat: fillers, "1h15", "call it an hour", totals ("we're now at 3"), two
changes in one line, an order or a robot said in passing."""

FORMAL: list[tuple[str, list[Change]]] = [
    (
        "Please be advised that the wall painting has been rescheduled to commence one hour later.",
        [shift("T13", 1)],
    ),
    ("Kindly note that the revised duration for the wiring is three hours.", [dur("T12", 3)]),
    ("The site inspection is now estimated at forty-five minutes.", [dur("T14", 0.75)]),
    ("The duct framing will require an additional hour.", [dur("T10", 3)]),
    ("We regret to inform you that the sprayer robot is inoperative.", [RobotDown(robot="R6-1")]),
    ("The inspection must precede the painting.", [dep("T14", "T13")]),
    ("Painting may only commence subsequent to the inspection.", [dep("T14", "T13")]),
    ("The painting and the inspection must not coincide.", [conflict("T13", "T14")]),
    ("The inspection shall be completed prior to hour 4.", [dl("T14", 4)]),
    ("The painting shall not commence prior to hour 3.", [es("T13", 3)]),
    ("Wiring has been deferred by ninety minutes.", [shift("T12", 1.5)]),
    ("The inspection has been expedited by one hour.", [shift("T14", -1)]),
    ("The drilling duration has been extended to one hour.", [dur("T6", 1)]),
    ("An additional cargo robot has been allocated to the site.", [count("R1", 1)]),
    ("One cargo robot has been withdrawn from the site.", [count("R1", -1)]),
    ("The inspection robot has been restored to service.", [RobotUp(robot="R7-1")]),
    ("Painting is not to overlap with the inspection.", [conflict("T13", "T14")]),
    ("The wiring is to be finished by hour 5 at the latest.", [dl("T12", 5)]),
    ("Drilling is scheduled to begin no earlier than hour 1.", [es("T6", 1)]),
    ("The painting will be carried out after the inspection.", [dep("T14", "T13")]),
    ("We anticipate the painting slipping by roughly an hour.", [shift("T13", 1)]),
    ("The wiring has overrun and will now take 2.5 hours in total.", [dur("T12", 2.5)]),
]
"""Formal notices: "rescheduled to commence", "revised duration", "precede", "subsequent
to", "must not coincide", "expedited", "withdrawn", "restored to service"."""

THREADS: list[tuple[str, list[Change]]] = [
    ("paintng delayd 1hr", [shift("T13", 1)]),
    ("wirng wil take 3hrs", [dur("T12", 3)]),
    ("insp not b4 hr 3", [es("T14", 3)]),
    ("sprayr is broken", [RobotDown(robot="R6-1")]),
    ("drilling +1hr longer", [dur("T6", 1.5)]),
    ("Mike: can we push painting 1h?\nSarah: no, keep it as is", []),
    ("Mike: wiring is 3h now\nSarah: ok noted", [dur("T12", 3)]),
    ("Tom: the sprayer's down\nTom: nvm it's back", []),
    ("Ana: inspection delayed 30 min\nAna: sorry, wrong project", []),
    ("Ben: drilling takes 1h\nBen: actually 45 min", [dur("T6", 0.75)]),
    ("the wiring is 3 hrs, painting unchanged", [dur("T12", 3)]),
    ("painting stays at 1 hour, wiring goes up to 3 hours", [dur("T12", 3)]),
    ("everything as per plan except the drilling, which is now 1 hour", [dur("T6", 1)]),
    ("re the inspection: no change", []),
    ("painting - on hold till hour 6", [es("T13", 6)]),
    ("Inspection ✅ 30 min as planned", []),
    ("scratch the delay on painting", []),
    ("wiring delay cancelled", []),
]
"""Chat threads and shorthand: typos, "+1hr longer", "actually 45 min" on its own line,
a question turned down, "nvm", "wrong project", "goes up to 3 hours", "as planned"."""
CONTRASTS: list[tuple[str, list[Change]]] = [
    ("drilling: originally 30 min, now 1 hour", [dur("T6", 1)]),
    ("painting was planned for 1 hour, will be 2 hours", [dur("T13", 2)]),
    ("the painting was planned for 1 hour, now 2 hours", [dur("T13", 2)]),
    ("the inspection was scheduled for 30 minutes, now 45 minutes", [dur("T14", 0.75)]),
    ("the wiring was expected to take 2 hours but now needs 3 hours", [dur("T12", 3)]),
    ("originally the drilling was supposed to take 1 hour", []),
    ("the duct framing was meant to take 2 hours", []),
]
"""A plan that was, then the present set against it ("now", "but", "will be"): the new
amount is the change; the old plan alone is none."""
LIFTED_AND_FLEET: list[tuple[str, list[Change]]] = [
    ("both cargo robots are down", [count("R1", -2)]),
    ("the sprayer isn't down any more", [RobotUp(robot="R6-1")]),
    ("the painting no longer has to wait for the wiring", [undep("T12", "T13")]),
    ("wiring and painting can be done in any order now", [undep("T12", "T13")]),
    ("the window install doesn't need the frame move any more", []),
    ("the conduit install can go ahead without the drilling", [undep("T6", "T7")]),
    ("scrap the requirement that the wiring waits for the conduit install", [undep("T7", "T12")]),
    ("the inspection robot is dead, battery gone", [RobotDown(robot="R7-1")]),
    ("R6-1 out, nozzle blocked", [RobotDown(robot="R6-1")]),
    ("the second heavy precise arm is being serviced", [count("R2", -1)]),
    ("lost the sprayer for the day", [RobotDown(robot="R6-1")]),
    ("the sprayer will be out for the rest of the day", [RobotDown(robot="R6-1")]),
    ("we're short one cargo robot", [count("R1", -1)]),
    ("the hired sprayer turned up this morning", [count("R6", 1)]),
]
"""Orders lifted ("no longer has to wait", "in any order", "scrap the requirement that"),
robots up again ("isn't down any more"), down, short, or hired."""
DELIVERIES: list[tuple[str, list[Change]]] = [
    ("the duct delivery is running an hour late", [shift("T5", 1)]),
    ("conduit won't arrive till hour 2", [es("T1", 2)]),
    ("the window frames are stuck in traffic, 45 min late", [shift("T2", 0.75)]),
    ("the windows got here early, half an hour ahead", [shift("T3", -0.5)]),
    ("the conduit is here on time", []),
    ("the frames should arrive an hour late, the driver confirmed", [shift("T2", 1)]),
]
"""Deliveries late, early or held: the move of what is delivered."""
NOT_YET: list[tuple[str, list[Change]]] = [
    ("inspection within the first 2 hours", [dl("T14", 2)]),
    ("the painting has to be finished within 4 hours", [dl("T13", 4)]),
    ("Joe: should we delay the wiring?\nKim: yes, by an hour", [shift("T12", 1)]),
]
"""Known misses: an answer that gives the amount ("yes, by an hour") to a question asking
for the change without one; "within N hours" as a deadline (read as a length or asked)."""


@pytest.mark.parametrize(("text", "expected"), CASES)
def test_recall(text: str, expected: list[Change]) -> None:
    project = case_study()
    result = interpret(text, project)
    got = Counter(paper_keys(result.change_list, project))
    assert got == Counter(paper_keys(expected, project)), (result.change_list, result.questions)


@pytest.mark.parametrize(("text", "expected"), SPOKEN)
def test_spoken_and_chat(text: str, expected: list[Change]) -> None:
    test_recall(text, expected)


@pytest.mark.parametrize(("text", "expected"), FORMAL)
def test_formal_notices(text: str, expected: list[Change]) -> None:
    test_recall(text, expected)


@pytest.mark.parametrize(("text", "expected"), THREADS)
def test_threads_and_shorthand(text: str, expected: list[Change]) -> None:
    test_recall(text, expected)


@pytest.mark.xfail(strict=True, reason="not read right yet")
@pytest.mark.parametrize(("text", "expected"), NOT_YET)
def test_not_yet(text: str, expected: list[Change]) -> None:
    test_recall(text, expected)


@pytest.mark.parametrize(("text", "expected"), CONTRASTS)
def test_old_plan_against_new(text: str, expected: list[Change]) -> None:
    test_recall(text, expected)


@pytest.mark.parametrize(("text", "expected"), LIFTED_AND_FLEET)
def test_lifted_orders_and_fleet(text: str, expected: list[Change]) -> None:
    test_recall(text, expected)


@pytest.mark.parametrize(("text", "expected"), DELIVERIES)
def test_deliveries(text: str, expected: list[Change]) -> None:
    test_recall(text, expected)
