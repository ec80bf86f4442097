"""Projects read from an IfcWorkSchedule another tool wrote (IFC4 and IFC2X3), and bad files."""

from __future__ import annotations

from pathlib import Path

import pytest
from bimtest import TEMPLATES_YAML, Solved, by_identification, ifc2x3_model, ifc4_schedule

from sitetwin.bim._ifc import format_duration, ifcopenshell, parse_duration_hours, set_pset
from sitetwin.bim.errors import (
    IfcFileError,
    ScheduleCycleError,
    ScheduleError,
    UnsupportedSchemaError,
)
from sitetwin.bim.importer import import_model
from sitetwin.bim.mapping import Mapping
from sitetwin.domain.io import parse_document
from sitetwin.errors import FileFormatError, InputError


@pytest.fixture
def templates() -> Mapping:
    return Mapping.model_validate(parse_document(TEMPLATES_YAML))


def test_ifc4_schedule(tmp_path: Path, templates: Mapping) -> None:
    """Leaves become tasks, summaries expand, milestones are bridged, products kept."""
    model = tmp_path / "hand.ifc"
    ifc4_schedule(model)
    result = import_model(model, templates)
    project, link = result.project, result.link
    assert result.source == "schedule" and "'Construction'" in (result.schedule or "")
    # add_task numbers nested tasks after the parent: W.1, W.2
    assert list(project.tasks) == ["W.1", "W.2", "X"]
    assert project.tasks["W.1"].duration_hours == 0.25
    assert project.tasks["W.2"].duration_hours == 1.5
    assert project.tasks["X"].duration_hours == 0.5
    assert project.tasks["W.2"].after == ["W.1"]
    assert project.tasks["X"].after == ["W.1", "W.2"]  # via summary W and milestone M
    assert project.tasks["W.1"].requires == {"cargo": 1}
    assert project.tasks["W.2"].requires == {"high_payload": 1, "normal_gripper": 1}
    wall = next(iter(link.elements))
    assert link.elements[wall].ifc_class == "IfcWall"
    assert link.products == {"W.1": [wall], "W.2": [wall], "X": []}
    assert set(link.ifc_tasks) == {"W.1", "W.2", "X"}
    assert project.fleet == {"R1": 1, "R4": 1}


def test_fleet_argument_wins(tmp_path: Path, templates: Mapping) -> None:
    model = tmp_path / "hand.ifc"
    ifc4_schedule(model)
    assert import_model(model, templates, {"R1": 3, "R4": 2}).project.fleet == {"R1": 3, "R4": 2}


def test_ifc2x3_schedule(tmp_path: Path, templates: Mapping) -> None:
    model = tmp_path / "old.ifc"
    ifc2x3_model(model)
    result = import_model(model, templates)
    tasks = result.project.tasks
    assert list(tasks) == ["A1", "A2"]
    assert (tasks["A1"].duration_hours, tasks["A2"].duration_hours) == (0.25, 1.5)
    assert tasks["A2"].after == ["A1"]
    assert result.link.ifc_schema == "IFC2X3"
    (wall,) = result.link.products["A2"]
    assert result.link.elements[wall].ifc_class == "IfcWallStandardCase"


def test_cycle_names_file_and_entities(tmp_path: Path, templates: Mapping) -> None:
    model = tmp_path / "loop.ifc"
    ifc4_schedule(model, cycle=True)
    with pytest.raises(ScheduleCycleError) as info:
        import_model(model, templates)
    message = str(info.value)
    assert message.startswith(f"{model}: IfcRelSequence cycle") and "#" in message
    assert info.value.cycle[0] == info.value.cycle[-1]
    assert isinstance(info.value, InputError)


def test_other_sequence_types_are_refused(tmp_path: Path, templates: Mapping) -> None:
    model = tmp_path / "ss.ifc"
    ifc4_schedule(model, sequence_type="START_START")
    with pytest.raises(ScheduleError, match=r"IfcRelSequence .*START_START is not supported"):
        import_model(model, templates)


def test_requirements_are_needed(tmp_path: Path) -> None:
    """Without pset or mapping template a task cannot be planned: say which one."""
    model = tmp_path / "hand.ifc"
    ifc4_schedule(model)
    bare = Mapping.model_validate(
        {"robot_types": {"R1": {"capabilities": ["cargo"]}}, "templates": {}}
    )
    with pytest.raises(ScheduleError, match=r"#\d+ IfcTask 'W.1': no requirements"):
        import_model(model, bare)


def test_schedule_or_mapping_is_needed(tmp_path: Path) -> None:
    model = tmp_path / "old.ifc"
    ifc2x3_model(model, schedule=False)
    with pytest.raises(FileFormatError, match="no IfcWorkSchedule with tasks; give a mapping"):
        import_model(model)


def test_not_ifc_and_unsupported_schema(tmp_path: Path) -> None:
    junk = tmp_path / "notes.ifc"
    junk.write_text("these are not the droids\n")
    with pytest.raises(IfcFileError, match=r"notes.ifc: not an IFC file"):
        import_model(junk)
    old = tmp_path / "ancient.ifc"
    old.write_text(
        "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((''),'2;1');\n"
        "FILE_NAME('a','2000-01-01T00:00:00',(''),(''),'','','');\n"
        "FILE_SCHEMA(('IFC2X2_FINAL'));\nENDSEC;\nDATA;\nENDSEC;\nEND-ISO-10303-21;\n"
    )
    with pytest.raises(
        UnsupportedSchemaError, match=r"ancient.ifc: unsupported schema IFC2X2_FINAL"
    ):
        import_model(old)
    with pytest.raises(IfcFileError, match="no such file"):
        import_model(tmp_path / "missing.ifc")


@pytest.mark.parametrize(
    ("text", "hours"),
    [
        ("PT15M", 0.25),
        ("PT1H30M", 1.5),
        ("P1D", 24.0),
        ("P1W", 168.0),
        ("PT90S", 0.025),
        ("PT0,5H", 0.5),
    ],
)
def test_iso_durations(text: str, hours: float) -> None:
    assert parse_duration_hours(text) == pytest.approx(hours)


def test_iso_duration_errors_and_format() -> None:
    for bad in ("P1M", "P1Y", "1H", "PT", "P"):
        with pytest.raises(ValueError, match="duration"):
            parse_duration_hours(bad)
    assert parse_duration_hours("P1D", day_hours=8) == 8
    assert [format_duration(h) for h in (0.25, 1.5, 26, 0)] == ["PT15M", "PT1H30M", "PT26H", "PT0S"]


def test_bad_task_property_is_named(solved: Solved, tmp_path: Path) -> None:
    model = ifcopenshell.open(str(solved.schedule))
    task = by_identification(model, "T8")
    set_pset(model, task, "Pset_SiteTwinTask", {"Requires": "high_payload=lots"})
    path = tmp_path / "edited.ifc"
    model.write(str(path))
    with pytest.raises(ScheduleError) as info:
        import_model(path)
    message = str(info.value)
    assert message.startswith(f"{path}: #{task.id()} IfcTask 'T8': Pset_SiteTwinTask.Requires")
    assert "'high_payload=lots'" in message
