"""Shared helpers of the BIM tests: paths, the CLI as a process, hand-made IFC files.

The hand-made files are built with the same ifcopenshell the product uses, the way another
BIM tool would write them (IFC4 with the sequence API, IFC2X3 entity by entity), so import is
tested against files sitetwin did not write itself.
"""

from __future__ import annotations

import os
import subprocess
import sys
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from typing import Any

from sitetwin.bim._ifc import ifcopenshell
from sitetwin.bim.importer import ImportResult
from sitetwin.domain.models import Plan

ROOT = Path(__file__).parents[2]
EXAMPLES = ROOT / "examples"
DEMO = EXAMPLES / "demo-building.ifc"
MAPPING = EXAMPLES / "demo-mapping.yaml"
CASE_STUDY = EXAMPLES / "paper-case-study.yaml"
SCRIPT = ROOT / "scripts" / "make_demo_building.py"
SITETWIN = Path(sys.executable).parent / "sitetwin"

Entity = Any

START = datetime(2025, 1, 6, 8, 0)
"""Plan hour 0 of the exported schedules."""
CREATED = datetime(2025, 1, 6, 7, 0)


@dataclass(frozen=True)
class Solved:
    """The demo building imported, solved and exported (the ``solved`` fixture)."""

    imported: ImportResult
    plan: Plan
    schedule: Path
    """The plan exported into a copy of the demo building (do not modify: copy it)."""


TEMPLATES_YAML = """
robot_types:
  R1: {name: Cargo robot, capabilities: [cargo]}
  R4: {name: Heavy manipulator, capabilities: [high_payload, normal_gripper]}
fleet: {R1: 1, R4: 1}
templates:
  move: {name: Move Material, duration_hours: 0.25, requires: [cargo]}
  install: {name: Install Element, duration_hours: 1.0, requires: [high_payload, normal_gripper]}
"""
"""A mapping that only gives requirements to schedule tasks named like its templates."""


def run(*args: str | Path) -> subprocess.CompletedProcess[str]:
    """``sitetwin ...`` as a user runs it."""
    env = {**os.environ, "COLUMNS": "200"}
    return subprocess.run(
        [str(SITETWIN), *map(str, args)], capture_output=True, text=True, env=env, timeout=120
    )


def _guid() -> str:
    return str(ifcopenshell.guid.new())


def ifc4_schedule(path: Path, *, cycle: bool = False, sequence_type: str = "FINISH_START") -> None:
    """An IFC4 model with a wall and a schedule as a BIM tool writes it.

    Summary task "Wall works" holds: "Move Material" (PT15M) -> "Install Element" (P0DT1H30M),
    then a milestone "Wall done" (zero length) before "Move Material" #2 (PT30M). The wall
    is the output of the install task and the input of the first move. ``cycle`` adds a
    sequence from the last task back to the first.
    """
    f = ifcopenshell.api.project.create_file(version="IFC4")
    ifcopenshell.api.root.create_entity(f, ifc_class="IfcProject", name="Hand-made")
    wall = ifcopenshell.api.root.create_entity(f, ifc_class="IfcWall", name="Wall 1")
    ws = ifcopenshell.api.sequence.add_work_schedule(
        f, name="Construction", start_time="2025-01-06T08:00:00"
    )
    summary = ifcopenshell.api.sequence.add_task(
        f, work_schedule=ws, name="Wall works", identification="W"
    )
    move = ifcopenshell.api.sequence.add_task(f, parent_task=summary, name="Move Material")
    install = ifcopenshell.api.sequence.add_task(f, parent_task=summary, name="Install Element")
    done = ifcopenshell.api.sequence.add_task(
        f, work_schedule=ws, name="Wall done", identification="M"
    )
    done.IsMilestone = True
    move2 = ifcopenshell.api.sequence.add_task(
        f, work_schedule=ws, name="Move Material", identification="X"
    )
    for task, duration in (
        (move, "PT15M"),
        (install, "P0DT1H30M"),
        (done, "PT0S"),
        (move2, "PT30M"),
    ):
        time = ifcopenshell.api.sequence.add_task_time(f, task=task)
        time.ScheduleDuration = duration
    pairs = [(move, install), (summary, done), (done, move2)]
    if cycle:
        pairs.append((move2, move))
    for a, b in pairs:
        f.create_entity(
            "IfcRelSequence",
            GlobalId=_guid(),
            RelatingProcess=a,
            RelatedProcess=b,
            SequenceType=sequence_type,
        )
    ifcopenshell.api.sequence.assign_product(f, relating_product=wall, related_object=install)
    ifcopenshell.api.sequence.assign_process(f, relating_process=move, related_object=wall)
    f.write(str(path))


def ifc2x3_model(path: Path, *, schedule: bool = True) -> None:
    """An IFC2X3 model: a standard-case wall, a window, a duct as IfcFlowSegment + type.

    With ``schedule``, an IfcWorkSchedule of two tasks (TaskId A1, A2) with durations in
    seconds (IfcScheduleTimeControl via IfcRelAssignsTasks), A1 -> A2, A2 building the wall.
    """
    f = ifcopenshell.file(schema="IFC2X3")
    person = f.createIfcPerson(None, "Doe", "Jane")
    org = f.createIfcOrganization(None, "ACME")
    app = f.createIfcApplication(org, "1.0", "Hand", "hand")
    history = f.createIfcOwnerHistory(
        f.createIfcPersonAndOrganization(person, org), app, None, "ADDED", None, None, None, 0
    )
    f.createIfcProject(_guid(), history, "Old model")
    wall = f.createIfcWallStandardCase(_guid(), history, "Wall 2x3")
    f.createIfcWindow(_guid(), history, "Window 2x3")
    duct = f.createIfcFlowSegment(_guid(), history, "Duct 2x3")
    duct_type = f.createIfcDuctSegmentType(
        _guid(), history, "Rect duct", PredefinedType="RIGIDSEGMENT"
    )
    f.createIfcRelDefinesByType(_guid(), history, None, None, [duct], duct_type)
    if not schedule:
        f.write(str(path))
        return
    now = f.createIfcDateAndTime(
        f.createIfcCalendarDate(6, 1, 2025), f.createIfcLocalTime(8, 0, 0.0)
    )
    ws = f.createIfcWorkSchedule(
        _guid(), history, "Old schedule", None, None, "WS1", now, None, None, None, None, now
    )
    a1 = f.createIfcTask(_guid(), history, "Move Material", None, None, "A1", None, None, False)
    a2 = f.createIfcTask(_guid(), history, "Install Element", None, None, "A2", None, None, False)
    for task, seconds in ((a1, 900.0), (a2, 5400.0)):
        control = f.createIfcScheduleTimeControl(_guid(), history, ScheduleDuration=seconds)
        f.createIfcRelAssignsTasks(_guid(), history, None, None, [task], None, ws, control)
    f.createIfcRelSequence(_guid(), history, None, None, a1, a2, 0.0, "FINISH_START")
    f.createIfcRelAssignsToProduct(_guid(), history, None, None, [a2], None, wall)
    f.write(str(path))


def add_element(src: Path, dst: Path, ifc_class: str, name: str) -> None:
    """A copy of a model with one more element."""
    f = ifcopenshell.open(str(src))
    ifcopenshell.api.root.create_entity(f, ifc_class=ifc_class, name=name)
    f.write(str(dst))


def by_identification(model: Any, ident: str) -> Entity:
    return next(t for t in model.by_type("IfcTask") if t.Identification == ident)
