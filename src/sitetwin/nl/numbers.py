"""The number and duration grammar: "an hour and a half", "45 min", "twice as long", "both".

Each grammar is a regex *source* (no capturing groups, so cue patterns can embed it) plus a
``parse_*`` function that turns the text a pattern matched into a value. All times are hours.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

__all__ = [
    "CLOCK",
    "COUNT",
    "DURATION",
    "FACTOR",
    "NUMBER",
    "TIMEPOINT",
    "TIME_OR_DURATION",
    "Count",
    "Duration",
    "compiled",
    "parse_count",
    "parse_duration",
    "parse_factor",
    "parse_number",
    "parse_ordinal",
    "parse_timepoint",
]

_UNITS = {
    "zero": 0,
    "one": 1,
    "two": 2,
    "three": 3,
    "four": 4,
    "five": 5,
    "six": 6,
    "seven": 7,
    "eight": 8,
    "nine": 9,
    "ten": 10,
    "eleven": 11,
    "twelve": 12,
    "thirteen": 13,
    "fourteen": 14,
    "fifteen": 15,
    "sixteen": 16,
    "seventeen": 17,
    "eighteen": 18,
    "nineteen": 19,
}
_TENS = {
    "twenty": 20,
    "thirty": 30,
    "forty": 40,
    "fourty": 40,
    "fifty": 50,
    "sixty": 60,
    "seventy": 70,
    "eighty": 80,
    "ninety": 90,
}
_ORDINALS = {
    "first": 1,
    "second": 2,
    "third": 3,
    "fourth": 4,
    "fifth": 5,
    "sixth": 6,
    "seventh": 7,
    "eighth": 8,
    "ninth": 9,
    "tenth": 10,
    "eleventh": 11,
    "twelfth": 12,
}


def _alt(words: object) -> str:
    return "|".join(sorted((str(w) for w in words), key=len, reverse=True))  # type: ignore[attr-defined]


_DIGITS = r"\d+/\d+|\d*\.\d+|\d+"
_SMALL = rf"(?:{_alt(_TENS)})(?:[\s-](?:{_alt(list(_UNITS)[1:10])}))?|{_alt(_UNITS)}"
_WORDS = rf"(?:(?:a|one|two|three|four|five)\s+hundred(?:\s+(?:and\s+)?(?:{_SMALL}))?|{_SMALL})"
NUMBER = rf"(?:{_DIGITS}|{_WORDS})"
"""A number written in digits (``1.5``, ``1/2``) or words (``forty-five``, ``a hundred``)."""

_H = r"(?:hours?|hrs?|h)"
_M = r"(?:minutes?|mins?|min)"
_X = r"(?:(?:more|extra|additional|further)[\s-]+)"
_N = rf"(?:{NUMBER}|a\s+couple\s+of|a\s+single|an?)"

_MINUTES_END = r"\s*(?:$|[,.;!)]|and\b|because\b|bc\b|tho\b|though\b|now\b|today\b|instead\b)"
"""Where bare minutes after hours end ("2 hours 45.", "1hr 15 tho")."""
_DURATION_NAMED = (
    rf"(?P<pre>(?:an?\s+)?(?:extra|additional|further)\s+|another\s+)?"
    r"(?:"
    rf"(?P<a1>{NUMBER})[\s-]+and[\s-]+(?:(?:a|one)[\s-]+)?(?P<f1>half|quarter)[\s-]+{_X}?{_H}"
    rf"|(?P<a1b>{NUMBER})\s+and\s+three[\s-]quarters?\s+{_X}?{_H}"
    rf"|(?P<a2>{_N})[\s-]+{_X}?{_H}[\s-]+and[\s-]+(?:an?[\s-]+)?(?P<f2>half|quarter)"
    rf"|(?P<a3>{_N})\s*-?\s*{_X}?{_H}\s*,?\s*(?:and\s+)?(?P<m3>{NUMBER})\s*-?\s*(?:{_M}|m)"
    r"|(?P<a4>\d+)h(?P<m4>\d\d)"
    rf"|(?P<a9>{_N})\s*-?\s*{_H}\s+(?:and\s+)?(?P<m9>[1-5]\d)(?={_MINUTES_END})"
    r"|(?P<full>(?:a\s+)?full\s+hour)"
    r"|(?P<half>half\s+an?\s+hour|an?\s+half[\s-]+hour|half[\s-]+(?:an[\s-]+)?(?:hour|hr)|half\s+of\s+an\s+hour)"
    r"|(?P<tq>three[\s-]quarters?\s+of\s+an\s+hour)"
    r"|(?P<ah>another\s+hour)"
    r"|(?P<q>(?:(?:a|one)[\s-]+)?quarter(?:\s+of)?(?:\s+an)?[\s-]+hour)"
    rf"|(?P<a6>{_N})\s*-?\s*(?P<x6>{_X})?{_H}"
    rf"|(?P<a7>{NUMBER}|a\s+couple\s+of)\s*-?\s*(?P<x7>{_X})?{_M}"
    r"|(?P<a8>[1-9]\d{1,2})m"  # "90m", "+30m": a foreman's minutes ("2m wide" is not)
    r")(?![\w])"
)


def _plain(named: str) -> str:
    """The same regex without capturing groups, for embedding."""
    return re.sub(r"\(\?P<\w+>", "(?:", named)


_AND_FRACTION = rf"[\s-]+and[\s-]+(?:(?:a|one)[\s-]+)?(?:half|quarter)[\s-]+{_X}?{_H}"
_AND_THREE_QUARTERS = rf"\s+and\s+three[\s-]quarters?\s+{_X}?{_H}"
_HOURS_AND_FRACTION = rf"[\s-]+{_X}?{_H}[\s-]+and[\s-]+(?:an?[\s-]+)?(?:half|quarter)"
_HOURS_MINUTES = rf"\s*-?\s*{_X}?{_H}\s*,?\s*(?:and\s+)?{NUMBER}\s*-?\s*(?:{_M}|m)"  # "1h 15m"
_HOURS_BARE_MINUTES = r"\s*-?\s*" + _H + rf"\s+(?:and\s+)?[1-5]\d(?={_MINUTES_END})"
""""2 hours 45", "1 hour and 15": the minutes go without saying."""
_HOURS = rf"\s*-?\s*{_X}?{_H}"
_MINUTES = rf"\s*-?\s*{_X}?{_M}"
_FIXED = (
    r"\d+h\d\d|(?:a\s+)?full\s+hour"
    r"|half\s+an?\s+hour|an?\s+half[\s-]+hour|half[\s-]+(?:an[\s-]+)?(?:hour|hr)|half\s+of\s+an\s+hour"
    r"|three[\s-]quarters?\s+of\s+an\s+hour|another\s+hour"
    r"|(?:(?:a|one)[\s-]+)?quarter(?:\s+of)?(?:\s+an)?[\s-]+hour"
)
DURATION = (
    r"(?:\b(?:(?:an?\s+)?(?:extra|additional|further)\s+|another\s+)?(?:"
    rf"{NUMBER}(?:{_AND_FRACTION}|{_AND_THREE_QUARTERS}|{_HOURS_AND_FRACTION}|{_HOURS_MINUTES}"
    rf"|{_HOURS_BARE_MINUTES}|{_HOURS}|{_MINUTES})"
    rf"|a\s+couple\s+of{_MINUTES}"
    rf"|(?:a\s+couple\s+of|a\s+single|an?)(?:{_HOURS_AND_FRACTION}|{_HOURS_MINUTES}"
    rf"|{_HOURS_BARE_MINUTES}|{_HOURS})"
    rf"|{_FIXED}|[1-9]\d{{1,2}}m"
    r")(?![\w]))"
)
"""A length of time: ``90 min``, ``an hour and a half``, ``another 30 minutes``. The same
strings as ``_DURATION_NAMED`` (which ``parse_duration`` reads), with the number grammar
written three times instead of nine: it is embedded in most cue patterns, and compiling
it is most of what the first read costs."""
DURATION_NAMED_PLAIN = rf"(?:\b{_plain(_DURATION_NAMED)})"
"""``DURATION`` as written for parsing (the tests check that both match alike)."""

_FACTOR_NAMED = (
    r"(?:"
    r"(?P<two>twice\s+(?:as\s+long|the\s+(?:time|duration)|longer)|double\s+(?:the\s+)?(?:time|duration)"
    r"|double\s+as\s+long)"
    r"|(?P<three>triple\s+(?:the\s+)?(?:time|duration)|thrice\s+as\s+long)"
    rf"|(?P<n>{NUMBER})\s+times\s+(?:as\s+long|longer|the\s+(?:time|duration)|slower)"
    r"|(?P<half>half\s+(?:the\s+)?(?:time|duration)|half\s+as\s+long)"
    r"|(?P<p>\d+(?:\.\d+)?)\s*(?:%|percent|per\s+cent)\s+"
    r"(?P<dir>longer|more(?:\s+time)?|slower|less(?:\s+time)?|shorter|faster|quicker)"
    r")(?![\w])"
)
FACTOR = rf"(?:\b{_plain(_FACTOR_NAMED)})"
"""A factor of the current duration: ``twice as long``, ``half the time``, ``50% longer``."""

_ORDINAL = rf"(?:{_alt(_ORDINALS)}|\d+(?:st|nd|rd|th))"
_START = r"(?:start|beginning|kick-?off|shift|project|day|plan|schedule|work)"
_TIMEPOINT_NAMED = (
    r"(?:"
    rf"(?:hour|hr)\s+(?P<n>{NUMBER})(?:\s+and\s+a\s+(?P<f>half|quarter))?"
    rf"|(?:the\s+)?(?P<o>{_ORDINAL})\s+hour"
    rf"|(?P<d>{DURATION})\s+(?:from|after|into)\s+(?:the\s+)?{_START}"
    rf"|the\s+first\s+(?P<d2>{DURATION})"
    rf"|t\s*=\s*(?P<t>{_DIGITS})\s*(?:h|hours?)?"
    r"|h(?P<hp>\d+(?:\.\d+)?)"  # a scheduler's "h7", "ES h1.5"
    r")(?![\w])"
)
TIMEPOINT = rf"(?:\b{_plain(_TIMEPOINT_NAMED)})"
"""A point of plan time in hours from the start: ``hour 6``, ``2 hours into the shift``."""

TIME_OR_DURATION = (
    rf"(?:\b(?:(?:hour|hr)\s+{NUMBER}(?:\s+and\s+a\s+(?:half|quarter))?|(?:the\s+)?{_ORDINAL}\s+hour|t\s*=\s*(?:{_DIGITS})\s*(?:h|hours?)?|h\d+(?:\.\d+)?"
    rf"|(?:the\s+first\s+)?{DURATION}(?:\s+(?:from|after|into)\s+(?:the\s+)?{_START})?)(?![\w]))"
)
"""After "until" or "within" a bare duration also names a point of plan time: ``TIMEPOINT``
or ``DURATION``, written with the duration grammar once (it is long to compile)."""

CLOCK = (
    r"(?:\b\d{1,2}(?::\d\d)?\s*(?:am|pm|a\.m\.|p\.m\.)|\b\d{1,2}:\d\d\b|\bnoon\b|\bmidday\b"
    r"|\bmidnight\b|\b\d{1,2}\s+o'clock\b|\b(?:end|close)\s+of\s+(?:the\s+)?(?:day|shift)\b"
    r"|\blunch(?:time)?\b|\btonight\b|\btomorrow\b)"
)
"""A wall-clock time, which the plan cannot place without knowing when the shift starts."""

_COUNT_NAMED = (
    r"(?:"
    r"(?P<both>both)|(?P<all>all|every|each)|(?P<another>another)"
    r"|(?P<two>a\s+couple\s+of|a\s+pair\s+of|a\s+couple)"
    r"|(?P<vague>a\s+few|several|some|many|a\s+number\s+of)"
    rf"|(?P<n>{NUMBER}|an?|a\s+single|single)"
    r")(?![\w])"
)
COUNT = rf"(?:\b{_plain(_COUNT_NAMED)})"
"""How many robots: ``one of the``, ``two more``, ``a couple of``, ``both``, ``another``."""


@lru_cache(maxsize=64)
def compiled(source: str) -> re.Pattern[str]:
    """One of the grammars above, compiled once and only when first used."""
    return re.compile(source)


@lru_cache(maxsize=64)
def _full(pattern: str) -> re.Pattern[str]:
    return re.compile(pattern, re.IGNORECASE)


def parse_number(text: str) -> float | None:
    """``"forty-five"`` -> 45, ``"1.5"`` -> 1.5, ``"1/2"`` -> 0.5; None if not a number."""
    s = text.strip().lower()
    if re.fullmatch(r"\d*\.\d+|\d+", s):
        return float(s)
    if m := re.fullmatch(r"(\d+)/(\d+)", s):
        den = int(m.group(2))
        return int(m.group(1)) / den if den else None
    if s in ("a", "an", "a single", "single"):
        return 1.0
    if s in ("a couple of", "a couple", "a pair of"):
        return 2.0
    total = 0.0
    words = re.split(r"[\s-]+", s)
    if "hundred" in words:
        i = words.index("hundred")
        head = " ".join(words[:i])
        mult = 1.0 if head in ("a", "one") else parse_number(head)
        if mult is None:
            return None
        total = 100 * mult
        words = [w for w in words[i + 1 :] if w != "and"]
        if not words:
            return total
    small = 0
    for w in words:
        if w in _TENS:
            small += _TENS[w]
        elif w in _UNITS:
            small += _UNITS[w]
        else:
            return None
    return total + small


@dataclass(frozen=True, slots=True)
class Duration:
    """A parsed length of time; ``extra`` when it is said to come on top ("30 more minutes")."""

    hours: float
    extra: bool = False


def parse_duration(text: str) -> Duration | None:
    """Hours in a duration phrase (``"an hour and a half"`` -> 1.5), or None."""
    m = _full(_DURATION_NAMED).fullmatch(text.strip())
    if not m:
        return None
    g = m.groupdict()
    extra = bool(g["pre"]) or bool(g.get("x6")) or bool(g.get("x7"))
    if g["pre"] is None and re.search(r"\b(?:more|extra|additional|further)\b", text, re.I):
        extra = True
    frac = {"half": 0.5, "quarter": 0.25}
    hours: float | None
    if g["a1"] is not None:
        a = parse_number(g["a1"])
        hours = None if a is None else a + frac[g["f1"].lower()]
    elif g["a1b"] is not None:
        a = parse_number(g["a1b"])
        hours = None if a is None else a + 0.75
    elif g["a2"] is not None:
        a = parse_number(g["a2"])
        hours = None if a is None else a + frac[g["f2"].lower()]
    elif g["a3"] is not None:
        a, mins = parse_number(g["a3"]), parse_number(g["m3"])
        hours = None if a is None or mins is None else a + mins / 60
    elif g["a4"] is not None:
        hours = int(g["a4"]) + int(g["m4"]) / 60
    elif g["a9"] is not None:  # "2 hours 45": the minutes go without saying
        a = parse_number(g["a9"])
        hours = None if a is None else a + int(g["m9"]) / 60
    elif g["full"] is not None:
        hours = 1.0
    elif g["half"] is not None:
        hours = 0.5
    elif g["tq"] is not None:
        hours = 0.75
    elif g["ah"] is not None:
        hours, extra = 1.0, True
    elif g["q"] is not None:
        hours = 0.25
    elif g["a6"] is not None:
        hours = parse_number(g["a6"])
    elif g["a8"] is not None:
        hours = float(g["a8"]) / 60
    else:
        mins = parse_number(g["a7"])
        hours = None if mins is None else mins / 60
    if hours is None:
        return None
    return Duration(hours=round(hours, 6), extra=extra)


def parse_factor(text: str) -> float | None:
    """The factor of the current duration (``"twice as long"`` -> 2), or None."""
    m = _full(_FACTOR_NAMED).fullmatch(text.strip())
    if not m:
        return None
    g = m.groupdict()
    if g["two"]:
        return 2.0
    if g["three"]:
        return 3.0
    if g["half"]:
        return 0.5
    if g["n"]:
        return parse_number(g["n"])
    pct = float(g["p"]) / 100
    longer = g["dir"].lower().split()[0] in ("longer", "more", "slower")
    return 1 + pct if longer else 1 - pct


def parse_ordinal(text: str) -> int | None:
    """``"second"`` -> 2, ``"3rd"`` -> 3."""
    s = text.strip().lower()
    if s in _ORDINALS:
        return _ORDINALS[s]
    if m := re.fullmatch(r"(\d+)(?:st|nd|rd|th)", s):
        return int(m.group(1))
    return None


def parse_timepoint(text: str) -> float | None:
    """Plan time in hours from a time point (``"hour 6"``) or a bare duration (``"6 hours"``)."""
    s = text.strip()
    if m := _full(_TIMEPOINT_NAMED).fullmatch(s):
        g = m.groupdict()
        if g["n"]:  # "hour one and a half"
            n = parse_number(g["n"])
            part = {"half": 0.5, "quarter": 0.25}.get(g["f"] or "", 0.0)
            return None if n is None else n + part
        if g["o"]:
            o = parse_ordinal(g["o"])
            return None if o is None else float(o)
        if g["d"] or g["d2"]:
            d = parse_duration(g["d"] or g["d2"])
            return None if d is None else d.hours
        return float(g["t"] or g["hp"])
    d = parse_duration(s)
    return None if d is None else d.hours


@dataclass(frozen=True, slots=True)
class Count:
    """How many robots a phrase names; ``every`` for "all", None ``n`` when vague."""

    n: int | None
    every: bool = False
    another: bool = False


def parse_count(text: str) -> Count | None:
    """``"two"`` -> 2, ``"both"`` -> 2, ``"all"`` -> every, ``"several"`` -> vague."""
    m = _full(_COUNT_NAMED).fullmatch(text.strip())
    if not m:
        return None
    g = m.groupdict()
    if g["both"]:
        return Count(2)
    if g["all"]:
        return Count(None, every=True)
    if g["another"]:
        return Count(1, another=True)
    if g["two"]:
        return Count(2)
    if g["vague"]:
        return Count(None)
    n = parse_number(g["n"])
    if n is None or n != int(n):
        return None
    return Count(int(n))
