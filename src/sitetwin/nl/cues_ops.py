"""Cues of a robotics integrator's ops log: e-stops, lock-outs, bricked units, robots pulled
or sent in for a part swap, returned to the vendor at lease end, and units that landed.

An integrator writes "R2-1 e-stopped, locked out till tomorrow", "the spray unit is
bricked", "pulled it for cleaning + recal", "off for a tyre change, back after lunch",
"going in for a gearbox swap", "returning one ... to the vendor (lease end)": each takes the
robot out now. "Two more cargo AMRs landed this morning" brings them.
"""

from __future__ import annotations

from sitetwin.nl.cue_base import Kind, R, Spec, pattern

__all__ = ["OPS_SPECS"]

_WORK = (
    r"(?:swap|change|replacement|repairs?|rebuild|overhaul|service|check|calibration|recal"
    r"|cleaning|refit)"
)
_VENDOR = (
    r"(?:vendor|supplier|depot|yard|lessor|rental\s+(?:company|firm|house)|hire\s+(?:company"
    r"|firm|depot)|manufacturer|oem)"
)

OPS_SPECS: tuple[Spec, ...] = (
    Spec(
        R,
        pattern(
            r"\b(?:e-?stop(?:ped|s)?|emergency[\s-]stop(?:ped)?|locked[\s-]out|tagged[\s-]out"
            r"|lock(?:ed)?[\s-]?out|bricked|unusable|out\s+of\s+commission"
            r"|flagged\s+(?:a\s+)?(?:[\w-]+\s+){0,2}fault"
            r"|(?:it's|is|now|been|so)\s+parked(?!\s+(?:at|by|near|in|on|next|outside|beside)\b)"
            r"|pulled\s+(?:it\s+|them\s+|the\s+[\w-]+\s+(?:[\w-]+\s+)?)?(?:off\s+)?for\s+(?:a\s+)?(?:[\w-]+\s+){0,2}?"
            + _WORK
            + r"|(?:going|gone|goes|went|off|in|out)\s+(?:in\s+)?for\s+(?:a\s+|an\s+|its\s+)?"
            r"(?:[\w-]+\s+){0,2}?" + _WORK + r"(?!\s+(?:done|finished|complete|completed)\b)"
            r")(?![\w-])"
        ),
    ),
    # "returning one of the two heavy precise arms to the vendor today (lease end)"
    Spec(
        R,
        pattern(
            r"\b(?:return|returns|returning|send|sending|sent|ship|shipping|shipped)\s+"
            r"(?:[\w-]+\s+){0,8}?(?:back\s+)?to\s+(?:the\s+)?" + _VENDOR + r"\b"
        ),
    ),
    Spec(
        Kind.ROBOT_ADDED,
        pattern(
            r"\b(?:landed|commissioned|came\s+online|onboarded|added\s+to\s+(?:the\s+)?fleet)\b"
        ),
    ),
)
