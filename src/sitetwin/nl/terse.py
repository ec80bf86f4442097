"""Terse notes: a task and an amount with no verb ("frame install 2h", "painting: 1.5 h").

Foremen's texts and lists drop the verb ("wiring takes 2.5 h, painting 1.5 h"). A duration
(or a factor) right after a task mention, ending its clause or list item, is read as the
task's new duration; "15 min extra" as an increase. Such a cue is less certain than one
with a verb, and never overrides one.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from sitetwin.nl.cue_base import Cue, Kind
from sitetwin.nl.mentions import TaskMention
from sitetwin.nl.numbers import DURATION, FACTOR, compiled, parse_duration, parse_factor

__all__ = ["terse_cues"]

_AMOUNT = rf"(?P<d>{DURATION})|(?P<f>{FACTOR}|double\s+the\s+time)"
_GAP = re.compile(
    r"\s*(?:[:=~]|-+>?|\u2192|\s-\s)?\s*(?:(?:now|approx\.?|about|around|roughly|is|will\s+be"
    r"|should\s+be|dur\.?|duration)\s+)?$"
)
_END = re.compile(
    r"(?P<x>\s+(?:extra|more|longer|over|less|shorter|total|in\s+total))?(?:\s+now\b)?"
    r"\s*(?:$|[,;.!()?]|\band\b|\bthen\b|\beach\b)"
)


def terse_cues(
    text: str, start: int, end: int, tasks: Sequence[TaskMention], cues: Sequence[Cue]
) -> list[Cue]:
    """Verb-less duration cues in ``text[start:end]`` that no other cue already covers."""
    out: list[Cue] = []
    for m in compiled(_AMOUNT).finditer(text, start, end):
        if any(c.start < m.end() and m.start() < c.end for c in cues):
            continue
        before = [
            t for t in tasks if t.end <= m.start() and _GAP.fullmatch(text[t.end : m.start()])
        ]
        tail = _END.match(text, m.end(), end)
        if not before or tail is None:
            if cue := _amount_for(text, m, end, tasks):  # "2 hrs for the HVAC install"
                out.append(cue)
            continue
        extra = (tail.group("x") or "").strip()
        cue_end = m.end() + (len(tail.group("x")) if tail.group("x") else 0)
        if m.group("f"):
            factor = parse_factor(m.group()) or (2.0 if m.group().startswith("double") else None)
            if factor is not None:
                out.append(Cue(Kind.DURATION_FACTOR, m.start(), cue_end, factor, terse=True))
            continue
        d = parse_duration(m.group())
        if d is None:
            continue
        if extra in ("extra", "more", "longer", "over") or d.extra:
            out.append(Cue(Kind.DURATION_DELTA, m.start(), cue_end, d.hours, terse=True))
        elif extra in ("less", "shorter"):
            out.append(Cue(Kind.DURATION_DELTA, m.start(), cue_end, -d.hours, terse=True))
        else:
            out.append(Cue(Kind.DURATION, m.start(), cue_end, d.hours, terse=True))
    return out


_FOR = re.compile(r"\s+(?:for|on)\s+(?:the\s+|our\s+|this\s+|that\s+)?")
_REASON = re.compile(
    r"(?:\s+(?:over|up|down|out|off|in|back|across))?"  # "bringing the windows *over*"
    r"(?:\s+(?:to|on|in|at|of)\s+(?:the\s+)?[a-z0-9]+(?:\s+\d+)?){0,2}"  # "*to the floor*"
    r"\s*(?:job|task|work)?\s*(?:from\s+now\s+on|going\s+forward|today|now|instead|in\s+total)?"
    r"\s*(?:$|[,;.!)]|\band\b|\b(?:b/c|because|due|since|as|so)\b)"
)
_LEAD = re.compile(
    r"(?:^|[:(,-]\s*|\b(?:approx\.?|about|around|roughly|another|an\s+extra|extra|got|have"
    r"|get|gets|has|had|budget|allow|reserve|plan\s+on|plan\s+for|set\s+aside|give|schedule)\s+)$"
)


def _amount_for(text: str, m: re.Match[str], end: int, tasks: Sequence[TaskMention]) -> Cue | None:
    """An amount for a task opening a list item: "approx 2 hrs for the HVAC install"."""
    d = parse_duration(m.group("d")) if m.group("d") else None
    gap = _FOR.match(text, m.end(), end)
    lead = text[max(0, m.start() - 24) : m.start()]
    item_start = max(lead.rfind(c) for c in ":(,\n") + 1
    if d is None or gap is None or not _LEAD.search(lead[item_start:].lstrip() or ""):
        return None
    after = [t for t in tasks if t.start == gap.end()]
    if not after or _REASON.match(text, after[0].end, end) is None:
        return None
    kind = Kind.DURATION_DELTA if d.extra or "extra" in lead[item_start:] else Kind.DURATION
    return Cue(kind, m.start(), after[0].end, d.hours, terse=True)
