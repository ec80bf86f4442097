"""The plan hour a chat line settles on: "ok go with hour 6 then", "fine, by hour 7, not 6".

In a thread, a deadline or earliest start said first is often bargained over; the line that
agrees names only the hour ("make it hour 1.5", "we'll put hour 10", "ok 1.5"). Such a line
names no task: it moves the hour of the last deadline or earliest start said, or of the one
last asked about ("can the inspection be done by hour 8?").
"""

from __future__ import annotations

import re

from sitetwin.nl.numbers import NUMBER, parse_number

__all__ = ["AGREED_FIRST", "SPEAKERS", "agreed_point"]

_SAYS = r"(?:[a-z][\w .&-]{0,24}(?:\([\w .&-]{1,24}\))?:\s*)?"
SPEAKERS = re.compile(r"(?m)^[ \t]*(?:>[ \t]*)?[a-z][\w .&-]{0,24}(?:\([\w .&-]{1,24}\))?:\s")
"""A post's speaker, quoted ones too ("> client: ..."): a thread has two or more."""
_POINT = re.compile(
    r"\b(?:go\s+with|make\s+it|(?:we'll|we\s+will|let's|i'll)\s+(?:put|say|go\s+with|make\s+it)"
    r"|put\s+it\s+at|by|at)\s+(?:hour|hr|h)\s*(?P<n>" + NUMBER + r")(?![\w.])"
)
_AGREEING = re.compile(
    r"\b(?:ok(?:ay)?|fine|agreed|then|instead|go\s+with|make\s+it|we'll\s+put|we\s+will\s+put)\b"
)
_BARE = re.compile(
    r"\s*" + _SAYS + r"(?:(?:ok(?:ay)?|yes|yeah|fine|agreed|right|sure)[\s,!.]+)+"
    r"(?:hour\s+)?(?P<n>\d+(?:\.\d+)?)(?:[\s,!.]+(?:then|it\s+is|ok|fine|agreed))*[\s,!.]*"
)
"""A bare agreed number ("ok 1.5") after a plan hour was bargained over."""


AGREED_FIRST = re.compile(
    r"\s*" + _SAYS + r"(?:(?:ok(?:ay)?|yes|yeah|yep|right|agreed|sure|correct)[\s,!.]+)+"
    r"(?P<n>\d+(?:\.\d+)?)\s*(?P<u>h\b|hrs?\b|hours?\b|mins?\b|minutes?\b)?[\s,!.]*"
)
"""An amount agreed on with the agreeing word first: "right, 2.5", "ok 1.25h"."""


def agreed_point(text: str, start: int, end: int) -> float | None:
    """The plan hour ``text[start:end]`` (one chat line) agrees on, if it agrees on one."""
    if (m := _BARE.fullmatch(text, start, end)) is None:
        m = None
        for found in _POINT.finditer(text, start, end):
            m = found
        if m is None or not _AGREEING.search(text, start, end):
            return None
    n = parse_number(m.group("n"))
    return n if n is not None and 0 <= n <= 48 else None
