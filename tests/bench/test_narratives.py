"""The narrative benchmark: the generator, the paper's metrics, the reports, the command."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from collections import Counter
from dataclasses import fields
from pathlib import Path

import pytest
from typer.testing import CliRunner

import sitetwin.nl as nl
from sitetwin.bench.cli import bench_app
from sitetwin.bench.narratives import (
    HELD_OUT,
    HELD_OUT_2,
    TUNED,
    TemplateSet,
    generate,
    narrative_project,
)
from sitetwin.bench.narratives.bench import run_benchmark
from sitetwin.bench.narratives.score import Outcome, key, metrics, per_type, score
from sitetwin.changes import (
    AddConflict,
    AddDependency,
    RemoveDependency,
    RobotCount,
    RobotDown,
    SetDuration,
    ShiftStart,
    apply,
)
from sitetwin.domain import Project
from sitetwin.nl import Interpretation

# ----------------------------------------------------------------------------- generator


@pytest.mark.parametrize("templates", [TUNED, HELD_OUT, HELD_OUT_2])
def test_five_equal_groups_whose_gold_applies(templates: TemplateSet) -> None:
    narratives = generate(50, 3, templates)
    assert Counter(n.group for n in narratives) == dict.fromkeys(range(1, 6), 10)
    project = narrative_project()
    kinds: Counter[int] = Counter()
    for n in narratives:
        assert len(n.gold) == n.group
        apply(project, n.gold)
        kinds.update(int(str(key(c)[0])) for c in n.gold)
        assert (n.text[0].isupper() or n.text[0].isdigit()) and n.text.endswith(".")
        assert "{" not in n.text
    assert set(kinds) == {1, 2, 3, 4, 5}


def test_the_same_seed_gives_the_same_narratives() -> None:
    assert generate(20, 7, TUNED) == generate(20, 7, TUNED)
    assert generate(20, 7, TUNED) != generate(20, 8, TUNED)
    assert [n.id for n in generate(10, 0, HELD_OUT)][:2] == ["held-out-000", "held-out-001"]


def test_duplicates_and_every_change_kind_occur() -> None:
    narratives = generate(200, 0, TUNED)
    assert any(len(set(n.gold)) < len(n.gold) for n in narratives)
    gold = [c for n in narratives for c in n.gold]
    for kind in (AddDependency, RemoveDependency, SetDuration, ShiftStart, RobotCount, AddConflict):
        assert any(isinstance(c, kind) for c in gold), kind
    assert any(isinstance(c, ShiftStart) and c.hours < 0 for c in gold)
    assert any(isinstance(c, RobotCount) and c.delta > 0 for c in gold)
    assert any("minutes" in n.text for n in narratives)


@pytest.mark.parametrize(
    ("a", "b"), [(TUNED, HELD_OUT), (TUNED, HELD_OUT_2), (HELD_OUT, HELD_OUT_2)]
)
def test_the_template_sets_share_no_phrasing(a: TemplateSet, b: TemplateSet) -> None:
    for f in fields(TUNED):
        ours, theirs = getattr(a, f.name), getattr(b, f.name)
        if isinstance(ours, tuple) and f.name not in ("hour_styles", "count_styles"):
            assert not set(ours) & set(theirs), f.name
    assert set(a.hour_styles) != set(b.hour_styles)


# ------------------------------------------------------------------------------- metrics


def test_keys_are_the_papers_form() -> None:
    assert key(AddConflict(tasks=("T9", "T13"))) == key(AddConflict(tasks=("T13", "T9")))
    assert key(AddDependency(task="T1", successor="T2")) == (1, "T1", "T2", "+")
    assert key(SetDuration(task="T6", hours=2 / 3)) == (2, "T6", 0.666667)
    assert key(RobotDown(robot="R1-1"))[0] == 0


def outcome(gold: list[object], predicted: list[object], group: int = 1) -> Outcome:
    return Outcome(group, tuple(map(key, gold)), tuple(map(key, predicted)), 0.001)  # type: ignore[arg-type]


def test_metrics_count_misses_extras_and_duplicates() -> None:
    a, b = SetDuration(task="T6", hours=2), ShiftStart(task="T7", hours=1)
    wrong_value = ShiftStart(task="T7", hours=2)
    right = outcome([a, b], [b, a])
    assert right.correct and right.type_hits == right.exact_hits == 2
    value = outcome([a, b], [a, wrong_value])
    assert (value.type_hits, value.exact_hits, value.correct) == (2, 1, False)
    extra = outcome([a], [a, RobotDown(robot="R1-1")])
    assert (extra.size, extra.type_hits, extra.exact_hits) == (2, 1, 1)
    twice = outcome([a, a], [a])
    assert (twice.size, twice.exact_hits, twice.correct) == (2, 1, False)
    m = metrics([right, value, extra, twice])
    assert m.constraint_accuracy == pytest.approx((2 + 2 + 1 + 1) / 8)
    assert m.parameter_accuracy == pytest.approx((2 + 1 + 1 + 1) / 8)
    assert m.correct_rate == 0.25
    types = {t.type: t for t in per_type([right, value, extra])}
    assert (types[3].gold, types[3].predicted, types[3].hits) == (2, 2, 1)
    assert types[0].predicted == 1 and types[0].precision == 0.0


def test_overall_is_the_mean_of_the_groups() -> None:
    a = SetDuration(task="T6", hours=2)
    s = score([outcome([a], [a], 1), outcome([a, a], [], 2), outcome([a, a], [a, a], 2)])
    assert s.groups[1].correct_rate == 1.0 and s.groups[2].correct_rate == 0.5
    assert s.overall.correct_rate == 0.75
    assert s.latency_ms["p95"] == pytest.approx(1.0)


# ------------------------------------------------------------------------------- reports


def test_reports_with_the_rules(tmp_path: Path) -> None:
    scores, written = run_benchmark(
        tmp_path,
        n=25,
        seed=1,
        sets=["tuned", "held-out", "held-out-2"],
        command="sitetwin bench narratives",
    )
    assert [p.name for p in written] == ["report.json", "report.md", "accuracy.svg"]
    assert scores["tuned"].overall.correct_rate >= 0.95
    data = json.loads((tmp_path / "report.json").read_text())
    assert data["backend"] == "rules"
    assert data["paper"]["gpt-4.1"]["correct_rate"] == 97.6
    tuned = data["sets"]["tuned"]
    assert tuned["n"] == 25
    assert set(tuned["groups"]) == {"1", "2", "3", "4", "5"}
    misses = [m for s in data["sets"].values() for m in s["misses"]]
    assert all(not m["correct"] for m in misses)
    for m in misses[:1]:
        keys = {"id", "text", "gold", "predicted", "described", "questions", "correct", "ms"}
        assert keys <= set(m)
    md = (tmp_path / "report.md").read_text()
    assert "| gpt-4.1 (paper) | paper's 500 | 99.8% | 99.2% | 97.6% |" in md
    assert "| claude-haiku (paper) | paper's 500 | 96.2% | 74.9% | 45.4% |" in md
    assert "| sitetwin rules | held-out |" in md
    assert "| sitetwin rules | held-out-2 |" in md
    assert "its misses were never used to change the rules" in md
    svg = ET.parse(tmp_path / "accuracy.svg").getroot()
    assert svg.tag.endswith("svg")
    assert len(svg.findall(".//{http://www.w3.org/2000/svg}rect")) >= 2 * 5 * 3


def test_a_reader_that_finds_nothing_scores_zero(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def nothing(text: str, _project: Project) -> Interpretation:
        return Interpretation(text=text, backend="nothing")

    monkeypatch.setitem(nl.BACKENDS, "nothing", nothing)
    scores, _ = run_benchmark(tmp_path, n=10, seed=0, sets=["tuned"], backend="nothing")
    m = scores["tuned"].overall
    assert (m.constraint_accuracy, m.parameter_accuracy, m.correct_rate) == (0.0, 0.0, 0.0)


# ------------------------------------------------------------------------------- command


def test_the_command(tmp_path: Path) -> None:
    runner = CliRunner()
    result = runner.invoke(
        bench_app,
        ["narratives", "--n", "10", "--seed", "2", "--templates", "held-out", "--out",
         str(tmp_path), "--json"],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    summary = json.loads(result.output)
    assert summary["backend"] == "rules"
    assert set(summary["sets"]) == {"held-out"}
    assert 0 <= summary["sets"]["held-out"]["correct_rate"] <= 1
    report = json.loads((tmp_path / "report.json").read_text())
    assert "--templates held-out" in report["command"]
    table = runner.invoke(bench_app, ["narratives", "--n", "5", "--out", str(tmp_path)])
    assert table.exit_code == 0
    assert "gpt-4.1 (paper)" in table.output


def test_the_command_refuses_bad_input(tmp_path: Path) -> None:
    runner = CliRunner()
    bad = runner.invoke(bench_app, ["narratives", "--backend", "gpt", "--out", str(tmp_path)])
    assert bad.exit_code == 2
    assert "unknown backend 'gpt'" in bad.output
    no_key = runner.invoke(
        bench_app,
        ["narratives", "--backend", "anthropic", "--out", str(tmp_path)],
        env={"ANTHROPIC_API_KEY": ""},
    )
    assert no_key.exit_code == 2
    assert "no API key for anthropic" in no_key.output


# --------------------------------------------------------------- bench messages


def test_messages_fold_robot_downs_into_the_type_count() -> None:
    from sitetwin.bench.narratives.messages import paper_keys
    from sitetwin.changes import RobotDown, RobotUp
    from sitetwin.domain import paper_case_study

    p = paper_case_study()
    down = paper_keys([RobotDown(robot="R1-1")], p)
    assert down == paper_keys([RobotCount(robot_type="R1", delta=-1)], p) == ((4, "R1", -1),)
    assert paper_keys([RobotDown(robot="R1-1"), RobotUp(robot="R1-2")], p) == ()


def test_bench_messages_scores_a_corpus_and_lists_the_misses(tmp_path: Path) -> None:
    corpus = tmp_path / "c.jsonl"
    lines = [
        {"id": "ok", "project": "case", "text": "painting takes 2 hours", "expected": [
            {"kind": "duration", "task": "T13", "hours": 2}]},
        {"id": "down", "project": "case", "text": "R1-1 is down", "expected": [
            {"kind": "robot_count", "robot_type": "R1", "delta": -1}]},
        {"id": "miss", "project": "case", "text": "hello there", "expected": [
            {"kind": "duration", "task": "T6", "hours": 1}]},
    ]  # fmt: skip
    corpus.write_text("\n".join(json.dumps(x) for x in lines) + "\n", encoding="utf-8")
    out = tmp_path / "out"
    result = CliRunner().invoke(bench_app, ["messages", str(corpus), "--out", str(out), "--json"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.output)
    assert summary["n"] == 3 and summary["misses"] == ["miss"]
    assert summary["correct_rate"] == pytest.approx(2 / 3)
    report = json.loads((out / "report.json").read_text(encoding="utf-8"))
    assert [m["id"] for m in report["misses"]] == ["miss"]
    assert "miss" in (out / "report.md").read_text(encoding="utf-8")


def test_bench_messages_refuses_a_bad_corpus(tmp_path: Path) -> None:
    corpus = tmp_path / "bad.jsonl"
    corpus.write_text('{"id": 1}\n', encoding="utf-8")
    result = CliRunner().invoke(bench_app, ["messages", str(corpus), "--out", str(tmp_path)])
    assert result.exit_code == 2
    assert "not a message line" in result.output


def test_bench_nl_is_an_alias_of_narratives() -> None:
    result = CliRunner().invoke(bench_app, ["nl", "--help"])
    assert result.exit_code == 0 and "--templates" in result.output
