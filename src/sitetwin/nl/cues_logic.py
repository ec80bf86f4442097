"""Cues in a scheduler's logic notation: "A → B", "A FS B", "remove logic A → B".

Planners write a finish-to-start link as an arrow or "FS" between two task names; a link
is dropped with "remove/drop/delete" before the pair or before the link's noun ("remove the
FS between A and B", "remove the dependency of A on B"). A duration arrow ("1h → 1h15") is
a longer cue of its own and wins where the two compete.
"""

from __future__ import annotations

from sitetwin.nl.cue_base import DEP, Kind, Spec, pattern

__all__ = ["LOGIC_SPECS"]

_ARROW = r"(?:→|->|=>)"
_REMOVE = r"(?:remove|removed|drop|dropped|delete|deleted|scrap|cut|kill)"
_LINK = (
    r"(?:fs|finish[\s-]to[\s-]start|logic|link|tie|dependency|dependence|precedence"
    r"|relationship|constraint|predecessor)"
)

LOGIC_SPECS: tuple[Spec, ...] = (
    # "Logic: Duct Structural Framing → Move Duct", "Move Duct Structural Materials FS Move Duct";
    # an arrow alone may be a radio call ("LOG-2 → BASE") or a change ("1h → 2h")
    Spec(
        DEP,
        pattern(
            rf"\b(?:logic|link|tie|sequence|dependency|add|adding|added|fs)\b(?:[^\n;:,.]|[:.](?!\s*$)){{0,60}}?"
            rf"{_ARROW}(?!\s*[+-]?\d)|\bfs\b(?!\s*[:→=-])(?!\s+(?:after|before|from)\b)"
        ),
        pred_first=True,
    ),
    # "Remove logic T2.2 → T8.2", "Drop T6 → T7": the pair, whichever way the plan has it
    Spec(
        Kind.DEP_REMOVE_PAIR,
        pattern(
            rf"\b{_REMOVE}\s+(?:the\s+)?(?:{_LINK}\s+)?(?:[^\n;:,.]|\.(?=\d)){{1,60}}?{_ARROW}"
        ),
    ),
    # "remove the FS between A and B", "remove the dependency of A on B"
    Spec(
        Kind.DEP_REMOVE_PAIR,
        pattern(
            rf"\b{_REMOVE}\s+(?:the\s+)?{_LINK}(?:\s+(?:link|logic|tie))?\s+(?:between|of|from)\b"
        ),
    ),
    # "the painting need not await completion of the wiring"
    Spec(
        Kind.DEP_REMOVE,
        pattern(
            r"\b(?:need\s+not|needn't|no\s+longer|(?:does|do)\s+not\s+(?:need|have)\s+to"
            r"|(?:doesn't|don't)\s+(?:need|have)\s+to|not)\s+await\b"
        ),
    ),
)
