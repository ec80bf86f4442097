"""Words a voice dictation wrote for the ones meant: "an our late", "to ours more", "our 3".

Speech-to-text writes what it heard: *our* for *hour*, *ours* for *hours*, *won* / *too* /
*ate* for *one* / *two* / *eight* beside an hour word (*to* / *for* only before *ours*),
*h vac* for *HVAC*; texting has its own spellings ("bk", "l8r", "hr 5", "wait 4 drilling").
Each is an ordinary English word, so typo repair cannot tell; the words around it can.
*our* is *hour* after a number or article ("one our", "half an our") or before a number
that ends the phrase ("by our ten", "not before our 3", but not "our two cranes"); *ours*
is *hours* after a number.
"""

from __future__ import annotations

import re

__all__ = ["sound_alikes"]

_NUMBER_WORDS = frozenset(
    re.findall(
        r"\S+",
        "a an one two three four five six seven eight nine ten eleven twelve fifteen twenty "
        "thirty forty fifty half quarter couple few several another extra more additional",
    )
)
_GLUE = frozenset(
    re.findall(
        r"\S+",
        "and or but so then because since as the a an at on in is it its please ok also too "
        "from till until to",
    )
)
_WORD = re.compile(r"[a-z]+|\d+(?:\.\d+)?")


def _number(word: str | None) -> bool:
    return word is not None and (word in _NUMBER_WORDS or word[0].isdigit())


_TEXTING = {"bk": "back", "bhnd": "behind", "behnd": "behind", "l8": "late", "l8r": "later"}
"""Texting spellings that mean one word only."""
_HOUR_WORDS = frozenset({"our", "ours", "hour", "hours", "hrs", "minutes", "mins", "minute"})
_NUMBER_SOUNDS = {"won": "one", "too": "two", "to": "two", "for": "four", "ate": "eight"}


def _numbers_heard(words: list[tuple[int, int, str]]) -> dict[int, str]:
    """Number words heard as others, beside an hour word: "won our", "too ours", "our ate"."""
    out: dict[int, str] = {}
    for i, (_, _, w) in enumerate(words):
        if w not in _NUMBER_SOUNDS:
            continue
        nxt = words[i + 1][2] if i + 1 < len(words) else None
        prev = words[i - 1][2] if i else None
        if w in ("to", "for"):  # common words: only before the misheard "ours"
            if nxt == "ours":
                out[i] = _NUMBER_SOUNDS[w]
        elif nxt in _HOUR_WORDS or (w == "ate" and prev in ("our", "hour")):
            out[i] = _NUMBER_SOUNDS[w]
    return out


def sound_alikes(text: str) -> list[tuple[int, int, str]]:
    """``(start, end, meant)`` for each misheard word of ``text`` (normalised), in order."""
    heard = [(m.start(), m.end(), m.group()) for m in _WORD.finditer(text)]
    numbers = _numbers_heard(heard)
    words = [(s, e, numbers.get(i, w)) for i, (s, e, w) in enumerate(heard)]
    out: list[tuple[int, int, str]] = [(words[i][0], words[i][1], n) for i, n in numbers.items()]
    for i, (s, e, w) in enumerate(words):
        prev = words[i - 1][2] if i else None
        nxt = words[i + 1][2] if i + 1 < len(words) else None
        after = heard[i + 2][2] if i + 2 < len(heard) else None  # as written: "to" is glue
        if w == "our" and (_number(prev) or (_number(nxt) and (after is None or after in _GLUE))):
            out.append((s, e, "hour"))
        elif w == "ours" and _number(prev):
            out.append((s, e, "hours"))
        elif w in _TEXTING:
            out.append((s, e, _TEXTING[w]))
        elif w == "hr" and nxt is not None and nxt[0].isdigit() and prev != nxt:  # "by hr 5"
            out.append((s, e, "hour"))
        elif w == "4" and prev in ("wait", "waits", "waiting"):  # "must wait 4 drilling"
            out.append((s, e, "for"))
        elif w == "h" and nxt == "vac" and words[i + 1][0] == e + 1:
            out.append((s, words[i + 1][1], "hvac"))
    return sorted(out)
