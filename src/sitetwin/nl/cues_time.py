"""Cues about time: durations, start shifts, earliest starts, deadlines, clock times."""

from __future__ import annotations

from sitetwin.nl.cue_base import CANT, DL, MODAL, D, E, Kind, S, Spec, pattern

__all__ = ["TIME_SPECS"]

TIME_SPECS: tuple[Spec, ...] = (
    # --- durations: "takes 2 hours", "1.5 hours instead of 1", "the duration is now 2 h"
    Spec(
        D,
        pattern(
            r"\b(?:take|takes|taking|took|taken|last|lasts|lasting|lasted|require|requires"
            r"|required|requiring|need|needs|needed|needing)\s+(?:us\s+|them\s+|me\s+|him\s+"
            r"|her\s+|you\s+)?§H(?P<v>§D)"
        ),
    ),
    Spec(
        D,
        pattern(
            r"\bduration\b[^;,]{0,60}?\b(?:is|be|becomes|become|to|now|at|was)\s+§H(?P<v>§D)"
            r"(?!\s+(?:to|instead|rather))"
        ),
    ),
    Spec(
        D,
        pattern(
            r"\b(?:estimated|expected|planned|scheduled|budgeted|forecast)\s+(?:at|to\s+be|for)"
            r"\s+§H(?P<v>§D)"
        ),
    ),
    Spec(
        D,
        pattern(
            r"\b(?:is|are|will\s+be)\s+now\s+§H(?P<v>§D)"
            r"(?!\s+(?:late|later|early|earlier|behind|ahead|delay))"
        ),
    ),
    Spec(
        D,
        pattern(
            r"(?P<v>§D)\s+(?:instead\s+of|rather\s+than)\b(?:\s+(?:the\s+)?(?:planned\s+"
            r"|usual\s+|original\s+|scheduled\s+)?(?:§D|§N)\b(?:\s+(?:planned|scheduled))?)?"
        ),
    ),
    Spec(D, pattern(r"\bfrom\s+(?:§D|§N)\s+to\s+(?P<v>§D)")),
    # "quicker than planned: 45 minutes"
    Spec(
        D,
        pattern(
            r"\b(?:slower|faster|quicker|longer|shorter)\s+than\s+(?:planned|expected|usual"
            r"|scheduled|estimated|thought)\s*[:,-]\s*(?:about\s+|around\s+|maybe\s+|approx\.?\s+)?"
            r"(?P<v>§D)"
        ),
    ),
    # "gonna take longer, maybe 3 hours total": the new total
    Spec(
        D,
        pattern(
            r"\b(?:take|takes|taking|last|lasts|need|needs)\s+(?:a\s+bit\s+|much\s+)?longer\b[,\s-]*"
            r"(?:(?:maybe|probably|about|around|roughly|like|so|say|i\s+think)[,\s]+)*(?P<v>§D)"
            r"\s+(?:total|in\s+total|overall|altogether|all\s+in)\b"
        ),
    ),
    # "the delivery now runs to two hours"
    Spec(D, pattern(r"\b(?:runs?|running|goes|going)\s+to\s+§H(?P<v>§D)(?!\s+(?:late|behind))")),
    # "let's allow an extra half hour", "fine with allowing an hour and a half for that"
    Spec(
        D,
        pattern(
            r"\ballow(?:s|ing)?\s+(?:for\s+)?(?:an?\s+)?(?:extra\s+|additional\s+|another\s+)?"
            r"§H(?P<v>§D)"
        ),
    ),
    # "the wiring can go back to the original two hours"
    Spec(
        D,
        pattern(
            r"\b(?:go|goes|going|went)\s+back\s+to\s+(?:the\s+|its\s+)?"
            r"(?:original|planned|usual|normal|old|previous|scheduled)\s+(?P<v>§D)"
        ),
    ),
    # "wiring 2h -> 3h", "drilling 1h (was 30 min)"
    Spec(D, pattern(r"(?:§D|§N)\s*(?:->|=>|\u2192)\s*(?P<v>§D)")),
    Spec(
        D,
        pattern(
            r"(?P<v>§D)\s*\(\s*(?:was|not|instead\s+of|planned|previously|before)\s*:?\s*"
            r"(?:§D|§N)(?:\s*\))?"
        ),
    ),
    # "wiring 3h not 2", "painting: 90 min, not 60"
    Spec(
        D,
        pattern(
            r"(?P<v>§D),?\s+(?:and\s+)?not\s+(?:the\s+)?(?:planned\s+|usual\s+)?(?:§D|§N)\b"
            r"(?!\s*(?:late|early|later|earlier|behind|ahead))"
        ),
    ),
    # "the estimate ... has been revised to 2 hours", "its duration was raised to 90 minutes"
    Spec(
        D,
        pattern(
            r"\b(?:revised|updated|changed|corrected|adjusted|increased|raised|extended|reduced"
            r"|lowered|shortened|cut|re-?estimated|re-?planned|set)\s+(?:up\s+|down\s+)?"
            r"(?:to|at)\s+§H(?P<v>§D)(?!\s+(?:from|into|after)\b)"
        ),
    ),
    Spec(D, pattern(r"\bduration\s*(?::|=|-|of)\s*§H(?P<v>§D)")),
    Spec(
        D,
        pattern(
            r"\b(?:is|are|will\s+be|becomes|become)\s+(?:now\s+)?(?:an?\s+)?§H(?P<v>§D)\s+"
            r"(?:job|task|operation|activity|effort)\b"
        ),
    ),
    Spec(
        Kind.DURATION_DELTA,
        pattern(
            r"\b(?:take|takes|taking|took|last|lasts|run|runs|running)\s+(?:longer|over)\s+by"
            r"\s+§H(?P<v>§D)"
        ),
    ),
    Spec(
        Kind.DURATION_DELTA,
        pattern(r"\b(?:take|takes|taking|took|last|lasts)\s+(?:shorter|less)\s+by\s+§H(?P<v>§D)"),
        sign=-1,
    ),
    Spec(
        Kind.DURATION_DELTA,
        pattern(
            r"\b(?:overrun|overruns|overrunning|run\s+over|runs\s+over)\s+(?:by\s+)?§H(?P<v>§D)"
        ),
    ),
    Spec(
        Kind.DURATION_DELTA,
        pattern(r"\b(?:run|runs|running|ran|go|goes|going|went)\s+§H(?P<v>§D)\s+(?:over|long)\b"),
    ),
    Spec(
        Kind.DURATION_DELTA,
        pattern(
            r"\badd(?:s|ed|ing)?\s+(?:an?\s+)?(?:extra\s+|additional\s+|another\s+)?(?P<v>§D)"
            r"(?:\s+to\b|(?=\s*(?:[.,;!]|$)))"
        ),
    ),
    Spec(
        Kind.DURATION_DELTA,
        pattern(
            r"\b(?:save|saves|saved|saving|cut|cuts|shave|shaves)\s+(?P<v>§D)\s+(?:off|from)\b"
        ),
        sign=-1,
    ),
    # "drilling: originally 30 min, now 1 hour", "planned for 1 hour, but will be 2 hours"
    Spec(
        D,
        pattern(
            r"(?:,|;|\s-+|\bbut|\band)\s*(?:it(?:'s|\s+is)\s+|its\s+|it\s+)?"
            r"(?:now|will\s+be|'ll\s+be|going\s+to\s+be|gonna\s+be)\s+(?:at\s+)?"
            r"§H(?P<v>§D)(?!\s+(?:late|later|early|earlier|behind|ahead|delay|longer|more|extra"
            r"|less|shorter|before|after|from|of|in|into))"
        ),
    ),
    # "wiring goes up to 3 hours", "the inspection went down to 20 minutes"
    Spec(
        D,
        pattern(
            r"\b(?:goes|go|going|went|gone|is|are|has\s+gone|have\s+gone)\s+(?:up|down)\s+to\s+"
            r"§H(?P<v>§D)(?!\s+(?:late|later|early|earlier|behind|ahead|delay))"
        ),
    ),
    # "gonna be more like three hours", "we're looking at 3 hours for the wiring"
    Spec(
        D,
        pattern(
            r"\b(?:more\s+like|closer\s+to|nearer\s+to|looking\s+(?:like|at))\s+§H(?P<v>§D)"
            r"(?!\s+(?:late|later|early|earlier|behind|ahead|delay|longer|more|extra))"
        ),
    ),
    # "extend the painting by an hour", "the wiring was extended by 30 min"
    Spec(
        Kind.DURATION_DELTA,
        pattern(
            r"\b(?:extend|extends|extended|extending|lengthen|lengthens|lengthened|prolong"
            r"|prolongs|prolonged)\s+(?:(?!by\b|and\b)[a-z0-9' .-]{1,60}?\s+)?by\s+(?:an?\s+)?"
            r"(?:extra\s+|additional\s+|further\s+|another\s+)?§H(?P<v>§D)"
        ),
    ),
    Spec(
        Kind.DURATION_DELTA,
        pattern(
            r"\b(?:shorten|shortens|shortened|shortening|reduce|reduces|reduced|reducing|trim"
            r"|trimmed)\s+(?:(?!by\b|and\b|to\b)[a-z0-9' .-]{1,60}?\s+)?by\s+§H(?P<v>§D)"
        ),
        sign=-1,
    ),
    Spec(
        Kind.DURATION_FACTOR,
        pattern(
            r"\b(?:take|takes|taking|took|last|lasts|need|needs|require|requires|run|runs)\s+§H"
            r"(?P<v>§F)"
        ),
    ),
    Spec(
        Kind.DURATION_FACTOR,
        pattern(
            r"\b(?:duration|time)\s+(?:will\s+|has\s+|is\s+going\s+to\s+)?"
            r"(?P<v>double|doubles|doubled|triple|triples|tripled|halve|halves|halved)\b"
        ),
    ),
    Spec(
        Kind.DURATION_VAGUE,
        pattern(
            r"\b(?:take|takes|taking|took|last|lasts|need|needs|require|requires)\s+"
            r"(?:a\s+(?:bit|little|lot)\s+|much\s+|even\s+|far\s+)?(?:longer|more\s+time"
            r"|less\s+time|extra\s+time|additional\s+time|forever)\b"
            r"|\b(?:slower|faster|quicker)\s+than\s+(?:planned|expected|usual|scheduled|estimated)\b"
            r"|\boverrun(?:s|ning)?\b"
        ),
    ),
    # --- start shifts: "an hour late", "delayed by 2 hours", "arrive in 150 minutes"
    # terse notes: "paint +1h", "T8 -30min" (the paper's own notation for type 3)
    Spec(S, pattern(r"(?<![\w.+-])\+\s?(?P<v>§D)")),
    Spec(S, pattern(r"(?<![\w.+-])-(?=\d)(?P<v>§D)"), sign=-1),
    Spec(
        S,
        pattern(
            r"(?P<v>§D)\s+(?:late|later|behind(?:\s+schedule)?|delay|delayed|overdue"
            r"|after\s+(?:the\s+)?(?:schedule|plan|planning|programme))\b"
        ),
    ),
    Spec(
        S,
        pattern(
            r"\b(?:delayed|delay|delays|late|postponed|postpone|pushed(?:\s+back|\s+out)?|set\s+back"
            r"|held\s+up|held\s+back|put\s+back|deferred|behind(?:\s+schedule)?|slipped|slips"
            r"|slip|slipping|slid|slides|slide|sliding|moved\s+back|starts?\s+later|starting\s+later)\s+"
            r"(?:(?:by|for|of)\s+)?§H"
            r"(?P<v>§D)"
        ),
    ),
    Spec(
        S,
        pattern(
            r"\b(?:arrive|arrives|arriving|arrival|come|comes|coming|be\s+(?:here|there"
            r"|on\s+site|onsite|available|ready|back))\s+(?:in|within|after)\s+"
            r"(?:the\s+next\s+)?§H(?P<v>§D)"
        ),
    ),
    Spec(
        S,
        pattern(
            r"\b(?:from|before)\s+(?:start|starting|starts|beginning|begin)(?:\s+work)?\s+for\s+"
            r"(?:the\s+next\s+)?§H(?P<v>§D)"
        ),
    ),
    Spec(
        S,
        pattern(
            rf"\b(?:{CANT}|unable\s+to|isn't\s+able\s+to)\s+(?:be\s+)?(?:[a-z]+\s+){{0,2}}(?:for|in)\s+"
            r"(?:the\s+(?:next|first)\s+)?§H(?P<v>§D)"
        ),
    ),
    Spec(
        S,
        pattern(r"\bwait(?:s|ing)?\s+(?:for\s+)?(?:an\s+extra\s+|a\s+further\s+)?§H(?P<v>§D)"),
    ),
    Spec(
        S,
        pattern(
            r"\b(?:delay|delays|delayed|delaying|postpone|postpones|postponed|postponing|push"
            r"|pushes|pushed|pushing|shift|shifts|shifted|shifting|bump|bumps|bumped|bumping)\s+"
            r"(?:(?!by\b|and\b)[a-z0-9' .-]){1,60}?\s+"  # "delayed by 90 min and X by 1 h"
            r"(?:(?:(?:back|later|out)\s+)?by\s+|(?:back|later|out)\s+)?§H(?P<v>§D)"
        ),
    ),
    # "can't be on site until 45 minutes past the original time", "one hour after the slot"
    Spec(
        S,
        pattern(
            r"(?P<v>§D)\s+(?:past|after|later\s+than|behind)\s+(?:the\s+|our\s+|their\s+)?"
            r"(?:original|planned|agreed|scheduled|booked|usual|arranged)(?:\s+(?:time|slot|start"
            r"|eta|window|delivery\s+time))?\b"
        ),
    ),
    Spec(
        S,
        pattern(
            r"(?P<v>§D)\s+(?:early|earlier|ahead(?:\s+of\s+schedule)?|sooner|in\s+advance"
            r"|before\s+schedule|before\s+than\s+(?:planned|scheduled|foreseen|expected)"
            r"|before\s+the\s+(?:plan|planning|schedule|programme)"  # "30 minutes before the plan"
            r"|before(?=\s*(?:$|[,;.])))\b"
        ),
        sign=-1,
    ),
    Spec(
        S,
        pattern(
            r"\b(?:brought\s+forward|moved\s+(?:up|forward)|pulled\s+forward|advanced|expedited"
            r"|anticipated(?:\s+of)?"
            r"|ahead(?:\s+of\s+schedule)?|earlier|early|sooner)\s+(?:by\s+)?§H(?P<v>§D)"
        ),
        sign=-1,
    ),
    Spec(
        S,
        pattern(
            r"\b(?:bring|brings|pull|pulls|move|moves)\s+[a-z0-9' .-]{1,60}?\s+"
            r"(?:forward|up|earlier)\s+by\s+§H(?P<v>§D)"
        ),
        sign=-1,
    ),
    Spec(
        Kind.SHIFT_VAGUE,
        pattern(
            r"\b(?:is|are|was|were|will\s+be|running|arrives?|arriving|starts?|starting|begins?"
            r"|got|gets?|be)\s+(?:a\s+(?:bit|little)\s+|slightly\s+|very\s+|quite\s+|now\s+"
            r"|also\s+)?(?:late|delayed|behind(?:\s+schedule)?|postponed|held\s+up)\b"
            r"(?!\s+(?:by|for)\b)"
        ),
    ),
    # --- earliest start and deadlines, in hours from the start of the plan
    Spec(
        E,
        pattern(
            rf"\b(?:{CANT}|unable\s+to|only)\s+(?:be\s+)?(?:(?:start|started|begin|begun|commence|arrive"
            r"|delivered|available|ready|proceed|go\s+ahead|happen|there|here|on\s+site|come"
            r"|get\s+here|get\s+there|make\s+it|show\s+up|turn\s+up)\s+)?"
            r"(?:until|till|til|before|b4)\s+§H(?P<v>§TD)(?!\s+(?:later|after|behind|past))"
        ),
    ),
    Spec(
        E,
        pattern(
            r"\b(?:start|starts|starting|begin|begins|beginning|arrive|arrives|arriving|come"
            r"|comes|coming|get\s+(?:here|there)|show\s+up|turn\s+up|be\s+(?:here|there|on\s+site)"
            r"|available|delivered|ready)\s+(?:only\s+)?(?:at|from|after|since|no\s+earlier\s+than"
            r"|not\s+before)\s+(?:the\s+)?(?P<v>§TP)"
        ),
    ),
    Spec(
        E,
        pattern(
            r"\b(?:pushed|moved|postponed|delayed|rescheduled|shifted|deferred|put\s+off|moves"
            r"|slides|slid|slips|slipped|goes|went|shifts)"
            r"(?:\s+back)?\s+(?:to|until|till|til)\s+(?P<v>§TP)"
        ),
    ),
    Spec(
        E,
        pattern(
            r"\b(?:move|push|postpone|delay|reschedule|shift|defer|put\s+off)\s+"
            r"(?:[a-z0-9.'-]+\s+){1,5}?(?:back\s+)?(?:to|until|till|til)\s+(?P<v>§TP)"
        ),
    ),
    Spec(E, pattern(r"\bearliest\s+start\b[^;]{0,40}?\b(?:is|at|of|to|be)\s+(?P<v>§TD)")),
    # a scheduler's shorthand: "ES h2", "earliest h3", "earliest start on T3 (set 1): h1.5"
    Spec(E, pattern(r"\b(?:es|earliest(?:\s+start)?)\b(?:[^;:.\n]{0,40}?:)?\s*(?P<v>§TP)")),
    Spec(E, pattern(r"\b(?:not\s+before|no\s+earlier\s+than)\s+(?P<v>§TP)")),
    # "new ETA for the glass is hour 3": it can start no earlier
    Spec(E, pattern(r"\beta\b[^;.]{0,40}?\b(?:is|now|at|of|to|=|:)\s*(?P<v>§TP)")),
    Spec(E, pattern(r"\bwait(?:s|ing)?\s+(?:until|till|til)\s+(?P<v>§TP)")),
    # "hold the painting until hour 5", "park the inspection till hour 3": not before then
    Spec(
        E,
        pattern(
            r"\b(?:hold|holds|holding|park|parks|parked|pause|pauses|paused|hold\s+off(?:\s+on)?)\s+"
            r"(?:[a-z0-9.'-]+\s+){0,5}?(?:off\s+|back\s+)?(?:until|till|til)\s+(?P<v>§TP)"
        ),
    ),
    Spec(
        DL,
        pattern(
            rf"\b{MODAL}\s+(?:be\s+)?(?:(?!delayed|postponed|pushed|late|moved|brought|held|set"
            r"|started|start|begin|wait|take|last)[a-z0-9.'-]+\s+){0,6}?(?:by|within|before|b4"
            r"|no\s+later\s+than"
            r"|in\s+under|inside)\s+§H(?P<v>§TD)"
        ),
    ),
    Spec(DL, pattern(r"\bdeadline\b[^;]{0,60}?\b(?:is|of|at|to|by|be)\s+(?P<v>§TD)")),
    Spec(DL, pattern(r"\bdeadline\s*[:=]?\s*(?P<v>§TP)")),  # a note's "dl h7": "deadline hour 7"
    # a second-language "until" for "by": "must be finished until (the) hour 6"
    Spec(
        DL,
        pattern(
            r"\b(?:finished|done|completed|complete|concluded|terminated|ready)\s+(?:at\s+the"
            r"\s+latest\s+)?(?:until|till)\s+(?:the\s+)?(?P<v>§TP)"
        ),
    ),
    Spec(DL, pattern(r"\bdue\s+(?:by|at|within|before)\s+(?P<v>§TD)")),
    Spec(
        DL,
        pattern(
            r"\b(?:finished|done|completed|complete|concluded|ready|finish|over)\s+(?:by|within"
            r"|no\s+later\s+than)\s+(?P<v>§TD)"
        ),
        weak=True,
    ),
    # "we need the window frames installed by hour 4"
    Spec(
        DL,
        pattern(
            r"\b(?:need|needs|want|wants|require|requires|expect|expects)\s+(?:[a-z0-9.'-]+\s+)"
            r"{1,5}?(?:\([^()]{0,60}\)\s+)?(?:done|finished|completed|installed|ready|in|up"
            r"|wrapped\s+up)\s+(?:by"
            r"|before|no\s+later\s+than)\s+§H(?P<v>§TP)"
        ),
    ),
    # "asked us to finish the site inspection by hour 4"
    Spec(
        DL,
        pattern(
            r"\b(?:finish|finished|complete|completed|conclude|concluded|wrap\s+up|get)\s+"
            r"(?:[a-z0-9.'-]+\s+){1,5}?"
            r"(?:done\s+|finished\s+|completed\s+)?(?:by|within|no\s+later\s+than)\s+§H(?P<v>§TP)"
        ),
        weak=True,
    ),
    Spec(
        Kind.DEADLINE_LIFT,
        pattern(
            r"\b(?:no\s+longer\s+(?:has|have)\s+(?:a\s+)?deadline|no\s+longer\s+(?:needs?|has"
            r"|have)\s+to\s+(?:be\s+)?(?:finish|finished|done|completed|ready)\s+by"
            r"|deadline\s+(?:for\s+[a-z0-9' .-]{1,40}?\s+)?(?:(?:is|has\s+been|was|got)\s+)?"
            r"(?:lifted|removed|dropped|cancel+ed|waived|gone|scrapped)"
            r"|(?:has|have)\s+no\s+deadline|without\s+(?:a\s+)?deadline"
            r"|no\s+(?:more\s+|longer\s+a\s+)?deadline(?=[^;.]{0,50}?\b(?:any\s*more|now|longer)\b)"
            r"|(?:lift|remove|drop|cancel|scrap|waive)\s+the\s+deadline"
            r"|forget\s+(?:about\s+)?the\s+(?:[a-z0-9.]+\s+){0,3}deadline"
            r"|deadline\b[^;.]{0,40}?\b(?:is|are)\s+no\s+longer\s+(?:needed|required|necessary"
            r"|relevant|applicable|in\s+force))\b"
        ),
    ),
    # "the owner no longer requires the inspection deadline"
    Spec(
        Kind.DEADLINE_LIFT,
        pattern(
            r"\b(?:no\s+longer\s+(?:requires?|needs?|wants?|insists?\s+on)|(?:does|do)\s+not"
            r"\s+(?:require|need)|(?:doesn't|don't)\s+(?:require|need))\s+(?:the\s+|a\s+|any\s+"
            r"|its\s+)?(?:[\w-]+\s+){0,3}?deadline\b"
        ),
    ),
    Spec(Kind.CLOCK, pattern(r"\b(?:by|before|no\s+later\s+than|until|till|at|from)\s+(?P<v>§C)")),
)
