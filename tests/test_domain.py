"""Project model: loading, the paper catalogue, copies, and validation errors naming culprits."""

from __future__ import annotations

from itertools import pairwise
from pathlib import Path
from typing import Any

import pytest

from sitetwin.domain import (
    Project,
    dump_project,
    load_project,
    paper_case_study,
    paper_catalogue,
    parse_project,
)
from sitetwin.domain.io import load_fleet
from sitetwin.errors import (
    DependencyCycleError,
    FileFormatError,
    InputError,
    UncoverableTaskError,
    UnknownIdError,
    WindowError,
)

EXAMPLES = Path(__file__).parents[1] / "examples"


def small(**overrides: Any) -> dict[str, Any]:
    data: dict[str, Any] = {
        "name": "small",
        "robot_types": {"R1": {"capabilities": ["cargo"], "count": 1}},
        "tasks": {
            "A": {"duration_hours": 1, "requires": ["cargo"]},
            "B": {"duration_hours": 0.5, "requires": {"cargo": 1}, "after": ["A"]},
        },
    }
    data.update(overrides)
    return data


def test_example_files_are_the_built_in_catalogue_and_case_study() -> None:
    assert load_project(EXAMPLES / "paper.yaml") == paper_catalogue()
    assert load_project(EXAMPLES / "paper-case-study.yaml") == paper_case_study()


def test_case_study_has_the_papers_tasks_and_fleet() -> None:
    p = paper_case_study()
    assert len(p.tasks) == 18
    assert {t: p.count(t) for t in p.robot_types if p.count(t)} == {
        "R1": 2, "R2": 2, "R3": 1, "R6": 1, "R7": 1,
    }  # fmt: skip
    assert p.tasks["T9.2"].after == ["T3.2", "T8.2"]
    assert p.tasks["T9.2"].template == "T9"
    assert p.tasks["T9"].after == ["T3", "T8"]
    assert "T1.2" not in p.tasks


def test_capabilities_as_list_or_map_and_yaml_json_round_trip(tmp_path: Path) -> None:
    p = Project.model_validate(small())
    assert p.robot_types["R1"].capabilities == {"cargo": 1}
    for fmt in ("yaml", "json"):
        f = tmp_path / f"p.{fmt}"
        f.write_text(dump_project(p, fmt))
        assert load_project(f) == p


def test_per_type_duration_is_the_slowest_member() -> None:
    p = Project.model_validate(
        small(
            robot_types={
                "R1": {"capabilities": ["cargo"], "count": 1},
                "R2": {"capabilities": ["cargo"], "count": 1},
            },
            tasks={"A": {"duration_hours": 1, "requires": ["cargo"],
                         "duration_hours_by_type": {"R2": 1.5}}},
        )
    )  # fmt: skip
    assert p.tasks["A"].duration_for({"R1"}) == 1
    assert p.tasks["A"].duration_for({"R1", "R2"}) == 1.5


def test_fleet_given_separately(tmp_path: Path) -> None:
    f = tmp_path / "fleet.yaml"
    f.write_text("R1: 2\nR2: 1\nR3: 1\nR6: 1\nR7: 1\n")
    p = paper_catalogue().with_fleet(load_fleet(f))
    assert [r.id for r in p.robots] == ["R1-1", "R1-2", "R2-1", "R3-1", "R6-1", "R7-1"]
    assert not paper_catalogue().has_fleet
    f.write_text("R1: 2\n")
    with pytest.raises(UncoverableTaskError, match="high_payload"):
        paper_catalogue().with_fleet(load_fleet(f))


@pytest.mark.parametrize(
    ("overrides", "error", "field"),
    [
        (
            {"tasks": {"A": {"duration_hours": 1, "requires": ["cargo"], "after": ["Z"]}}},
            UnknownIdError,
            "tasks.A.after[0]",
        ),
        ({"conflicts": [["A", "Q"]]}, UnknownIdError, "conflicts[0][1]"),
        ({"fleet": {"R9": 1}}, UnknownIdError, "fleet.R9"),
        ({"robots_down": ["R1-7"]}, UnknownIdError, "robots_down[0]"),
        (
            {"tasks": {"A": {"duration_hours": 1, "requires": ["welding"]}}},
            UncoverableTaskError,
            "tasks.A.requires.welding",
        ),
        (
            {"tasks": {"A": {"duration_hours": 1, "requires": {"cargo": 2}}}},
            UncoverableTaskError,
            "tasks.A.requires.cargo",
        ),
        (
            {
                "tasks": {
                    "A": {"duration_hours": 2, "requires": ["cargo"]},
                    "B": {
                        "duration_hours": 1,
                        "requires": ["cargo"],
                        "after": ["A"],
                        "deadline_hours": 2.5,
                    },
                }
            },
            WindowError,
            "tasks.B.deadline_hours",
        ),
    ],
)
def test_semantic_errors_name_the_culprit(
    overrides: dict[str, Any], error: type[InputError], field: str
) -> None:
    with pytest.raises(error) as info:
        Project.model_validate(small(**overrides))
    assert info.value.field == field
    assert field in str(info.value)


def test_cycle_is_printed() -> None:
    preds = {"A": ["C"], "B": ["A"], "C": ["B"]}
    tasks = {t: {"duration_hours": 1, "requires": ["cargo"], "after": p} for t, p in preds.items()}
    with pytest.raises(DependencyCycleError) as info:
        Project.model_validate(small(tasks=tasks))
    cycle = info.value.cycle
    assert cycle[0] == cycle[-1]
    assert set(cycle) == {"A", "B", "C"}
    for before, after in pairwise(cycle):
        assert before in preds[after], "each arrow must be a real precedence"
    assert " -> ".join(cycle) in str(info.value)


def test_window_error_names_the_chain() -> None:
    tasks = {
        "A": {"duration_hours": 2, "requires": ["cargo"], "release_hours": 1},
        "B": {"duration_hours": 1, "requires": ["cargo"], "after": ["A"], "deadline_hours": 3.5},
    }
    with pytest.raises(WindowError, match=r"earliest finish is 4 h \(via A -> B\)"):
        Project.model_validate(small(tasks=tasks))


@pytest.mark.parametrize(
    ("text", "line", "field"),
    [
        ("name: x\nrobot_types: {R1: {capabilities: [cargo], count: 1}}\ntasks:\n"
         "  A: {duration_hours: 0, requires: [cargo]}\n", 4, "tasks.A.duration_hours"),
        ("name: x\nrobot_types: {R1: {capabilities: [cargo], count: -1}}\ntasks: {}\n",
         2, "robot_types.R1.count"),
        ("name: x\nrobot_types: {R1: {capabilities: [cargo], count: 1}}\ntasks:\n"
         "  A: {duration_hours: 1, requires: [cargo], colour: red}\n", 4, "tasks.A.colour"),
        ("name: x\nrobot_types: {R1: {capabilities: [cargo], count: 1}}\ntasks:\n"
         "  A: {duration_hours: 1, requires: [cargo]}\n  B: {duration_hours: 1, requires: [cargo],"
         " after: [Q]}\n", 5, "tasks.B.after[0]"),
        ("name: x\ntasks: [unclosed\n", 3, None),
    ],
)  # fmt: skip
def test_malformed_files_report_line_and_field(text: str, line: int, field: str | None) -> None:
    with pytest.raises(FileFormatError) as info:
        parse_project(text, "site.yaml")
    assert info.value.line == line
    assert info.value.field == field
    assert str(info.value).startswith(f"site.yaml:{line}: ")
    assert "\n" not in str(info.value)


def test_malformed_json_reports_line(tmp_path: Path) -> None:
    f = tmp_path / "p.json"
    f.write_text('{\n "name": "x",\n "tasks": {,}\n}')
    with pytest.raises(FileFormatError) as info:
        load_project(f)
    assert info.value.line == 3


def test_missing_file_and_non_mapping(tmp_path: Path) -> None:
    with pytest.raises(FileFormatError, match="no such file"):
        load_project(tmp_path / "nope.yaml")
    f = tmp_path / "list.yaml"
    f.write_text("- a\n- b\n")
    with pytest.raises(FileFormatError, match="mapping"):
        load_project(f)
