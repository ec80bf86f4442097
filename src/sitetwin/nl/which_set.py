"""A thread that asks "which set?" and gets no answer: the change it asks about stays open.

"Marta: the window move is delayed 20 min / PM: which set? / Marta: not sure, will check":
the delay is said of work done once per set, the reply asks which copy, and nothing after
names one. The sentences before the question that name such work without a set say nothing
the plan can take yet; an answer ("set 2", "the second one", "both") after it settles it.
"""

from __future__ import annotations

import re

__all__ = ["SET_SAID", "unanswered_which_set"]

_WHICH = re.compile(
    r"\bwhich\s+(?:set|one|batch|lot|copy)\b[^?\n]{0,30}\?|\bset\s+(?:1|one)\s+or\s+(?:2|two)\s*\?"
)
SET_SAID = re.compile(
    r"\b(?:sets?|batch|lot)\s*(?:no\.?\s*|#)?(?:\d|one|two)\b|\b(?:first|second|1st|2nd|both"
    r"|other)\b"
)
"""A set named: "set 2", "the second one", "both"."""


def unanswered_which_set(text: str) -> int | None:
    """Where ``text`` (read in order) asks which set and no later words name one; else None."""
    last = None
    for m in _WHICH.finditer(text):
        last = m
    if last is None or SET_SAID.search(text, last.end()):
        return None
    return last.start()
