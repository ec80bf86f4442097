"""External sets: loaders (mapping, typed errors) and the bench commands as real processes.

The benchmark files are read in place from ``$SITETWIN_BENCHMARKS`` or ``../shared/benchmarks``;
they are never copied into the repository, so these tests fail (not skip) without them.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from sitetwin.bench.external import benchmarks_root, load_dzn, load_fjs, load_sm
from sitetwin.bench.external.cases import external_options, mspsp_cases
from sitetwin.bench.external.known import read_mspsp_known
from sitetwin.errors import FileFormatError, InputError
from sitetwin.plan.check import check
from sitetwin.solver import solve

SITETWIN = Path(sys.executable).parent / "sitetwin"


@pytest.fixture(scope="module")
def root() -> Path:
    try:
        return benchmarks_root()
    except InputError as e:
        pytest.fail(f"external benchmark files are needed for these tests: {e}")


def bench(*args: str | Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [str(SITETWIN), "bench", *map(str, args)],
        capture_output=True,
        text=True,
        env={**os.environ, "COLUMNS": "200"},
        timeout=180,
    )


def report(out: Path) -> dict[str, Any]:
    data: dict[str, Any] = json.loads((out / "report.json").read_text())
    return data


# -- loaders -------------------------------------------------------------------------------


def test_psplib_maps_resources_to_robot_pools(root: Path) -> None:
    p = load_sm(root / "psplib_j30" / "sm" / "j301_1.sm")
    assert len(p.tasks) == 30  # 32 jobs minus source and sink
    assert {t: rt.count for t, rt in p.robot_types.items()} == {
        "R1": 12,
        "R2": 13,
        "R3": 4,
        "R4": 12,
    }
    assert p.tasks["J2"].duration_hours == 8
    assert p.tasks["J2"].requires == {"R1": 4}
    assert p.tasks["J2"].after == []  # after the dropped source only
    assert "J2" in p.tasks["J6"].after


def test_psplib_solves_to_the_known_optimum(root: Path) -> None:
    p = load_sm(root / "psplib_j30" / "sm" / "j301_1.sm")
    r = solve(p, external_options(10, 2))
    assert r.plan is not None
    assert check(p, r.plan) == []
    assert r.makespan_hours == 43  # j30_optimum_kobe.csv


def test_mspsp_is_one_skill_unit_per_resource(root: Path) -> None:
    path = root / "mspsp/instances/set-1/set-1a/inst_set1a_sf0.5_nc1.5_n20_m10_00.dzn"
    p = load_dzn(path)
    assert p.capability_mode == "one_per_robot"
    assert len(p.tasks) == 20
    assert all(rt.count == 1 for rt in p.robot_types.values())
    assert p.robot_types["W1"].capabilities == {"s1": 1, "s2": 1, "s3": 1}
    assert p.tasks["A3"].requires == {"s2": 3, "s3": 1}
    r = solve(p, external_options(10, 2))
    assert r.plan is not None
    assert check(p, r.plan) == []
    assert r.makespan_hours == 61  # mspsp_bks.csv, proven


def test_mspsp_repeated_rows_go_to_the_sibling_files(root: Path) -> None:
    known = read_mspsp_known(root / "mspsp" / "mspsp_bks.csv")
    base = "instances/set-2/set-2c/inst_set2c_sf0_nc2.1_n20_l9_m15"
    assert known[f"{base}_00.dzn"][1].value == 35
    assert known[f"{base}_01.dzn"][1].value == 21
    assert len(mspsp_cases(root, ("2c",))) == 91


def test_fjsp_machines_and_eligibility(root: Path) -> None:
    p = load_fjs(root / "fjsp_brandimarte" / "Mk01.fjs")
    assert len(p.robot_types) == 6
    assert len(p.tasks) == 55
    op = p.tasks["J1.1"]  # '2 1 5 3 4': machine 1 for 5, machine 3 for 4
    assert op.duration_hours_by_type == {"M1": 5, "M3": 4}
    assert op.requires == {"on:M1|M3": 1}
    assert op.duration_hours == 5
    assert p.tasks["J1.2"].after == ["J1.1"]
    holders = {t for t, rt in p.robot_types.items() if "on:M1|M3" in rt.capabilities}
    assert holders == {"M1", "M3"}


def _broken(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_malformed_sm_names_file_and_line(root: Path, tmp_path: Path) -> None:
    lines = (root / "psplib_j30" / "sm" / "j301_1.sm").read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("REQUESTS/DURATIONS")) + 4
    lines[k] = lines[k].replace("8", "x", 1)
    path = _broken(tmp_path, "bad.sm", "\n".join(lines))
    with pytest.raises(FileFormatError) as e:
        load_sm(path)
    assert e.value.line == k + 1
    assert str(path) in str(e.value)


def test_malformed_dzn_names_statement_line(tmp_path: Path) -> None:
    text = "nActs = 2;\nnSkills = 1;\nnResources = 1;\n% comment\ndur = [1,\n x];\n"
    path = _broken(tmp_path, "bad.dzn", text)
    with pytest.raises(FileFormatError) as e:
        load_dzn(path)
    assert e.value.line == 5
    assert "dur" in str(e.value)


def test_malformed_fjs_names_line(tmp_path: Path) -> None:
    path = _broken(tmp_path, "bad.fjs", "2 2 1\n1 1 1 5\n2 1 3 4 1 2 6\n")
    with pytest.raises(FileFormatError) as e:
        load_fjs(path)
    assert e.value.line == 3
    assert "machine 3" in str(e.value)


# -- commands --------------------------------------------------------------------------------


def _all_at_known(out: Path) -> dict[str, Any]:
    data = report(out)
    assert data["ok"], data["failed"]
    assert (out / "report.md").is_file()
    assert (out / "times.svg").is_file()
    assert "## Against the known values" in (out / "report.md").read_text()
    return data


def test_psplib_command(root: Path, tmp_path: Path) -> None:
    out = tmp_path / "psplib"
    proc = bench("psplib", "--data", root, "--first", "3", "--time-limit", "10", "--out", out)
    assert proc.returncode == 0, proc.stderr
    [summary] = _all_at_known(out)["known"]
    assert summary["n"] == 3
    assert summary["at_known"] == 3
    assert summary["optima_matched"] == 3


@pytest.mark.usefixtures("root")
def test_mspsp_command(tmp_path: Path) -> None:
    out = tmp_path / "mspsp"
    proc = bench("mspsp", "--set", "1a", "--first", "3", "--time-limit", "10", "--out", out)
    assert proc.returncode == 0, proc.stderr
    [summary] = _all_at_known(out)["known"]
    assert summary["family"] == "mspsp-1a"
    assert summary["at_known"] == 3


@pytest.mark.usefixtures("root")
def test_fjsp_command(tmp_path: Path) -> None:
    out = tmp_path / "fjsp"
    proc = bench("fjsp", "--instances", "mk01", "--time-limit", "10", "--json", "--out", out)
    assert proc.returncode == 0, proc.stderr
    printed = json.loads(proc.stdout)
    assert printed["ok"]
    [row] = _all_at_known(out)["records"]
    assert row["name"] == "mk01"
    assert row["known_objective"] == 40
    assert row["gap_to_known"] is not None
    assert row["gap_to_known"] <= 0.05


def test_missing_data_folder_is_bad_input(tmp_path: Path) -> None:
    proc = bench("psplib", "--data", tmp_path / "nowhere", "--out", tmp_path / "out")
    assert proc.returncode == 2
    assert "benchmark folder" in proc.stderr
    assert "SITETWIN_BENCHMARKS" in proc.stderr
