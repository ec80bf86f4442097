"""The public API of ``sitetwin.nl``: shapes, errors, spans and confidences."""

from __future__ import annotations

import pydantic
import pytest
from nl_catalogues import big_fleet, case_study

import sitetwin.nl as nl
from sitetwin.changes import SetDuration, ShiftStart
from sitetwin.domain import Project
from sitetwin.errors import InputError
from sitetwin.nl import Clarification, Extracted, Interpretation, interpret


def test_all_names_exist() -> None:
    assert sorted(nl.__all__) == [
        "BACKENDS",
        "Backend",
        "Clarification",
        "Extracted",
        "Interpretation",
        "LLM_BACKENDS",
        "MAX_TEXT_CHARS",
        "backend_names",
        "check_text",
        "interpret",
        "make_backend",
    ]
    for name in nl.__all__:
        assert hasattr(nl, name)


def test_unknown_backend() -> None:
    with pytest.raises(InputError, match=r"unknown backend 'gpt' .*hybrid"):
        interpret("painting takes 2 hours", case_study(), backend="gpt")


def test_too_long_text_is_refused() -> None:
    with pytest.raises(InputError, match=r"text: too long \(20016 characters"):
        interpret("painting takes 2 hours. " * 834, case_study())


def test_backends_plug_in(monkeypatch: pytest.MonkeyPatch) -> None:
    def echo(text: str, project: Project) -> Interpretation:
        return Interpretation(text=text, backend=project.name)

    monkeypatch.setitem(nl.BACKENDS, "echo", echo)
    assert interpret("hi", case_study(), backend="echo").backend == "Paper case study"


def test_results_are_frozen() -> None:
    result = interpret("painting takes 2 hours", case_study())
    assert result.backend == "rules"
    with pytest.raises(pydantic.ValidationError):
        result.changes[0].confidence = 0.1  # type: ignore[misc]
    with pytest.raises(pydantic.ValidationError):
        Extracted(change=SetDuration(task="T1", hours=1), span=(0, 1), text="x", confidence=1.5)


def test_round_trip_through_json() -> None:
    result = interpret("painting takes 2 hours; the window task is late", case_study())
    again = Interpretation.model_validate_json(result.model_dump_json())
    assert again == result
    assert isinstance(again.questions[0], Clarification)


def test_spans_cover_subject_cue_and_value() -> None:
    text = "Morning! Drilling takes 2 hours and painting is delayed by an hour. Thanks."
    result = interpret(text, case_study())
    assert [e.text for e in result.changes] == [
        "Drilling takes 2 hours",
        "painting is delayed by an hour",
    ]
    assert result.change_list == [
        SetDuration(task="T6", hours=2),
        ShiftStart(task="T13", hours=1),
    ]
    for e in result.changes:
        assert text[e.span[0] : e.span[1]] == e.text


def test_spans_keep_the_original_case_and_quotes() -> None:
    text = "The WALL PAINTING\u2019s going to take 2 hours"
    (e,) = interpret(text, case_study()).changes
    assert e.text == "WALL PAINTING\u2019s going to take 2 hours"


def confidence(text: str, project: Project | None = None) -> float:
    result = interpret(text, project or case_study())
    assert len(result.changes) == 1, result
    return result.changes[0].confidence


def test_fuzzy_matches_are_less_certain() -> None:
    assert confidence("paintng takes 2 hours") < confidence("painting takes 2 hours")
    assert confidence("electrcal condiut instalation takes 2 hours") < confidence(
        "electrical conduit installation takes 2 hours"
    )


def test_hedged_text_is_less_certain() -> None:
    assert confidence("painting probably takes 2 hours") < confidence("painting takes 2 hours")


def test_full_names_are_more_certain_than_a_word_of_them() -> None:
    assert confidence("painting takes 2 hours") < confidence("wall painting takes 2 hours")


def test_robots_by_capability_are_less_certain_than_by_name() -> None:
    described = confidence("a robot with a spray gun is down", big_fleet())
    named = confidence("a sprayer robot is down", big_fleet())
    assert described < named


def test_empty_and_whitespace_text() -> None:
    for text in ("", "   ", "...", "?"):
        result = interpret(text, case_study())
        assert result.changes == []
        assert result.questions == []
