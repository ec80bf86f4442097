"""``python -m sitetwin.twin.run``: a site end to end from the command line."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from sitetwin.twin.run import main


def test_the_module_runs_the_case_study(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    db = f"sqlite:///{tmp_path / 'cli.db'}"
    assert main(["--db", db, "--site", "cli", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out.splitlines()[-1])
    assert summary["complete"] and summary["site"] == "cli"
    assert summary["planned_makespan_hours"] == pytest.approx(5.25)
    # Running a finished site again resumes it: nothing left to do, same state.
    assert main(["--db", db, "--site", "cli", "--json"]) == 0
    again = json.loads(capsys.readouterr().out.splitlines()[-1])
    assert again["state_digest"] == summary["state_digest"]


def test_a_bad_scenario_exits_2_naming_the_field(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("disruptions:\n  - {at: 1, kind: robot_breakdown, robot: R9-1}\n")
    db = f"sqlite:///{tmp_path / 'bad.db'}"
    assert main(["--db", db, "--scenario", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "disruptions[0].robot" in err and "R9-1" in err


def test_the_module_starts_in_a_subprocess(tmp_path: Path) -> None:
    db = f"sqlite:///{tmp_path / 'sub.db'}"
    done = subprocess.run(
        [sys.executable, "-W", "error", "-m", "sitetwin.twin.run", "--db", db, "--speed", "max"],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert "complete" in done.stdout and "plan versions" in done.stdout
