"""Clause splitting keeps offsets and separates the facts a sentence strings together."""

from __future__ import annotations

import pytest

from sitetwin.nl.clauses import split_clauses
from sitetwin.nl.text import normalise


def clauses(text: str) -> list[str]:
    return [c.text for c in split_clauses(normalise(text))]


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (
            "Drilling takes 2 hours. Painting is late.",
            ["drilling takes 2 hours", "painting is late"],
        ),
        (
            "drilling takes 2 hours; painting is late",
            ["drilling takes 2 hours", "painting is late"],
        ),
        (
            "drilling takes 2 hours, and painting is late",
            ["drilling takes 2 hours", "painting is late"],
        ),
        (
            "drilling takes 2 hours and also painting is late",
            ["drilling takes 2 hours", "painting is late"],
        ),
        (
            "drilling takes 2 hours. Additionally, painting is late",
            ["drilling takes 2 hours", "painting is late"],
        ),
        (
            "the worker is sick; however, another one can arrive in an hour",
            ["the worker is sick", "another one can arrive in an hour"],
        ),
        ("painting is late while wiring is early", ["painting is late", "wiring is early"]),
        ("T8.2 takes 1.5 hours", ["t8.2 takes 1.5 hours"]),
        ("It takes 1.5 hours.", ["it takes 1.5 hours"]),
    ],
)
def test_split(text: str, expected: list[str]) -> None:
    assert clauses(text) == expected


def test_a_negated_while_stays_one_conflict() -> None:
    assert clauses("drilling cannot happen while wiring is ongoing") == [
        "drilling cannot happen while wiring is ongoing"
    ]


def test_and_before_a_verb_shares_the_subject() -> None:
    text = "two robots were not charged, and have now run out of power"
    assert clauses(text) == [text]


def test_offsets_point_into_the_original() -> None:
    text = "Due to rain, drilling takes 2 hours; however, Painting is late!"
    for c in split_clauses(normalise(text)):
        assert text[c.start : c.end].lower() == c.text


def test_questions_are_marked() -> None:
    got = split_clauses(normalise("Painting takes 2 hours. Is drilling late?"))
    assert [c.question for c in got] == [False, True]
