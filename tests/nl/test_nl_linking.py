"""Catalogue linking: tasks by name, synonym and typo; robots by id, name and capability."""

from __future__ import annotations

import pytest
from nl_catalogues import big_fleet, case_study, masonry

from sitetwin.domain import Project
from sitetwin.nl.linking import Linker, RobotMention, TaskMention
from sitetwin.nl.text import normalise


def tasks(text: str, project: Project) -> list[TaskMention]:
    n = normalise(text)
    return Linker(project).tasks(n, 0, len(n))


def robots(text: str, project: Project) -> list[RobotMention]:
    n = normalise(text)
    return Linker(project).robots(n, 0, len(n))


def only_task(text: str, project: Project) -> TaskMention:
    found = tasks(text, project)
    assert len(found) == 1, found
    return found[0]


@pytest.mark.parametrize(
    ("text", "target"),
    [
        ("drilling", "T6"),
        ("the wall drilling", "T6"),
        ("wiring", "T12"),
        ("painting", "T13"),
        ("painting of the wall", "T13"),
        ("window installation", "T9"),
        ("installing the window", "T9"),
        ("window frame installation", "T8"),
        ("the installation of the window frame", "T8"),
        ("moving the window frame", "T2"),
        ("delivering the window frame", "T2"),
        ("the window frame delivery", "T2"),
        ("transporting the windows", "T3"),
        ("install the HVAC duct", "T11"),
        ("duct installation", "T11"),
        ("the duct framing", "T10"),
        ("framing", "T10"),
        ("the structural materials", "T4"),
        ("electrical conduit installation", "T7"),
        ("moving the electrical conduit", "T1"),
        ("site inspection", "T14"),
        ("the construction site inspection", "T14"),
        ("T8.2", "T8.2"),
        ("task T10", "T10"),
    ],
)
def test_paper_tasks(text: str, target: str) -> None:
    assert only_task(text, case_study()).targets == (target,)


@pytest.mark.parametrize(
    ("text", "target"),
    [
        ("bricklaying", "M3"),
        ("laying the bricks", "M3"),
        ("brick-laying", "M3"),
        ("the concrete pour", "M2"),
        ("pouring the slab", "M2"),
        ("drywall installation", "M4"),
        ("drywall hanging", "M4"),
        ("plastering", "M5"),
        ("the brick delivery", "M1"),
        ("the drywall panel delivery", "M6"),
    ],
)
def test_masonry_tasks(text: str, target: str) -> None:
    assert only_task(text, masonry()).targets == (target,)


@pytest.mark.parametrize(
    ("text", "fits"),
    [
        ("the window", {"T3", "T8", "T9"}),
        ("the window task", {"T3", "T8", "T9"}),
        ("the duct", {"T5", "T10", "T11"}),
        ("the conduit", {"T1", "T7"}),
        ("the installation", {"T7", "T8", "T9", "T11", "T12"}),
        ("the window frame", {"T2", "T8"}),
    ],
)
def test_ambiguous_mentions_keep_their_candidates(text: str, fits: set[str]) -> None:
    m = only_task(text, case_study())
    assert m.ambiguous
    assert fits <= set(m.candidates)


def test_ambiguous_masonry_delivery() -> None:
    m = only_task("the delivery", masonry())
    assert m.ambiguous
    assert set(m.candidates) == {"M1", "M6"}


def test_a_neighbour_settles_an_ambiguous_word() -> None:
    found = tasks("the wall will be drilled manually", case_study())
    assert all(m.targets == ("T6",) for m in found)


def test_generic_words_are_not_tasks() -> None:
    assert tasks("the construction site is busy today", case_study()) == []
    assert tasks("the task is done", case_study()) == []


@pytest.mark.parametrize(
    ("text", "target", "project"),
    [
        ("instal wirring", "T12", case_study()),
        ("paintng", "T13", case_study()),
        ("electrcal condiut instalation", "T7", case_study()),
        ("drilng the wall", "T6", case_study()),
        ("plastring", "M5", masonry()),
        ("bricklayng", "M3", masonry()),
    ],
)
def test_typos(text: str, target: str, project: Project) -> None:
    assert only_task(text, project).targets == (target,)


def test_typos_cost_confidence() -> None:
    assert (
        only_task("paintng", case_study()).confidence
        < only_task("painting", case_study()).confidence
    )


@pytest.mark.parametrize(
    ("text", "targets"),
    [
        ("both window frame installations", ("T8", "T8.2")),
        ("all window installations", ("T9", "T9.2")),
        ("each window frame installation", ("T8", "T8.2")),
        ("the second window installation", ("T9.2",)),
        ("the first window installation", ("T9",)),
        ("the other window frame installation", ("T8.2",)),
        ("the window installation", ("T9",)),
        ("painting", ("T13",)),
        ("both paintings", ("T13",)),
    ],
)
def test_copies(text: str, targets: tuple[str, ...]) -> None:
    assert only_task(text, case_study()).targets == targets


def test_quantifier_is_part_of_the_span() -> None:
    text = "both window frame installations"
    m = only_task(text, case_study())
    assert (m.start, m.end) == (0, len(text))


def test_both_as_coordination_is_not_a_quantifier() -> None:
    found = tasks("both window installation and painting", case_study())
    assert [m.targets for m in found] == [("T9",), ("T13",)]


@pytest.mark.parametrize(
    ("text", "robot_type"),
    [
        (
            "one of the robots capable of handling heavy loads and performing fine, precise tasks",
            "R2",
        ),
        ("two robots with high-capacity arms and fine-movement grippers", "R2"),
        ("a heavy-lifting robot with a suction gripper", "R3"),
        ("a robot with a vacuum gripper and high payload", "R3"),
        ("the robot with high payload and a normal gripper", "R4"),
        ("a high-payload robot with a standard gripper", "R4"),
        ("a robot with a precise gripper", "R5"),
        ("the robot with a camera", "R7"),
        ("the robot with the air quality sensors", "R7"),
        ("a painting robot", "R6"),
        ("the spray robots", "R6"),
        ("the sprayer", "R6"),
        ("the cargo robots", "R1"),
        ("a transport robot", "R1"),
        ("the heavy manipulator", "R4"),
        ("the heavy precise manipulator", "R2"),
        ("the inspection robot", "R7"),
        ("the cargo robt", "R1"),
        ("both R2 robots", "R2"),
    ],
)
def test_robot_types(text: str, robot_type: str) -> None:
    found = robots(text, big_fleet())
    assert [m.robot_type for m in found] == [robot_type]


@pytest.mark.parametrize(
    ("text", "robot_type"),
    [
        ("the robot with the extrusion nozzle", "CP"),
        ("one of the concrete printers", "CP"),
        ("the printer", "CP"),
        ("a drywall lifter", "DL"),
        ("the bricklayer bot", "BL"),
        ("the brick-laying robot", "BL"),
        ("a robot with a spraying nozzle", "PS"),
        ("the plastering robot", "PS"),
        ("the material cart", "MC"),
    ],
)
def test_masonry_robot_types(text: str, robot_type: str) -> None:
    assert [m.robot_type for m in robots(text, masonry())] == [robot_type]


@pytest.mark.parametrize(
    ("text", "fits"),
    [
        ("a heavy-lifting robot", {"R2", "R3", "R4"}),
        ("one of the manipulators", {"R2", "R3", "R4", "R5"}),
        ("one of the robots", {"R1", "R7"}),
    ],
)
def test_robots_left_open(text: str, fits: set[str]) -> None:
    (m,) = robots(text, big_fleet())
    assert m.robot_type is None
    assert fits <= set(m.candidates)


def test_robot_ids_and_counts() -> None:
    (m,) = robots("robot R3-1", big_fleet())
    assert (m.robot, m.robot_type, m.start) == ("R3-1", "R3", 0)
    (m,) = robots("two more cargo robots", big_fleet())
    assert m.count is not None
    assert (m.count.n, m.addition, m.plural, m.start) == (2, True, True, 0)
    (m,) = robots("another inspection robot", big_fleet())
    assert m.count is not None
    assert (m.count.n, m.addition, m.plural) == (1, True, False)


def test_task_words_are_not_robots() -> None:
    assert robots("bricklaying takes long", masonry()) == []
    assert robots("the inspection is late", big_fleet()) == []
    assert robots("plastering is done", masonry()) == []
