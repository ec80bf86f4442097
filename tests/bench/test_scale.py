"""The scale bench: the generated sites' structure and ``sitetwin bench scale`` as a process."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from sitetwin.bench.scale import ZONES_PER_FLOOR, site_fleet, site_project

SITETWIN = Path(sys.executable).parent / "sitetwin"


def test_fleet_keeps_the_paper_proportions() -> None:
    fleet = site_fleet(100)
    assert sum(fleet.values()) == 100
    assert set(fleet) == {f"R{k}" for k in range(1, 8)}
    assert fleet["R1"] > fleet["R2"] > fleet["R7"] >= 1


def test_site_has_floors_zones_deliveries_and_floor_precedences() -> None:
    p = site_project(300, 50, seed=1)
    zones = sum(1 for t in p.tasks if t.split(".")[0] == "T6")
    floors = sum(1 for t in p.tasks if t.split(".")[0] == "T14")
    assert len(p.tasks) == 13 * zones + floors
    assert floors == -(-zones // ZONES_PER_FLOOR)
    assert abs(len(p.tasks) - 300) <= 14
    assert len(p.robots) == 50
    above = f"T8.{1 + ZONES_PER_FLOOR}"
    assert "T9" in p.tasks[above].after  # the window below comes first
    assert p.tasks["T1"].release_hours < 1 <= p.tasks[f"T1.{1 + ZONES_PER_FLOOR}"].release_hours
    assert {"T9", "T11", "T13"} <= set(p.tasks["T14"].after)
    assert site_project(300, 50, seed=1) == p


def test_scale_command(tmp_path: Path) -> None:
    out = tmp_path / "scale"
    proc = subprocess.run(
        [str(SITETWIN), "bench", "scale", "--tasks", "50", "--robots", "20", "--limits", "3",
         "--out", str(out)],
        capture_output=True,
        text=True,
        env={**os.environ, "COLUMNS": "200"},
        timeout=120,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    data = json.loads((out / "report.json").read_text())
    assert data["ok"]
    [row] = data["scale"]
    assert row["tasks"] == 53
    assert row["status"] in ("optimal", "feasible")
    assert 0 < row["first_plan_s"] < 3
    assert row["peak_rss_mib"] > 10
    assert "## Scale" in (out / "report.md").read_text()
