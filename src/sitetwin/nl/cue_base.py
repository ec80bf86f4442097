"""What every cue pattern is made of: the kinds of cue, the spec type, shared regex pieces.

Patterns are written with placeholders (``§D`` a duration, ``§TP`` a point of plan time,
``§F`` a factor, ``§N`` a number, ``§C`` a clock time, ``§H`` hedges like "about") that
``pattern`` expands from the number grammar.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass
from enum import StrEnum

from sitetwin.nl.numbers import CLOCK, DURATION, FACTOR, NUMBER, TIME_OR_DURATION, TIMEPOINT
from sitetwin.nl.prefilter import required_literals

__all__ = [
    "AT_PLACE",
    "CANT",
    "CON",
    "DEP",
    "DL",
    "MODAL",
    "RUN",
    "TOGETHER",
    "VAGUE",
    "Cue",
    "D",
    "E",
    "Kind",
    "LazyPattern",
    "R",
    "S",
    "Spec",
    "pattern",
]


class Kind(StrEnum):
    """What a cue says; ``*_VAGUE`` cues lack the amount and become questions."""

    DURATION = "duration"
    DURATION_DELTA = "duration_delta"
    DURATION_FACTOR = "duration_factor"
    DURATION_VAGUE = "duration_vague"
    SHIFT = "shift"
    SHIFT_VAGUE = "shift_vague"
    EARLIEST = "earliest"
    DEADLINE = "deadline"
    DEADLINE_LIFT = "deadline_lift"
    CLOCK = "clock"
    DEP_ADD = "dep_add"
    DEP_REMOVE = "dep_remove"
    DEP_REMOVE_PAIR = "dep_remove_pair"
    CONFLICT_ADD = "conflict_add"
    CONFLICT_REMOVE = "conflict_remove"
    ROBOT_DOWN = "robot_down"
    ROBOT_ADDED = "robot_added"
    ROBOT_BACK = "robot_back"
    ROBOT_TOTAL = "robot_total"


VAGUE = frozenset({Kind.DURATION_VAGUE, Kind.SHIFT_VAGUE, Kind.CLOCK})


@dataclass(frozen=True, slots=True)
class Cue:
    """One cue found in the text."""

    kind: Kind
    start: int
    end: int
    value: float | None = None
    pred_first: bool = False
    """Dependency cues: the task before the cue is the predecessor ("Y before X")."""
    weak: bool = False
    """Needs a directive in the clause ("must", "requested") and its arguments close by."""
    strong: bool = False
    """Robot additions that need no "more"/"new" to mean more robots ("rented")."""
    terse: bool = False
    """Found without a verb ("painting 1.5 h"): less certain (``terse``)."""
    guessed: bool = False
    """Decided from the clause's contents, not a known phrase: less certain (``fallback``)."""


@dataclass(frozen=True, slots=True)
class Spec:
    """One cue pattern and what a match of it says."""

    kind: Kind
    pattern: LazyPattern
    sign: float = 1.0
    pred_first: bool = False
    weak: bool = False
    strong: bool = False


HEDGE = (
    r"(?:(?:about|around|roughly|approximately|approx\.?|some|nearly|almost|at\s+least|up\s+to"
    r"|only|just|now|maybe|probably|likely|an\s+estimated|a\s+total\s+of|a\s+good|well\s+over"
    r"|over|under|possibly|perhaps|easily|exactly|another|a\s+further|a\s+full|full)\s+)*"
)
PLACEHOLDERS = {
    "§TD": TIME_OR_DURATION,
    "§TP": TIMEPOINT,
    "§D": DURATION,
    "§F": FACTOR,
    "§N": NUMBER,
    "§C": CLOCK,
    "§H": HEDGE,
}
CANT = (
    r"(?:can't|cant|cannot|can\s+not|won't|will\s+not|must\s+not|mustn't|should\s+not"
    r"|shouldn't|may\s+not|not)"
)
MODAL = (
    r"(?:must|should|has\s+to|have\s+to|had\s+to|needs?\s+to|is\s+to|are\s+to|will\s+have\s+to"
    r"|ought\s+to|shall|got\s+to)"
)
TOGETHER = (
    r"(?:at\s+the\s+same\s+time|simultaneously|concurrently|in\s+parallel|together|at\s+once"
    r"|side\s+by\s+side|alongside|same\s+time(?!\s+as\b))"
)
RUN = (
    r"(?:run|running|happen|happening|done|do|performed|perform|carried\s+out|take\s+place|work"
    r"|worked|go|overlap|scheduled|executed|proceed|occur)"
)


AT_PLACE = (
    r"\s+(?:at|on|in|by|near)\s+(?:the\s+)?(?:(?:east|west|north|south|ground|top|bottom|far"
    r"|back|front|lower|upper)\s+)?(?:level|floor|wall|bay|corridor|room|yard|gate|entrance"
    r"|basement|stairwell|end|side|corner|area|zone)\b"
)
"""A place after "down" ("down at the east wall", "down on level 1"): where a robot is."""


_NEEDS = re.compile(r"\(\?P<v>§(TD|TP|D|F)\)")


class LazyPattern:
    """A cue regex compiled on first use.

    The number grammar makes each cue pattern thousands of characters long; compiling all
    of them costs about a second, which a one-shot ``sitetwin nl parse`` should not pay at
    import, nor for the patterns a text never reaches (see ``needs``).
    """

    __slots__ = ("_compiled", "_filtered", "_literals", "needs", "pattern")

    def __init__(self, source: str) -> None:
        m = _NEEDS.search(source)
        self.needs: str | None = m.group(1) if m else None
        """The quantity (``D``, ``TP``, ``TD``, ``F``) the value needs: a text without one
        cannot match."""
        for key, value in PLACEHOLDERS.items():
            source = source.replace(key, value)
        self.pattern = source
        self._compiled: re.Pattern[str] | None = None
        self._literals: frozenset[str] | None = None
        self._filtered = False

    @property
    def compiled(self) -> re.Pattern[str]:
        if self._compiled is None:
            self._compiled = re.compile(self.pattern)
        return self._compiled

    @property
    def literals(self) -> frozenset[str] | None:
        """Strings one of which every match contains (``prefilter``); ``None``: unknown."""
        if not self._filtered:
            self._literals = required_literals(self.pattern)
            self._filtered = True
        return self._literals

    @property
    def has_value(self) -> bool:
        return "(?P<v>" in self.pattern

    def finditer(self, text: str, pos: int, endpos: int) -> Iterator[re.Match[str]]:
        return self.compiled.finditer(text, pos, endpos)


def pattern(source: str) -> LazyPattern:
    """A cue pattern with its placeholders expanded, compiled when first used."""
    return LazyPattern(source)


D, S, E, DL, DEP, CON, R = (
    Kind.DURATION,
    Kind.SHIFT,
    Kind.EARLIEST,
    Kind.DEADLINE,
    Kind.DEP_ADD,
    Kind.CONFLICT_ADD,
    Kind.ROBOT_DOWN,
)
