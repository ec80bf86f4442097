"""``sitetwin nl parse``: readable diffs, JSON, --apply, JSONL batches, and one-line errors."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from fake_llm import FakeLLM, Reply, openai_answer
from typer.testing import CliRunner

from sitetwin.cli import app
from sitetwin.domain import load_project

ROOT = Path(__file__).parents[2]
CASE_STUDY = ROOT / "examples" / "paper-case-study.yaml"
TEXT = "The window frame delivery is an hour late, and painting must wait for the inspection."


@pytest.fixture(autouse=True)
def clean_env(monkeypatch: pytest.MonkeyPatch) -> None:
    for var in [v for v in os.environ if v.startswith("SITETWIN_LLM_") or v.endswith("_API_KEY")]:
        monkeypatch.delenv(var, raising=False)


def nl(*args: str | Path) -> Any:
    return CliRunner().invoke(app, ["nl", "parse", *map(str, args)])


def test_shows_the_changes_as_a_diff_with_evidence() -> None:
    result = nl(TEXT, "--project", CASE_STUDY)
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0] == "2 changes (rules):"
    assert lines[1].startswith("  1. Move Window Frame (T2): earliest start +1 h  confidence 0.95")
    assert 'from "window frame delivery is an hour late" (characters 4-41)' in lines[2]
    assert "Wall Painting (T13) now waits for Construction Site Inspection (T14)" in lines[3]


def test_questions_and_nothing_to_change() -> None:
    result = nl("The window task is delayed by an hour.")
    assert result.exit_code == 0
    assert "questions:" in result.output
    assert "? Which task do you mean by 'window': T3 (Move Window)" in result.output
    assert nl("Good morning, all fine here.").output.strip() == "nothing to change (rules)"


def test_json_output() -> None:
    result = nl("R1-2 is down and drilling takes 2 hours", "--json")
    assert result.exit_code == 0
    data = json.loads(result.output)
    assert data["typed"] == [
        {"kind": "robot_down", "robot": "R1-2"},
        {"kind": "duration", "task": "T6", "hours": 2.0},
    ]
    # the paper's form: a robot down is its type's robot number change
    assert data["changes"] == [
        {"constraint_type": 4, "parameters": ["R1", -1]},
        {"constraint_type": 2, "parameters": ["T6", 2]},
    ]
    first = data["interpretation"][0]
    assert first["described"] == "robot R1-2 is down"
    assert data["text"][slice(*first["span"])] == first["text"]
    assert data["questions"] == [] and data["notes"] == []
    later = json.loads(nl("painting can't start before hour 3", "--json").output)
    # no paper type for an absolute earliest start: ours, with its kind
    assert later["changes"] == [{"kind": "earliest_start", "task": "T13", "hours": 3.0}]


def test_apply_writes_the_new_project(tmp_path: Path) -> None:
    new = tmp_path / "new.yaml"
    result = nl(TEXT, "-p", CASE_STUDY, "--apply", "-o", new)
    assert result.exit_code == 0, result.output
    project = load_project(new)
    assert project.tasks["T2"].release_hours == 1
    assert "T14" in project.tasks["T13"].after


def test_apply_refuses_while_questions_are_open(tmp_path: Path) -> None:
    new = tmp_path / "new.yaml"
    result = nl("Drilling takes 2 hours; the window task is late.", "--apply", "-o", new)
    assert result.exit_code == 1
    assert "not applied: 1 open question" in result.output
    assert not new.exists()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["   "], "error: TEXT is empty"),
        (["x" * 20_000], "error: text: too long (20000 characters"),
        (["hi", "--backend", "gpt"], "error: backend: unknown backend 'gpt'"),
        (["hi", "--backend", "openai"], "error: api_key: no API key for openai"),
        (["hi", "--model", "gpt-4.1"], "error: backend: the rules backend takes no settings"),
        (["hi", "-p", "nowhere.yaml"], "error: nowhere.yaml"),
        (["hi", "--apply"], "error: --apply needs -o"),
        ([], "error: give TEXT or --jsonl FILE"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(args: list[str], message: str) -> None:
    result = nl(*args)
    assert result.exit_code == 2
    assert result.output.startswith(message)
    assert len(result.output.strip().splitlines()) == 1


def test_jsonl_batch(tmp_path: Path) -> None:
    batch = tmp_path / "in.jsonl"
    lines = [
        {"id": "a", "text": "drilling takes 2 hours"},
        "not json",
        {"id": 7, "text": "Good morning!"},
    ]
    batch.write_text("\n".join(x if isinstance(x, str) else json.dumps(x) for x in lines) + "\n")
    result = nl("--jsonl", batch)
    assert result.exit_code == 0
    answers = [json.loads(line) for line in result.output.splitlines()]
    assert [a["id"] for a in answers] == ["a", None, 7]
    assert answers[0]["changes"] == [{"constraint_type": 2, "parameters": ["T6", 2]}]
    assert "in.jsonl:2" in answers[1]["error"]
    assert answers[2]["changes"] == []


def test_an_llm_backend_from_the_command_line() -> None:
    answer = {
        "changes": [{"kind": "start_shift", "task": "T2", "hours": 1, "evidence": "an hour late"}],
        "questions": [],
    }
    with FakeLLM(openai_answer(answer)) as llm:
        os.environ["OPENAI_API_KEY"] = "k"
        try:
            ok = nl(TEXT, "--backend", "openai", "--base-url", llm.openai_url, "--json")
        finally:
            del os.environ["OPENAI_API_KEY"]
    assert ok.exit_code == 0, ok.output
    assert json.loads(ok.output)["changes"] == [{"constraint_type": 3, "parameters": ["T2", 1]}]
    assert llm.requests[0].body["model"] == "gpt-4.1"


def test_a_failing_service_is_exit_3() -> None:
    slow = Reply(openai_answer({"changes": [], "questions": []}).body, delay_s=5)
    with FakeLLM(slow, slow) as llm:  # the SDK tries twice
        url = llm.openai_url
        result = CliRunner(env={"OPENAI_API_KEY": "k", "SITETWIN_LLM_TIMEOUT": "0.2"}).invoke(
            app, ["nl", "parse", TEXT, "--backend", "openai", "--base-url", url]
        )
    assert result.exit_code == 3
    assert result.output.startswith("error: openai (http://127.0.0.1:")
    assert "did not answer within 0.2 s" in result.output


def test_a_real_process_exits_2_without_a_traceback() -> None:
    sitetwin = Path(sys.executable).parent / "sitetwin"
    proc = subprocess.run(
        [str(sitetwin), "nl", "parse", "drilling takes 2 hours", "--backend", "anthropic"],
        capture_output=True,
        text=True,
        timeout=60,
        env={k: v for k, v in os.environ.items() if not k.endswith("_API_KEY")},
    )
    assert proc.returncode == 2
    assert proc.stderr == (
        "error: api_key: no API key for anthropic: set ANTHROPIC_API_KEY "
        "(or SITETWIN_LLM_API_KEY)\n"
    )
