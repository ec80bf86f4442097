"""Hand-written messages for the structural mechanisms of round 5 (tuned on the fresh
corpus): abbreviated and synonym task words, values restated or corrected across lines,
ordinal sets, reported states that match the plan, conflicts said as "keep apart" or "never
both", robots "parked" or "back". Each runs on the case study and on other trades, so a
mechanism that only knows the paper's words fails here.
"""

from __future__ import annotations

from collections.abc import Callable

import pytest
from nl_catalogues import big_fleet, case_study, facade, fitout, fitout_two_floors, masonry
from nl_changes import conflict, count, dep, dur, shift

from sitetwin.changes import (
    AddConflict,
    Change,
    RobotDown,
    SetDeadline,
    SetEarliestStart,
    apply,
)
from sitetwin.domain import Project
from sitetwin.nl import interpret

PROJECTS: dict[str, Callable[[], Project]] = {
    "case": case_study,
    "big": big_fleet,
    "masonry": masonry,
    "facade": facade,
    "fitout": fitout,
    "floors": fitout_two_floors,
}


def _key(c: Change) -> object:
    if isinstance(c, AddConflict):
        return ("conflict", frozenset(c.tasks))
    d = c.model_dump()
    return tuple(round(v, 4) if isinstance(v, float) else v for v in d.values())


MESSAGES: list[tuple[str, str, list[Change]]] = [
    # --- abbreviations and trade synonyms of task words
    ("case", "insp takes 1hr today, more rooms", [dur("T14", 1)]),
    ("case", "elec conduit install 2h", [dur("T7", 2)]),
    ("case", "duct supports 45 min late, crane busy", [shift("T4", 0.75)]),
    ("case", "the duct mats r 1h late", [shift("T4", 1)]),
    ("fitout", "plumb install takes 4h today", [dur("P2", 4)]),
    ("fitout", "ceil panels 2.5h, bigger room", [dur("P6", 2.5)]),
    ("fitout", "Cheers mate, tiles are 30 min late", [shift("P4", 0.5)]),
    ("facade", "scaff insp by hr 3 please", [SetDeadline(task="F6", hours=3)]),
    # --- a line is a turn: chat threads and logs, values corrected or confirmed later
    (
        "case",
        "Raj: painting 1h30 today\nKim: you sure? that's a lot\nRaj: yes, sprayer is slow",
        [dur("T13", 1.5)],
    ),
    (
        "masonry",
        "Ali: bricks 1h late\nBo: supplier rang, only 30 min late now\nAli: ok noted",
        [shift("M1", 0.5)],
    ),
    (
        "fitout",
        "> plumbing install takes 3h\nWe know more now: plumbing install 4h, tiles 1h late.",
        [dur("P2", 4), shift("P4", 1)],
    ),
    (
        "facade",
        "Roof battens take 3h. Sealing the facade joints takes 2h. As mentioned, the battens "
        "take 3h.",
        [dur("F2", 3), dur("F4", 2)],
    ),
    (
        "case",
        "Lee: wiring 2.5h\nAmy: and drilling 45 min\nLee: ok final: wiring 2.5h, drilling 45 min",
        [dur("T12", 2.5), dur("T6", 0.75)],
    ),
    # --- ordinal sets: "second", "2nd set", "the second set of X ... than the first set"
    ("case", "2nd set frames late 1.5h", [shift("T2.2", 1.5)]),
    ("case", "Second window-frame delivery is 1h late. First batch fine.", [shift("T2.2", 1)]),
    ("case", "The second set of windows takes 45 min to install.", [dur("T9.2", 0.75)]),
    (
        "case",
        "Second set: frame install 1h30, window install 45'.",
        [dur("T8.2", 1.5), dur("T9.2", 0.75)],
    ),
    (
        "floors",
        "The second set of floor tiles will take 5 hours to lay, the room is bigger than the "
        "first set.",
        [dur("P5.2", 5)],
    ),
    ("floors", "2nd set tiles 30 min late", [shift("P4.2", 0.5)]),
    # --- what is said not to happen, or only supposed, changes nothing
    ("big", "Sprayer OK. Cargo bots OK. Suction manipulator NOT ok - cup torn.", [count("R3", -1)]),
    (
        "facade",
        "The drone dropped off the network and would not reboot.",
        [RobotDown(robot="DR-1")],
    ),
    ("fitout", "A cart got dropped off at gate 2 this morning.", [count("CT", 1)]),
    (
        "fitout",
        "We're adding a second ceiling lifter. (The extra test rig we talked about is not "
        "happening.)",
        [count("CL", 1)],
    ),
    (
        "masonry",
        "We looked at what happens if the cement is late; in that case the slab pour would "
        "slip by an hour, but nothing is decided.",
        [],
    ),
    # --- "it" / "they" stand for what was named last; a state said later settles it
    (
        "fitout",
        "The copper pipes were late yesterday, and today they're late again, about 40 minutes.",
        [shift("P1", 40 / 60)],
    ),
    (
        "masonry",
        "We feared the brick delivery would be an hour late, but the yard says it's on schedule.",
        [],
    ),
    (
        "facade",
        "The battens crew was 20 min late this morning, but they're here now and the battens "
        "start on time.",
        [],
    ),
    (
        "fitout",
        "The test rig was down for half an hour but it's back up and working fine.",
        [],
    ),
    (
        "big",
        "One cargo robot was down for a bit but it's back up. The sprayer is down though.",
        [count("R6", -1)],
    ),
    # --- conflicts said as "keep apart", "one at a time", "can't either", of a clause subject
    ("fitout", "Keep the test rig away from the tiling.", [conflict("P3", "P5")]),
    (
        "masonry",
        "One at a time: brick delivery or panel delivery, never both.",
        [conflict("M1", "M6")],
    ),
    (
        "facade",
        "Sealing the joints and the roof battens can't run together, and the facade cleaning "
        "and the battens can't either.",
        [conflict("F4", "F2"), conflict("F5", "F2")],
    ),
    (
        "fitout",
        "Ceiling panels update: they take 3h, must be done by hour 8 and mustn't run while the "
        "tiles are laid.",
        [dur("P6", 3), SetDeadline(task="P6", hours=8), conflict("P6", "P5")],
    ),
    # --- robots described by a relative clause or "with both ...", joining the team
    (
        "case",
        "A robot that carries only a precise parallel gripper has been borrowed.",
        [count("R5", 1)],
    ),
    (
        "big",
        "One of the heavy robots that combine a high payload with a precise parallel gripper "
        "has failed its self-test.",
        [count("R2", -1)],
    ),
    (
        "case",
        "One robot with both a high payload and a precise parallel gripper will join the team.",
        [count("R2", 1)],
    ),
    ("facade", "A robot that carries a nail gun will join the crew tomorrow.", [count("NB", 1)]),
    (
        "fitout",
        "The test rig is down and we're getting one more cart.",
        [RobotDown(robot="PT-1"), count("CT", 1)],
    ),
    # --- "until N hours later" is a delay, not an hour from the start
    (
        "masonry",
        "The plastering crew is held up and cannot begin until two hours later than planned.",
        [shift("M5", 2)],
    ),
    # --- a value said anew ("the supplier says 2h now"); "after A and after B"
    ("fitout", "Tiles were supposed to be 1h late, now the supplier says 2h.", [shift("P4", 2)]),
    (
        "masonry",
        "Ana: bricks 30 min late\nBen: the driver says 1h now\nAna: noted",
        [shift("M1", 1)],
    ),
    (
        "facade",
        "The scaffold inspection has to happen after the battens and after the joint sealing.",
        [dep("F2", "F6"), dep("F4", "F6")],
    ),
    # --- "X too" in a list, a thing said to be on time too, "til", "adding one", "moving them"
    (
        "fitout",
        "pipes 1h late, tiles too. same truck",
        [shift("P1", 1), shift("P4", 1)],
    ),
    ("masonry", "Bricks 1h late. Drywall panels on time too.", [shift("M1", 1)]),
    (
        "facade",
        "The facade cleaning can't start til hour 5.",
        [SetEarliestStart(task="F5", hours=5)],
    ),
    ("fitout", "Should we rent a ceiling lifter? Decided: yes, renting one.", [count("CL", 1)]),
    (
        "masonry",
        "The drywall panels went to the wrong gate, and delivering them will start an hour late.",
        [shift("M6", 1)],
    ),
    # --- hour 0 said after the clock time; "hour one and a half"
    (
        "fitout",
        "Crew in at 6:30 - that's hour 0 for the planner. Tiles can't be delivered before 9:30.",
        [SetEarliestStart(task="P4", hours=3)],
    ),
    (
        "facade",
        "The facade cleaning can't start before hour one and a half.",
        [SetEarliestStart(task="F5", hours=1.5)],
    ),
    # --- a reported state that matches the plan; "before 08:00" is a time, not a task
    (
        "fitout",
        "We checked the fleet: both pipe fitters, the ceiling lifter and the carts are all "
        "online. The plan stands.",
        [],
    ),
    (
        "masonry",
        "Hour 0 is 06:00. Bricks can't be delivered before 08:00 and the slab pour must be done "
        "by 11:00.",
        [SetEarliestStart(task="M1", hours=2), SetDeadline(task="M2", hours=5)],
    ),
    # --- a name of work "delivered" late is its delivery; a verb left out ("Y is, by 1.5h")
    ("fitout", "The floor tiles will be delivered 45 minutes late.", [shift("P4", 0.75)]),
    ("case", "The HVAC duct will be shipped an hour late.", [shift("T5", 1)]),
    (
        "facade",
        "The joint sealing is NOT delayed; the battens are, by 1.5h.",
        [shift("F2", 1.5)],
    ),
    # --- "the company has delivered X, together with Y": both are the object
    (
        "fitout",
        "After a look at the robot logs, the rental firm has delivered two tiling robots, "
        "together with one more cart.",
        [count("TR", 2), count("CT", 1)],
    ),
    # --- "one of them": the robots named before, that many
    (
        "fitout",
        "Both pipe fitters were checked. One of them is down, the other is fine.",
        [count("PF", -1)],
    ),
    ("big", "The sprayers are old. Two of them are out of service today.", [count("R6", -2)]),
    # --- a robot "back tomorrow" is down until then; "on time" of another task keeps a delay
    ("facade", "The drone is down. It should be back tomorrow.", [RobotDown(robot="DR-1")]),
    ("fitout", "One cart is down; it will be back after lunch.", [count("CT", -1)]),
    ("masonry", "The bricks were 1h late; the slab pour is on time.", [shift("M1", 1)]),
    # --- a hard-wrapped email line that ends mid-phrase runs on
    (
        "fitout",
        "Hi team, the plumbing install will take\n4 hours because of the\nextra risers. Thanks",
        [dur("P2", 4)],
    ),
    ("facade", "The drone will be\nout of service today.", [RobotDown(robot="DR-1")]),
    # --- work named by its verb is an antecedent; a fault "again" is no robot back
    ("masonry", "Plastering was delayed 30 min this morning but it's on track now.", []),
    ("fitout", "Test rig down. It's the gauge again.", [RobotDown(robot="PT-1")]),
]


def read(project: str, text: str) -> list[Change]:
    p = PROJECTS[project]()
    result = interpret(text, p)
    apply(p, result.change_list)  # what is read always applies
    return result.change_list


@pytest.mark.parametrize(("project", "text", "expected"), MESSAGES)
def test_structure_messages(project: str, text: str, expected: list[Change]) -> None:
    got = read(project, text)
    assert sorted(map(str, map(_key, got))) == sorted(map(str, map(_key, expected)))
