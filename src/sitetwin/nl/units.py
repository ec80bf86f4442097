"""Amounts a terse note gives without their unit: "the delivery is 15 late", "behind by ninety".

Nobody on site is 15 hours late: a bare number of ten or more right before *late* / *early*
/ *behind*, or after *late by* / *behind by* where the phrase ends, is minutes. The unit is
written in ("15 min late") so the duration grammar reads it; smaller bare numbers stay as
they are (2 could be hours) and the rules ask.
"""

from __future__ import annotations

import re

from sitetwin.nl.numbers import NUMBER, parse_number

__all__ = ["implied_minutes"]

_BEFORE = re.compile(
    rf"(?<![\w.:])(?P<n>{NUMBER})(?=\s+(?:late|early|later|earlier|behind|ahead|overdue)\b)"
)
_AFTER = re.compile(
    rf"\b(?:late|behind|delayed|early|ahead|earlier|later|pushed|slipped|back)\s+by\s+"
    rf"(?P<n>{NUMBER})(?=\s*(?:$|[,.;!)]|too\b|as\s+well\b|also\b|and\b|so\b|but\b))"
)
_SMALLEST = 10


def implied_minutes(text: str) -> list[tuple[int, int, str]]:
    """``(end, end, " min")`` after each bare number of ``text`` that means minutes."""
    out: list[tuple[int, int, str]] = []
    for rx in (_BEFORE, _AFTER):
        for m in rx.finditer(text):
            n = parse_number(m.group("n"))
            if n is not None and n >= _SMALLEST and n == int(n):
                out.append((m.end("n"), m.end("n"), " min"))
    return sorted(set(out))
