"""Misspelt cue words ("delayd", "postponned", "minuts") and misheard ones ("an our late",
``homophones``) repaired before cues are matched, and clock times as plan hours where the
text says when hour 0 is (``clock``).

Task and robot names are matched with typo tolerance by linking; the words *around* them
(delayed, postponed, minutes, tomorrow) are matched by exact regexes, so a foreman's typo
there hides the whole change. Here a word that is one edit away from a cue word (two for
long words), starts with the same letter, and is neither a cue word, a catalogue word nor
a common English word close to one ("worker" is not "worked", "remote" is not "remove")
is replaced by that cue word. Offsets into the original text are kept in ``origin``.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass
from functools import lru_cache

from rapidfuzz.distance import OSA

from sitetwin.nl.clock import plan_hours
from sitetwin.nl.cues import cue_words
from sitetwin.nl.heard import misheard_names
from sitetwin.nl.homophones import sound_alikes
from sitetwin.nl.keys import slip
from sitetwin.nl.lexicon import GENERIC, NOT_TYPOS, PHRASE_END, STOP
from sitetwin.nl.shorthand import shorthand
from sitetwin.nl.text import canon, synonym_words
from sitetwin.nl.units import implied_minutes

__all__ = ["Repaired", "repair"]

MIN_LENGTH = 6
_WORD_RE = re.compile(r"[a-z]+")

# English words one edit from a cue word that people write on site and must stay as written.
_ENGLISH = frozenset(
    re.findall(
        r"[a-z]+",
        """
        broker brokers change changes finnish listed leaked linger retain remote sawing
        stepped talking worker workers played places fasten shapes shafts waited cleaned
        crushed dripped painter painters printed printer printers tapped topped scraped
        shower joiner joiners planted rested ruining become became minute minutes hours
        farther fellows hollow auction aground insider litter seconds happens projects
        upgraded shaped shaper loving leased lasted lifted gifted turner tuned
        hauling wording wanted wanting waiting writing wiring filled trained grilled
        started startled stolen stooped unchanged changing changed carries combines
        lifter lifters loader loaders carrier carriers hauler haulers trolley trolleys
        planner planners
        """,
    )
)


@dataclass(frozen=True, slots=True)
class Repaired:
    """A text with its cue-word typos fixed, and where each character came from."""

    text: str
    origin: tuple[int, ...]
    """``origin[i]``: the offset in the original text of character ``i`` (and of the end)."""

    def span(self, start: int, end: int) -> tuple[int, int]:
        """A span of the repaired text as a span of the original."""
        return self.origin[start], self.origin[end]


@lru_cache(maxsize=1)
def _targets() -> tuple[frozenset[str], dict[str, tuple[str, ...]]]:
    words = frozenset(w for w in cue_words() if len(w) >= MIN_LENGTH - 1)
    by_first: dict[str, list[str]] = {}
    for w in sorted(words):
        by_first.setdefault(w[0], []).append(w)
    return words, {k: tuple(v) for k, v in by_first.items()}


def _fix(word: str, keep: frozenset[str]) -> str | None:
    cues, by_first = _targets()
    if len(word) < MIN_LENGTH or word in cues or word in keep:
        return None
    limit = 1 if len(word) < 9 else 2
    best: list[tuple[int, str]] = []
    for target in by_first.get(word[0], ()):
        if abs(len(target) - len(word)) > limit:
            continue
        d = OSA.distance(word, target, score_cutoff=limit)
        if d <= limit and slip(word, target):
            best.append((d, target))
    if not best:
        return None
    best.sort()
    tied = [t for d, t in best if d == best[0][0]]
    if len({canon(t) for t in tied}) > 1:
        return None  # two different cue words as close: leave it
    missing = [t for t in tied if _subsequence(word, t)]  # "delayd" lost a letter of "delayed"
    return (missing or tied)[0]


def _subsequence(short: str, long: str) -> bool:
    it = iter(long)
    return all(ch in it for ch in short)


_NO_APOSTROPHE = re.compile(
    r"\b(?:do|does|did|is|are|was|were|has|have|had|should|would|could|must|need|ca|wo)"
    r"(?=nt\b)"
)


def _apostrophes(text: str) -> list[tuple[int, int, str]]:
    """ "doesnt" -> "doesn't": the negation the cue patterns spell with an apostrophe."""
    return [(m.end(), m.end() + 2, "n't") for m in _NO_APOSTROPHE.finditer(text)]


def repair(text: str, known: Iterable[str] = ()) -> Repaired:
    """``text`` (normalised) with misspelt cue words replaced; ``known`` words stay."""
    keep = frozenset(known) | _ENGLISH | NOT_TYPOS | GENERIC | PHRASE_END | STOP
    keep = keep | synonym_words()
    edits = [
        *sound_alikes(text),
        *shorthand(text),
        *misheard_names(text),
        *plan_hours(text),
        *implied_minutes(text),
        *_apostrophes(text),
    ]
    heard = [(s, e) for s, e, _ in edits]
    for m in _WORD_RE.finditer(text):
        if any(s <= m.end() and m.start() <= e for s, e in heard):
            continue
        if (fixed := _fix(m.group(), keep)) is not None:
            edits.append((m.start(), m.end(), fixed))
    edits.sort()
    parts: list[str] = []
    origin: list[int] = []
    last = 0
    for start, end, fixed in edits:
        if start < last:
            continue
        parts.append(text[last:start])
        origin.extend(range(last, start))
        parts.append(fixed)
        origin.extend(min(start + k, end - 1) for k in range(len(fixed)))
        last = end
    if not parts:
        return Repaired(text, tuple(range(len(text) + 1)))
    parts.append(text[last:])
    origin.extend(range(last, len(text) + 1))
    return Repaired("".join(parts), tuple(origin))
