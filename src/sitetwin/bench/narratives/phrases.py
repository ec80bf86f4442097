"""How a site manager names the paper's tasks and robots, and says amounts of time.

Task references are the catalogue's descriptions in the forms people use ("drilling the
wall", "the window frame delivery"); robots are described by capability, as in the paper's
examples ("robots capable of handling heavy loads and performing fine, precise tasks" is
R2). Each table has a ``tuned`` part and a ``held_out`` part: the held-out forms are only
used by the held-out template set.
"""

from __future__ import annotations

import random

__all__ = [
    "COUNT_WORDS",
    "ROBOTS",
    "ROBOTS_HELD_OUT",
    "ROBOTS_HELD_OUT_2",
    "TASK_REFS",
    "TASK_REFS_HELD_OUT",
    "TASK_REFS_HELD_OUT_2",
    "TASK_VERBS",
    "WORKERS",
    "article",
    "cap",
    "say_count",
    "say_hours",
]

TASK_REFS: dict[str, tuple[str, ...]] = {
    "T1": ("moving the electrical conduit", "the electrical conduit delivery"),
    "T2": ("moving the window frame", "the window frame delivery"),
    "T3": ("moving the windows", "the window delivery"),
    "T4": ("moving the duct structural materials", "the delivery of the duct structural materials"),
    "T5": ("moving the duct", "the duct delivery"),
    "T6": ("wall drilling", "drilling the wall", "the wall-drilling job"),
    "T7": ("electrical conduit installation", "installing the electrical conduit"),
    "T8": ("window frame installation", "installing the window frame"),
    "T9": ("window installation", "installing the windows"),
    "T10": ("duct structural framing", "the duct framing"),
    "T11": ("HVAC duct installation", "installing the HVAC duct"),
    "T12": ("wiring installation", "installing the wiring"),
    "T13": ("wall painting", "painting the walls"),
    "T14": ("the construction site inspection", "the site inspection"),
}
TASK_REFS_HELD_OUT: dict[str, tuple[str, ...]] = {
    "T1": ("hauling the electrical conduit",),
    "T2": ("the delivery of the window frames",),
    "T3": ("bringing the windows over",),
    "T4": ("transporting the duct structural materials",),
    "T5": ("carrying the duct to the floor",),
    "T6": ("the drilling of the wall",),
    "T7": ("the conduit installation",),
    "T8": ("mounting the window frames",),
    "T9": ("the window install",),
    "T10": ("framing the duct structure",),
    "T11": ("the HVAC duct install",),
    "T12": ("the wiring job",),
    "T13": ("the wall paint job",),
    "T14": ("inspecting the construction site",),
}
TASK_REFS_HELD_OUT_2: dict[str, tuple[str, ...]] = {
    "T1": ("the conduit haul",),
    "T2": ("bringing the window frames up",),
    "T3": ("the window drop-off",),
    "T4": ("getting the duct structural materials up",),
    "T5": ("the duct haul",),
    "T6": ("drilling the walls",),
    "T7": ("putting in the electrical conduit",),
    "T8": ("fitting the window frames",),
    "T9": ("fitting the windows",),
    "T10": ("the structural framing for the ducts",),
    "T11": ("the HVAC ductwork installation",),
    "T12": ("the cabling",),
    "T13": ("the wall paint",),
    "T14": ("the site walk-through inspection",),
}
TASK_VERBS: dict[str, str] = {
    "T1": "move the electrical conduit",
    "T2": "move the window frame",
    "T3": "move the windows",
    "T4": "move the duct structural materials",
    "T5": "move the duct",
    "T6": "drill the wall",
    "T7": "install the electrical conduit",
    "T8": "install the window frame",
    "T9": "install the windows",
    "T10": "frame the duct structure",
    "T11": "install the HVAC duct",
    "T12": "install the wiring",
    "T13": "paint the walls",
    "T14": "inspect the construction site",
}
WORKERS: dict[str, str] = {
    "T6": "wall-drilling worker",
    "T7": "conduit installer",
    "T8": "window frame installer",
    "T9": "window installer",
    "T10": "duct framing crew",
    "T11": "HVAC duct installer",
    "T12": "wiring electrician",
    "T13": "wall painter",
    "T14": "site inspector",
}
"""Tasks a person does; the others are moved by cargo robots."""

ROBOTS: dict[str, tuple[str, ...]] = {
    # "{s}" is the plural ending; a leading article is added by the template
    "R1": ("robot{s} with a cargo container", "cargo-carrying robot{s}"),
    "R2": (
        "robot{s} capable of handling heavy loads and performing fine, precise tasks",
        "robot{s} with high-capacity arms and fine-movement grippers",
        "high-payload robot{s} with precise parallel grippers",
    ),
    "R3": ("heavy-lifting robot{s} with suction grippers", "high-payload suction-gripper robot{s}"),
    "R4": (
        "high-payload robot{s} with normal parallel grippers",
        "heavy-duty robot{s} with standard grippers",
    ),
    "R5": ("robot{s} with a precise parallel gripper", "precision-gripper robot{s}"),
    "R6": ("spraying robot{s}", "robot{s} with a sprayer"),
    "R7": ("robot{s} carrying a camera and IAQ sensors", "inspection robot{s}"),
}
ROBOTS_HELD_OUT: dict[str, tuple[str, ...]] = {
    "R1": ("material transport robot{s}", "logistics robot{s} with cargo bins"),
    "R2": ("strong robot{s} with both precise and normal grippers",),
    "R3": ("vacuum-gripper robot{s} built for heavy panels",),
    "R4": ("heavy-lift robot{s} with ordinary parallel grippers",),
    "R5": ("fine-manipulation robot{s} with a precise gripper",),
    "R6": ("paint-spraying robot{s}",),
    "R7": ("air-quality monitoring robot{s} with cameras",),
}

ROBOTS_HELD_OUT_2: dict[str, tuple[str, ...]] = {
    "R1": ("cargo bot{s}", "robot{s} with a cargo box"),
    "R2": ("heavy-duty precision robot{s} with both gripper types",),
    "R3": ("suction-cup lifting robot{s}",),
    "R4": ("heavy robot{s} with plain parallel grippers",),
    "R5": ("light robot{s} with a precision gripper",),
    "R6": ("spray-painting robot{s}",),
    "R7": ("IAQ-sensing camera robot{s}",),
}

_HOUR_WORDS = {
    0.25: ("a quarter of an hour",),
    0.5: ("half an hour",),
    0.75: ("three quarters of an hour",),
    1.0: ("an hour", "one hour"),
    1.25: ("an hour and a quarter",),
    1.5: ("an hour and a half", "one and a half hours"),
    2.0: ("two hours",),
    2.5: ("two and a half hours",),
    3.0: ("three hours",),
    3.5: ("three and a half hours",),
    4.0: ("four hours",),
}
_MINUTE_WORDS = {
    15: "fifteen",
    30: "thirty",
    45: "forty-five",
    60: "sixty",
    75: "seventy-five",
    90: "ninety",
    120: "a hundred and twenty",
    150: "a hundred and fifty",
    180: "a hundred and eighty",
    210: "two hundred and ten",
    240: "two hundred and forty",
}
COUNT_WORDS = {1: "one", 2: "two", 3: "three"}


def say_hours(hours: float, style: str, rng: random.Random) -> str:
    """``hours`` in one of the styles: digits, words, minutes, minute-words, short."""
    minutes = round(hours * 60)
    if style == "words" and hours in _HOUR_WORDS:
        return rng.choice(_HOUR_WORDS[hours])
    if style == "minutes":
        return f"{minutes} minutes"
    if style == "minute-words" and minutes in _MINUTE_WORDS:
        return f"{_MINUTE_WORDS[minutes]} minutes"
    if style == "short":
        return f"{minutes} min" if hours < 1 or minutes % 60 else f"{hours:g} h"
    return f"{hours:g} hour{'' if hours == 1 else 's'}"


def say_count(n: int, style: str) -> str:
    return str(n) if style == "digits" else COUNT_WORDS.get(n, str(n))


def article(phrase: str) -> str:
    """``a`` or ``an`` before a phrase ("an inspection robot", "a high-payload robot")."""
    return "an" if phrase[:1].lower() in "aeio" or phrase.startswith("IAQ") else "a"


def cap(text: str) -> str:
    return text[:1].upper() + text[1:]
