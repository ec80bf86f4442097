"""Modality: whether a clause states a change as decided, or only supposes, floats or drops it.

A schedule change is a decision. The same words that state one ("painting takes 2 hours")
state none when they are only possible ("might take 2 hours", "worst case 2 hours"), offered
for discussion ("I suggest ...", "to be discussed"), an expectation that was ("was supposed
to take 1 hour"), or taken back later in the message ("never mind", "disregard", "wrong
site"). ``rules`` asks these questions of each clause; negation next to a cue and plain
conditionals ("if", "in case") are handled there, this module holds the rest.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

__all__ = ["Retraction", "retracts", "says_no_change", "superseded", "undecided", "unreal"]

_POSSIBLE = re.compile(
    r"\b(?:might|may\s+(?:need|have|be|well|take|slip|end\s+up|also)|worst\s+case|best\s+case"
    r"|potentially|in\s+the\s+event\s+(?:of|that))\b"
)
"""Possibility: "might take 3 hours", "may need to", "worst case".
"May run / go ahead" permits (an order or clash lifted) and "could take up to" warns of an
amount to plan for: both still state something."""
_WAS = re.compile(
    r"\b(?:(?:is|are|was|were)\s+(?:supposed|meant)\s+to|(?<!than\s)(?<!as\s)(?:originally|initially)"
    r"|(?:was|were|had\s+been)\s+(?:planned|scheduled|expected)\s+(?:to|for|at)"
    r"|(?:was|were)\s+(?:going\s+to|gonna)|(?:had|we'd)\s+planned\s+to)\b"
)
"""A plan that was: "was supposed to take 1 hour", "originally 30 min" - unless what is
said after it contrasts the present with it (``_NOW``)."""
_NOW = re.compile(r"\b(?:now|but|instead|actually)\b")
_ELSEWHERE = re.compile(
    r"\b(?:next\s+(?:week|month|monday|tuesday|wednesday|thursday|friday|job|project|phase)"
    r"|(?:on|at)\s+the\s+(?:other|next|previous|last|old)\s+(?:job|site|project|block)"
    r"|on\s+(?:another|a\s+different)\s+(?:job|site|project|block)"
    r"|as\s+(?:usual|always|normal|every\s+day)|like\s+every\s+day)\b"
)
"""Another time or place than the plan's, or every day's routine: "next week", "on the
other block", "charges at lunch as usual" (a site named
by its own name may be this one: "For the catalogue job: ...")."""
_PROPOSED = re.compile(
    r"\b(?:i\s+(?:would\s+)?(?:suggest|propose|recommend)|(?:my\s+)?(?:suggestion|proposal)\s*:"
    r"|how\s+about|what\s+about|maybe\s+we\s+(?:should|could|can)|perhaps\s+we\s+(?:should|could)"
    r"|we\s+could|shall\s+we|should\s+we|why\s+don't\s+we|(?:thinking|thought)\s+(?:about|of)"
    r"|option\s+(?:is|would\s+be)|one\s+option"
    r"|^(?:there's\s+|there\s+is\s+)?no\s+(?:need|reason)\s+to|(?:nobody|no\s+one|noone)\s+(?:said"
    r"|says|asked|told\s+(?:me|us))|decided\s+against|talked\s+about)\b"
)
"""Put forward or denied, not decided: "I suggest delaying ...", "how about letting ...",
"we could", "no need to wait for ...", "nobody said ... had to wait"."""
_UNDECIDED = re.compile(
    r"\b(?:not\s+sure\s+(?:yet|if|whether|about)|(?:will|i'll|we'll)\s+(?:double-?)?check(?=\s*(?:$|[.,;!]|\s+(?:and|later|tomorrow"
    r"|back|again)\b))"
    r"|unconfirmed|tb[cd]|to\s+be\s+(?:discussed|confirmed|decided|agreed)"
    r"|(?:not|nothing)\s+(?:is\s+|yet\s+|been\s+)*(?:decided|confirmed|final|agreed)"
    r"|hard\s+to\s+say|we(?:'ll|\s+will)\s+see|let's\s+(?:decide|discuss|talk)|up\s+for\s+discussion|for\s+discussion|thoughts\s*\?"
    r"|what\s+do\s+you\s+(?:think|reckon)|any\s+objections|decide\s+(?:tomorrow|later)"
    r"|will\s+(?:confirm|decide)\s+(?:later|tomorrow|after|once|when|in\s+the)"
    r"|(?:i|we)(?:'ll|\s+will)\s+(?:tell|let)\s+you\s+(?:know\s+)?(?:tomorrow|later|when|after|once"
    r"|in\s+the))"  # "maybe 1,5 hours, I will tell you tomorrow when I see the wall"
)
"""A sentence that leaves what it says open: "..., not sure yet", "- to be discussed"."""
_RETRACTS = re.compile(
    r"^(?:(?:oh|ok|okay|sorry|actually|wait|no)[\s,]+)*(?:never\s*mind|nvm"
    r"|(?:scrap|scratch|ignore|forget|disregard|cancel|drop)\s+(?P<what>that|this|it|the\s+above"
    r"|all\s+(?:of\s+)?(?:that|this|the\s+above)|everything(?:\s+above)?|what\s+i\s+(?:said|wrote|sent)"
    r"|my\s+(?:last|previous|earlier)(?:\s+(?:message|msg|note|text|email|update))?)\b"
    r"(?P<last>\s+last\s+(?:bit|part|one|point|line|item))?)"
    r"|\b(?:wrong\s+(?:site|job|project|chat|group|thread|person|channel)|please\s+disregard"
    r"|not\s+happy\s+with\s+(?:that|this)"  # a reply turning the proposal down
    r"|(?:that's|that\s+is|this\s+is|it's)\s+(?:now\s+)?(?:superseded|obsolete|void)"
    r"|disregard(?:\s+(?:that|this|the\s+above))?\s*$|sent\s+(?:that\s+|this\s+)?by\s+mistake)"
)
"""A clause taking back what the message said before it."""
_ABOUT = re.compile(r"\babout\s+(?:the\s+)?")
_ALL = ("all", "every", "the above", "my ", "what ")


@dataclass(frozen=True, slots=True)
class Retraction:
    """What a clause takes back: ``reach`` is "last" (the clause before), "all" (all said
    before) or "near" (the sentence before and this one); ``about`` is where the words
    naming what is taken back start, if said ("ignore what I said *about* the drilling")."""

    reach: str
    about: int | None
    at: int
    """Where the taking back is said in the clause (an amount after it corrects instead)."""


def unreal(clause: str) -> bool:
    """The clause supposes, floats, recalls or places elsewhere a change, not states one."""
    was = _WAS.search(clause)
    if was is not None and not _NOW.search(clause, was.end()):
        return True
    return bool(_POSSIBLE.search(clause) or _PROPOSED.search(clause) or _ELSEWHERE.search(clause))


def superseded(text: str, start: int, end: int) -> tuple[int, int] | None:
    """Where ``text[start:end]`` states a plan that was, when what follows contrasts the
    present with it ("was planned for 1 hour, *now* 2 hours"): the old plan's cues go."""
    was = _WAS.search(text, start, end)
    now = _NOW.search(text, was.end(), end) if was is not None else None
    return None if was is None or now is None else (was.start(), now.start())


_NO_CHANGE = re.compile(
    r"^(?:so\s+|and\s+)?(?:no|nothing)\s+(?:changes?|impact|effect)(?:\s+(?:is\s+|are\s+)?(?:needed"
    r"|required|necessary|to\s+(?:the\s+)?(?:plan|schedule|programme)|for\s+(?:the\s+)?(?:plan"
    r"|schedule|programme)|on\s+(?:the\s+)?(?:plan|schedule|programme)))*$"
)


def says_no_change(clause: str) -> bool:
    """The clause is only "no changes needed (for the plan)": its sentence reports, it
    changes nothing ("the drilling was quick today, 20 minutes instead of 30, no changes
    needed")."""
    return bool(_NO_CHANGE.match(clause.strip()))


def undecided(sentence: str) -> bool:
    """The sentence says its content is still open."""
    return bool(_UNDECIDED.search(sentence))


def retracts(clause: str) -> Retraction | None:
    """What the clause takes back of what came before, if anything."""
    m = _RETRACTS.search(clause)
    if m is None:
        return None
    about = _ABOUT.search(clause, m.end())
    what = m.group("what") or ""
    reach = "last" if m.group("last") else "all" if what.startswith(_ALL) else "near"
    return Retraction(reach, None if about is None else about.end(), m.start())
