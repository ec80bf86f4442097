"""Names a voice dictation split or misheard: "age vac duck", "are too one", "hour too".

Speech-to-text spells what it heard: *HVAC* as "age vac" / "h vac", *duct* as "duck"
beside the HVAC or its work, a robot id "R2-1" as "are too one" / "r two dash one", and
*two* as "too" after *hour* ("before hour too"). Each is written back as meant; "are" and
"our" are a robot's letter only before a misheard number ("are too one"), not "are two".
"""

from __future__ import annotations

import re

__all__ = ["misheard_names"]

_DIGIT = {
    "one": "1",
    "won": "1",
    "two": "2",
    "too": "2",
    "to": "2",
    "three": "3",
    "four": "4",
    "for": "4",
    "five": "5",
    "six": "6",
    "seven": "7",
}
_N = r"(?:one|won|two|too|to|three|four|for|five|six|seven|[1-7])"
_ROBOT_ID = re.compile(
    rf"\b(?:(?P<r>r)|(?P<are>are|our))\s+(?P<t>{_N})(?:\s+dash|\s*-)?(?:\s+(?P<c>{_N}))?\b"
)
_HVAC = re.compile(r"\b(?:age|aitch|h)\s+vac\b")
_DUCK = re.compile(
    r"\bduck(?P<s>s)?\b(?=\s+(?:install|installation|framing|run|work|job|materials?|delivery"
    r"|move))|(?<=\bhvac\s)duck(?P<t>s)?\b"
)
_HOUR_TOO = re.compile(r"(?<=\bhour\s)too\b")


def _digit(word: str) -> str:
    return _DIGIT.get(word, word)


def misheard_names(text: str) -> list[tuple[int, int, str]]:
    """``(start, end, meant)`` for each misheard name of ``text`` (normalised), in order."""
    out: list[tuple[int, int, str]] = []
    for m in _ROBOT_ID.finditer(text):
        t, c = m.group("t"), m.group("c")
        if m.group("are") and not (t == "too" and c):  # "are two robots": just English
            continue
        if m.group("r") and t in ("to", "for") and not c:
            continue
        meant = f"r{_digit(t)}" + (f"-{_digit(c)}" if c else "")
        out.append((m.start(), m.end(), meant))
    out.extend((m.start(), m.end(), "hvac") for m in _HVAC.finditer(text))
    out.extend(
        (m.start(), m.end(), "ducts" if m.group("s") or m.group("t") else "duct")
        for m in _DUCK.finditer(text)
    )
    out.extend((m.start(), m.end(), "two") for m in _HOUR_TOO.finditer(text))
    return sorted(out)
