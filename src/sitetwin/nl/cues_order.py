"""Cues about order: dependencies added or removed, tasks that may (not) overlap."""

from __future__ import annotations

from sitetwin.nl.cue_base import CANT, CON, DEP, MODAL, RUN, TOGETHER, Kind, Spec, pattern

__all__ = ["ORDER_SPECS"]

ORDER_SPECS: tuple[Spec, ...] = (
    # --- dependencies. "X waits for Y": Y is the predecessor (pred_first=False)
    # "the duct install needs the framing and the drilling done first"
    Spec(
        DEP,
        pattern(
            r"\b(?:needs?|requires?|wants?)\b(?=(?:\s+[a-z0-9'-]+){1,8}?\s+(?:done|finished"
            r"|completed|in|installed|out\s+of\s+the\s+way)\s+first\b)"
        ),
    ),
    # "the painting needs the inspection finished": done, with nothing after (not "by hour 4")
    Spec(
        DEP,
        pattern(
            r"\b(?:needs?|requires?)\b(?!\s+to\b)(?=(?:\s+[a-z0-9'-]+){1,8}?\s+(?:done|finished"
            r"|completed|complete|in\s+place|out\s+of\s+the\s+way)(?:\s+first)?\s*(?:$|[,;.!]))"
        ),
    ),
    Spec(
        DEP,
        pattern(
            r"\b(?:(?:(?:has|have|had|needs?|will\s+(?:have|need)|is\s+going|ought)\s+to|must"
            r"|should|will|to|can\s+only|now)\s+)?wait(?:s|ing)?\s+(?:for|until|till|on)\b"
        ),
    ),
    Spec(
        DEP,
        pattern(r"\b(?:depends?|dependent|depending|relies|rely|reliant|contingent)\s+(?:up)?on\b"),
    ),
    Spec(
        DEP,
        pattern(
            r"\b(?:must|should|has\s+to|have\s+to|needs?\s+to|can|may|will|shall|is\s+to|are\s+to)"
            r"\s+(?:only\s+)?(?:be\s+)?(?:(?:start|started|begin|begun|happen|go|run|done"
            r"|performed|take\s+place|carried\s+out|come|scheduled|proceed|placed|put|do"
            r"|commence|commenced)\s+)?(?:only\s+)?(?:after|once|following|subsequent\s+to)\b"
        ),
    ),
    Spec(
        DEP,
        pattern(
            r"\b(?:must|should|has\s+to|have\s+to|needs?\s+to|can|may|will|shall)\s+(?:only\s+)?"
            r"(?:start|begin|go\s+ahead|proceed)\s+(?:only\s+)?when\b"
        ),
    ),
    Spec(
        DEP,
        pattern(
            rf"\b{CANT}\s+(?:be\s+)?(?:take\s+place\s+|(?!take|last|need)[a-z]+\s+){{1,2}}?"
            r"(?:until|before|till|unless)\b"
        ),
    ),
    Spec(DEP, pattern(r"\bonly\s+(?:after|once|when)\b")),
    # "the inspection is now blocked until the window delivery is done"
    Spec(DEP, pattern(r"\b(?:blocked|held)\s+(?:until|till|by|on)\b")),
    Spec(
        DEP,
        pattern(
            r"\b(?:follows?|(?:is|are)\s+(?:now\s+)?(?:a\s+)?(?:successor|follow-?up)\s+(?:of|to))\b"
        ),
        weak=True,
    ),
    Spec(DEP, pattern(r"\bafter\b"), weak=True),
    # "hold the plastering until the bricks are laid" (an order: needs a directive)
    Spec(DEP, pattern(r"\b(?:until|till|til)\b(?!\s+further\s+notice)"), weak=True),
    Spec(DEP, pattern(r"\b(?:before|prior\s+to|ahead\s+of)\b"), pred_first=True, weak=True),
    Spec(
        DEP,
        pattern(
            rf"\b{MODAL}\s+(?:be\s+)?(?:done|completed|complete|finished|finish|performed"
            r"|carried\s+out|happen|go|come|take\s+place|start|started|begin|run|scheduled"
            r"|installed|painted|drilled)\s+(?:first\s+)?(?:before|prior\s+to|ahead\s+of)\b"
        ),
        pred_first=True,
    ),
    Spec(DEP, pattern(r"\bfirst\b,?\s*(?:and\s+)?then\b"), pred_first=True),
    Spec(
        DEP,
        pattern(
            r"\b(?:is|are|has\s+become|have\s+become|becomes|become|will\s+be)\s+(?:now\s+)?"
            r"(?:a\s+)?(?:prerequisite|predecessor|precondition|requirement)\s+(?:for|of|to)\b"
        ),
        pred_first=True,
    ),
    Spec(DEP, pattern(rf"\b{MODAL}\s+(?:be\s+)?followed\s+by\b"), pred_first=True),
    Spec(DEP, pattern(r"\bfollowed\s+by\b"), pred_first=True, weak=True),
    Spec(
        Kind.DEP_REMOVE,
        pattern(
            r"\b(?:no\s+longer|doesn't|does\s+not|don't|do\s+not|won't|will\s+not|needn't"
            r"|need\s+not|not|never)\s+(?:(?:have|need|has|needs)\s+to\s+)?(?:depend|depends"
            r"|wait|waits|rely|relies)\s+(?:up)?(?:on|for|until)\b"
        ),
    ),
    # "wiring doesn't need the conduit installation anymore"
    Spec(
        Kind.DEP_REMOVE,
        pattern(
            r"\b(?:doesn't|does\s+not|don't|do\s+not|no\s+longer)\s+needs?\b"
            r"(?=[^;.]{1,60}?\b(?:any\s*more|now|any\s+longer)\b)"
        ),
    ),
    Spec(
        Kind.DEP_REMOVE,
        pattern(
            r"\b(?:no\s+longer|not|isn't|is\s+not|aren't|are\s+not)\s+(?:dependent|contingent"
            r"|waiting|reliant)\s+(?:up)?(?:on|for)\b"
        ),
    ),
    Spec(
        Kind.DEP_REMOVE,
        pattern(
            r"\b(?:can|may|could|(?:is|are)\s+(?:now\s+)?(?:free|allowed|able|cleared)\s+to)\s+"
            r"(?:now\s+|also\s+)?(?:start|begin|go\s+ahead|proceed|run"
            r"|be\s+done|happen|take\s+place|go\s+in)\s+(?:before|without(?:\s+waiting\s+for)?"
            r"|independently\s+of|regardless\s+of|ahead\s+of|whether\s+or\s+not"
            r"|(?:in\s+parallel|alongside|at\s+the\s+same\s+time)\s+(?:with|as)?)\b"
        ),
    ),
    # "the set 2 window install no longer needs the move", "... without waiting for the frames
    # to be moved", "we don't need that robot moves them before"
    Spec(
        Kind.DEP_REMOVE,
        pattern(
            r"\bno\s+longer\s+needs?\b(?!\s+(?:to|more|extra|an?|\d))"
            r"|\bwithout\s+waiting\s+(?:for|on)\b"
            r"|\b(?:don't|do\s+not|doesn't|does\s+not)\s+need\b(?=[^.;]{1,50}?\b(?:before|first)\b)"
        ),
    ),
    # "happy for the duct to go in whether or not the duct has been moved"
    Spec(
        Kind.DEP_REMOVE,
        pattern(
            r"\b(?:go\s+in|go\s+ahead|start|begin|proceed|run|happen|be\s+done)\s+"
            r"(?:whether\s+or\s+not|regardless\s+of\s+whether)\b"
        ),
    ),
    # "the drilling no longer needs to be finished before the conduit installation"
    Spec(
        Kind.DEP_REMOVE,
        pattern(
            r"\b(?:no\s+longer|doesn't|does\s+not|don't|do\s+not|needn't|need\s+not|won't)\s+"
            r"(?:(?:needs?|has|have)\s+to\s+)?(?:be\s+)?(?:finished|done|complete|completed|over"
            r"|ready)\s+(?:before|ahead\s+of|prior\s+to)\b"
        ),
        pred_first=True,
    ),
    # "the wiring is no longer needed before the painting", "isn't required ahead of"
    Spec(
        Kind.DEP_REMOVE,
        pattern(
            r"\b(?:(?:is|are)\s+no\s+longer|(?:isn't|aren't|is\s+not|are\s+not)(?:\s+any\s+longer)?)"
            r"\s+(?:needed|required|necessary)\s+(?:before|ahead\s+of|prior\s+to|first)\b"
        ),
        pred_first=True,
    ),
    Spec(
        Kind.DEP_REMOVE,
        pattern(r"\b(?:is|are)\s+(?:now\s+)?(?:independent|decoupled)\s+(?:of|from)\b"),
    ),
    Spec(
        Kind.DEP_REMOVE_PAIR,
        pattern(
            r"\b(?:dependency|dependence|precedence|link|relationship|relation|constraint"
            r"|ordering)\s+between\b(?=[^;]*\b(?:removed|dropped|deleted|lifted|cancel+ed|gone"
            r"|no\s+longer|not\s+needed|obsolete|scrapped)\b)"
            r"|\b(?:are|is)\s+(?:now\s+)?independent(?:\s+(?:of|from)\s+(?:each\s+other"
            r"|one\s+another))?\b(?!\s+(?:of|from))"
            # "wiring and painting can be done in any order now"
            r"|\b(?:in\s+(?:any|either)\s+order|whichever\s+order|in\s+whatever\s+order)\b"
        ),
    ),
    # --- conflicts: "X and Y can't run at the same time"
    # "drilling is too noisy to run alongside the inspection"
    Spec(
        CON,
        pattern(
            r"\btoo\s+(?:noisy|loud|dusty|dirty|dangerous|risky|close|crowded|messy)\s+to\s+"
            r"(?:run|work|happen|be\s+done|go\s+on|take\s+place)\s+(?:alongside|with|next\s+to"
            r"|near|during|while|at\s+the\s+same\s+time\s+as)\b"
        ),
    ),
    # "only one of drilling and wiring can be on the go at any time"
    Spec(
        CON,
        pattern(
            r"\bonly\s+one\s+of\b(?=[^;.]{0,90}?\b(?:at\s+(?:any\s+one|any|a|one|the\s+same)\s+time"
            r"|at\s+once|simultaneously|in\s+parallel|together|on\s+the\s+go)\b)"
        ),
    ),
    # "the panel delivery and the brick delivery can't both use the cart"
    Spec(
        CON,
        pattern(rf"\b{CANT}\s+both\s+(?:be\s+)?(?:{RUN}|use|share|have|happen|need|take)\b"),
    ),
    # "painting and drilling at the same time is a no-go"
    Spec(
        CON,
        pattern(
            rf"{TOGETHER}\s+(?:is|are|would\s+be|will\s+be)\s+(?:a\s+no-?go|not\s+(?:allowed"
            r"|possible|ok|okay|an\s+option|permitted|safe)|forbidden|impossible|unsafe"
            r"|dangerous|out\s+of\s+the\s+question)\b"
        ),
    ),
    # "please don't schedule the inspection during painting"
    Spec(
        CON,
        pattern(
            r"\b(?:don't|do\s+not|never|avoid|let's\s+not|let\s+us\s+not|we\s+shouldn't"
            r"|we\s+should\s+not)\s+(?:schedule|scheduling|plan|planning|run|running"
            r"|put|putting|do|doing|have|having|let)\b(?=[^;.]{0,60}?\b(?:during|while|whilst"
            r"|alongside|together\s+with|at\s+the\s+same\s+time\s+as|in\s+parallel\s+with)\b)"
        ),
    ),
    # "no drilling while wiring", "no painting during the inspection"
    Spec(
        CON,
        pattern(
            r"\bno\b(?=(?:\s+[a-z0-9'-]+){1,5}?\s+(?:while|whilst|during|alongside"
            r"|at\s+the\s+same\s+time\s+as)\b)"
        ),
    ),
    Spec(
        CON,
        pattern(
            rf"\b(?:{CANT}|never|(?:aren't|are\s+not|isn't|is\s+not)\s+allowed\s+to)\s+"
            rf"(?:be\s+)?(?:{RUN}\s+)?(?:{TOGETHER}|while|during|whilst)\b"
        ),
    ),
    Spec(CON, pattern(rf"\b{CANT}\s+overlap\b")),
    # "must not coincide", "shouldn't clash": forbidden (a plain "don't clash" lifts one)
    Spec(
        CON,
        pattern(
            r"\b(?:must\s+not|mustn't|should\s+not|shouldn't|can't|cannot|can\s+not|may\s+not"
            r"|(?:is|are)\s+not\s+to)\s+(?:clash|coincide|collide|interfere)\b(?:\s+with\b)?"
        ),
    ),
    # "keep the sprayer away from the drilling", "one at a time: X or Y, never both"
    Spec(
        CON,
        pattern(
            r"\bkeep\b(?=[^;.]{0,60}?\b(?:away\s+from|clear\s+of|apart\s+from|well\s+away)\b)"
            r"|\b(?:kept|keep|run|done|scheduled)\s+(?:separate|separately|apart)\b"
            r"|\bone\s+at\s+a\s+time\b|\b(?:never|not)\s+both\b(?=\s*(?:$|[.;,!)]))"
        ),
    ),
    Spec(
        CON,
        pattern(
            r"\b(?:doesn't|does\s+not|don't|do\s+not|won't)\s+(?:want|allow|permit)\b[^;]{0,60}?"
            rf"\bto\s+(?:be\s+)?(?:{RUN}\s+)?(?:{TOGETHER}|while)\b"
        ),
    ),
    Spec(
        CON,
        pattern(
            r"\b(?:conflict|conflicts|conflicting|clash|clashes|clashing|interfere|interferes"
            r"|collide|collides|coincide|coincides)\b(?:\s+with\b)?"
        ),
    ),
    Spec(
        CON,
        pattern(
            r"\b(?:share|shares|sharing|need|needs|use|uses|require|requires|rely\s+on|relies\s+on)"
            r"\s+(?:the\s+)?(?:same|one|a\s+single|only\s+one|only)\s+[a-z]+\b"
        ),
    ),
    Spec(
        CON,
        pattern(
            r"\b(?:one\s+at\s+a\s+time|separately|sequentially|one\s+after\s+(?:the\s+)?other"
            rf"|not\s+{TOGETHER})\b"
        ),
        weak=True,
    ),
    Spec(
        Kind.CONFLICT_REMOVE,
        pattern(
            r"\b(?:can|may|could|(?:are|is)\s+(?:allowed|free|able)\s+to)\s+(?:now\s+|again\s+"
            rf"|also\s+)?(?:be\s+)?(?:(?:{RUN}\s+)?{TOGETHER}|overlap)(?:\s+again)?\b"
        ),
    ),
    Spec(
        Kind.CONFLICT_REMOVE,
        pattern(
            r"\b(?:fine|ok|okay|alright|all\s+right|safe|possible)\s+(?:now\s+)?(?:for|that)\b"
            rf"[^;]{{0,60}}?\b(?:to\s+)?(?:be\s+)?(?:{RUN}\s+)?{TOGETHER}\b"
        ),
    ),
    Spec(
        Kind.CONFLICT_REMOVE,
        pattern(
            r"\b(?:no\s+longer|don't|do\s+not|doesn't|does\s+not|won't|will\s+not)\s+"
            r"(?:conflict|clash|interfere|collide)\b(?:\s+with\b)?"
        ),
    ),
    Spec(
        Kind.CONFLICT_REMOVE,
        pattern(
            r"\b(?:conflict|clash)\b[^;]{0,60}?\b(?:is|has\s+been|was|got)\s+(?:now\s+)?"
            r"(?:resolved|removed|lifted|gone|over|cleared|dropped|fixed)\b"
            r"|\b(?:remove|drop|delete|lift|cancel)\s+the\s+conflict\b"
        ),
    ),
)
