"""External-set loaders and bench commands on a miniature tree of our own instances.

The real sets stay in ``../shared/benchmarks`` (a clean clone does not have them); the full
runs are the committed reports under ``bench/results/``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from mini_benchmarks import FJSP_OPTIMUM, MSPSP_OPTIMUM, PSPLIB_OPTIMUM, write_mini_benchmarks
from svg_marks import instance_marks

from sitetwin.bench.external import load_dzn, load_fjs, load_sm
from sitetwin.bench.external.cases import external_options
from sitetwin.errors import FileFormatError
from sitetwin.plan.check import check
from sitetwin.solver import Status, solve

SITETWIN = Path(sys.executable).parent / "sitetwin"


@pytest.fixture(scope="module")
def root(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return write_mini_benchmarks(tmp_path_factory.mktemp("benchmarks"))


def bench(*args: str | Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [str(SITETWIN), "bench", *map(str, args)],
        capture_output=True,
        text=True,
        env={**os.environ, "COLUMNS": "200"},
        timeout=180,
    )


def test_psplib_resources_become_robot_pools(root: Path) -> None:
    p = load_sm(root / "psplib_j30" / "sm" / "j30tiny_1.sm")
    assert sorted(p.tasks) == ["J2", "J3", "J4", "J5"]  # source and sink dropped
    assert {t: rt.count for t, rt in p.robot_types.items()} == {"R1": 2, "R2": 2}
    assert p.tasks["J5"].requires == {"R1": 2, "R2": 1}
    assert p.tasks["J4"].after == ["J2"]
    r = solve(p, external_options(10, 2))
    assert r.status is Status.OPTIMAL and r.plan is not None
    assert check(p, r.plan) == []
    assert r.makespan_hours == PSPLIB_OPTIMUM


def test_mspsp_is_one_skill_unit_per_resource(root: Path) -> None:
    p = load_dzn(root / "mspsp/instances/set-1/set-1a/tiny_00.dzn")
    assert p.capability_mode == "one_per_robot"
    assert p.robot_types["W1"].capabilities == {"s1": 1, "s2": 1}
    assert p.tasks["A3"].requires == {"s1": 2}
    r = solve(p, external_options(10, 2))
    assert r.status is Status.OPTIMAL and r.plan is not None
    assert check(p, r.plan) == []
    assert r.makespan_hours == MSPSP_OPTIMUM
    assert len(r.plan.by_id["A2"].robots) == 2, "W1 alone may not cover s1 and s2"


def test_fjsp_machines_eligibility_and_durations(root: Path) -> None:
    p = load_fjs(root / "fjsp_brandimarte" / "Mk01.fjs")
    op = p.tasks["J1.1"]
    assert op.duration_hours_by_type == {"M1": 3, "M2": 5}
    assert p.tasks["J1.2"].after == ["J1.1"]
    r = solve(p, external_options(10, 2))
    assert r.plan is not None
    assert check(p, r.plan) == []
    assert r.makespan_hours == FJSP_OPTIMUM


def test_malformed_sm_names_file_and_line(root: Path, tmp_path: Path) -> None:
    lines = (root / "psplib_j30" / "sm" / "j30tiny_1.sm").read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("REQUESTS/DURATIONS")) + 4
    lines[k] = lines[k].replace("3", "x", 1)
    path = tmp_path / "bad.sm"
    path.write_text("\n".join(lines))
    with pytest.raises(FileFormatError) as e:
        load_sm(path)
    assert e.value.line == k + 1
    assert str(path) in str(e.value)


def _report(out: Path) -> dict[str, Any]:
    data: dict[str, Any] = json.loads((out / "report.json").read_text())
    assert data["ok"], data["failed"]
    assert (out / "report.md").is_file()
    assert (out / "times.svg").is_file()
    names = [r["name"] for r in data["records"]]
    assert [t.split(":")[0] for t in instance_marks(out / "gaps.svg")] == names
    assert not (out / "compare.svg").exists(), "no second solver, no comparison plot"
    return data


@pytest.mark.parametrize("command", [["psplib"], ["mspsp", "--set", "1a"]])
def test_an_unknown_instance_name_is_bad_input(
    root: Path, tmp_path: Path, command: list[str]
) -> None:
    proc = bench(*command, "--data", root, "--instances", "tiny_00,nosuch", "--out", tmp_path)
    assert proc.returncode == 2
    assert "nosuch" in proc.stderr
    assert not (tmp_path / "report.json").exists()


@pytest.mark.parametrize(
    ("command", "family", "known"),
    [
        (["psplib"], "j30", PSPLIB_OPTIMUM),
        (["mspsp", "--set", "1a"], "mspsp-1a", MSPSP_OPTIMUM),
        (["fjsp", "--instances", "Mk01"], "brandimarte", FJSP_OPTIMUM),
        (["psplib", "--instances", "j30tiny_1.sm"], "j30", PSPLIB_OPTIMUM),
        (["mspsp", "--instances", "tiny_00"], "mspsp-1a", MSPSP_OPTIMUM),
    ],
)
def test_bench_commands_reach_the_known_values(
    root: Path, tmp_path: Path, command: list[str], family: str, known: int
) -> None:
    out = tmp_path / "out"
    proc = bench(*command, "--data", root, "--time-limit", "10", "--out", out)
    assert proc.returncode == 0, proc.stderr
    [row] = _report(out)["records"]
    assert row["family"] == family
    assert row["known_objective"] == known
    assert row["makespan"] == known
