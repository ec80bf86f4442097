"""``--executor ray``: the same records as worker processes, every plan checked, and Ray
imported only when chosen."""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import ray
from typer.testing import CliRunner

from sitetwin.cli import app
from sitetwin.domain import load_plan, load_project
from sitetwin.plan.check import check

PAPER = ["bench", "paper", "--family", "all", "--n", "1", "--time-limit", "10", "--jobs", "2"]
PAPER += ["--workers", "1"]
"""One CP-SAT worker: a deterministic search, so a replan starts from the same original plan."""


@pytest.fixture(scope="module")
def local_ray() -> Iterator[None]:
    """A local Ray of two CPUs for this module; the harness uses it and leaves it running."""
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


def _run(out: Path, *extra: str) -> dict[str, Any]:
    result = CliRunner().invoke(app, [*PAPER, "--out", str(out), "--save-plans", *extra])
    assert result.exit_code == 0, result.output
    data: dict[str, Any] = json.loads((out / "report.json").read_text())
    return data


def _content(record: dict[str, Any]) -> tuple[Any, ...]:
    """What a record says about its instance, without the timings."""
    return (
        record["name"], record["tasks"], record["robots"], record["status"],
        record["objective"], record["makespan"], record["violations"], record["failures"],
    )  # fmt: skip


@pytest.mark.usefixtures("local_ray")
def test_ray_gives_the_process_pools_records_and_every_plan_checks(tmp_path: Path) -> None:
    on_ray = _run(tmp_path / "ray", "--executor", "ray")
    in_processes = _run(tmp_path / "processes")
    assert on_ray["ok"]
    assert on_ray["settings"]["executor"] == "Ray (local)"
    assert "--executor ray" in on_ray["command"]
    assert [_content(r) for r in on_ray["records"]] == [
        _content(r) for r in in_processes["records"]
    ]
    assert len(on_ray["records"]) == 4
    assert ray.is_initialized(), "a Ray the caller started is left to the caller"
    for r in on_ray["records"]:
        assert r["status"] == "optimal"
        saved = tmp_path / "ray" / "plans" / r["name"]
        project, plan = load_project(saved / "project.json"), load_plan(saved / "plan-pooled.json")
        previous = load_plan(saved / "previous.json") if r["family"] == "replan" else None
        at = float((saved / "at_hours.txt").read_text()) if previous is not None else None
        assert check(project, plan, previous=previous, at_hours=at) == []


def test_ray_address_needs_the_ray_executor(tmp_path: Path) -> None:
    args = [*PAPER, "--ray-address", "127.0.0.1:6379", "--out", str(tmp_path)]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 2
    assert "--ray-address needs --executor ray" in result.output


def test_the_cli_starts_without_ray_or_pyjobshop() -> None:
    code = (
        "import sys, sitetwin.cli, sitetwin.bench.cli\n"
        "print(sorted(m for m in ('ray', 'pyjobshop') if m in sys.modules))"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.strip() == "[]"


def test_an_unreachable_cluster_is_a_clear_error_not_a_hang(tmp_path: Path) -> None:
    """Port 1 on this host has no listener: refused at once instead of Ray's minutes of retries."""
    args = [*PAPER, "--executor", "ray", "--ray-address", "127.0.0.1:1", "--out", str(tmp_path)]
    sitetwin = Path(sys.executable).parent / "sitetwin"
    proc = subprocess.run([str(sitetwin), *args], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert "error: cannot reach the Ray cluster at 127.0.0.1:1" in proc.stderr
    assert "Traceback" not in proc.stderr
