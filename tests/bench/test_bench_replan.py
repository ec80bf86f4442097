"""``sitetwin bench replan``: one change on a small site, replanned at T_R, every record
consistent (plan checked, frozen work kept, the change honoured), and the checks biting."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from typer.testing import CliRunner

from sitetwin.bench.cli import bench_app
from sitetwin.bench.replan import (
    CHANGES,
    base_plan,
    build_replan,
    change_failures,
    moved,
    timed_replan,
)
from sitetwin.bench.scale import MeasuredResult
from sitetwin.domain.models import Assignment, Plan
from sitetwin.plan.check import check
from sitetwin.plan.frozen import frozen_tasks
from sitetwin.solver import SolveOptions

TASKS, ROBOTS, AT = 40, 10, 1.5
OPTIONS = SolveOptions(time_limit_s=2, workers=2)


@pytest.mark.parametrize("site", ["twin", "site"])
@pytest.mark.parametrize("change", CHANGES)
def test_a_replan_keeps_frozen_work_and_honours_the_change(site: str, change: str) -> None:
    problem = build_replan(site, TASKS, ROBOTS, 0, change, AT, 3.0, OPTIONS)
    assert problem.previous is not None and problem.at_hours == AT
    _, base = base_plan(site, TASKS, ROBOTS, 0, 3.0, OPTIONS.workers)
    assert problem.previous == base.plan
    frozen = frozen_tasks(problem.project, problem.previous, AT)
    assert len(frozen) == problem.meta["frozen"] > 0
    result = timed_replan(problem.project, OPTIONS, previous=problem.previous, at_hours=AT)
    assert result.plan is not None
    plan, old = result.plan.by_id, problem.previous.by_id
    assert check(problem.project, result.plan, previous=problem.previous, at_hours=AT) == []
    assert all(plan[t] == old[t] for t in frozen)
    c = problem.meta["change"]
    if c["kind"] == "duration":
        a = plan[c["task"]]
        assert a.end_hours - a.start_hours == pytest.approx(c["hours"])
        assert c["hours"] > old[c["task"]].end_hours - old[c["task"]].start_hours
    elif c["kind"] == "earliest_start":
        assert plan[c["task"]].start_hours >= c["hours"] > old[c["task"]].start_hours
    else:
        assert c["kind"] == "robot_down"
        assert any(c["robot"] in old[t].robots for t in old if t not in frozen)
        assert all(c["robot"] not in a.robots for t, a in plan.items() if t not in frozen)
    assert change_failures(problem, result.plan) == []
    assert isinstance(result, MeasuredResult)
    meta = result.meta
    assert meta["checked"] and meta["frozen_moved"] == 0
    assert meta["tasks_moved"] >= 1 and meta["robots_changed"] >= 1
    assert meta["to_checked_plan_s"] >= meta["replan_s"] > 0
    # The plan before the change does not honour it: the check must say so.
    assert change_failures(problem, problem.previous)


def test_moved_counts_tasks_and_robots() -> None:
    a = Assignment(id="A", start_hours=0, end_hours=1, robots=["R1-1"])
    b = Assignment(id="B", start_hours=1, end_hours=2, robots=["R1-1"])
    before = Plan(tasks=[a, b])
    after = Plan(tasks=[a, b.model_copy(update={"robots": ["R1-2"], "start_hours": 1.5})])
    assert moved(before, after, {"A"}) == {
        "tasks_moved": 1,
        "tasks_retimed": 1,
        "tasks_reassigned": 1,
        "robots_changed": 2,
        "frozen_moved": 0,
    }
    assert moved(before, before, set())["tasks_moved"] == 0


def test_replan_command_writes_consistent_records(tmp_path: Path) -> None:
    out = tmp_path / "replan"
    args = ["replan", "--tasks", str(TASKS), "--robots", str(ROBOTS), "--sites", "site"]
    args += ["--time-limit", "2", "--plan-time-limit", "3", "--at", "1.5", "--out", str(out)]
    result = CliRunner().invoke(bench_app, args)
    assert result.exit_code == 0, result.output
    data = json.loads((out / "report.json").read_text())
    assert data["ok"] and data["failed"] == []
    assert data["command"].startswith("sitetwin bench replan --tasks 40 --robots 10")
    rows = data["replan"]
    assert [r["change_kind"] for r in rows] == list(CHANGES)
    for r in rows:
        assert r["checked"] and r["failures"] == [] and r["frozen_moved"] == 0
        assert r["status"] in ("optimal", "feasible")
        assert r["to_checked_plan_s"] >= r["replan_s"] > 0
        assert r["at_hours"] == AT and r["frozen"] > 0 and r["tasks_moved"] >= 1
        assert r["base_makespan_h"] > AT + 0.5
    assert len({r["base_objective"] for r in rows}) == 1  # one plan before every change
    md = (out / "report.md").read_text()
    assert "## Replans" in md and md.count("| ok |") == 3
    svg = ET.parse(out / "replan.svg").getroot()
    bars = svg.findall(".//{http://www.w3.org/2000/svg}rect[@class='figure']")
    assert len(bars) == 3
    titles = [b.findtext("{http://www.w3.org/2000/svg}title") or "" for b in bars]
    assert [t.split(":")[0] for t in titles] == ["site"] * 3
    assert "down" in titles[1] and titles[0].endswith(" s")
    assert {"times.svg", "gaps.svg"} <= {p.name for p in out.iterdir()}


def test_replan_command_rejects_unknown_changes(tmp_path: Path) -> None:
    args = ["replan", "--changes", "duration,flood", "--out", str(tmp_path)]
    result = CliRunner().invoke(bench_app, args)
    assert result.exit_code == 2
    assert not (tmp_path / "report.json").exists()
