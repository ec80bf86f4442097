"""Tasks generated from elements: the demo building + mapping is the paper's case study."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from bimtest import DEMO, MAPPING, SCRIPT, add_element, ifc2x3_model

from sitetwin.bim.errors import ScheduleCycleError, UnmappedElementError
from sitetwin.bim.importer import ImportResult, import_model
from sitetwin.bim.mapping import Mapping, load_mapping
from sitetwin.domain import copy_groups, paper_case_study, paper_catalogue
from sitetwin.errors import FileFormatError


def test_demo_building_is_the_case_study(demo_import: ImportResult) -> None:
    """Same ids, templates, durations, requirements, precedences, robot types and fleet."""
    project, paper = demo_import.project, paper_case_study()
    assert demo_import.source == "elements"
    assert set(project.tasks) == set(paper.tasks)
    for tid, task in project.tasks.items():
        assert task.model_copy(update={"description": ""}) == paper.tasks[tid], tid
    assert project.robot_types == paper.robot_types
    assert project.fleet == paper.fleet
    assert project.capabilities == paper.capabilities


def test_groups_follow_elements(demo_import: ImportResult) -> None:
    """One task group per element; the two windows are copies with ids T8 / T8.2."""
    link = demo_import.link
    names = {gid: ref.name for gid, ref in link.elements.items()}
    by_element: dict[str | None, set[str]] = {}
    for tid, gids in link.products.items():
        assert len(gids) == 1
        by_element.setdefault(names[gids[0]], set()).add(tid)
    assert by_element == {
        "Wall A": {"T6", "T13"},
        "Conduit run C1": {"T1", "T7", "T12"},
        "Window 1": {"T2", "T3", "T8", "T9"},
        "Window 2": {"T2.2", "T3.2", "T8.2", "T9.2"},
        "Supply duct D1": {"T4", "T5", "T10", "T11"},
        "Level 0": {"T14"},
    }
    assert demo_import.project.tasks["T9.2"].template == "T9"
    assert demo_import.project.tasks["T9.2"].description == "IfcWindow Window 2"


def test_mapping_templates_are_the_paper_catalogue() -> None:
    mapping = load_mapping(MAPPING)
    catalogue = paper_catalogue()
    assert set(mapping.templates) == set(catalogue.tasks)
    for key, template in mapping.templates.items():
        task = catalogue.tasks[key]
        assert (template.name, template.duration_hours, template.requires) == (
            task.name,
            task.duration_hours,
            task.requires,
        )
    assert mapping.robot_types == catalogue.robot_types


def test_checked_in_demo_building_is_up_to_date(tmp_path: Path) -> None:
    """The script is deterministic and the committed file is its output."""
    out = tmp_path / "demo.ifc"
    proc = subprocess.run(
        [sys.executable, str(SCRIPT), "-o", str(out)], capture_output=True, text=True, timeout=60
    )
    assert proc.returncode == 0, proc.stderr
    assert out.read_bytes() == DEMO.read_bytes()
    assert DEMO.stat().st_size < 20_000


def test_more_elements_more_groups(tmp_path: Path) -> None:
    """A third window is a third copy of the window group, numbered like copy_groups."""
    model = tmp_path / "three-windows.ifc"
    add_element(DEMO, model, "IfcWindow", "Window 3")
    project = import_model(model, MAPPING).project
    paper = paper_catalogue()
    expected = copy_groups(
        paper,
        [
            ("T1", "T6", "T7", "T12", "T13"),
            ("T2", "T3", "T8", "T9"),
            ("T4", "T5", "T10", "T11"),
            ("T14",),
        ],
        [1, 3, 1, 1],
        project.fleet or {},
        name=project.name,
    )
    assert {t: (x.after, x.template) for t, x in project.tasks.items()} == {
        t: (x.after, x.template) for t, x in expected.tasks.items()
    }


def test_unmapped_class_is_named(tmp_path: Path) -> None:
    model = tmp_path / "with-slab.ifc"
    add_element(DEMO, model, "IfcSlab", "Floor")
    with pytest.raises(UnmappedElementError) as info:
        import_model(model, MAPPING)
    message = str(info.value)
    assert message.startswith(str(model))
    assert "IfcSlab" in message and "'Floor'" in message and "\n" not in message
    assert info.value.ifc_class == "IfcSlab"
    ignoring = load_mapping(MAPPING).model_copy(update={"ignore": ["IfcSlab"]})
    assert len(import_model(model, ignoring).project.tasks) == 18


def test_type_rules_and_ifc2x3(tmp_path: Path) -> None:
    """IFC2X3 models map too; ``type`` picks flow segments by their type object."""
    model = tmp_path / "old.ifc"
    ifc2x3_model(model, schedule=False)
    mapping = Mapping.model_validate(
        {
            **load_mapping(MAPPING).model_dump(exclude={"elements"}, by_alias=True),
            "elements": [
                {"class": "IfcWall", "tasks": {"T6": [], "T13": []}},
                {"class": "IfcWindow", "tasks": {"T2": [], "T8": ["T2"]}},
                {"class": "IfcDuctSegment", "tasks": {"T4": []}},  # not in IFC2X3: skipped
                {"class": "IfcFlowSegment", "type": "IfcDuctSegmentType", "tasks": {"T5": []}},
            ],
        }
    )
    result = import_model(model, mapping)
    assert result.link.ifc_schema == "IFC2X3"
    assert list(result.project.tasks) == ["T6", "T13", "T2", "T8", "T5"]
    assert result.project.tasks["T8"].after == ["T2"]


def test_mapping_cycle_names_elements() -> None:
    """A relation loop (wall after conduit after wall) is a cycle error naming the elements."""
    data = load_mapping(MAPPING).model_dump(by_alias=True)
    data["elements"][0]["tasks"]["T6"] = ["connected:T7"]
    with pytest.raises(ScheduleCycleError) as info:
        import_model(DEMO, Mapping.model_validate(data))
    assert "'Wall A'" in str(info.value) and "'Conduit run C1'" in str(info.value)
    assert set(info.value.cycle) >= {"T6", "T7"}


@pytest.mark.parametrize(
    ("edit", "needle"),
    [
        ('T7: [T1, "connected:T6"]', "elements"),
        ('T7: [T1, "nearby:T6"]', "unknown relation 'nearby'"),
        ("T7: [T1, T99]", "unknown template 'T99'"),
        ("T7: [T1, T6]", "'T6' is not a task of this rule"),
    ],
)
def test_bad_mapping_files_name_line_and_field(tmp_path: Path, edit: str, needle: str) -> None:
    text = MAPPING.read_text().replace('T7: [T1, "connected:T6"]', edit)
    path = tmp_path / "map.yaml"
    path.write_text(text)
    if needle == "elements":  # the unchanged mapping loads
        assert load_mapping(path).elements
        return
    with pytest.raises(FileFormatError) as info:
        load_mapping(path)
    message = str(info.value)
    assert message.startswith(f"{path}:") and needle in message, message
    assert "elements[1].tasks.T7" in message
