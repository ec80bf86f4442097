"""A chat or mail thread pasted newest first, put oldest first: "[WhatsApp, newest first]".

The rules read a thread in the order it was said, so that a later line settles or takes back
an earlier one ("ok 45 then"). A thread whose header says it is *newest first* lists the
final word on top; its posts (each opening with a speaker, "Lena: ", or after a "---" rule)
are put in the order they were written. Offsets into the original text are kept.
"""

from __future__ import annotations

import re
from itertools import pairwise

from sitetwin.nl.spelling import Repaired

__all__ = ["oldest_first"]

_NEWEST_FIRST = re.compile(r"\A\s*\[[^\]\n]{0,40}\bnewest\s+first\b[^\]\n]{0,40}\][ \t]*\n")
_POST = re.compile(
    r"(?m)^(?:[ \t]*>[ \t]*)?(?:[a-z][\w .&-]{0,24}(?:\([\w .&-]{1,24}\))?:\s|-{3,}[ \t]*$)"
)
"""Where a post opens: a speaker ("Raj: ", "> Client: ") or a rule line ("---")."""


def oldest_first(repaired: Repaired) -> Repaired:
    """``repaired`` with the posts of a newest-first thread in the order they were written."""
    text = repaired.text
    head = _NEWEST_FIRST.match(text)
    if head is None:
        return repaired
    starts = [m.start() for m in _POST.finditer(text, head.end())]
    if len(starts) < 2:
        return repaired
    bounds = [head.end(), *starts[1:], len(text)]  # words before the first speaker: its post
    posts = [(a, b) for a, b in pairwise(bounds) if a < b]
    parts: list[str] = [text[: head.end()]]
    origin: list[int] = list(repaired.origin[: head.end()])
    for a, b in reversed(posts):
        piece = text[a:b]
        parts.append(piece if piece.endswith("\n") else piece + "\n")
        origin.extend(repaired.origin[a:b])
        if not piece.endswith("\n"):
            origin.append(repaired.origin[b - 1] if b > a else repaired.origin[a])
    out = "".join(parts)
    origin.append(repaired.origin[len(text)])
    if len(origin) != len(out) + 1:
        return repaired
    return Repaired(out, tuple(origin))
