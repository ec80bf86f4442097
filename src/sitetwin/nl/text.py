"""Words with character offsets and the normal form that linking compares.

Everything here keeps offsets: ``normalise`` never changes the length of the text, so a span
found in the normalised text is a span of the original.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

__all__ = ["Token", "canon", "normalise", "stem", "synonym_words", "tokenize"]

_SAME_LENGTH = str.maketrans({"\u2019": "'", "\u2018": "'", "\u201c": '"', "\u201d": '"'})
_DASHES = str.maketrans(
    {"\u2013": "-", "\u2014": "-", "\u2010": "-", "\u2011": "-", "\u2212": "-"}  # minus sign
)

_WORD_RE = re.compile(r"[^\W\d_]+|\d+(?:\.\d+)?")


_PHRASES = {
    "putting in": "installing",
    "puts in": "install",
    "put in": "instal",
    "drop-off": "dropoff ",
    "b/c": "bc ",
    "heavy lifter": "heavy robot ",  # not "lifter": its stem is that of "lifted"
    "heavy lifters": "heavy robots ",
    "conduit runs": "conduit fits",  # a run of conduit is conduit put in, not carried
    "conduit run": "conduit fit",
    "cable runs": "cable fits",
}
"""Two-word names of one thing, rewritten to the one word at the same length."""
_PHRASE_RE = re.compile(r"\b(?:" + "|".join(re.escape(p) for p in _PHRASES) + r")(?![\w])")


_DECIMAL_COMMA = re.compile(
    r"(?<![\d,.])(\d{1,2}),(\d{1,2})(?=\s*(?:h|hr|hrs|hour|hours|min|mins|minutes)\b)"
)
"""A decimal comma ("1,5 hour", "2,5 hours"): a point to the number grammar."""


_FILLER = re.compile(r",?\s*(?<![\w'-])(?:uh+|um+|erm+|ah+|hm+)(?![\w'-])[,.]?(?=\s)")
"""Spoken fillers ("the, uh, the two R2s"): blanked, so the words around them meet."""
_STUTTER = re.compile(r"(?<![\w'-])([a-z]+,?\s+)(?=(?P<w>[a-z]+)\b)")
"""A word said twice ("the, the two R2s", "the the wiring"): the first is blanked."""


def _unstutter(m: re.Match[str]) -> str:
    said = m.group(1)
    return " " * len(said) if said.rstrip(", \t\n") == m.group("w") else said


def normalise(text: str) -> str:
    """Lower case, straight quotes and plain dashes, with exactly the length of ``text``."""
    out = []
    for ch in text.translate(_SAME_LENGTH).translate(_DASHES):
        low = ch.lower()
        out.append(low if len(low) == 1 else ch)
    text = _DECIMAL_COMMA.sub(r"\1.\2", "".join(out))
    text = _FILLER.sub(lambda m: " " * len(m.group()), text)
    text = _STUTTER.sub(_unstutter, text)
    return _PHRASE_RE.sub(lambda m: _PHRASES[m.group()], text)


@dataclass(frozen=True, slots=True)
class Token:
    """A word or number of the (normalised) text and where it is."""

    text: str
    start: int
    end: int


def tokenize(text: str, start: int = 0, end: int | None = None) -> list[Token]:
    """Letter runs and numbers of ``text[start:end]``; hyphens and apostrophes split words."""
    stop = len(text) if end is None else end
    return [Token(m.group(), m.start(), m.end()) for m in _WORD_RE.finditer(text, start, stop)]


_SUFFIXES = ("ations", "ation", "ings", "ing", "ions", "ion", "ers", "er", "ed", "s")
_KEEP_DOUBLE = frozenset("lsz")


_IRREGULAR = {
    "laid": "lay",
    "built": "build",
    "hung": "hang",
    "dug": "dig",
    "brought": "bring",
    "made": "make",
    "put": "put",
    "set": "set",
    "cut": "cut",
    "held": "hold",
    "sprung": "spring",
    "poured": "pour",
}


@lru_cache(maxsize=8192)
def stem(word: str) -> str:
    """A crude, deterministic stem: ``installation``/``installing`` -> ``install``.

    Good enough to equate the inflections a site manager uses with the catalogue's words;
    it only has to be consistent, not linguistically right.
    """
    w = word.lower()
    w = _IRREGULAR.get(w, w)
    for _ in range(2):
        if w.endswith("ies") and len(w) > 4:
            w = w[:-3] + "y"
            continue
        for suffix in _SUFFIXES:
            if w.endswith(suffix) and len(w) - len(suffix) >= 3 and not w.endswith("ss"):
                w = w[: -len(suffix)]
                break
        else:
            break
    if len(w) > 3 and w[-1] == w[-2] and w[-1] not in _KEEP_DOUBLE and w[-1] not in "aeiou":
        w = w[:-1]
    if len(w) > 3 and w.endswith("e"):
        w = w[:-1]
    return w


# Words a site manager uses for the verbs and nouns of construction task names.
_TASK_SYNONYMS: dict[str, tuple[str, ...]] = {
    "move": (
        "deliver",
        "delivery",
        "deliveries",
        "transport",
        "transportation",
        "carry",
        "carrying",
        "haul",
        "hauling",
        "bring",
        "bringing",
        "relocate",
        "relocation",
        "moving",
        "drop",
        "dropoff",
        "shipment",
        "shipping",
    ),
    "install": ("installation", "instal", "mount", "mounting", "fit", "fitting", "fitted"),
    "wire": ("cabling", "cable", "cables", "wiring", "looms"),
    "window": ("glazing", "glass", "pane", "panes"),
    "duct": ("ductwork", "ducting", "ventilation"),
    "electrical": ("electric", "electrics"),
    "inspect": ("inspection", "survey", "walkthrough", "walkthru", "walkround"),
    "paint": ("painting", "painter", "coating", "coat"),
    "structural": ("support", "supports"),
    "material": ("mat", "mats", "matl", "matls"),
}


@lru_cache(maxsize=1)
def _synonym_stems() -> dict[str, str]:
    table: dict[str, str] = {}
    for target, words in _TASK_SYNONYMS.items():
        for w in words:
            table[stem(w)] = stem(target)
    return table


def canon(word: str) -> str:
    """Stem, then map domain synonyms to one form (``delivering`` -> ``mov``)."""
    s = stem(word)
    return _synonym_stems().get(s, s)


def synonym_words() -> frozenset[str]:
    """The construction words the synonym table knows (they are words, not typos)."""
    return frozenset([*_TASK_SYNONYMS, *(w for ws in _TASK_SYNONYMS.values() for w in ws)])
