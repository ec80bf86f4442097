"""Cue patterns: the phrases that say *what kind* of change a clause states.

Each cue is a regex over normalised text, with the quantity it needs (a duration, a factor,
a point of plan time) built in, so "an hour late" and "delayed by an hour" carry their value.
Which task or robot a cue is about is decided later, from its position (``rules``). The
patterns live in ``cues_time``, ``cues_order`` and ``cues_robots``; this module finds them.
"""

from __future__ import annotations

import re
from functools import cache

from sitetwin.nl.cue_base import VAGUE, Cue, Kind, Spec
from sitetwin.nl.cues_logic import LOGIC_SPECS
from sitetwin.nl.cues_ops import OPS_SPECS
from sitetwin.nl.cues_order import ORDER_SPECS
from sitetwin.nl.cues_robots import ROBOT_SPECS
from sitetwin.nl.cues_time import TIME_SPECS
from sitetwin.nl.fallback import fallback_words
from sitetwin.nl.numbers import (
    COUNT,
    DURATION,
    FACTOR,
    TIMEPOINT,
    parse_duration,
    parse_factor,
    parse_number,
    parse_timepoint,
)

__all__ = ["Cue", "Kind", "cue_words", "find_cues"]

_SPECS: tuple[Spec, ...] = (*TIME_SPECS, *ORDER_SPECS, *LOGIC_SPECS, *ROBOT_SPECS, *OPS_SPECS)
_PRIORITY = {id(spec): i for i, spec in enumerate(_SPECS)}
_NOT_BACK = frozenset(
    re.findall(
        r"\w+",
        "went go goes going put pushed push moved move set held way step stepped fall fell bring "
        "brought pull pulled get got come came sent send",
    )
)
_FACTOR_WORDS = {"doub": 2.0, "trip": 3.0, "halv": 0.5}
_ON_TOP = re.compile(r"\b(?:another|a\s+further|further|extra|additional)\s+$")
_MORE_AFTER = re.compile(r"\s+(?:longer|more|extra|additional|over)\b")
_LONGER_AFTER = re.compile(r"\s*longer\b")
"""After a "+1 h" that would be a delay: "drilling +1hr longer" lengthens the work."""
_LESS_AFTER = re.compile(r"\s+(?:less|shorter|quicker|faster|fewer)\b")


def _value(spec: Spec, m: re.Match[str], text: str) -> tuple[Kind, float | None, int]:
    """The cue's value and kind (a duration may turn out to be an increase), and its end."""
    raw = m.group("v") if spec.pattern.has_value else None
    end = m.end()
    if raw is None:
        return spec.kind, None, end
    kind = spec.kind
    value: float | None
    if kind in (Kind.DURATION, Kind.DURATION_DELTA, Kind.SHIFT):
        d = parse_duration(raw)
        value = None if d is None else d.hours * spec.sign
        if kind is Kind.DURATION and d is not None:
            after = text[m.end("v") :]
            if _ON_TOP.search(text, m.start(), m.start("v")):  # "need another 30 mins"
                kind = Kind.DURATION_DELTA
            if more := _MORE_AFTER.match(after):
                kind, end = Kind.DURATION_DELTA, max(end, m.end("v") + more.end())
            elif less := _LESS_AFTER.match(after):
                kind, value, end = Kind.DURATION_DELTA, -d.hours, max(end, m.end("v") + less.end())
            elif d.extra:
                kind = Kind.DURATION_DELTA
        longer = _LONGER_AFTER.match(text, m.end("v")) if kind is Kind.SHIFT else None
        if longer is not None and d is not None:
            kind, end = Kind.DURATION_DELTA, max(end, longer.end())
    elif kind is Kind.DURATION_FACTOR:
        value = parse_factor(raw)
        if value is None:
            value = next((f for k, f in _FACTOR_WORDS.items() if raw.startswith(k)), None)
    elif kind is Kind.CLOCK:
        value = None
    elif kind in (Kind.ROBOT_TOTAL, Kind.ROBOT_ADDED):  # "sprayer x2", "R2 fleet +1"
        value = parse_number(raw)
    else:
        value = parse_timepoint(raw)
    return kind, value, end


_MAY_BE_TIME = re.compile(r"\d|hour|hr|min|half|quarter|\bh\b")
"""Every duration and point of plan time has a digit or one of these words."""
_MAY_BE_FACTOR = re.compile(r"twice|double|triple|thrice|half|times|%|percent|per\s+cent")


def _quantities(text: str, start: int, stop: int) -> frozenset[str]:
    """Which quantities the text may hold: a pattern whose value needs one it cannot hold
    cannot match. A word test, far cheaper than the grammar (an overestimate is safe)."""
    found: set[str] = set()
    if _MAY_BE_TIME.search(text, start, stop):
        found |= {"D", "TP", "TD"}
    if _MAY_BE_FACTOR.search(text, start, stop):
        found.add("F")
    return frozenset(found)


@cache
def _literals() -> tuple[str, ...]:
    """Every spec's required literals, once: a clause is searched for each of them once
    (a substring test), and a spec none of whose literals it holds is not run."""
    found: set[str] = set()
    for spec in _SPECS:
        found |= spec.pattern.literals or frozenset()
    return tuple(sorted(found))


def find_cues(text: str, start: int = 0, end: int | None = None) -> list[Cue]:
    """Non-overlapping cues in ``text[start:end]``, longest first where they compete."""
    stop = len(text) if end is None else end
    present = _quantities(text, start, stop)
    segment = text[start:stop]
    said = {lit for lit in _literals() if lit in segment}
    found: list[tuple[int, int, Spec, Cue]] = []
    for spec in _SPECS:
        if spec.pattern.needs is not None and spec.pattern.needs not in present:
            continue
        lits = spec.pattern.literals
        if lits is not None and lits.isdisjoint(said):
            continue
        for m in spec.pattern.finditer(text, start, stop):
            if m.end() == m.start():
                continue
            if spec.kind is Kind.ROBOT_BACK and m.group().startswith("back"):
                before = text[start : m.start()].split()
                if before and before[-1] in _NOT_BACK:
                    continue
            kind, value, cue_end = _value(spec, m, text)
            if spec.pattern.has_value and value is None and kind is not Kind.CLOCK:
                continue
            cue = Cue(
                kind,
                m.start(),
                min(cue_end, stop),
                value,
                spec.pred_first,
                spec.weak,
                spec.strong,
            )
            found.append((cue.end - cue.start, _PRIORITY[id(spec)], spec, cue))
    found.sort(key=lambda f: (f[3].kind in VAGUE, -f[0], f[1]))
    chosen: list[Cue] = []
    for _, _, _, cue in found:
        if all(cue.end <= c.start or cue.start >= c.end for c in chosen):
            chosen.append(cue)
    chosen.sort(key=lambda c: c.start)
    return chosen


def cue_words() -> frozenset[str]:
    """Every word the cue patterns and the number grammar spell out (for ``spelling``)."""
    sources = [spec.pattern.pattern for spec in _SPECS] + [DURATION, FACTOR, TIMEPOINT, COUNT]
    words: set[str] = set()
    for src in sources:
        words.update(re.findall(r"[a-z]{3,}", re.sub(r"\\[a-zA-Z]", " ", src)))
    return frozenset(words) | fallback_words()
