"""Amounts a terse note gives without their unit: "the delivery is 15 late", "takes 2.5".

Nobody on site is 15 hours late: a bare number of ten or more right before *late* / *early*
/ *behind*, or after *late by* / *behind by* where the phrase ends, is minutes. The unit is
written in ("15 min late") so the duration grammar reads it; smaller bare numbers stay as
they are (2 could be hours) and the rules ask. A bare number as what work takes ("takes
2.5") is hours.
"""

from __future__ import annotations

import re

from sitetwin.nl.numbers import NUMBER, parse_number

__all__ = ["implied_minutes"]

_BEFORE = re.compile(
    rf"(?<![\w.:])(?P<n>{NUMBER})(?!\.?\d)(?=\s+(?:late|early|later|earlier|behind|ahead|overdue)\b)"
)
_AFTER = re.compile(
    rf"\b(?:late|behind|delayed|early|ahead|earlier|later|pushed|slipped|back)\s+by\s+"
    rf"(?P<n>{NUMBER})(?!\.?\d)(?=\s*(?:$|[,.;!)]|too\b|as\s+well\b|also\b|and\b|so\b|but\b))"
)
_PRIME = re.compile(r"(?<![\w.:'])(?P<n>[1-9]\d?)(?=')(?!'\w)")
"""A prime after minutes, as written on plans and notes: "window install 45'"."""
_SMALLEST = 10
_SIGNED = re.compile(
    r"(?<![\w.])[+-](?P<n>\d{2,3})(?=\s*(?:$|[,.;!)]|and\b|late\b|early\b|start\b|delay\b))"
)
"""A sign on a bare number is a shift in minutes: "glass delivery +45"."""
_TAKES = re.compile(
    r"\b(?:take|takes|taking|need|needs|lasts?|is\s+now|now)\s+(?P<n>\d{1,2}(?:\.\d+)?)(?!\.?\d)"
    r"(?=\s*(?:$|[,.;!)]|and\b|now\b|instead\b|today\b))"
)
"""A bare number as the length of work is hours: "the duct install itself takes 2.5"."""


_LISTED = re.compile(
    r"(?<=[a-z])\s+(?P<n>\d{1,2}\.\d{1,2}|(?:one|two|three|four|five|six|\d)\s+and\s+a\s+half)"
    r"(?=\s*(?:$|[,.;!)]))"
)
"""A fraction of hours after a task in a list that gives hours ("duct 3hrs. framing 2.5")."""
_HOURS_SAID = re.compile(r"\d\s*(?:h|hr|hrs)\b|\bhours\b|\b(?:an?|one)\s+hour\b")


def implied_minutes(text: str) -> list[tuple[int, int, str]]:
    """``(end, end, unit)`` after each bare number of ``text`` whose unit goes unsaid."""
    out: list[tuple[int, int, str]] = []
    for rx in (_BEFORE, _AFTER, _SIGNED, _PRIME):
        for m in rx.finditer(text):
            n = parse_number(m.group("n"))
            if n is not None and n >= _SMALLEST and n == int(n):
                out.append((m.end("n"), m.end("n"), " min"))
    out.extend((m.end("n"), m.end("n"), " h") for m in _TAKES.finditer(text))
    if _HOURS_SAID.search(text):
        out.extend((m.end("n"), m.end("n"), " hours") for m in _LISTED.finditer(text))
    return sorted(set(out))
