"""Misspelt cue words are repaired, spans still point into what the user wrote."""

from __future__ import annotations

import pytest
from nl_catalogues import case_study

from sitetwin.changes import ShiftStart
from sitetwin.nl import interpret
from sitetwin.nl.spelling import repair


@pytest.mark.parametrize(
    ("text", "fixed"),
    [
        ("painting delayd by an hour", "painting delayed by an hour"),
        ("dealyed by 2 hours", "delayed by 2 hours"),
        ("postponned 2 hrs", "postponed 2 hrs"),
        ("30 minuts late", "30 minutes late"),
        ("reschedualed to hour 3", "rescheduled to hour 3"),
    ],
)
def test_typos_of_cue_words(text: str, fixed: str) -> None:
    assert repair(text).text == fixed


@pytest.mark.parametrize(
    "text",
    [
        "the worker is remote and the roof leaked",
        "the printer printed the shafts",
        "we waited and talked, then cleaned up",
        "painter painters change",
        "short words stay: delyd lat",
    ],
)
def test_real_words_stay(text: str) -> None:
    assert repair(text).text == text


def test_catalogue_words_stay() -> None:
    assert repair("the wirring crew", known={"wirring"}).text == "the wirring crew"


def test_offsets_map_back() -> None:
    r = repair("x delayd y")
    assert r.text == "x delayed y"
    assert r.span(2, 9) == (2, 8)
    assert r.span(10, 11) == (9, 10)


def test_spans_are_the_users_words() -> None:
    text = "Painting delayd by an hour, and the duct delivry is postponned 30 minuts."
    result = interpret(text, case_study())
    assert result.change_list == [
        ShiftStart(task="T13", hours=1),
        ShiftStart(task="T5", hours=0.5),
    ]
    assert [e.text for e in result.changes] == [
        "Painting delayd by an hour",
        "duct delivry is postponned 30 minuts",
    ]
    for e in result.changes:
        assert text[e.span[0] : e.span[1]] == e.text
