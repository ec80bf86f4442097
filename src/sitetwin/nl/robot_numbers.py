"""A robot type said with its fleet number after it: "cargo one", "crgo 2 back".

On radio and in night notes a robot is its type and its number on site ("cargo one and cargo
two are both down"); the number is which robot, not how many (a count comes before:
"2 cargo robots"). Only a number the fleet has an id for is read so, and not one that is an
amount ("cargo 2 hours late", "sprayer 1 more").
"""

from __future__ import annotations

import re
from collections.abc import Collection

__all__ = ["numbered_robot"]

_NUMBER = {"one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6}
_AFTER = re.compile(
    r"\s+(?:no\.?\s*|number\s+|#)?(?P<n>[1-9]|one|two|three|four|five|six)\b"
    r"(?![.,]\d|\s*(?:-|x\b|h\b|hrs?\b|hours?\b|mins?\b|minutes?\b|more\b|extra\b|others?\b"
    r"|robots?\b|bots?\b|units?\b|of\b|%|:\d|am\b|pm\b))"
)


def numbered_robot(
    text: str, pos: int, end: int, robot_type: str, ids: Collection[str]
) -> tuple[str, int] | None:
    """The robot id (and where its number ends) a number right after ``text[:pos]``, a
    mention of ``robot_type``, names, if the fleet has that robot."""
    m = _AFTER.match(text, pos, end)
    if m is None:
        return None
    word = m.group("n")
    n = _NUMBER.get(word) or int(word)
    rid = f"{robot_type}-{n}"
    return (rid, m.end()) if rid in ids else None
