"""Robots called by what they are on site rather than by their type's name.

A technician says "cart 2", "the suction lifter", "the big two-gripper arm", "the light one
with the fine gripper, no heavy lift". The nouns imply a capability (a cart carries, a lifter
lifts heavy loads); a pair of grippers, a capability denied ("no heavy lift") and a small
size narrow the types further. ``robot_links`` applies these while it reads a robot phrase.
"""

from __future__ import annotations

import re

__all__ = ["DENIED", "LIGHT", "NOUNS", "PAIR_OF_GRIPPERS", "WEAK_HEADS", "implied"]

NOUNS: dict[str, str] = {
    **dict.fromkeys(
        ("cart", "carts", "trolley", "trolleys", "hauler", "haulers", "carrier", "carriers"),
        "cargo",
    ),
    **dict.fromkeys(("buggy", "buggies", "mule", "mules"), "cargo"),
    **dict.fromkeys(("lifter", "lifters"), "heavy"),
}
"""Robot nouns and the capability word each implies (a word of ``CAPABILITY_SYNONYMS``)."""

WEAK_HEADS = frozenset({"unit", "units", "machine", "machines"})
"""Nouns that are a robot only after what it does ("the vacuum-head unit", "the spray
machine"); "the glazing units" are glass."""

LIGHT = frozenset({"light", "little", "small", "lightweight", "mini", "tiny"})
"""Sizes that deny a heavy payload ("the little arm with the fine gripper")."""

PAIR_OF_GRIPPERS = re.compile(
    r"\b(?:two|both|2|double|twin|dual)[\s-]+(?:parallel\s+)?grip(?:per|pers|s)?\b"
)
"""Two grippers on one robot ("the two-gripper arm", "the one with both grippers")."""

DENIED = re.compile(r"\b(?:no|not|without|non)[\s-]+(?:a\s+|any\s+)?$")
"""Just before a capability the robot lacks: "*no* heavy lift", "*without* a camera"."""


def implied(word: str) -> str | None:
    """The capability word a robot noun implies, if it is one."""
    return NOUNS.get(word)
