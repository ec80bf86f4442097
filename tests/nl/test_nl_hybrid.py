"""``hybrid``: the rules first, a (fake) model only for the clauses they were unsure of."""

from __future__ import annotations

import os

import pytest
from fake_llm import FakeLLM, anthropic_tool, openai_answer
from nl_catalogues import case_study

from sitetwin.changes import AddDependency, SetDuration, ShiftStart
from sitetwin.nl import interpret
from sitetwin.nl.hybrid import silent_clauses, unsure_regions
from sitetwin.nl.llm import LLMConfigError


@pytest.fixture(autouse=True)
def clean_env(monkeypatch: pytest.MonkeyPatch) -> None:
    for var in [v for v in os.environ if v.startswith("SITETWIN_LLM_") or v.endswith("_API_KEY")]:
        monkeypatch.delenv(var, raising=False)


TEXT = "Drilling takes 2 hours. The window task is delayed by an hour."
UNSURE = "The window task is delayed by an hour"


def test_only_the_unsure_clause_goes_to_the_model() -> None:
    answer = {
        "changes": [
            # the model also repeats the sure clause: outside the focus, so it is dropped
            {"kind": "duration", "task": "T6", "hours": 2, "evidence": "Drilling takes 2 hours"},
            {"kind": "start_shift", "task": "T9", "hours": 1, "evidence": UNSURE},
        ],
        "questions": [],
    }
    with FakeLLM(openai_answer(answer)) as llm:
        result = interpret(
            TEXT, case_study(), backend="hybrid", api_key="k", base_url=llm.openai_url
        )
    assert result.backend == "hybrid"
    assert result.change_list == [SetDuration(task="T6", hours=2), ShiftStart(task="T9", hours=1)]
    assert result.questions == []
    assert result.changes[0] == interpret(TEXT, case_study()).changes[0]  # the rules' reading
    prompt = llm.requests[0].body["messages"][1]["content"]
    focus = prompt.split("FOCUS:", 1)[1]
    assert f'1. "{UNSURE}"' in focus
    assert "Drilling" not in focus


def test_a_sure_reading_asks_no_model() -> None:
    with FakeLLM() as llm:
        result = interpret(
            "Drilling takes 2 hours.", case_study(), backend="hybrid", api_key="k",
            base_url=llm.openai_url,
        )  # fmt: skip
    assert result.change_list == [SetDuration(task="T6", hours=2)]
    assert llm.requests == []


def test_a_silent_clause_goes_to_the_model_too() -> None:
    text = "Drilling takes 2 hours. Painting goes after the inspection. Thanks, all!"
    answer = {
        "changes": [
            {
                "kind": "add_dependency",
                "task": "T14",
                "successor": "T13",
                "evidence": "Painting goes after the inspection",
            }
        ],
        "questions": [],
    }
    with FakeLLM(openai_answer(answer)) as llm:
        result = interpret(
            text, case_study(), backend="hybrid", api_key="k", base_url=llm.openai_url
        )
    assert result.change_list == [
        SetDuration(task="T6", hours=2),
        AddDependency(task="T14", successor="T13"),
    ]
    focus = llm.requests[0].body["messages"][1]["content"].split("FOCUS:", 1)[1]
    assert '1. "painting goes after the inspection"' in focus.lower()
    assert "thanks" not in focus.lower()  # names nothing of the project: not asked about


def test_silent_clauses() -> None:
    text = "Painting looks great. Everyone attended the toolbox talk. Is R1-2 down?"
    result = interpret(text, case_study())
    assert silent_clauses(text, case_study(), result) == [(0, len("Painting looks great"))]


def test_an_unreachable_model_leaves_the_rules_reading() -> None:
    with FakeLLM() as llm:
        url = llm.openai_url
    result = interpret(
        TEXT, case_study(), backend="hybrid", api_key="k", base_url=url, network_retries=0
    )
    assert result.change_list == [SetDuration(task="T6", hours=2)]
    assert [q.about for q in result.questions] == ["task"]
    assert "the rules' reading stands" in result.notes[0]


def test_the_model_is_chosen_by_sitetwin_llm_backend(monkeypatch: pytest.MonkeyPatch) -> None:
    answer: dict[str, list[object]] = {"changes": [], "questions": []}
    with FakeLLM(anthropic_tool(answer)) as llm:
        monkeypatch.setenv("SITETWIN_LLM_BACKEND", "anthropic")
        monkeypatch.setenv("ANTHROPIC_API_KEY", "k")
        result = interpret(TEXT, case_study(), backend="hybrid", base_url=llm.anthropic_url)
    assert llm.requests[0].path == "/v1/messages"
    assert result.change_list == [SetDuration(task="T6", hours=2)]
    assert result.questions == []  # the model saw nothing to change there


def test_no_key_fails_before_reading() -> None:
    with pytest.raises(LLMConfigError, match="OPENAI_API_KEY"):
        interpret("Drilling takes 2 hours.", case_study(), backend="hybrid")


def test_unsure_regions_are_whole_clauses() -> None:
    text = "Drilling takes 2 hours, and the window task is late; painting too."
    s = text.index("window")
    assert unsure_regions(text, [(s, s + 6)]) == [(text.index("the window"), text.index(";"))]
    assert unsure_regions(text, [(0, 3), (1, 5)]) == [(0, text.index(","))]
