"""Cue patterns: the phrases that say *what kind* of change a clause states.

Each cue is a regex over normalised text, with the quantity it needs (a duration, a factor,
a point of plan time) built in, so "an hour late" and "delayed by an hour" carry their value.
Which task or robot a cue is about is decided later, from its position (``rules``).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from enum import StrEnum

from sitetwin.nl.numbers import (
    CLOCK,
    DURATION,
    FACTOR,
    NUMBER,
    TIME_OR_DURATION,
    TIMEPOINT,
    parse_duration,
    parse_factor,
    parse_timepoint,
)

__all__ = ["Cue", "Kind", "find_cues"]


class Kind(StrEnum):
    """What a cue says; ``*_VAGUE`` cues lack the amount and become questions."""

    DURATION = "duration"
    DURATION_DELTA = "duration_delta"
    DURATION_FACTOR = "duration_factor"
    DURATION_VAGUE = "duration_vague"
    SHIFT = "shift"
    SHIFT_VAGUE = "shift_vague"
    EARLIEST = "earliest"
    DEADLINE = "deadline"
    DEADLINE_LIFT = "deadline_lift"
    CLOCK = "clock"
    DEP_ADD = "dep_add"
    DEP_REMOVE = "dep_remove"
    DEP_REMOVE_PAIR = "dep_remove_pair"
    CONFLICT_ADD = "conflict_add"
    CONFLICT_REMOVE = "conflict_remove"
    ROBOT_DOWN = "robot_down"
    ROBOT_ADDED = "robot_added"
    ROBOT_BACK = "robot_back"
    ROBOT_TOTAL = "robot_total"


VAGUE = frozenset({Kind.DURATION_VAGUE, Kind.SHIFT_VAGUE, Kind.CLOCK})


@dataclass(frozen=True, slots=True)
class Cue:
    """One cue found in the text."""

    kind: Kind
    start: int
    end: int
    value: float | None = None
    pred_first: bool = False
    """Dependency cues: the task before the cue is the predecessor ("Y before X")."""
    weak: bool = False
    """Needs a directive in the clause ("must", "requested") and its arguments close by."""
    strong: bool = False
    """Robot additions that need no "more"/"new" to mean more robots ("rented")."""


@dataclass(frozen=True, slots=True)
class _Spec:
    kind: Kind
    pattern: re.Pattern[str]
    sign: float = 1.0
    pred_first: bool = False
    weak: bool = False
    strong: bool = False


_HEDGE = (
    r"(?:(?:about|around|roughly|approximately|approx\.?|some|nearly|almost|at\s+least|up\s+to"
    r"|only|just|now|maybe|probably|likely|an\s+estimated|a\s+total\s+of|a\s+good|well\s+over"
    r"|over|under|possibly|perhaps|easily|exactly|another|a\s+further)\s+)*"
)
_PLACEHOLDERS = {
    "§TD": TIME_OR_DURATION,
    "§TP": TIMEPOINT,
    "§D": DURATION,
    "§F": FACTOR,
    "§N": NUMBER,
    "§C": CLOCK,
    "§H": _HEDGE,
}
_CANT = (
    r"(?:can't|cant|cannot|can\s+not|won't|will\s+not|must\s+not|mustn't|should\s+not"
    r"|shouldn't|may\s+not|not)"
)
_MODAL = (
    r"(?:must|should|has\s+to|have\s+to|had\s+to|needs?\s+to|is\s+to|are\s+to|will\s+have\s+to"
    r"|ought\s+to|shall|got\s+to)"
)
_TOGETHER = (
    r"(?:at\s+the\s+same\s+time|simultaneously|concurrently|in\s+parallel|together|at\s+once"
    r"|side\s+by\s+side|alongside)"
)
_RUN = (
    r"(?:run|running|happen|happening|done|do|performed|perform|carried\s+out|take\s+place|work"
    r"|worked|go|overlap|scheduled|executed|proceed|occur)"
)


def _p(source: str) -> re.Pattern[str]:
    for key, value in _PLACEHOLDERS.items():
        source = source.replace(key, value)
    return re.compile(source)


D, S, E, DL, DEP, CON, R = (
    Kind.DURATION,
    Kind.SHIFT,
    Kind.EARLIEST,
    Kind.DEADLINE,
    Kind.DEP_ADD,
    Kind.CONFLICT_ADD,
    Kind.ROBOT_DOWN,
)

_SPECS: tuple[_Spec, ...] = (
    # --- durations: "takes 2 hours", "1.5 hours instead of 1", "the duration is now 2 h"
    _Spec(
        D,
        _p(
            r"\b(?:take|takes|taking|took|taken|last|lasts|lasting|lasted|require|requires"
            r"|required|requiring|need|needs|needed|needing)\s+(?:us\s+|them\s+|me\s+|him\s+"
            r"|her\s+|you\s+)?§H(?P<v>§D)"
        ),
    ),
    _Spec(
        D,
        _p(
            r"\bduration\b[^;,]{0,60}?\b(?:is|be|becomes|become|to|now|at|was)\s+§H(?P<v>§D)"
            r"(?!\s+(?:to|instead|rather))"
        ),
    ),
    _Spec(
        D,
        _p(
            r"\b(?:estimated|expected|planned|scheduled|budgeted|forecast)\s+(?:at|to\s+be|for)"
            r"\s+§H(?P<v>§D)"
        ),
    ),
    _Spec(
        D,
        _p(
            r"\b(?:is|are|will\s+be)\s+now\s+§H(?P<v>§D)"
            r"(?!\s+(?:late|later|early|earlier|behind|ahead|delay))"
        ),
    ),
    _Spec(
        D,
        _p(
            r"(?P<v>§D)\s+(?:instead\s+of|rather\s+than)\b(?:\s+(?:the\s+)?(?:planned\s+"
            r"|usual\s+|original\s+|scheduled\s+)?(?:§D|§N)\b(?:\s+(?:planned|scheduled))?)?"
        ),
    ),
    _Spec(D, _p(r"\bfrom\s+(?:§D|§N)\s+to\s+(?P<v>§D)")),
    _Spec(D, _p(r"\bduration\s*(?::|=|-|of)\s*§H(?P<v>§D)")),
    _Spec(
        D,
        _p(
            r"\b(?:is|are|will\s+be|becomes|become)\s+(?:now\s+)?(?:an?\s+)?§H(?P<v>§D)\s+"
            r"(?:job|task|operation|activity|effort)\b"
        ),
    ),
    _Spec(
        Kind.DURATION_DELTA,
        _p(
            r"\b(?:take|takes|taking|took|last|lasts|run|runs|running)\s+(?:longer|over)\s+by"
            r"\s+§H(?P<v>§D)"
        ),
    ),
    _Spec(
        Kind.DURATION_DELTA,
        _p(r"\b(?:take|takes|taking|took|last|lasts)\s+(?:shorter|less)\s+by\s+§H(?P<v>§D)"),
        sign=-1,
    ),
    _Spec(
        Kind.DURATION_DELTA,
        _p(r"\b(?:overrun|overruns|overrunning|run\s+over|runs\s+over)\s+(?:by\s+)?§H(?P<v>§D)"),
    ),
    _Spec(
        Kind.DURATION_DELTA,
        _p(r"\badd(?:s|ed|ing)?\s+(?:an?\s+)?(?:extra\s+|additional\s+)?(?P<v>§D)\s+to\b"),
    ),
    _Spec(
        Kind.DURATION_DELTA,
        _p(r"\b(?:save|saves|saved|saving|cut|cuts|shave|shaves)\s+(?P<v>§D)\s+(?:off|from)\b"),
        sign=-1,
    ),
    _Spec(
        Kind.DURATION_FACTOR,
        _p(
            r"\b(?:take|takes|taking|took|last|lasts|need|needs|require|requires|run|runs)\s+§H"
            r"(?P<v>§F)"
        ),
    ),
    _Spec(
        Kind.DURATION_FACTOR,
        _p(
            r"\b(?:duration|time)\s+(?:will\s+|has\s+|is\s+going\s+to\s+)?"
            r"(?P<v>double|doubles|doubled|triple|triples|tripled|halve|halves|halved)\b"
        ),
    ),
    _Spec(
        Kind.DURATION_VAGUE,
        _p(
            r"\b(?:take|takes|taking|took|last|lasts|need|needs|require|requires)\s+"
            r"(?:a\s+(?:bit|little|lot)\s+|much\s+|even\s+|far\s+)?(?:longer|more\s+time"
            r"|less\s+time|extra\s+time|additional\s+time|forever)\b"
            r"|\b(?:slower|faster|quicker)\s+than\s+(?:planned|expected|usual|scheduled|estimated)\b"
            r"|\boverrun(?:s|ning)?\b"
        ),
    ),
    # --- start shifts: "an hour late", "delayed by 2 hours", "arrive in 150 minutes"
    _Spec(
        S,
        _p(
            r"(?P<v>§D)\s+(?:late|later|behind(?:\s+schedule)?|delay|delayed|overdue"
            r"|after\s+(?:schedule|plan))\b"
        ),
    ),
    _Spec(
        S,
        _p(
            r"\b(?:delayed|delay|delays|late|postponed|postpone|pushed\s+back|set\s+back"
            r"|held\s+up|held\s+back|put\s+back|deferred|behind(?:\s+schedule)?|slipped|slips"
            r"|slip|moved\s+back|starts?\s+later|starting\s+later)\s+(?:by|for|of)\s+§H(?P<v>§D)"
        ),
    ),
    _Spec(
        S,
        _p(
            r"\b(?:arrive|arrives|arriving|arrival|come|comes|coming|be\s+(?:here|there"
            r"|on\s+site|onsite|available|ready|back))\s+(?:in|within|after)\s+"
            r"(?:the\s+next\s+)?§H(?P<v>§D)"
        ),
    ),
    _Spec(
        S,
        _p(
            r"\b(?:from|before)\s+(?:start|starting|starts|beginning|begin)(?:\s+work)?\s+for\s+"
            r"(?:the\s+next\s+)?§H(?P<v>§D)"
        ),
    ),
    _Spec(
        S,
        _p(
            rf"\b(?:{_CANT}|unable\s+to|isn't\s+able\s+to)\s+(?:be\s+)?(?:[a-z]+\s+)?(?:for|in)\s+"
            r"(?:the\s+(?:next|first)\s+)?§H(?P<v>§D)"
        ),
    ),
    _Spec(
        S,
        _p(r"\bwait(?:s|ing)?\s+(?:for\s+)?(?:an\s+extra\s+|a\s+further\s+)?§H(?P<v>§D)"),
    ),
    _Spec(
        S,
        _p(
            r"\b(?:delay|delays|delayed|postpone|postpones|postponed|push|pushes|pushed|shift"
            r"|shifts|shifted)\s+[a-z0-9' .-]{1,60}?\s+(?:back\s+|later\s+)?by\s+§H(?P<v>§D)"
        ),
    ),
    _Spec(
        S,
        _p(
            r"(?P<v>§D)\s+(?:early|earlier|ahead(?:\s+of\s+schedule)?|sooner|in\s+advance"
            r"|before\s+schedule)\b"
        ),
        sign=-1,
    ),
    _Spec(
        S,
        _p(
            r"\b(?:brought\s+forward|moved\s+(?:up|forward)|pulled\s+forward|advanced"
            r"|ahead(?:\s+of\s+schedule)?|earlier|early|sooner)\s+by\s+§H(?P<v>§D)"
        ),
        sign=-1,
    ),
    _Spec(
        S,
        _p(
            r"\b(?:bring|brings|pull|pulls|move|moves)\s+[a-z0-9' .-]{1,60}?\s+"
            r"(?:forward|up|earlier)\s+by\s+§H(?P<v>§D)"
        ),
        sign=-1,
    ),
    _Spec(
        Kind.SHIFT_VAGUE,
        _p(
            r"\b(?:is|are|was|were|will\s+be|running|arrives?|arriving|starts?|starting|begins?"
            r"|got|gets?|be)\s+(?:a\s+(?:bit|little)\s+|slightly\s+|very\s+|quite\s+|now\s+"
            r"|also\s+)?(?:late|delayed|behind(?:\s+schedule)?|postponed|held\s+up)\b"
            r"(?!\s+(?:by|for)\b)"
        ),
    ),
    # --- earliest start and deadlines, in hours from the start of the plan
    _Spec(
        E,
        _p(
            rf"\b(?:{_CANT}|unable\s+to|only)\s+(?:be\s+)?(?:(?:start|started|begin|begun|arrive"
            r"|delivered|available|ready|proceed|go\s+ahead|happen|there|here|on\s+site)\s+)?"
            r"(?:until|till|before)\s+§H(?P<v>§TD)"
        ),
    ),
    _Spec(
        E,
        _p(
            r"\b(?:start|starts|starting|begin|begins|beginning|arrive|arrives|arriving"
            r"|available|delivered|ready)\s+(?:at|from|after|no\s+earlier\s+than|not\s+before)\s+"
            r"(?P<v>§TP)"
        ),
    ),
    _Spec(
        E,
        _p(
            r"\b(?:pushed|moved|postponed|delayed|rescheduled|shifted|deferred|put\s+off)"
            r"(?:\s+back)?\s+(?:to|until|till)\s+(?P<v>§TP)"
        ),
    ),
    _Spec(E, _p(r"\bearliest\s+start\b[^;]{0,40}?\b(?:is|at|of|to|be)\s+(?P<v>§TD)")),
    _Spec(E, _p(r"\b(?:not\s+before|no\s+earlier\s+than)\s+(?P<v>§TP)")),
    _Spec(
        DL,
        _p(
            rf"\b{_MODAL}\s+(?:be\s+)?(?:(?!delayed|postponed|pushed|late|moved|brought|held|set"
            r"|started|start|begin|wait|take|last)[a-z0-9.'-]+\s+){0,6}?(?:by|within|before"
            r"|no\s+later\s+than"
            r"|in\s+under|inside)\s+§H(?P<v>§TD)"
        ),
    ),
    _Spec(DL, _p(r"\bdeadline\b[^;]{0,60}?\b(?:is|of|at|to|by|be)\s+(?P<v>§TD)")),
    _Spec(DL, _p(r"\bdue\s+(?:by|at|within|before)\s+(?P<v>§TD)")),
    _Spec(
        DL,
        _p(
            r"\b(?:finished|done|completed|complete|ready|finish|over)\s+(?:by|within"
            r"|no\s+later\s+than)\s+(?P<v>§TD)"
        ),
        weak=True,
    ),
    _Spec(
        Kind.DEADLINE_LIFT,
        _p(
            r"\b(?:no\s+longer\s+(?:has|have)\s+(?:a\s+)?deadline|no\s+longer\s+(?:needs?|has"
            r"|have)\s+to\s+(?:be\s+)?(?:finish|finished|done|completed|ready)\s+by"
            r"|deadline\s+(?:for\s+[a-z0-9' .-]{1,40}?\s+)?(?:(?:is|has\s+been|was|got)\s+)?"
            r"(?:lifted|removed|dropped|cancel+ed|waived|gone|scrapped)"
            r"|(?:has|have)\s+no\s+deadline|without\s+(?:a\s+)?deadline"
            r"|(?:lift|remove|drop|cancel|scrap|waive)\s+the\s+deadline)\b"
        ),
    ),
    _Spec(Kind.CLOCK, _p(r"\b(?:by|before|no\s+later\s+than|until|till|at|from)\s+(?P<v>§C)")),
    # --- dependencies. "X waits for Y": Y is the predecessor (pred_first=False)
    _Spec(
        DEP,
        _p(
            r"\b(?:(?:(?:has|have|had|needs?|will\s+(?:have|need)|is\s+going|ought)\s+to|must"
            r"|should|will|to|can\s+only|now)\s+)?wait(?:s|ing)?\s+(?:for|until|till|on)\b"
        ),
    ),
    _Spec(
        DEP, _p(r"\b(?:depends?|dependent|depending|relies|rely|reliant|contingent)\s+(?:up)?on\b")
    ),
    _Spec(
        DEP,
        _p(
            r"\b(?:must|should|has\s+to|have\s+to|needs?\s+to|can|may|will|shall|is\s+to|are\s+to)"
            r"\s+(?:only\s+)?(?:be\s+)?(?:(?:start|started|begin|begun|happen|go|run|done"
            r"|performed|take\s+place|carried\s+out|come|scheduled|proceed|placed|put|do)\s+)?"
            r"(?:only\s+)?(?:after|once|following)\b"
        ),
    ),
    _Spec(
        DEP,
        _p(
            r"\b(?:must|should|has\s+to|have\s+to|needs?\s+to|can|may|will|shall)\s+(?:only\s+)?"
            r"(?:start|begin|go\s+ahead|proceed)\s+(?:only\s+)?when\b"
        ),
    ),
    _Spec(
        DEP,
        _p(
            rf"\b{_CANT}\s+(?:be\s+)?(?:(?!take|last|need)[a-z]+\s+){{1,2}}?"
            r"(?:until|before|till|unless)\b"
        ),
    ),
    _Spec(DEP, _p(r"\bonly\s+(?:after|once|when)\b")),
    _Spec(
        DEP,
        _p(
            r"\b(?:follows?|(?:is|are)\s+(?:now\s+)?(?:a\s+)?(?:successor|follow-?up)\s+(?:of|to))\b"
        ),
        weak=True,
    ),
    _Spec(DEP, _p(r"\bafter\b"), weak=True),
    _Spec(DEP, _p(r"\b(?:before|prior\s+to|ahead\s+of)\b"), pred_first=True, weak=True),
    _Spec(
        DEP,
        _p(
            rf"\b{_MODAL}\s+(?:be\s+)?(?:done|completed|complete|finished|finish|performed"
            r"|carried\s+out|happen|go|come|take\s+place|start|started|begin|run|scheduled"
            r"|installed|painted|drilled)\s+(?:first\s+)?(?:before|prior\s+to|ahead\s+of)\b"
        ),
        pred_first=True,
    ),
    _Spec(DEP, _p(r"\bfirst\b,?\s*(?:and\s+)?then\b"), pred_first=True),
    _Spec(
        DEP,
        _p(
            r"\b(?:is|are)\s+(?:now\s+)?(?:a\s+)?(?:prerequisite|predecessor|precondition"
            r"|requirement)\s+(?:for|of|to)\b"
        ),
        pred_first=True,
    ),
    _Spec(DEP, _p(rf"\b{_MODAL}\s+(?:be\s+)?followed\s+by\b"), pred_first=True),
    _Spec(DEP, _p(r"\bfollowed\s+by\b"), pred_first=True, weak=True),
    _Spec(
        Kind.DEP_REMOVE,
        _p(
            r"\b(?:no\s+longer|doesn't|does\s+not|don't|do\s+not|won't|will\s+not|needn't"
            r"|need\s+not|not|never)\s+(?:(?:have|need|has|needs)\s+to\s+)?(?:depend|depends"
            r"|wait|waits|rely|relies)\s+(?:up)?(?:on|for|until)\b"
        ),
    ),
    _Spec(
        Kind.DEP_REMOVE,
        _p(
            r"\b(?:no\s+longer|not|isn't|is\s+not|aren't|are\s+not)\s+(?:dependent|contingent"
            r"|waiting|reliant)\s+(?:up)?(?:on|for)\b"
        ),
    ),
    _Spec(
        Kind.DEP_REMOVE,
        _p(
            r"\b(?:can|may|could)\s+(?:now\s+|also\s+)?(?:start|begin|go\s+ahead|proceed|run"
            r"|be\s+done|happen|take\s+place)\s+(?:before|without\s+waiting\s+for"
            r"|independently\s+of|regardless\s+of|ahead\s+of)\b"
        ),
    ),
    _Spec(
        Kind.DEP_REMOVE, _p(r"\b(?:is|are)\s+(?:now\s+)?(?:independent|decoupled)\s+(?:of|from)\b")
    ),
    _Spec(
        Kind.DEP_REMOVE_PAIR,
        _p(
            r"\b(?:dependency|dependence|precedence|link|relationship|relation|constraint"
            r"|ordering)\s+between\b(?=[^;]*\b(?:removed|dropped|deleted|lifted|cancel+ed|gone"
            r"|no\s+longer|not\s+needed|obsolete|scrapped)\b)"
            r"|\b(?:are|is)\s+(?:now\s+)?independent(?:\s+(?:of|from)\s+(?:each\s+other"
            r"|one\s+another))?\b(?!\s+(?:of|from))"
        ),
    ),
    # --- conflicts: "X and Y can't run at the same time"
    _Spec(
        CON,
        _p(
            rf"\b(?:{_CANT}|never|(?:aren't|are\s+not|isn't|is\s+not)\s+allowed\s+to)\s+"
            rf"(?:be\s+)?(?:{_RUN}\s+)?(?:{_TOGETHER}|while|during|whilst)\b"
        ),
    ),
    _Spec(CON, _p(rf"\b{_CANT}\s+overlap\b")),
    _Spec(
        CON,
        _p(
            r"\b(?:doesn't|does\s+not|don't|do\s+not|won't)\s+(?:want|allow|permit)\b[^;]{0,60}?"
            rf"\bto\s+(?:be\s+)?(?:{_RUN}\s+)?(?:{_TOGETHER}|while)\b"
        ),
    ),
    _Spec(
        CON,
        _p(
            r"\b(?:conflict|conflicts|conflicting|clash|clashes|clashing|interfere|interferes"
            r"|collide|collides)\b(?:\s+with\b)?"
        ),
    ),
    _Spec(
        CON,
        _p(
            r"\b(?:share|shares|sharing|need|needs|use|uses|require|requires|rely\s+on|relies\s+on)"
            r"\s+(?:the\s+)?(?:same|one|a\s+single|only\s+one)\s+[a-z]+\b"
        ),
    ),
    _Spec(
        CON,
        _p(
            r"\b(?:one\s+at\s+a\s+time|separately|sequentially|one\s+after\s+(?:the\s+)?other"
            rf"|not\s+{_TOGETHER})\b"
        ),
        weak=True,
    ),
    _Spec(
        Kind.CONFLICT_REMOVE,
        _p(
            r"\b(?:can|may|could|(?:are|is)\s+(?:allowed|free|able)\s+to)\s+(?:now\s+|again\s+"
            rf"|also\s+)?(?:be\s+)?(?:{_RUN}\s+)?{_TOGETHER}(?:\s+again)?\b"
        ),
    ),
    _Spec(
        Kind.CONFLICT_REMOVE,
        _p(
            r"\b(?:fine|ok|okay|alright|all\s+right|safe|possible)\s+(?:now\s+)?(?:for|that)\b"
            rf"[^;]{{0,60}}?\b(?:to\s+)?(?:be\s+)?(?:{_RUN}\s+)?{_TOGETHER}\b"
        ),
    ),
    _Spec(
        Kind.CONFLICT_REMOVE,
        _p(
            r"\b(?:no\s+longer|don't|do\s+not|doesn't|does\s+not|won't|will\s+not)\s+"
            r"(?:conflict|clash|interfere|collide)\b(?:\s+with\b)?"
        ),
    ),
    _Spec(
        Kind.CONFLICT_REMOVE,
        _p(
            r"\b(?:conflict|clash)\b[^;]{0,60}?\b(?:is|has\s+been|was|got)\s+(?:now\s+)?"
            r"(?:resolved|removed|lifted|gone|over|cleared|dropped|fixed)\b"
            r"|\b(?:remove|drop|delete|lift|cancel)\s+the\s+conflict\b"
        ),
    ),
    # --- robots
    _Spec(
        R,
        _p(
            r"\b(?:(?<!slow\s)(?<!slowed\s)(?<!calm\s)(?<!put\s)(?<!set\s)(?<!sit\s)(?<!lay\s)"
            r"(?<!laid\s)(?<!shut\s)(?<!upside\s)(?<!written\s)(?<!wrote\s)down|shut\s+down"
            r"|out\s+of\s+(?:service|order|action|commission|power|battery|charge|juice)"
            r"|broken(?:\s+down)?|broke(?:\s+down)?|breaks?\s+down|offline|inoperable|inoperative"
            r"|unavailable|not\s+available|no\s+longer\s+available|damaged|malfunction(?:ing|ed|s)?"
            r"|faulty|defective|stuck|failed|fails|died|dead|lost|missing"
            r"|r[au]n\s+out\s+of\s+(?:power|battery|charge|juice)|not\s+charged|uncharged"
            r"|(?:battery|batteries)\s+(?:is\s+|are\s+|went\s+|ran\s+)?(?:dead|flat|empty|drained)"
            r"|(?:flat|dead|empty|drained)\s+batter(?:y|ies)"
            r"|under\s+(?:maintenance|repair)"
            r"|(?:in|out)\s+for\s+(?:repairs?|maintenance|service|servicing)"
            r"|being\s+(?:repaired|serviced|fixed|maintained)"
            r"|not\s+(?:working|functioning|operational|running|responding)"
            r"|stopped\s+(?:working|responding)|(?:isn't|aren't)\s+(?:working|functioning|responding)"
            r"|(?:was|were|has\s+been|have\s+been|got|is|are|being)\s+(?:removed|taken\s+away"
            r"|taken\s+off\s+site|withdrawn|reassigned|sent\s+(?:away|back|elsewhere"
            r"|to\s+another\s+site)|recalled|stolen|decommissioned)"
            r"|(?:leaving|left|leave)\s+the\s+site|lose|losing|crashed|tipped\s+over|fell\s+over)\b"
        ),
    ),
    _Spec(
        Kind.ROBOT_ADDED,
        _p(
            r"\b(?:(?:has|have|had|was|were|got|is|are|been|be)\s+(?:been\s+|being\s+)?)?"
            r"(?:added|rented|leased|hired|purchased|bought|brought\s+in|received)\b"
            r"|\b(?:was|were|been|got|get|being|be)\s+delivered\b"
        ),
        strong=True,
    ),
    _Spec(
        Kind.ROBOT_ADDED,
        _p(
            r"\b(?:has\s+|have\s+)?(?:arrived|arrive|arrives|arriving|joined|joins|join|joining"
            r"|deployed|got|get|acquired)\b|\b(?:is|are)\s+coming\b|\bon\s+(?:its|their)\s+way\b"
            r"|\b(?:showed|turned)\s+up\b|\b(?:is|are)\s+(?:now\s+)?(?:available|on\s+site|here)\b"
        ),
    ),
    _Spec(
        Kind.ROBOT_TOTAL,
        _p(
            r"\b(?:(?:are|is|we're|we\s+are)\s+)?down\s+to\b"
            r"|\bonly\b(?=\s+\S+(?:\s+\S+){0,4}?\s+(?:left|remaining|remain|remains|working"
            r"|available|running)\b)"
        ),
    ),
    _Spec(
        Kind.ROBOT_BACK,
        _p(
            r"\b(?:back(?:\s+(?:in\s+service|online|up|in\s+action|to\s+work|on\s+site"
            r"|in\s+operation))?|repaired|fixed|working\s+again|running\s+again|up\s+again"
            r"|online\s+again|operational(?:\s+again)?|recharged|charged\s+(?:again|up)"
            r"|fully\s+charged|available\s+again|returned|restored|up\s+and\s+running"
            r"|in\s+service\s+again)\b"
        ),
    ),
)
_PRIORITY = {id(spec): i for i, spec in enumerate(_SPECS)}
_NOT_BACK = frozenset(
    re.findall(
        r"\w+",
        "went go goes going put pushed push moved move set held way step stepped fall fell bring "
        "brought pull pulled get got come came sent send",
    )
)
_FACTOR_WORDS = {"doub": 2.0, "trip": 3.0, "halv": 0.5}
_MORE_AFTER = re.compile(r"\s+(?:longer|more|extra|additional|over)\b")
_LESS_AFTER = re.compile(r"\s+(?:less|shorter|quicker|faster|fewer)\b")


def _value(spec: _Spec, m: re.Match[str], text: str) -> tuple[Kind, float | None, int]:
    """The cue's value and kind (a duration may turn out to be an increase), and its end."""
    raw = m.group("v") if "v" in spec.pattern.groupindex else None
    end = m.end()
    if raw is None:
        return spec.kind, None, end
    kind = spec.kind
    value: float | None
    if kind in (Kind.DURATION, Kind.DURATION_DELTA, Kind.SHIFT):
        d = parse_duration(raw)
        value = None if d is None else d.hours * spec.sign
        if kind is Kind.DURATION and d is not None:
            after = text[m.end("v") :]
            if more := _MORE_AFTER.match(after):
                kind, end = Kind.DURATION_DELTA, max(end, m.end("v") + more.end())
            elif less := _LESS_AFTER.match(after):
                kind, value, end = Kind.DURATION_DELTA, -d.hours, max(end, m.end("v") + less.end())
            elif d.extra:
                kind = Kind.DURATION_DELTA
    elif kind is Kind.DURATION_FACTOR:
        value = parse_factor(raw)
        if value is None:
            value = next((f for k, f in _FACTOR_WORDS.items() if raw.startswith(k)), None)
    elif kind is Kind.CLOCK:
        value = None
    else:
        value = parse_timepoint(raw)
    return kind, value, end


def find_cues(text: str, start: int = 0, end: int | None = None) -> list[Cue]:
    """Non-overlapping cues in ``text[start:end]``, longest first where they compete."""
    stop = len(text) if end is None else end
    found: list[tuple[int, int, _Spec, Cue]] = []
    for spec in _SPECS:
        for m in spec.pattern.finditer(text, start, stop):
            if m.end() == m.start():
                continue
            if spec.kind is Kind.ROBOT_BACK and m.group().startswith("back"):
                before = text[start : m.start()].split()
                if before and before[-1] in _NOT_BACK:
                    continue
            kind, value, cue_end = _value(spec, m, text)
            if "v" in spec.pattern.groupindex and value is None and kind is not Kind.CLOCK:
                continue
            cue = Cue(
                kind,
                m.start(),
                min(cue_end, stop),
                value,
                spec.pred_first,
                spec.weak,
                spec.strong,
            )
            found.append((cue.end - cue.start, _PRIORITY[id(spec)], spec, cue))
    found.sort(key=lambda f: (f[3].kind in VAGUE, -f[0], f[1]))
    chosen: list[Cue] = []
    for _, _, _, cue in found:
        if all(cue.end <= c.start or cue.start >= c.end for c in chosen):
            chosen.append(cue)
    chosen.sort(key=lambda c: c.start)
    return chosen
