"""The ``sitetwin`` command as a user runs it: a real process, JSON output, exit codes 0/1/2."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from sitetwin.domain import load_plan, paper_case_study
from sitetwin.plan.check import assert_valid

ROOT = Path(__file__).parents[1]
CASE_STUDY = ROOT / "examples" / "paper-case-study.yaml"
SITETWIN = Path(sys.executable).parent / "sitetwin"


def run(*args: str | Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "COLUMNS": "200"}
    return subprocess.run(
        [str(SITETWIN), *map(str, args)], capture_output=True, text=True, env=env, timeout=120
    )


@pytest.fixture(scope="module")
def plan_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    proc = run("solve", CASE_STUDY, "--json", "--workers", "1", "--seed", "1")
    assert proc.returncode == 0, proc.stderr
    path = tmp_path_factory.mktemp("plan") / "plan.json"
    path.write_text(proc.stdout)
    return path


def test_solve_json(plan_file: Path) -> None:
    out: dict[str, Any] = json.loads(plan_file.read_text())
    assert out["status"] == "optimal"
    assert out["makespan_hours"] == 5.25
    assert out["objective"] == pytest.approx(out["bound"])
    assert out["wall_s"] > 0
    assert {"id", "start_hours", "end_hours", "robots"} <= set(out["tasks"][0])
    assert_valid(paper_case_study(), load_plan(plan_file))


def test_solve_prints_table_gantt_and_svg(tmp_path: Path) -> None:
    svg = tmp_path / "plan.svg"
    proc = run("solve", CASE_STUDY, "--gantt", svg, "--lexicographic")
    assert proc.returncode == 0, proc.stderr
    assert "Install Window Frame" in proc.stdout
    assert "R2-1 |" in proc.stdout
    assert "status optimal, makespan 5.25 h" in proc.stdout
    assert svg.read_text().startswith("<svg")


def test_replan_with_paper_changes(plan_file: Path, tmp_path: Path) -> None:
    changes = tmp_path / "late.json"
    changes.write_text(json.dumps({"changes": [{"constraint_type": 3, "parameters": ["T11", 5]}]}))
    proc = run(
        "replan", CASE_STUDY, "--plan", plan_file, "--at", "0.2", "--changes", changes,
        "--json", "--workers", "1",
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["status"] == "optimal"
    t11 = next(t for t in out["tasks"] if t["id"] == "T11")
    assert t11["start_hours"] >= 5
    assert "T11" in out["changed"]
    old = {t["id"]: t for t in json.loads(plan_file.read_text())["tasks"]}
    for task in out["tasks"]:
        if old[task["id"]]["start_hours"] <= 0.2:
            assert task == old[task["id"]]


def test_check_accepts_a_valid_plan_and_lists_violations(plan_file: Path, tmp_path: Path) -> None:
    proc = run("check", CASE_STUDY, plan_file)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("ok: 18 tasks")
    data = json.loads(plan_file.read_text())
    data["tasks"][-1]["start_hours"] = 0
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(data))
    proc = run("check", CASE_STUDY, bad)
    assert proc.returncode == 1
    assert "violation" in proc.stdout


def test_infeasible_exits_1(tmp_path: Path) -> None:
    project = tmp_path / "tight.yaml"
    project.write_text(
        "robot_types: {R1: {capabilities: [cargo], count: 1}}\n"
        "tasks:\n"
        "  A: {duration_hours: 1, requires: [cargo], deadline_hours: 1}\n"
        "  B: {duration_hours: 1, requires: [cargo], deadline_hours: 1}\n"
    )
    proc = run("solve", project)
    assert proc.returncode == 1
    assert "infeasible" in proc.stderr


def _write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


BAD_PROJECTS = {
    "unknown-id.yaml": (
        "robot_types: {R1: {capabilities: [cargo], count: 1}}\n"
        "tasks: {A: {duration_hours: 1, requires: [cargo], after: [Z]}}\n",
        "tasks.A.after[0]",
    ),
    "cycle.yaml": (
        "robot_types: {R1: {capabilities: [cargo], count: 1}}\n"
        "tasks:\n  A: {duration_hours: 1, requires: [cargo], after: [B]}\n"
        "  B: {duration_hours: 1, requires: [cargo], after: [A]}\n",
        "dependency cycle",
    ),
    "uncoverable.yaml": (
        "robot_types: {R1: {capabilities: [cargo], count: 1}}\n"
        "tasks: {A: {duration_hours: 1, requires: [welding]}}\n",
        "welding",
    ),
    "duration.yaml": (
        "robot_types: {R1: {capabilities: [cargo], count: 1}}\n"
        "tasks: {A: {duration_hours: -1, requires: [cargo]}}\n",
        "tasks.A.duration_hours",
    ),
    "window.yaml": (
        "robot_types: {R1: {capabilities: [cargo], count: 1}}\n"
        "tasks: {A: {duration_hours: 2, requires: [cargo], release_hours: 1, deadline_hours: 2}}\n",
        "tasks.A.deadline_hours",
    ),
    "malformed.yaml": ("tasks: [\n", "malformed.yaml:2"),
    "malformed.json": ('{"tasks": }', "malformed.json:1"),
    "negative-count.yaml": (
        "robot_types: {R1: {capabilities: [cargo], count: -2}}\ntasks: {}\n",
        "robot_types.R1.count",
    ),
}


@pytest.mark.parametrize("name", sorted(BAD_PROJECTS))
def test_bad_project_exits_2_with_one_line(tmp_path: Path, name: str) -> None:
    text, expected = BAD_PROJECTS[name]
    proc = run("solve", _write(tmp_path, name, text))
    assert proc.returncode == 2
    assert expected in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "Traceback" not in proc.stderr + proc.stdout


@pytest.mark.parametrize(
    ("changes", "expected"),
    [
        ('{"changes": [{"constraint_type": 4, "parameters": ["R9", 1]}]}', "R9"),
        ('{"changes": [{"constraint_type": 1, "parameters": ["T9", "T3", "+"]}]}', "cycle"),
        ('{"changes": [{"constraint_type": 4, "parameters": ["R1", -5]}]}', "cannot remove 5"),
        ('{"changes": [{"kind": "duration", "task": "T1", "hours": 0}]}', "greater than 0"),
        ("not json", "bad.json:1"),
    ],
)
def test_bad_changes_exit_2(plan_file: Path, tmp_path: Path, changes: str, expected: str) -> None:
    bad = _write(tmp_path, "bad.json", changes)
    proc = run("replan", CASE_STUDY, "--plan", plan_file, "--at", "1", "--changes", bad)
    assert proc.returncode == 2, proc.stdout
    assert expected in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr


@pytest.mark.parametrize(
    "args",
    [
        ["solve", "missing.yaml"],
        ["solve", str(CASE_STUDY), "--time-limit", "-1"],
        ["solve", str(CASE_STUDY), "--bogus"],
        ["replan", str(CASE_STUDY), "--plan", str(CASE_STUDY), "--at", "1"],
        ["replan", str(CASE_STUDY), "--plan", "nope.json", "--at", "-1"],
        ["check", str(CASE_STUDY), "nope.json"],
    ],
)
def test_bad_arguments_exit_2(args: list[str]) -> None:
    proc = run(*args)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "Traceback" not in proc.stderr


def test_reading_a_message_loads_neither_the_solver_nor_the_benches_nor_the_robot_bus() -> None:
    """Sub-commands are imported when they run, so ``nl parse`` starts fast."""
    code = (
        "import sys\n"
        "from sitetwin.cli import main\n"
        "sys.argv = ['sitetwin', 'nl', 'parse', 'wiring will take twice as long', '--json']\n"
        "try:\n"
        "    main()\n"
        "finally:\n"
        "    heavy = ('ortools', 'sitetwin.solver', 'sitetwin.bench', 'paho', 'ifcopenshell')\n"
        "    print(sorted(m for m in heavy if m in sys.modules), file=sys.stderr)\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert json.loads(proc.stdout)["changes"] == [{"constraint_type": 2, "parameters": ["T12", 4]}]
    assert proc.stderr.strip() == "[]"
