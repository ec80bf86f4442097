"""A robot said down and then, later in the same message, fine: not down after all.

A radio call corrects itself on the fly ("r2-1 is down, no correction, r2-2 is down, r2-1
is fine"): the robot named by its id and then said to be fine, ok or working is not down.
A robot said fine *before* its fault was reported ("R2-1 ok ... R2-1 down") stays down.
"""

from __future__ import annotations

import re
from collections.abc import Callable

from sitetwin.changes import RobotDown
from sitetwin.nl.check import Draft
from sitetwin.nl.model import Clarification

__all__ = ["fine_after_all"]

_FINE = re.compile(
    r"\b(?P<id>r\d+-\d+)\s+(?:is|'s|was)\s+(?:(?:actually|still|all)\s+)?"
    r"(?:fine|ok|okay|good|working|running|alright|all\s+right)\b"
)


def fine_after_all(
    text: str,
    out: list[Draft | Clarification],
    span_of: Callable[[int, int], tuple[int, int]],
) -> list[Draft | Clarification]:
    """``out`` without the downs of robots ``text`` says are fine after their down was said;
    ``span_of`` maps a span of ``text`` to the original's, as the drafts' spans are."""
    fine = [(m.group("id").upper(), span_of(m.start(), m.end())[0]) for m in _FINE.finditer(text)]
    if not fine:
        return out
    return [
        d
        for d in out
        if not (
            isinstance(d, Draft)
            and isinstance(d.change, RobotDown)
            and any(d.change.robot == r and d.span[0] < at for r, at in fine)
        )
    ]
