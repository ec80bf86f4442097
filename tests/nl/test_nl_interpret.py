"""``interpret`` on many phrasings of every change kind, for two unrelated catalogues.

Each case names the project it is read against; every extracted change list must apply to
that project as a whole.
"""

from __future__ import annotations

import re
from collections.abc import Callable

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from nl_catalogues import big_fleet, case_study, masonry, with_deadline, with_history
from nl_changes import conflict, count, dep, dur, shift, undep

from sitetwin.changes import (
    Change,
    RemoveConflict,
    RobotDown,
    RobotUp,
    SetDeadline,
    SetEarliestStart,
    apply,
)
from sitetwin.domain import Project
from sitetwin.nl import Interpretation, interpret

PROJECTS: dict[str, Callable[[], Project]] = {
    "case": case_study,
    "big": big_fleet,
    "history": with_history,
    "deadline": with_deadline,
    "masonry": masonry,
}


def read(text: str, project: str) -> tuple[Interpretation, Project]:
    p = PROJECTS[project]()
    result = interpret(text, p)
    apply(p, result.change_list)
    for e in result.changes:
        assert result.text[e.span[0] : e.span[1]] == e.text
        assert 0.0 <= e.confidence <= 1.0
    return result, p


def rounded(changes: list[Change]) -> list[dict[str, object]]:
    out = []
    for c in changes:
        d = c.model_dump()
        out.append({k: round(v, 4) if isinstance(v, float) else v for k, v in d.items()})
    return out


CASES: list[tuple[str, str, list[Change]]] = [
    # --- durations
    ("instal wirring takes 3 hours", "case", [dur("T12", 3)]),
    ("Drilling the wall will take an hour and a half", "case", [dur("T6", 1.5)]),
    ("The window frame installation now takes forty-five minutes", "case", [dur("T8", 0.75)]),
    ("moving the duct will take half an hour", "case", [dur("T5", 0.5)]),
    ("HVAC duct installation takes 90 min", "case", [dur("T11", 1.5)]),
    ("Wall painting takes 1.5 hours instead of 1 hour", "case", [dur("T13", 1.5)]),
    ("the site inspection needs 150 minutes", "case", [dur("T14", 2.5)]),
    ("Installing the wiring takes twice as long", "case", [dur("T12", 4)]),
    ("Duct structural framing will take half the time", "case", [dur("T10", 1)]),
    ("the conduit installation will take three times as long", "case", [dur("T7", 3)]),
    ("window installation takes 30 minutes longer", "case", [dur("T9", 1)]),
    ("painting will need an extra hour", "case", [dur("T13", 2)]),
    ("the duration of the wiring is now 2.5 hours", "case", [dur("T12", 2.5)]),
    ("Drilling: 1 hour rather than 30 minutes", "case", [dur("T6", 1)]),
    ("both window frame installations take 2 hours", "case", [dur("T8", 2), dur("T8.2", 2)]),
    ("the second window frame installation takes 1.5 hours", "case", [dur("T8.2", 1.5)]),
    ("moving the electrical conduit takes 45 min", "case", [dur("T1", 0.75)]),
    ("T10 takes 3 hours", "case", [dur("T10", 3)]),
    ("task T8.2 will take 2 hours and 15 minutes", "case", [dur("T8.2", 2.25)]),
    ("Painting will take 25% longer", "case", [dur("T13", 1.25)]),
    ("The duct delivery takes 30 minutes", "case", [dur("T5", 0.5)]),
    ("the HVAC duct installation should take about 3 hours", "case", [dur("T11", 3)]),
    ("window installation will take 15 minutes less", "case", [dur("T9", 0.25)]),
    ("add 30 minutes to the wall painting", "case", [dur("T13", 1.5)]),
    ("electrcal condiut instalation takes 2 hours", "case", [dur("T7", 2)]),
    # --- start shifts
    ("Our skilled wall-drilling worker will be arriving an hour late", "case", [shift("T6", 1)]),
    ("the window delivery is delayed by half an hour", "case", [shift("T3", 0.5)]),
    ("The electrician for the wiring is arriving 150 minutes late", "case", [shift("T12", 2.5)]),
    ("the conduit installation can start 30 minutes earlier", "case", [shift("T7", -0.5)]),
    ("HVAC duct installation is postponed by 2 hours", "case", [shift("T11", 2)]),
    ("the painter calls in sick, so painting can't start for 3 hours", "case", [shift("T13", 3)]),
    ("Inspection of the site will be 45 minutes late", "case", [shift("T14", 0.75)]),
    ("the window frame delivery is brought forward by 15 minutes", "case", [shift("T2", -0.25)]),
    (
        "all window installations are postponed by an hour",
        "case",
        [shift("T9", 1), shift("T9.2", 1)],
    ),
    ("the second window installation is delayed by 30 minutes", "case", [shift("T9.2", 0.5)]),
    ("Delay the duct framing by 45 minutes", "case", [shift("T10", 0.75)]),
    ("The structural materials for the duct will arrive 2 hours late", "case", [shift("T4", 2)]),
    ("the wiring crew will be here in 45 minutes", "case", [shift("T12", 0.75)]),
    ("moving the windows is running two hours behind schedule", "case", [shift("T3", 2)]),
    ("Push the site inspection back by an hour", "case", [shift("T14", 1)]),
    # --- earliest start
    (
        "the duct materials will not arrive until hour 2",
        "case",
        [SetEarliestStart(task="T4", hours=2)],
    ),
    (
        "window installation can't start before hour 3",
        "case",
        [SetEarliestStart(task="T9", hours=3)],
    ),
    ("Painting can only begin at hour 4", "case", [SetEarliestStart(task="T13", hours=4)]),
    # --- deadlines
    ("painting must finish within 6 hours", "case", [SetDeadline(task="T13", hours=6)]),
    ("window installation must be done by hour 4", "case", [SetDeadline(task="T9", hours=4)]),
    ("the deadline for the site inspection is hour 5", "case", [SetDeadline(task="T14", hours=5)]),
    (
        "The HVAC duct has to be installed no later than hour 7",
        "case",
        [SetDeadline(task="T11", hours=7)],
    ),
    ("the deadline for painting is lifted", "deadline", [SetDeadline(task="T13", hours=None)]),
    ("painting no longer has a deadline", "deadline", [SetDeadline(task="T13", hours=None)]),
    # --- dependencies
    (
        "The owner has requested that painting be completed before window installation",
        "case",
        [dep("T13", "T9")],
    ),
    ("window installation has to wait for painting", "case", [dep("T13", "T9")]),
    ("The site inspection must wait for the HVAC duct installation", "case", [dep("T11", "T14")]),
    ("Inspection can only start after wall painting", "case", [dep("T13", "T14")]),
    (
        "the window frame installation no longer depends on moving the window frame",
        "case",
        [undep("T2", "T8")],
    ),
    (
        "Installing the wiring doesn't have to wait for the conduit installation anymore",
        "case",
        [undep("T7", "T12")],
    ),
    ("Drilling must be done before the site inspection", "case", [dep("T6", "T14")]),
    ("Do the duct framing first, then the inspection", "case", [dep("T10", "T14")]),
    (
        "the HVAC duct installation can start before the duct framing is finished",
        "case",
        [undep("T10", "T11")],
    ),
    (
        "the inspection cannot start until both window installations are finished",
        "case",
        [dep("T9", "T14"), dep("T9.2", "T14")],
    ),
    ("Moving the window is now a prerequisite for drilling", "case", [dep("T3", "T6")]),
    (
        "Painting and wiring must both wait for the site inspection",
        "case",
        [dep("T14", "T13"), dep("T14", "T12")],
    ),
    (
        "the dependency between the conduit installation and the wiring is removed",
        "case",
        [undep("T7", "T12")],
    ),
    # --- conflicts
    ("drilling and wiring can't run together", "case", [conflict("T6", "T12")]),
    ("Drilling and wiring cannot be performed at the same time", "case", [conflict("T6", "T12")]),
    ("painting and drilling share the same worker", "case", [conflict("T13", "T6")]),
    (
        "The site inspection must not happen while painting is in progress",
        "case",
        [conflict("T14", "T13")],
    ),
    ("window frame installation conflicts with duct framing", "case", [conflict("T8", "T10")]),
    (
        "drilling, wiring, and painting cannot run at the same time",
        "case",
        [conflict("T6", "T12"), conflict("T6", "T13"), conflict("T12", "T13")],
    ),
    (
        "both window frame installations cannot be done simultaneously",
        "case",
        [conflict("T8", "T8.2")],
    ),
    (
        "drilling and wiring may run together again",
        "history",
        [RemoveConflict(tasks=("T6", "T12"))],
    ),
    (
        "the conflict between the conduit installation and wiring has been resolved",
        "history",
        [RemoveConflict(tasks=("T7", "T12"))],
    ),
    (
        "conduit installation and wiring no longer clash",
        "history",
        [RemoveConflict(tasks=("T7", "T12"))],
    ),
    # --- robots
    ("one of the spray robots is down", "big", [count("R6", -1)]),
    ("two more cargo robots arrived", "case", [count("R1", 2)]),
    ("R1-2 is down", "case", [RobotDown(robot="R1-2")]),
    ("robot R3-1 is back", "history", [RobotUp(robot="R3-1")]),
    ("R3-1 has been repaired", "history", [RobotUp(robot="R3-1")]),
    # Not down in the project, but the site says it is back: one more robot in the paper's
    # form, as the hand-written corpora (tests/nl/data) label it.
    ("DL-1 is working again.", "masonry", [RobotUp(robot="DL-1")]),
    ("R6-1 is back in service.", "history", [RobotUp(robot="R6-1")]),
    ("R2-1 broke down", "case", [RobotDown(robot="R2-1")]),
    (
        "one of the robots capable of handling heavy loads and performing fine, precise tasks "
        "is currently out of service",
        "big",
        [count("R2", -1)],
    ),
    (
        "two robots with high-capacity arms and fine-movement grippers were not charged",
        "big",
        [count("R2", -2)],
    ),
    ("a heavy-lifting robot with a suction gripper is out of service", "big", [count("R3", -1)]),
    ("the robot with high payload and a normal gripper is broken", "big", [count("R4", -1)]),
    ("a robot with a precise gripper stopped working", "big", [count("R5", -1)]),
    ("we rented another inspection robot", "case", [count("R7", 1)]),
    ("An additional sprayer robot has been added to the fleet", "case", [count("R6", 1)]),
    ("two of the inspection robots are being repaired", "big", [count("R7", -2)]),
    ("The camera robot's battery is dead", "big", [count("R7", -1)]),
    ("an extra R4 arrived", "case", [count("R4", 1)]),
    ("we lost one cargo robot", "case", [count("R1", -1)]),
    # --- masonry: another trade, its own words
    ("bricklaying will take 5 hours", "masonry", [dur("M3", 5)]),
    ("the concrete pour is delayed by 45 minutes", "masonry", [shift("M2", 0.75)]),
    ("laying the bricks has to wait for the drywall panel delivery", "masonry", [dep("M6", "M3")]),
    ("one of the concrete printers is broken", "masonry", [count("CP", -1)]),
    ("two more drywall lifters arrived", "masonry", [count("DL", 2)]),
    ("the robot with the extrusion nozzle is down", "masonry", [count("CP", -1)]),
    ("the bricklayer bot is out of service", "masonry", [count("BL", -1)]),
    (
        "bricklaying and plastering cannot be done at the same time",
        "masonry",
        [conflict("M3", "M5")],
    ),
    (
        "slab pouring and drywall panel delivery may run together again",
        "masonry",
        [RemoveConflict(tasks=("M2", "M6"))],
    ),
    ("plastering takes twice as long", "masonry", [dur("M5", 3)]),
    ("the brick delivery will arrive 15 minutes late", "masonry", [shift("M1", 0.25)]),
    ("drywall hanging takes an hour and a half", "masonry", [dur("M4", 1.5)]),
    ("BL-2 is down", "masonry", [RobotDown(robot="BL-2")]),
    (
        "the plaster walls task no longer depends on installing drywall",
        "masonry",
        [undep("M4", "M5")],
    ),
    ("a robot with a spraying nozzle is broken", "masonry", [count("PS", -1)]),
    ("plastring takes 3 hours", "masonry", [dur("M5", 3)]),
    (
        "the drywall installation must be finished by hour 12",
        "masonry",
        [SetDeadline(task="M4", hours=12)],
    ),
    ("Spraying plaster on the new walls will take 2 hours", "masonry", [dur("M5", 2)]),
    ("the brick-laying robot is back", "masonry", [count("BL", 1)]),
    ("Pouring the slab has to happen before the brick delivery", "masonry", [dep("M2", "M1")]),
    ("installing drywall can start 1 hour earlier", "masonry", [shift("M4", -1)]),
    ("we lost one material cart", "masonry", [count("MC", -1)]),
    ("the drywall panels will be delivered 30 minutes late", "masonry", [shift("M6", 0.5)]),
    ("The slab pour will need 4 hours because of the rain.", "masonry", [dur("M2", 4)]),
    ("Brick laying is 30 minutes behind.", "masonry", [shift("M3", 0.5)]),
    (
        "The plastering has to wait until the drywall panels are delivered.",
        "masonry",
        [dep("M6", "M5")],
    ),
    ("One concrete printer is out for maintenance.", "masonry", [count("CP", -1)]),
    ("We just got a third brick-laying robot.", "masonry", [count("BL", 1)]),
    (
        "Plastering and brick laying should not be scheduled together.",
        "masonry",
        [conflict("M5", "M3")],
    ),
    ("Pouring concrete should finish by hour 5.", "masonry", [SetDeadline(task="M2", hours=5)]),
    ("The drywall lifter DL-1 broke down.", "masonry", [RobotDown(robot="DL-1")]),
    ("Installing drywall takes 20% less time with the new lifter.", "masonry", [dur("M4", 1.6)]),
    ("Drywall installation: 2.5 h instead of 2 h.", "masonry", [dur("M4", 2.5)]),
    ("Lay bricks after delivering the drywall panels.", "masonry", [dep("M6", "M3")]),
    ("Brick delivery and panel delivery share one cart.", "masonry", [conflict("M1", "M6")]),
    # --- longer, looser wording
    (
        "The painting crew says wall painting will run 2 hours instead of one.",
        "case",
        [dur("T13", 2)],
    ),
    (
        "Heads up: the HVAC duct won't be installed for another 90 minutes.",
        "case",
        [shift("T11", 1.5)],
    ),
    (
        "We need to finish the site inspection by hour 3.",
        "case",
        [SetDeadline(task="T14", hours=3)],
    ),
    ("Drilling now depends on moving the electrical conduit.", "case", [dep("T1", "T6")]),
    ("The cargo robot R1-1 has a flat battery.", "case", [RobotDown(robot="R1-1")]),
    ("Another two spray robots have joined the site.", "case", [count("R6", 2)]),
    ("Because of a software update, both inspection robots are offline.", "big", [count("R7", -2)]),
    ("Move the inspection forward by 30 minutes.", "case", [shift("T14", -0.5)]),
    ("The duct framing crew has been held up for 45 minutes.", "case", [shift("T10", 0.75)]),
    (
        "Window installation and window frame installation must not overlap.",
        "case",
        [conflict("T9", "T8")],
    ),
    ("Wiring may start before the conduit installation is complete.", "case", [undep("T7", "T12")]),
    (
        "It is fine for drilling and wiring to happen at the same time now.",
        "history",
        [RemoveConflict(tasks=("T6", "T12"))],
    ),
    (
        "The electrical conduit installation is expected to last 75 minutes.",
        "case",
        [dur("T7", 1.25)],
    ),
    ("Painting the walls is going to take roughly three hours.", "case", [dur("T13", 3)]),
    ("Our precise manipulator is being serviced.", "big", [count("R5", -1)]),
    ("The drilling could take up to 2 hours.", "case", [dur("T6", 2)]),
    (
        "Inspection should be done within the first 2 hours.",
        "case",
        [SetDeadline(task="T14", hours=2)],
    ),
    (
        "Due to a crane failure, the window frame delivery is delayed by 50 minutes.",
        "case",
        [shift("T2", 50 / 60)],
    ),
    ("We lost both cargo robots to another site.", "big", [count("R1", -2)]),
    ("wall paintng will take 2h", "case", [dur("T13", 2)]),
    ("Installing the HVAC ducting takes 3 hours.", "case", [dur("T11", 3)]),
    ("Wiring is pushed to hour 3.", "case", [SetEarliestStart(task="T12", hours=3)]),
    ("The window installation got moved up by 20 minutes.", "case", [shift("T9", -1 / 3)]),
    ("Let's do the site inspection after the HVAC duct installation.", "case", [dep("T11", "T14")]),
    (
        "The painting must happen only once the window installation is done.",
        "case",
        [dep("T9", "T13")],
    ),
    (
        "Wiring and conduit installation are now independent of each other.",
        "case",
        [undep("T7", "T12")],
    ),
    (
        "Window frame installation can go ahead without waiting for the frame delivery.",
        "case",
        [undep("T2", "T8")],
    ),
    ("We've added a third sprayer.", "case", [count("R6", 1)]),
    (
        "The owner doesn't want painting and window installation to happen at the same time.",
        "case",
        [conflict("T13", "T9")],
    ),
    ("Wall painting is now a 2-hour job.", "case", [dur("T13", 2)]),
    ("Moving the duct will take 10 more minutes.", "case", [dur("T5", 0.25 + 1 / 6)]),
    ("The duct delivery arrives at hour 1.", "case", [SetEarliestStart(task="T5", hours=1)]),
    ("The drilling team is 1h late.", "case", [shift("T6", 1)]),
    ("The painter is stuck in traffic and will be 40 minutes late.", "case", [shift("T13", 2 / 3)]),
    ("Window installation duration: 45 minutes.", "case", [dur("T9", 0.75)]),
    ("Framing the duct has been rescheduled to start 1 hour later.", "case", [shift("T10", 1)]),
    ("We are down to one cargo robot.", "big", [count("R1", -2)]),
    ("Only one cargo robot is left.", "big", [count("R1", -2)]),
    ("We have only two sprayers left.", "big", [count("R6", -1)]),
    ("R1-1 and R1-2 are down.", "case", [RobotDown(robot="R1-1"), RobotDown(robot="R1-2")]),
    ("The sprayer and the cargo robot are down.", "big", [count("R6", -1), count("R1", -1)]),
    (
        "Painting and wiring are both delayed by an hour.",
        "case",
        [shift("T13", 1), shift("T12", 1)],
    ),
    (
        "Plastering and drywall installation take 3 hours each.",
        "masonry",
        [dur("M5", 3), dur("M4", 3)],
    ),
]


@pytest.mark.parametrize(("text", "project", "expected"), CASES)
def test_phrasings(text: str, project: str, expected: list[Change]) -> None:
    result, _ = read(text, project)
    assert rounded(result.change_list) == rounded(expected), result.questions


NO_CHANGE: list[tuple[str, str]] = [
    ("Good morning team, great work yesterday!", "case"),
    ("How long does painting take?", "case"),
    ("Is R1-2 down?", "case"),
    ("Painting takes 1 hour, as planned.", "case"),
    ("If drilling takes 3 hours we will be late.", "case"),
    ("Drilling won't take 2 hours.", "case"),
    ("Everything is on schedule and all robots are working fine.", "case"),
    ("The cargo robot moved the window frame to the second floor.", "case"),
    ("Wiring is finished.", "case"),
    ("Could drilling and wiring run at the same time?", "case"),
    ("Thanks! The weather is great today.", "case"),
    ("R1-2 is not down.", "case"),
    ("The electrical conduit installation still depends on drilling.", "case"),
    ("Painting is not delayed.", "case"),
    ("the robots are all charged and ready", "case"),
    ("drilling and wiring can run in parallel", "case"),
    ("bricklaying is going well", "masonry"),
    ("the concrete printer will be here in 2 hours", "masonry"),
    ("What if the slab takes 4 hours?", "masonry"),
    ("Drilling machine is not functioning, so the wall will be drilled manually.", "case"),
    ("The slab pour and the brick delivery can now run in parallel.", "masonry"),
    ("Hey, just checking in - how is the painting going?", "case"),
    ("Electrical conduit installation has to wait for the wall drilling, as planned.", "case"),
    ("Moving the window frame takes a quarter of an hour.", "case"),
    ("All the inspection robots are back.", "history"),
    ("Drilling and HVAC duct installation are now independent of each other.", "case"),
]


@pytest.mark.parametrize(("text", "project"), NO_CHANGE)
def test_nothing_to_change(text: str, project: str) -> None:
    result, _ = read(text, project)
    assert result.changes == []
    assert result.questions == []


QUESTIONS: list[tuple[str, str, str, set[str]]] = [
    ("The window task is delayed by an hour", "case", "task", {"T3", "T8", "T9"}),
    ("one of the robots is down", "case", "robot", {"R1", "R2", "R6"}),
    ("the heavy-lifting robot is down", "big", "robot", {"R2", "R3", "R4"}),
    ("the drilling is late", "case", "amount", {"T6"}),
    ("painting will take longer than planned", "case", "amount", {"T13"}),
    ("windows must be installed by 4 pm", "case", "time", {"T9"}),
    ("drilling has to wait for wiring", "case", "invalid", set()),
    ("the installation takes 2 hours", "case", "task", {"T7", "T8", "T9", "T11", "T12"}),
    ("the delivery is late", "masonry", "task", {"M1", "M6"}),
    ("It will take 2 hours.", "case", "task", {"T1", "T14"}),
    ("one of the spray robots is down", "case", "invalid", set()),
    ("the conduit will take 2 hours", "case", "task", {"T1", "T7"}),
    ("several cargo robots are down", "big", "amount", {"R1"}),
    ("two more robots arrived", "masonry", "robot", {"BL", "CP"}),
    ("the slab must be poured within 2 hours", "masonry", "invalid", set()),
]


@pytest.mark.parametrize(("text", "project", "about", "fits"), QUESTIONS)
def test_questions_instead_of_guesses(text: str, project: str, about: str, fits: set[str]) -> None:
    result, _ = read(text, project)
    assert result.changes == []
    assert len(result.questions) == 1
    (q,) = result.questions
    assert q.about == about
    assert fits <= set(q.candidates)
    assert result.text[q.span[0] : q.span[1]] == q.text
    assert q.question.endswith("?")


def test_a_question_does_not_hide_the_other_changes() -> None:
    result, _ = read("The window task is delayed by an hour, and drilling takes 2 hours.", "case")
    assert result.change_list == [dur("T6", 2)]
    assert [q.about for q in result.questions] == ["task"]


def test_removing_more_robots_than_there_are_asks() -> None:
    text = "One R2 is out of service. Additionally, two more R2 robots ran out of power."
    result, _ = read(text, "case")
    assert result.change_list == [count("R2", -1)]
    assert [q.about for q in result.questions] == ["invalid"]


WORDS = tuple(
    re.findall(
        r"\S+",
        "painting drilling wiring window frame installation duct the a an is are takes "
        "take hours minutes 2 1.5 half an hour late early delayed by must before after "
        "wait for and, ; . ? robot robots cargo spray R1-2 T8.2 both all second down "
        "back arrived more two one of cannot run together at the same time deadline hour "
        "4 pm not no longer depends on ",
    )
)


@settings(max_examples=300, deadline=None)
@given(
    st.lists(st.sampled_from(WORDS), max_size=30),
    st.sampled_from(sorted(PROJECTS)),
)
def test_any_text_reads_and_applies(words: list[str], project: str) -> None:
    result, _ = read(" ".join(words), project)
    for q in result.questions:
        assert result.text[q.span[0] : q.span[1]] == q.text
