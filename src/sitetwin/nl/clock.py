"""Clock times as plan hours, where the text says which clock time hour 0 is.

The plan counts hours from its start, so "by 2pm" cannot be placed on it without knowing
when the shift starts; the rules ask. But a message often says it: "Plan hour 0 = 8am",
"our shift starts at 07:00, which is hour 0", "we start at seven". Then every later clock
time after a word of time ("till 2pm", "before half past ten", "by twelve") is rewritten
as the plan hour it is ("till hour 6"), and the cue patterns read it as any other.
"""

from __future__ import annotations

import re

from sitetwin.nl.numbers import parse_number

__all__ = ["plan_hours"]

_WORD_HOURS = (
    "one|two|three|four|five|six|seven|eight|nine|ten|eleven|twelve"  # a clock says no more
)
_CLOCK = (
    rf"(?:(?:half\s+past|quarter\s+past|quarter\s+to)\s+(?:\d{{1,2}}|{_WORD_HOURS})"
    rf"|\d{{1,2}}(?::\d\d)?\s*(?:am|pm|a\.m\.|p\.m\.)|\d{{1,2}}:\d\d|noon|midday"
    rf"|(?:{_WORD_HOURS})(?:\s+o'clock)?|\d{{1,2}}\s+o'clock)"
)
_BASE = re.compile(
    rf"\bhour\s+(?:0|zero)\s*(?:=|is|:|-|was)\s*(?:at\s+)?(?P<a>{_CLOCK})(?![\w:])"
    rf"|\b(?P<b>{_CLOCK})\s*[,(]?\s*(?:-+\s*)?(?:which\s+is|that's|that\s+is|is|=|-)\s*"
    r"(?:(?:the|our|plan|planner's)\s+)?hour\s+(?:0|zero)\b"
    rf"|\b(?:shift|we|day|work|plan|crew|site)\s+(?:starts?|started|begins?|began|kicks?\s+off"
    rf"|kicked\s+off|opens?|opened)\s+(?:at\s+)?(?P<c>{_CLOCK})(?![\w:])"
    rf"|(?:^|\n|\b(?:shift|shifts|day|site|work)(?:\s+(?:pattern|times?|hours))?\s*[:=-])[\s*-]*"
    rf"(?P<d>{_CLOCK})\s+(?:start|kick-?off)\b(?!\s+(?:of|for)\b)"
)
"""When hour 0 is: "hour 0 = 8am", "07:00, that's hour 0", "shift starts at 7", and a log's
or shift note's "Shift pattern: 07:00 start" (a line that opens with the time)."""
_AT_TIME = re.compile(
    rf"\b(?:by|before|until|till|til|at|from|after|no\s+later\s+than|not\s+before)\s+"
    rf"(?P<t>{_CLOCK})(?![\w:])(?!\s+(?:of|more|extra|hours?|minutes?|mins?|h)\b)"
)


def _hours(clock: str) -> tuple[float, bool] | None:
    """The clock time in hours of the day, and whether it said am or pm."""
    s = clock.strip().replace(".", "")
    if s in ("noon", "midday"):
        return 12.0, True
    if m := re.fullmatch(r"(half past|quarter past|quarter to)\s+(\S+)", s):
        h = parse_number(m.group(2))
        if h is None:
            return None
        shift = {"half past": 0.5, "quarter past": 0.25, "quarter to": -0.25}[m.group(1)]
        return h + shift, False
    m = re.fullmatch(r"(\d{1,2}|[a-z]+)(?::(\d\d))?\s*(am|pm)?(?:\s+o'clock)?", s)
    if m is None:
        return None
    h = parse_number(m.group(1))
    if h is None or h > 24:
        return None
    h += int(m.group(2) or 0) / 60
    if m.group(3) == "pm" and h < 12:
        h += 12
    if m.group(3) == "am" and h >= 12:
        h -= 12
    return h, m.group(3) is not None


_THEN = re.compile(r"\b(?:before|until|till|by|at)\s+(?P<t>then)\b")
_HOUR = re.compile(r"\bhour\s+(?P<n>\d+(?:\.\d+)?)\b")


def plan_hours(text: str) -> list[tuple[int, int, str]]:
    """``(start, end, "hour N")`` for each clock time of ``text`` once hour 0 is stated, and
    for "then" after a time ("has to leave at hour 6, so ... finished by then")."""
    clocks = _clocks(text)
    said = sorted(
        [(m.start(), f"hour {m.group('n')}") for m in _HOUR.finditer(text)]
        + [(s, new) for s, _, new in clocks]
    )
    thens: list[tuple[int, int, str]] = []
    for m in _THEN.finditer(text):
        before = [new for s, new in said if m.start() - 200 <= s < m.start()]
        if before:
            thens.append((m.start("t"), m.end("t"), before[-1]))
    return sorted([*clocks, *thens])


def _clocks(text: str) -> list[tuple[int, int, str]]:
    base = _BASE.search(text)
    if base is None:
        return []
    group = next(g for g in ("a", "b", "c", "d") if base.group(g) is not None)
    start = _hours(base.group(group))
    if start is None:
        return []
    zero = start[0]
    out: list[tuple[int, int, str]] = []
    for m in _AT_TIME.finditer(text):
        if base.start() <= m.start("t") < base.end():
            continue
        said = _hours(m.group("t"))
        if said is None:
            continue
        h, marked = said
        if not marked and h < zero:  # "we start at seven ... by two": two in the afternoon
            h += 12
        hours = round(h - zero, 4)
        if hours < 0:
            continue
        value = f"{hours:g}"
        out.append((m.start("t"), m.end("t"), f"hour {value}"))
    return out
