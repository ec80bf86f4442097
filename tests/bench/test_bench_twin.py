"""``sitetwin bench twin``: the sizes it builds, and a small run end to end (real server
process, real HTTP, real SQLite) writing both reports."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

from typer.testing import CliRunner

from sitetwin.bench.cli import bench_app
from sitetwin.bench.twin import TARGETS, bench_project, bench_scenario
from sitetwin.fleet.scenario import check_scenario
from sitetwin.twin.materials import materials_of


def test_the_default_site_is_300_tasks_and_50_robots() -> None:
    project = bench_project()
    assert len(project.tasks) == 300
    assert len(project.robots) == 50
    scenario = bench_scenario(project)
    check_scenario(scenario, project, [m.id for m in materials_of(project)])
    kinds = {d.kind for d in scenario.disruptions}
    assert kinds == {"material_delay", "task_slow", "robot_breakdown", "robot_repair"}
    assert scenario.operator


def test_small_sizes_keep_every_robot_type() -> None:
    project = bench_project(14, 7)
    assert len(project.tasks) == 14
    assert {r.type for r in project.robots} == {"R1", "R2", "R3", "R4", "R5", "R6", "R7"}
    check_scenario(bench_scenario(project), project, [m.id for m in materials_of(project)])


def test_a_small_bench_end_to_end(tmp_path: Path) -> None:
    out = tmp_path / "report"
    args = ["twin", "--out", str(out), "--tasks", "14", "--robots", "7", "--clients", "2"]
    args += ["--stream-speed", "7200", "--stream-seconds", "15", "--store-events", "50"]
    args += ["--time-limit", "2", "--burst-reports", "500"]
    done = CliRunner().invoke(bench_app, args)
    assert done.exit_code == 0, done.output
    report = json.loads((out / "report.json").read_text())
    assert report["ok"] is True
    assert report["run"]["complete"] and report["run"]["plans_checked"] >= 2
    assert report["run"]["plan_violations"] == []
    (stream,) = report["stream"]
    assert stream["every_client_in_order"] and stream["live_messages"] > 0
    assert set(report["measured"]) == set(TARGETS)
    assert report["command"].startswith("sitetwin bench twin --out ")
    assert report["settings"]["time_limit_s"] == 2 and "--time-limit 2" in report["command"]
    text = (out / "report.md").read_text()
    bars = [e for e in ET.parse(out / "targets.svg").getroot().iter() if e.get("class") == "figure"]
    assert len(bars) == len(TARGETS)
    assert "p95 event → SSE delivery, 2 clients, 7200x" in text and "while a replan runs" in text
    assert "plans, at most 2 s each" in text
