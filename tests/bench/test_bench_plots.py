"""The gap and comparison plots: valid SVG, one mark per instance, in sorted order."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from svg_marks import instance_marks

from sitetwin.bench import ui
from sitetwin.bench.svg import GapMark, Pair, Target, gap_plot, ratio_plot, target_plot

SITETWIN = Path(sys.executable).parent / "sitetwin"


def test_gap_plot_sorts_instances_and_crosses_those_without_a_plan(tmp_path: Path) -> None:
    marks = [
        GapMark("b", "j30", 0.05, proven=False),
        GapMark("a", "j30", 0.0, proven=True),
        GapMark("none", "j30", None, proven=False),
        GapMark("c", "1a", 0.30, proven=True),
        GapMark("below", "1a", -0.02, proven=True),
    ]
    path = tmp_path / "gaps.svg"
    path.write_text(gap_plot("title & <gaps>", "gap", marks))
    titles = instance_marks(path)
    assert [t.split(":")[0] for t in titles] == ["below", "a", "b", "c", "none"]
    assert titles[-1] == "none: no plan"
    root = ET.parse(path).getroot()
    labels = [e.text for e in root.iter("{http://www.w3.org/2000/svg}text")]
    assert "title & <gaps>" in labels
    ticks = [float(t[:-1]) for t in labels if t and t.endswith("%")]
    assert min(ticks) <= -2 and max(ticks) >= 30, "the axis spans every gap"


def test_ratio_plot_has_one_mark_per_pair(tmp_path: Path) -> None:
    pairs = [
        Pair(f"i{k}", 0.01 * (k + 1), 0.5 / (k + 1), [True, None, False][k % 3]) for k in range(7)
    ]
    path = tmp_path / "compare.svg"
    path.write_text(ratio_plot("t", "pooled", "pyjobshop", pairs))
    assert [t.split(":")[0] for t in instance_marks(path)] == [p.name for p in pairs]
    fills = [e.get("fill") for e in ET.parse(path).getroot().iter() if e.get("class") == "instance"]
    assert fills.count("#d62728") == 2  # i2 and i5: optima differ


def test_empty_plots_are_still_valid(tmp_path: Path) -> None:
    (tmp_path / "g.svg").write_text(gap_plot("t", "gap", []))
    (tmp_path / "r.svg").write_text(ratio_plot("t", "a", "b", []))
    assert instance_marks(tmp_path / "g.svg") == []
    assert instance_marks(tmp_path / "r.svg") == []


@pytest.mark.timeout(180)
def test_scale_writes_a_gap_to_bound_plot(tmp_path: Path) -> None:
    out = tmp_path / "scale"
    proc = subprocess.run(
        [str(SITETWIN), "bench", "scale", "--tasks", "30,50", "--robots", "10,20", "--limits", "2",
         "--out", str(out)],
        capture_output=True,
        text=True,
        env={**os.environ, "COLUMNS": "200"},
        timeout=170,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    records = json.loads((out / "report.json").read_text())["records"]
    titles = instance_marks(out / "gaps.svg")
    assert sorted(t.split(":")[0] for t in titles) == sorted(r["name"] for r in records)
    for t in titles:
        name, gap = t.split(": ")
        (r,) = (r for r in records if r["name"] == name)
        assert gap == f"{r['gap']:.2%}"


def _bars(svg: str, tmp_path: Path) -> list[tuple[str, str, float]]:
    (tmp_path / "t.svg").write_text(svg)
    root = ET.parse(tmp_path / "t.svg").getroot()
    return [
        (e.findtext("{http://www.w3.org/2000/svg}title") or "", e.get("fill") or "",
         float(e.get("width") or 0))
        for e in root.iter()
        if e.get("class") == "figure"
    ]  # fmt: skip


def test_target_plot_colours_met_and_missed_both_ways(tmp_path: Path) -> None:
    figures = [
        Target("latency", 40, 50, "ms"),
        Target("slow", 80, 50, "ms"),
        Target("rate", 3000, 2000, "events/s", higher_is_better=True),
        Target("low rate", 1000, 2000, "events/s", higher_is_better=True),
        Target("missing", None, 10, "ms"),
    ]
    bars = _bars(target_plot("t", figures), tmp_path)
    green, red = "#2ca02c", "#d62728"
    assert [b[1] for b in bars] == [green, red, green, red, red]
    assert bars[0][2] < bars[1][2], "bars grow with the measured share of the target"
    assert bars[4][0] == "missing: not measured" and bars[4][2] == 0


def test_ui_targets_plot_has_a_bar_per_goal(tmp_path: Path) -> None:
    stats = {"n": 5, "median": 10.0, "p95": 20.0, "max": 30.0}
    results = {
        "first_paint": {"warm": stats},
        "gantt": {"painted": {**stats, "p95": 2000.0}},
        "sse_to_dom": {"summary": stats},
    }
    bars = _bars(ui.targets_plot(results), tmp_path)
    assert len(bars) == len(ui.GOALS_MS)
    assert [b[1] for b in bars] == ["#2ca02c", "#d62728", "#2ca02c"]
