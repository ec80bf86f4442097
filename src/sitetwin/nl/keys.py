"""Which one-letter swaps are typos: a thumb hits a neighbouring key, or a vowel for a vowel.

"shaking" is one letter from "sharing", "changing" from "charging": both are words, and
their letters are far apart on the keyboard. Spelling repair and the fallback's word classes
only take a swap of neighbouring keys (or vowels) as a slip.
"""

from __future__ import annotations

__all__ = ["slip"]

_ROWS = ("qwertyuiop", "asdfghjkl", "zxcvbnm")
_NEAR = frozenset(
    (a, b)
    for r, row in enumerate(_ROWS)
    for i, a in enumerate(row)
    for rr in range(max(0, r - 1), min(len(_ROWS), r + 2))
    for j, b in enumerate(_ROWS[rr])
    if a != b and abs(i + (r - rr) * 0.5 - j) <= 1
)
_VOWELS = frozenset("aeiouy")


def slip(word: str, target: str) -> bool:
    """``word`` may be a typo of ``target`` as far as a swapped letter goes (other edits,
    a dropped or doubled letter, are always possible slips)."""
    if len(word) != len(target):
        return True
    diff = [(a, b) for a, b in zip(word, target, strict=True) if a != b]
    if len(diff) != 1:
        return True
    a, b = diff[0]
    return (a, b) in _NEAR or (a in _VOWELS and b in _VOWELS)
