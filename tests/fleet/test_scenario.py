"""Scenario files: what they say, and typed errors that name the field when they are wrong."""

from __future__ import annotations

from pathlib import Path

import pytest

from sitetwin.domain import paper_case_study
from sitetwin.errors import FileFormatError, InvalidValueError, UnknownIdError
from sitetwin.fleet.scenario import (
    MaterialDelay,
    RobotBreakdown,
    Scenario,
    TaskSlow,
    check_scenario,
    load_scenario,
    parse_scenario,
)

GOOD = """
seed: 7
disruptions:
  - {at: 1.0, kind: robot_breakdown, robot: R2-1}
  - {at: 0.5, kind: task_slow, task: T10, factor: 1.5}
  - {at: 0.0, kind: material_delay, material: M-T5, until: 1.5}
operator:
  - {at: 1.0, text: "Installing the window frame will take 2 hours."}
  - {at: 2.0, changes: [{kind: duration, task: T13, hours: 1.5}]}
"""
MATERIALS = ["M-T1", "M-T5"]


def test_a_scenario_file_reads_into_typed_disruptions(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    s = load_scenario(path)
    assert s == parse_scenario(GOOD)
    assert s.seed == 7
    assert s.disruptions == [
        RobotBreakdown(at=1.0, robot="R2-1"),
        TaskSlow(at=0.5, task="T10", factor=1.5),
        MaterialDelay(at=0.0, material="M-T5", until=1.5),
    ]
    assert s.operator[0].text and s.operator[1].changes[0].kind == "duration"
    check_scenario(s, paper_case_study(), MATERIALS)
    assert parse_scenario("") == Scenario()


@pytest.mark.parametrize(
    ("text", "field", "line"),
    [
        ("disruptions:\n  - {at: 1, kind: robot_breakdown, robt: R1-1}\n", "disruptions[0]", 2),
        ("disruptions:\n  - {at: -1, kind: robot_repair, robot: R1-1}\n", "disruptions[0]", 2),
        ("disruptions:\n  - {at: 1, kind: meteor, robot: R1-1}\n", "disruptions[0]", 2),
        (
            "operator:\n  - {at: 1, text: hi, changes: [{kind: robot_up, robot: R1-1}]}\n",
            "operator[0]",
            2,
        ),
        ("seed: 1\nsurprise: true\n", "surprise", 2),
    ],
)
def test_a_malformed_scenario_names_the_field(text: str, field: str, line: int) -> None:
    with pytest.raises(FileFormatError) as e:
        parse_scenario(text, "bad.yaml")
    assert e.value.field is not None and e.value.field.startswith(field)
    assert e.value.line == line
    assert str(e.value).startswith(f"bad.yaml:{line}: {e.value.field}")


def test_broken_yaml_and_missing_files_are_file_errors(tmp_path: Path) -> None:
    with pytest.raises(FileFormatError) as e:
        parse_scenario("disruptions: [\n  {at: 1\n", "broken.yaml")
    assert e.value.line is not None
    with pytest.raises(FileFormatError, match="no such file"):
        load_scenario(tmp_path / "missing.yaml")


@pytest.mark.parametrize(
    ("entry", "error", "field"),
    [
        ("{at: 1, kind: robot_breakdown, robot: R9-9}", UnknownIdError, "disruptions[0].robot"),
        ("{at: 1, kind: task_slow, task: T99, factor: 2}", UnknownIdError, "disruptions[0].task"),
        (
            "{at: 1, kind: material_delay, material: M-X, until: 2}",
            UnknownIdError,
            "disruptions[0].material",
        ),
        (
            "{at: 2, kind: material_delay, material: M-T1, until: 1}",
            InvalidValueError,
            "disruptions[0].until",
        ),
    ],
)
def test_a_scenario_about_things_the_project_lacks_is_refused(
    entry: str, error: type[Exception], field: str
) -> None:
    s = parse_scenario(f"disruptions:\n  - {entry}\n")
    with pytest.raises(error) as e:
        check_scenario(s, paper_case_study(), MATERIALS)
    assert getattr(e.value, "field", None) == field
