"""``sitetwin bench paper`` as a user runs it: a real process, parallel workers, reports."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import pytest

from sitetwin.domain import load_plan, load_project
from sitetwin.plan.check import check

SITETWIN = Path(sys.executable).parent / "sitetwin"
SVG = "{http://www.w3.org/2000/svg}"


def run(*args: str | Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "COLUMNS": "200"}
    return subprocess.run(
        [str(SITETWIN), "bench", "paper", *map(str, args)],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )


@pytest.fixture(scope="module")
def all_families(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("bench") / "tmp"
    proc = run(
        "--n", "4", "--family", "all", "--jobs", "2", "--workers", "1", "--time-limit", "3",
        "--out", out, "--save-plans",
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert "seconds per solve" in proc.stdout
    return out


@pytest.fixture(scope="module")
def compared(tmp_path_factory: pytest.TempPathFactory) -> Path:
    pytest.importorskip("sitetwin.solver.bigm", reason="the big-M reference solver is not here")
    out = tmp_path_factory.mktemp("compare")
    proc = run(
        "--family", "original", "--n", "2", "--seed", "25", "--time-limit", "10",
        "--compare", "bigm", "--out", out,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    return out


def _report(out: Path) -> dict[str, Any]:
    data: dict[str, Any] = json.loads((out / "report.json").read_text())
    return data


def test_json_records_all_pass_the_checker(all_families: Path) -> None:
    report = _report(all_families)
    assert report["ok"] is True
    assert report["command"].startswith("sitetwin bench paper --family all --n 4 --seed 0")
    assert {"cpu_count", "platform", "ortools", "date"} <= set(report["machine"])
    records = report["records"]
    assert [r["family"] for r in records] == ["original"] * 4 + ["window"] * 4 + [
        "conflict"
    ] * 4 + ["replan"] * 4
    for r in records:
        assert r["failures"] == []
        assert r["violations"] == []
        assert r["status"] in ("optimal", "feasible")
        assert 14 <= r["tasks"] <= 27
        assert r["robots"] <= 15
        for key in ("objective", "bound", "gap", "makespan", "wall_s", "variables", "constraints"):
            assert r[key] is not None
    assert [s["family"] for s in report["summary"]] == ["original", "window", "conflict", "replan"]
    assert all(r["meta"]["replan_at_hours"] == 0.0 for r in records[12:])


def test_saved_plans_pass_the_checker_independently(all_families: Path) -> None:
    folders = sorted((all_families / "plans").iterdir())
    assert len(folders) == 16
    for folder in folders:
        project = load_project(folder / "project.json")
        plan = load_plan(folder / "plan-pooled.json")
        if (folder / "previous.json").exists():
            at = float((folder / "at_hours.txt").read_text())
            assert (
                check(project, plan, previous=load_plan(folder / "previous.json"), at_hours=at)
                == []
            )
        else:
            assert check(project, plan) == []


def test_markdown_table_sets_our_figures_beside_the_papers(all_families: Path) -> None:
    md = (all_families / "report.md").read_text()
    assert "| Family | Source | Tasks | Robots | Max # of Vars | Max # of Cons. |" in md
    for label, figures in [
        ("Original", "| 345 | 377 | 3.40 | 0.13 |"),
        ("Time window", "| 345 | 379 | 1.26 | 0.05 |"),
        ("Task conflicts", "| 345 | 378 | 23.76 | 0.48 |"),
        ("Replanning", "| 372 | 406 | 0.08 | 0.02 |"),
    ]:
        assert f"| {label} | pooled |" in md
        assert figures in md
    assert "No failures" in md


def test_svg_is_well_formed_with_a_dot_per_solve(all_families: Path) -> None:
    root = ET.parse(all_families / "times.svg").getroot()
    assert root.tag == f"{SVG}svg"
    assert len(root.findall(f"{SVG}circle")) == 16 + 1  # one dot per solve + the legend's
    labels = {t.text for t in root.iter(f"{SVG}text")}
    assert {"Original", "Time window", "Task conflicts", "Replanning"} <= labels


def test_compare_bigm_reports_ratios_and_agreement(compared: Path) -> None:
    report = _report(compared)
    assert report["ok"] is True
    for r in report["records"]:
        assert r["solver"] == "pooled"
        assert r["other_solver"] == "bigm"
        assert r["other_violations"] == []
        assert r["time_ratio"] > 0
        if r["status"] == r["other_status"] == "optimal":
            assert r["objectives_agree"] is True
            assert r["objective"] == pytest.approx(r["other_objective"])
    (summary,) = report["summary"]
    assert summary["other"]["solver"] == "bigm"
    assert summary["mean_time_ratio"] > 0
    md = (compared / "report.md").read_text()
    assert "## pooled against bigm" in md
    assert "| original | pooled |" not in md  # rows are labelled like the paper
    root = ET.parse(compared / "times.svg").getroot()
    assert {"pooled", "bigm"} <= {t.text for t in root.iter(f"{SVG}text")}
