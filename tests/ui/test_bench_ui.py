"""``sitetwin bench ui`` as a user runs it (small: a real server, the system Chromium, a
short watch); the figures are the bench's business, here only that they are all there."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

SITETWIN = Path(sys.executable).parent / "sitetwin"


def test_the_ui_bench_writes_every_figure_with_its_goal(tmp_path: Path) -> None:
    out = tmp_path / "ui"
    args = ["--out", str(out), "--runs", "2", "--sse-seconds", "6"]
    args += ["--tasks", "40", "--robots", "10", "--speed", "600"]
    proc = subprocess.run(
        [str(SITETWIN), "bench", "ui", *args], capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 0, proc.stderr
    report = json.loads((out / "report.json").read_text())
    assert report["command"] == (
        f"sitetwin bench ui --out {out} --runs 2 --speed 600 --sse-seconds 6 --tasks 40 --robots 10"
    )
    assert set(report["summary"]) == {"first_paint", "gantt_300", "sse_to_dom"}
    for row in report["summary"].values():
        assert row["n"] >= 1 and row["median"] > 0 and row["goal_ms"] > 0
    gantt = report["results"]["gantt"]
    assert gantt["bars"] >= 40 and gantt["lanes"] == 10
    assert report["results"]["sse_to_dom"]["shown"] > 0
    assert report["browser"].startswith("Chromium")
    md = (out / "report.md").read_text()
    assert "| First paint of the dashboard (warm cache) | 1 |" in md
    assert json.loads(proc.stdout) == report["summary"]
