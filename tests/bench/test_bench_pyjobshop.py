"""``--compare pyjobshop``: the same problems as PyJobShop models agree with ours where both
are optimal, their plans pass ``plan.check``, and a contradiction fails the run."""

from __future__ import annotations

import json
from functools import partial
from importlib.util import find_spec
from itertools import combinations
from pathlib import Path

import pytest
from mini_benchmarks import FJSP_OPTIMUM, PSPLIB_OPTIMUM, write_mini_benchmarks
from svg_marks import instance_marks
from typer.testing import CliRunner

from sitetwin.bench import Case, RunConfig, run_cases
from sitetwin.bench.harness import Solver, run_case
from sitetwin.bench.paper import FAMILIES, build_problem
from sitetwin.bench.pyjobshop_model import conflict_cliques
from sitetwin.bench.solvers import pooled, pyjobshop
from sitetwin.cli import app
from sitetwin.domain import Plan, Project
from sitetwin.plan.check import check
from sitetwin.solver import Result, SolveOptions

OPTIONS = SolveOptions(time_limit_s=10, workers=2)
PYJOBSHOP = Solver("pyjobshop", pyjobshop, measures="makespan")


def test_conflict_cliques_cover_every_pair_with_true_cliques() -> None:
    pairs = [*combinations("abcd", 2), ("d", "e"), ("e", "f"), ("f", "d"), ("x", "y")]
    cliques = conflict_cliques(pairs)
    conflicting = {frozenset(p) for p in pairs}
    covered = {frozenset(p) for c in cliques for p in combinations(c, 2)}
    assert covered == conflicting, "every pair covered, no pair that does not conflict"
    assert sorted(map(sorted, cliques)) == [["a", "b", "c", "d"], ["d", "e", "f"], ["x", "y"]]


def _paper_cases(n: int) -> list[Case]:
    return [
        Case(f"{f}-{k}", f, partial(build_problem, f, 0, k)) for f in FAMILIES for k in range(n)
    ]


def test_paper_instances_agree_on_makespan_and_both_plans_pass_check() -> None:
    config = RunConfig(options=OPTIONS, other=PYJOBSHOP, keep_plans=True)
    outcome = run_cases(_paper_cases(2), config)
    assert outcome.ok, [r.failures for r in outcome.failures]
    for r in outcome.records:
        assert r.main is not None and r.other is not None
        assert r.compared_on == "makespan"
        assert r.other.status == "optimal", r.name
        assert r.objectives_agree is True, (r.name, r.main.makespan, r.other.makespan)
        assert r.other.objective == r.other.makespan == r.main.makespan
        a = r.artifacts
        assert a is not None
        assert (
            check(a.project, a.plans["pyjobshop"], previous=a.previous, at_hours=a.at_hours) == []
        )
    conflict = next(r for r in outcome.records if r.family == "conflict")
    assert conflict.artifacts is not None and conflict.artifacts.project.conflicts


def _lying_bound(
    project: Project,
    options: SolveOptions | None = None,
    *,
    previous: Plan | None = None,
    at_hours: float | None = None,
) -> Result:
    """A real plan with a makespan bound an hour above its own makespan: impossible."""
    result = pooled(project, options, previous=previous, at_hours=at_hours)
    assert result.makespan_hours is not None
    return result.model_copy(update={"bound": result.makespan_hours + 1})


def test_a_plan_below_the_others_makespan_bound_fails() -> None:
    config = RunConfig(options=OPTIONS, other=Solver("liar", _lying_bound, measures="makespan"))
    r = run_case(_paper_cases(1)[0], config)
    assert r.compared_on == "makespan"
    assert any("pooled makespan" in f and "below liar's bound" in f for f in r.failures)


def _invoke(*args: str | Path) -> None:
    result = CliRunner().invoke(app, ["bench", *map(str, args)])
    assert result.exit_code == 0, result.output


def test_paper_command_compares_and_draws_the_comparison(tmp_path: Path) -> None:
    out = tmp_path / "paper"
    args = ["--family", "conflict", "--n", "2", "--time-limit", "10", "--compare", "pyjobshop"]
    _invoke("paper", *args, "--out", out)
    data = json.loads((out / "report.json").read_text())
    assert data["settings"]["compare"] == "pyjobshop"
    assert "--compare pyjobshop" in data["command"]
    names = [r["name"] for r in data["records"]]
    assert [t.split(":")[0] for t in instance_marks(out / "compare.svg")] == names
    md = (out / "report.md").read_text()
    assert "## pooled against pyjobshop" in md
    assert "compared on makespan" in md


@pytest.fixture(scope="module")
def root(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return write_mini_benchmarks(tmp_path_factory.mktemp("benchmarks"))


@pytest.mark.parametrize(
    ("command", "family", "instance", "known"),
    [
        (["psplib"], "j30", "j30tiny_1", PSPLIB_OPTIMUM),
        (["fjsp", "--instances", "mk01"], "brandimarte", "mk01", FJSP_OPTIMUM),
    ],
)
def test_external_compare_uses_pyjobshops_own_reader(
    root: Path, tmp_path: Path, command: list[str], family: str, instance: str, known: int
) -> None:
    out = tmp_path / "out"
    args: list[str | Path] = ["--data", root, "--compare", "pyjobshop", "--time-limit", "10"]
    args += ["--out", out]
    _invoke(*command, *args)
    data = json.loads((out / "report.json").read_text())
    (row,) = data["records"]
    assert row["compared_on"] == "objective", "both minimise makespan here"
    assert row["other_solver"] == "pyjobshop"
    assert row["other_makespan"] == row["makespan"] == known
    assert row["other_violations"] == []
    assert row["objectives_agree"] is True
    assert [k["family"] for k in data["known"]] == [family, f"{family} (pyjobshop)"]
    assert data["known"][1]["at_known"] == 1
    assert instance_marks(out / "gaps.svg") == [f"{instance}: 0.00%"]
    assert len(instance_marks(out / "compare.svg")) == 1


def test_with_our_objective_set_to_makespan_the_comparison_is_strict(tmp_path: Path) -> None:
    out = tmp_path / "makespan"
    args = ["--n", "1", "--time-limit", "10", "--compare", "pyjobshop", "--objective", "makespan"]
    _invoke("paper", *args, "--out", out)
    data = json.loads((out / "report.json").read_text())
    assert "--objective makespan" in data["command"]
    assert len(data["records"]) == len(FAMILIES)
    for row in data["records"]:
        assert row["compared_on"] == "objective", "both minimise makespan"
        assert row["objective"] == row["makespan"] == row["other_objective"], row["name"]
        assert row["objectives_agree"] is True
    assert "compared on makespan" not in (out / "report.md").read_text()


@pytest.mark.parametrize(
    ("missing", "args"),
    [
        ("pyjobshop", ["paper", "--n", "1", "--compare", "pyjobshop"]),
        ("pyjobshop", ["psplib", "--compare", "pyjobshop"]),
        ("ray", ["paper", "--n", "1", "--executor", "ray"]),
    ],
)
def test_a_missing_optional_dependency_is_a_usage_error(
    root: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, missing: str, args: list[str]
) -> None:
    monkeypatch.setattr(
        "sitetwin.bench.options.find_spec",
        lambda name: None if name == missing else find_spec(name),
    )
    data = ["--data", str(root)] if args[0] == "psplib" else []
    argv = ["bench", *args, *data, "--out", str(tmp_path / "out")]
    result = CliRunner().invoke(app, argv, env={"COLUMNS": "200"})
    assert result.exit_code == 2, result.output
    assert f"pip install 'sitetwin[{missing}]'" in result.output
    assert not (tmp_path / "out").exists(), "nothing ran"
