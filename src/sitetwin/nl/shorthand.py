"""Night-shift shorthand written out: "drll dly 45m", "R3 dwn", "paint not b4 h5", "dl h7".

Handover notes and radio logs drop vowels ("wrng", "cndt", "glz"), write hours as *h5*
and *before* as *b4*. Each shorthand here stands for one word only, so it is written out
before the cue patterns and linking read the text; a bare number after a delay word
("dly 30") is minutes, as nobody notes a 30-hour delay. "ok again" / "fine again" of a
robot is the robot back. A decimal comma after *hour* ("from the hour 1,5") is a point.
"""

from __future__ import annotations

import re

__all__ = ["shorthand"]

_WORDS = {
    "dwn": "down",
    "dly": "delayed",
    "dlyd": "delayed",
    "drll": "drilling",
    "drl": "drilling",
    "cndt": "conduit",
    "wrng": "wiring",
    "glz": "glazing",
    "frm": "frame",
    "frms": "frames",
    "mv": "move",
    "insp": "inspection",
    "crgo": "cargo",
    "wndw": "window",
    "wndws": "windows",
    "spry": "sprayer",
    "b4": "before",
    "xtra": "extra",
    "dl": "deadline",
    "l8r": "later",
    "l8": "late",
}
_WORD = re.compile(r"(?<![\w-])[a-z][a-z0-9]*(?![\w-])")
_HOUR = re.compile(r"(?<![\w.:+-])h(?=\d{1,2}(?:\.\d)?(?![\w:]))")
"""*h5* for hour 5 (a unit after its number, "5h", is left alone)."""
_BARE_MINUTES = re.compile(
    r"\b(?:dly|dlyd|delayed|delay)\s+\+?(?P<n>[1-9]\d)(?![\w.:]|,\d)"
    r"(?!\s*(?:m|min|mins|minutes?|h|hrs?|hours?|%|'|\.\d)(?![a-z]))"
)
_AGAIN = re.compile(r"\b(?:ok|okay|fine|good)\s+again\b")
_SET_GLUED = re.compile(r"\b(?:set|sets|lot|batch)(?=\d\b)")
"""*set2* for set 2."""
_HOUR_COMMA = re.compile(r"\bhour\s+\d(?P<c>,)\d(?!\d)")


def shorthand(text: str) -> list[tuple[int, int, str]]:
    """``(start, end, meant)`` for each shorthand of ``text`` (normalised), in order."""
    out = [
        (m.start(), m.end(), _WORDS[m.group()]) for m in _WORD.finditer(text) if m.group() in _WORDS
    ]
    out.extend((m.start(), m.end(), "hour ") for m in _HOUR.finditer(text))
    out.extend((m.end("n"), m.end("n"), " min") for m in _BARE_MINUTES.finditer(text))
    out.extend((m.start(), m.end(), "back up") for m in _AGAIN.finditer(text))
    out.extend((m.start("c"), m.end("c"), ".") for m in _HOUR_COMMA.finditer(text))
    out.extend((m.start(), m.end(), m.group() + " ") for m in _SET_GLUED.finditer(text))
    return sorted(out)
