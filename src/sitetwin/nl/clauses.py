"""Clause splitting with character offsets.

A site update strings several changes together ("painting takes 1.5 hours, and the
electrician calls in sick; however ..."). Cues and their arguments are looked for inside one
clause, so a duration in one clause never attaches to a task in another.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

__all__ = ["Clause", "split_clauses"]

_SENTENCE_END = r"[.!?]+(?=[\s,\"')]|$)"
_CONNECTORS = (
    r",\s*(?:and|but|so|yet|whereas|although|though|plus)\b(?!\s+(?:has|have|had|is|are|was|were"
    r"|will|would|can|could|must|should|may|might|then|now|also\s+(?:has|have|is|are)))"
    r"|\band\s+also\b|\band\s+additionally\b|\badditionally\b|\bhowever\b|\bmoreover\b"
    r"|\bfurthermore\b|\bmeanwhile\b|\bin\s+addition\b|\bon\s+top\s+of\s+that\b"
    r"|\bapart\s+from\s+that\b|\bon\s+the\s+other\s+hand\b|\bwhereas\b|\bbut\b|\bwhile\b|\bwhilst\b"
    # "X - and Y": a spaced dash before a conjunction ("drilling - 45 min" is one clause)
    r"|\s-+\s+(?:and|also|plus|but|then|so)\b"
)
_RUN_ON = re.findall(
    r"\w+",
    "and or the to of a an be been being will would can could must should is are was were has "
    "have had for with by at in on from into our their its this that these those than as so but "
    "because while when if very more take takes taking need needs",
)
"""Words a hard-wrapped line may end on mid-sentence ("the painting will take\n2 hours")."""
_LINE = (
    r"\n\s*\n\s*|\n\s*(?=[-*\u2022>]|\d+[.)]\s)"
    r"|(?=\n)(?<![,&+/(-])" + "".join(rf"(?<!\b{w})" for w in _RUN_ON) + r"\n\s*"
)
"""A blank line, a line break before a list item, or one after a line that does not run on
(chat turns, log lines, notes): a line says its own thing unless it ends mid-phrase."""
_SPLIT_RE = re.compile(
    rf"(?P<end>{_SENTENCE_END}|{_LINE})|(?P<semi>;(?=\s|$))|(?P<conn>{_CONNECTORS})"
)
_ASIDE = re.compile(r"\s*,")
_NEGATION_RE = re.compile(r"\b(?:not|never|no|cannot|mustn|nor)\b|n't\b")
_TRIM = " \t\r\n,.;:!?-*>\u2022\"'()"
_LEADING_RE = re.compile(r"^(?:(?:and|also|so|then|plus|but|yet|too|now)\b[\s,]*)+")


@dataclass(frozen=True, slots=True)
class Clause:
    """A stretch of the text that states at most a few related facts."""

    start: int
    end: int
    text: str
    sentence: int
    question: bool
    """The sentence it belongs to ends with a question mark."""


def _split_points(text: str) -> list[tuple[int, int, bool]]:
    """(start, end, ends_sentence) of every separator."""
    points: list[tuple[int, int, bool]] = []
    last = 0
    for m in _SPLIT_RE.finditer(text):
        # "drilling cannot happen while wiring is done" states one conflict: keep it whole.
        whilst = m.group("conn") and m.group().strip().startswith("whil")
        if whilst and _NEGATION_RE.search(text, last, m.start()):
            continue
        aside = m.group("conn") and m.group().strip() in ("however", "though")
        before = text[last : m.start()].rstrip()
        if (
            aside
            and _ASIDE.match(text, m.end())
            and before.endswith(",")
            and len(before.split()) <= 7
        ):
            continue  # "the glass for the first set, however, will be moved": one clause
        if m.group("end") and m.start() > 0 and text[m.start() - 1].isdigit():
            nxt = text[m.end() : m.end() + 1]
            if nxt.isdigit():
                continue
        points.append((m.start(), m.end(), m.group("end") is not None))
        last = m.end()
    return points


def split_clauses(text: str) -> list[Clause]:
    """Clauses of a (normalised) text in order, trimmed of connectors and punctuation."""
    clauses: list[Clause] = []
    pieces: list[tuple[int, int, int]] = []
    sentence = 0
    start = 0
    ends: dict[int, str] = {}
    for s, e, ends_sentence in [*_split_points(text), (len(text), len(text), True)]:
        pieces.append((start, s, sentence))
        if ends_sentence:
            ends[sentence] = text[s:e]
            sentence += 1
        start = e
    for s, e, sent in pieces:
        while s < e and text[s] in _TRIM:
            s += 1
        while e > s and text[e - 1] in _TRIM:
            e -= 1
        if m := _LEADING_RE.match(text, s, e):
            s = m.end()
        if s >= e:
            continue
        clauses.append(Clause(s, e, text[s:e], sent, "?" in ends.get(sent, "")))
    return clauses
