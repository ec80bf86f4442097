"""The number and duration grammar."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from sitetwin.nl.numbers import (
    COUNT,
    DURATION,
    DURATION_NAMED_PLAIN,
    FACTOR,
    TIME_OR_DURATION,
    Count,
    parse_count,
    parse_duration,
    parse_factor,
    parse_number,
    parse_ordinal,
    parse_timepoint,
)


@pytest.mark.parametrize(
    ("text", "hours"),
    [
        ("an hour and a half", 1.5),
        ("forty-five minutes", 0.75),
        ("a quarter of an hour", 0.25),
        ("quarter of an hour", 0.25),
        ("three quarters of an hour", 0.75),
        ("90 min", 1.5),
        ("90 mins", 1.5),
        ("1.5 hours", 1.5),
        ("half an hour", 0.5),
        ("a half hour", 0.5),
        ("150 minutes", 2.5),
        ("two hours", 2.0),
        ("an hour", 1.0),
        ("2h", 2.0),
        ("2 hrs", 2.0),
        ("a 2-hour", 2.0),
        ("2 hours and 15 minutes", 2.25),
        ("1 hour 30 minutes", 1.5),
        ("1h30", 1.5),
        ("two and a half hours", 2.5),
        ("one-and-a-half hours", 1.5),
        ("two hours and a half", 2.5),
        ("a couple of hours", 2.0),
        ("twenty five minutes", 25 / 60),
        ("a hundred and twenty minutes", 2.0),
        ("0.25 hours", 0.25),
        ("1/2 hour", 0.5),
    ],
)
def test_durations_in_hours(text: str, hours: float) -> None:
    m = re.search(DURATION, text)
    assert m is not None
    d = parse_duration(m.group())
    assert d is not None
    assert d.hours == pytest.approx(hours, abs=1e-5)
    assert not d.extra


@pytest.mark.parametrize(
    "text", ["another 30 minutes", "an extra hour", "30 more minutes", "an additional 15 minutes"]
)
def test_durations_said_to_come_on_top(text: str) -> None:
    m = re.search(DURATION, text)
    assert m is not None
    d = parse_duration(m.group())
    assert d is not None
    assert d.extra


@pytest.mark.parametrize(
    "text", ["one of the robots", "two cargo robots", "hour 6", "the 2nd floor"]
)
def test_no_duration_without_a_unit_of_time(text: str) -> None:
    assert re.search(DURATION, text) is None


@pytest.mark.parametrize(
    ("text", "factor"),
    [
        ("twice as long", 2.0),
        ("double the time", 2.0),
        ("half the time", 0.5),
        ("half as long", 0.5),
        ("three times as long", 3.0),
        ("3 times longer", 3.0),
        ("50% longer", 1.5),
        ("20 percent faster", 0.8),
    ],
)
def test_factors_of_the_current_duration(text: str, factor: float) -> None:
    m = re.search(FACTOR, text)
    assert m is not None
    assert parse_factor(m.group()) == pytest.approx(factor)


@pytest.mark.parametrize(
    ("text", "hours"),
    [
        ("hour 6", 6.0),
        ("the 6th hour", 6.0),
        ("the third hour", 3.0),
        ("2 hours into the shift", 2.0),
        ("6 hours", 6.0),
        ("t=4", 4.0),
    ],
)
def test_points_of_plan_time(text: str, hours: float) -> None:
    m = re.search(TIME_OR_DURATION, text)
    assert m is not None
    assert parse_timepoint(m.group()) == pytest.approx(hours)


@pytest.mark.parametrize(
    ("text", "count"),
    [
        ("two", Count(2)),
        ("a couple of", Count(2)),
        ("one", Count(1)),
        ("an", Count(1)),
        ("both", Count(2)),
        ("another", Count(1, another=True)),
        ("all", Count(None, every=True)),
        ("several", Count(None)),
        ("3", Count(3)),
    ],
)
def test_counts(text: str, count: Count) -> None:
    assert re.fullmatch(COUNT, text)
    assert parse_count(text) == count


@pytest.mark.parametrize(
    ("text", "value"),
    [("forty-five", 45), ("twelve", 12), ("1.5", 1.5), ("1/4", 0.25), ("one hundred", 100)],
)
def test_numbers_in_words_and_digits(text: str, value: float) -> None:
    assert parse_number(text) == value


def test_not_numbers() -> None:
    assert parse_number("plenty") is None
    assert parse_duration("a while") is None
    assert parse_count("the") is None
    assert parse_ordinal("second") == 2
    assert parse_ordinal("3rd") == 3
    assert parse_ordinal("next") is None


def test_compact_duration_grammar_matches_as_the_parsing_one() -> None:
    """``DURATION`` is written compactly (fast to compile); it must match what the grammar
    ``parse_duration`` reads matches, at every position of hand-written messages."""
    compact, full = re.compile(DURATION), re.compile(DURATION_NAMED_PLAIN)
    data = Path(__file__).parent / "data"
    texts = [
        json.loads(line)["text"].lower()
        for f in sorted(data.glob("messages_*.jsonl"))
        for line in f.read_text().splitlines()
    ]
    texts += [
        "2h30 late, an hour and a half, a couple of hours and a half, 1 and a half hours",
        "2 and three quarters hours, an extra 15 min, another hour, a quarter of an hour",
        "three-quarters of an hour, half an hour, 90m, 2 hours 45, a full hour, a single hour",
        "two hours, 30 minutes; one hour and half; a hundred and twenty minutes; an half hour",
        "forty-five minutes, a couple of minutes, 1.5h, 3 hrs, twenty five mins, a minute",
    ]
    for text in texts:
        for pos in range(len(text)):
            a, b = compact.match(text, pos), full.match(text, pos)
            assert (a and a.group()) == (b and b.group()), text[pos : pos + 40]
