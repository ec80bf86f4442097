"""Words a voice dictation wrote for the ones meant: "an our late", "to ours more", "our 3".

Speech-to-text writes what it heard: *our* for *hour*, *ours* for *hours*, *to* / *for* for
*two* / *four* before them, *h vac* for *HVAC*. Each is an ordinary English word, so typo
repair cannot tell; the words around it can. *our* is *hour* after a number or article
("one our", "half an our") or before a number that ends the phrase ("by our ten", "not
before our 3", but not "our two cranes"); *ours* is *hours* after a number.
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


def sound_alikes(text: str) -> list[tuple[int, int, str]]:
    """``(start, end, meant)`` for each misheard word of ``text`` (normalised), in order."""
    words = [(m.start(), m.end(), m.group()) for m in _WORD.finditer(text)]
    out: list[tuple[int, int, str]] = []
    for i, (s, e, w) in enumerate(words):
        prev = words[i - 1][2] if i else None
        nxt = words[i + 1][2] if i + 1 < len(words) else None
        after = words[i + 2][2] if i + 2 < len(words) else None
        if w == "our" and (_number(prev) or (_number(nxt) and (after is None or after in _GLUE))):
            out.append((s, e, "hour"))
        elif w == "ours" and (_number(prev) or prev in ("to", "for")):
            out.append((s, e, "hours"))
        elif w in ("to", "for") and nxt == "ours":
            out.append((s, e, "two" if w == "to" else "four"))
        elif w == "h" and nxt == "vac" and words[i + 1][0] == e + 1:
            out.append((s, words[i + 1][1], "hvac"))
    return out
