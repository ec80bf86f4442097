"""Where a message quotes another: "> ..." lines, a forwarded mail, words in quote marks.

A coordinator forwards a supplier's mail and says what it means ("> Conduit ready 15 min
later than agreed. So the conduit move starts 15 min late."): the quote and the summary are
one change, not two. ``rules`` counts a change said both inside and outside a quote once.
"""

from __future__ import annotations

import re

__all__ = ["quoted_spans"]

_QUOTED_LINE = re.compile(r"(?m)^[ \t]*>.*$")
_FORWARDED = re.compile(
    r"(?im)^[ \t]*(?:-{2,}\s*(?:forwarded\s+message|original\s+message)\s*-{2,}"
    r"|begin\s+forwarded\s+message:|forwarded\s+(?:msg|message)\s*:"
    r"|on\s+.{3,80}\s+wrote:)[ \t]*$"
)
_MARKS = re.compile(r"(?<![\w'\"])(['\"])(?=\S)([^'\"\n]{8,}?)(?<=\S)\1(?![\w'\"])")


def quoted_spans(text: str) -> list[tuple[int, int]]:
    """Spans of ``text`` that quote someone else, in order."""
    spans = [m.span() for m in _QUOTED_LINE.finditer(text)]
    if fwd := _FORWARDED.search(text):
        spans.append((fwd.end(), len(text)))
    spans += [m.span() for m in _MARKS.finditer(text) if len(m.group(2).split()) >= 3]
    return sorted(spans)
