"""Change vocabulary: apply returns a new valid project or raises; paper JSON format in and out."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from sitetwin.changes import (
    AddConflict,
    AddDependency,
    Change,
    RemoveConflict,
    RemoveDependency,
    RobotCount,
    RobotDown,
    RobotUp,
    SetDeadline,
    SetDuration,
    SetEarliestStart,
    ShiftStart,
    apply,
    describe,
    from_paper,
    load_changes,
    parse_changes,
    to_paper,
)
from sitetwin.domain import Project, paper_case_study
from sitetwin.errors import ChangeError, FileFormatError, UnknownIdError


@pytest.fixture
def site() -> Project:
    return paper_case_study()


def test_each_change_kind(site: Project) -> None:
    p = apply(site, [AddDependency(task="T13", successor="T9")])
    assert "T13" in p.tasks["T9"].after
    p = apply(site, [RemoveDependency(task="T2", successor="T8")])
    assert p.tasks["T8"].after == []
    p = apply(site, [SetDuration(task="T6", hours=2)])
    assert p.tasks["T6"].duration_hours == 2
    p = apply(site, [ShiftStart(task="T6", hours=1), ShiftStart(task="T6", hours=0.5)])
    assert p.tasks["T6"].release_hours == 1.5
    assert apply(p, [ShiftStart(task="T6", hours=-5)]).tasks["T6"].release_hours == 0
    assert apply(site, [SetEarliestStart(task="T4", hours=0.5)]).tasks["T4"].release_hours == 0.5
    p = apply(site, [RobotCount(robot_type="R2", delta=-1), RobotCount(robot_type="R4", delta=2)])
    assert (p.count("R2"), p.count("R4")) == (1, 2)
    assert [r.id for r in p.robots if r.type == "R4"] == ["R4-1", "R4-2"]
    p = apply(site, [AddConflict(tasks=("T6", "T12"))])
    assert p.conflicts == [("T6", "T12")]
    assert apply(p, [RemoveConflict(tasks=("T12", "T6"))]).conflicts == []
    p = apply(site, [RobotDown(robot="R1-2")])
    assert p.robots_down == ["R1-2"] and p.available("R1") == 1
    assert apply(p, [RobotUp(robot="R1-2")]).available("R1") == 2
    assert apply(site, [SetDeadline(task="T9", hours=6)]).tasks["T9"].deadline_hours == 6


def test_removing_robots_drops_their_down_marks(site: Project) -> None:
    p = apply(site, [RobotDown(robot="R1-2"), RobotCount(robot_type="R1", delta=-1)])
    assert p.robots_down == [] and p.count("R1") == 1


@pytest.mark.parametrize(
    ("change", "error", "match"),
    [
        (AddDependency(task="T99", successor="T9"), UnknownIdError, r"changes\[0\]\.task"),
        (AddDependency(task="T9", successor="T3"), ChangeError, "dependency cycle"),
        (RemoveDependency(task="T1", successor="T9"), ChangeError, "does not depend"),
        (RobotCount(robot_type="R1", delta=-3), ChangeError, "cannot remove 3"),
        (RobotCount(robot_type="R8", delta=1), UnknownIdError, "robot type 'R8'"),
        (RobotCount(robot_type="R3", delta=-1), ChangeError, "suction_gripper"),
        (RobotDown(robot="R5-1"), UnknownIdError, "unknown robot 'R5-1'"),
        (RemoveConflict(tasks=("T6", "T7")), ChangeError, "not in conflict"),
        (SetDeadline(task="T13", hours=1), ChangeError, "cannot finish by 1 h"),
    ],
)
def test_bad_changes_raise_and_leave_the_project_untouched(
    site: Project, change: Change, error: type[Exception], match: str
) -> None:
    before = site.model_dump()
    with pytest.raises(error, match=match):
        apply(site, [change])
    assert site.model_dump() == before


def test_negative_duration_is_rejected_by_the_schema() -> None:
    with pytest.raises(ChangeError, match="greater than 0"):
        parse_changes({"changes": [{"kind": "duration", "task": "T1", "hours": -1}]})


PAPER_EXAMPLES = [
    (
        {"changes": [{"constraint_type": 2, "parameters": ["T6", 2]},
                     {"constraint_type": 3, "parameters": ["T11", "+2.5"]}]},
        [SetDuration(task="T6", hours=2), ShiftStart(task="T11", hours=2.5)],
    ),
    (
        {"changes": [{"constraint_type": 4, "parameters": ["R2", -1]},
                     {"constraint_type": 4, "parameters": ["R2", "-2"]}]},
        [RobotCount(robot_type="R2", delta=-1), RobotCount(robot_type="R2", delta=-2)],
    ),
    (
        {"changes": [{"constraint_type": 1, "parameters": ["T13", "T9", "+"]},
                     {"constraint_type": 1, "parameters": ["T2", "T8", "-"]},
                     {"constraint_type": 5, "parameters": ["T6", "T12"]}]},
        [AddDependency(task="T13", successor="T9"), RemoveDependency(task="T2", successor="T8"),
         AddConflict(tasks=("T6", "T12"))],
    ),
]  # fmt: skip


@pytest.mark.parametrize(("paper", "ours"), PAPER_EXAMPLES)
def test_paper_format_in_and_out(paper: dict[str, object], ours: list[Change]) -> None:
    assert from_paper(paper) == ours
    assert from_paper(to_paper(ours)) == ours
    assert parse_changes(paper) == ours
    assert parse_changes({"changes": [c.model_dump() for c in ours]}) == ours


def test_paper_numbers_are_written_in_simplest_form() -> None:
    out = to_paper([SetDuration(task="T13", hours=1.5), ShiftStart(task="T7", hours=2.0)])
    assert json.dumps(out) == (
        '{"changes": [{"constraint_type": 2, "parameters": ["T13", 1.5]}, '
        '{"constraint_type": 3, "parameters": ["T7", 2]}]}'
    )


def test_paper_format_cannot_express_our_extra_kinds() -> None:
    with pytest.raises(ChangeError, match="robot_down"):
        to_paper([RobotDown(robot="R1-1")])


@pytest.mark.parametrize(
    ("entry", "field"),
    [
        ({"constraint_type": 9, "parameters": []}, "changes[0].constraint_type"),
        ({"constraint_type": 1, "parameters": ["T1", "T7"]}, "changes[0].parameters"),
        ({"constraint_type": 1, "parameters": ["T1", "T7", "?"]}, "changes[0].parameters[2]"),
        ({"constraint_type": 2, "parameters": ["T1", "long"]}, "changes[0].parameters[1]"),
        ({"constraint_type": 4, "parameters": ["R1", 0.5]}, "changes[0].parameters[1]"),
        ({"constraint_type": 2, "parameters": ["T1", -1]}, "changes[0].parameters"),
    ],
)
def test_malformed_paper_changes_name_the_field(entry: dict[str, object], field: str) -> None:
    with pytest.raises(ChangeError) as info:
        from_paper({"changes": [entry]})
    assert info.value.field == field


def test_load_changes_file(tmp_path: Path) -> None:
    f = tmp_path / "c.json"
    f.write_text(json.dumps(PAPER_EXAMPLES[0][0]))
    assert load_changes(f) == PAPER_EXAMPLES[0][1]
    f.write_text('{"changes": [{"kind": "teleport"}]}')
    with pytest.raises(FileFormatError, match=r"c\.json"):
        load_changes(f)


def test_describe_reads_like_a_diff(site: Project) -> None:
    assert (
        describe(ShiftStart(task="T8", hours=1), site)
        == "Install Window Frame (T8): earliest start +1 h"
    )
    assert describe(RobotCount(robot_type="R6", delta=-1), site) == "R6 Sprayer robots: 1 -> 0"
    assert describe(SetDuration(task="T6", hours=2), site) == "Drill Wall (T6): duration 0.5 -> 2 h"
