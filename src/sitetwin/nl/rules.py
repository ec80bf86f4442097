"""The offline backend: clauses -> cues -> arguments by position -> checked changes.

Deterministic, no network, no model weights. Where the text does not settle an argument (an
ambiguous task, a robot without a type, a delay without an amount) it asks a question; a
change that would not apply to the project becomes a question too, so what it returns can
always be applied as a whole.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from itertools import combinations
from typing import TypeVar, cast

from sitetwin.changes import (
    AddConflict,
    AddDependency,
    Change,
    RemoveConflict,
    RemoveDependency,
    RobotCount,
    RobotDown,
    RobotUp,
    SetDeadline,
    SetDuration,
    SetEarliestStart,
    ShiftStart,
)
from sitetwin.changes.apply import describe
from sitetwin.domain.models import Project
from sitetwin.nl.bare_step import named_before, step_of_named, verb_of_thing
from sitetwin.nl.check import Draft, problem, settle
from sitetwin.nl.clauses import Clause, split_clauses
from sitetwin.nl.cue_base import TOGETHER
from sitetwin.nl.cues import Cue, Kind, find_cues
from sitetwin.nl.fallback import fallback_cues, per_item
from sitetwin.nl.fine_again import fine_after_all
from sitetwin.nl.lexicon import GENERIC
from sitetwin.nl.linking import Linker, RobotMention, TaskMention, linker_for
from sitetwin.nl.modality import retracts, says_no_change, superseded, undecided, unreal
from sitetwin.nl.model import About, Clarification, Interpretation
from sitetwin.nl.numbers import (
    DURATION,
    NUMBER,
    TIME_OR_DURATION,
    TIMEPOINT,
    Count,
    compiled,
    parse_count,
    parse_duration,
    parse_number,
    parse_timepoint,
)
from sitetwin.nl.quotes import quoted_spans
from sitetwin.nl.robot_fleet import on_site_down
from sitetwin.nl.settle import AGREED_FIRST, SPEAKERS, agreed_point
from sitetwin.nl.spelling import Repaired, repair
from sitetwin.nl.terse import terse_cues
from sitetwin.nl.text import canon, normalise, stem, tokenize
from sitetwin.nl.threads import oldest_first
from sitetwin.nl.unsure import says_unsure
from sitetwin.nl.which_set import SET_SAID, unanswered_which_set

__all__ = ["interpret_rules"]

BASE_CONFIDENCE = 0.95
WEAK_CUE = 0.85
CARRIED = 0.85
HEDGED = 0.85
TERSE = 0.8
GUESSED = 0.85

_NEGATION = re.compile(r"\b(?:not|never|cannot|hardly|neither|nor)\b|n't\b|\bno\b(?!\s*,)")
_HEDGE = re.compile(
    r"\b(?:might|maybe|possibly|perhaps|probably|likely|unlikely|not\s+sure|unsure|i\s+think"
    r"|i\s+guess|apparently|could)\b"
)
_HYPOTHETICAL = re.compile(
    r"\b(?:if|unless|suppose|supposing|assuming|in\s+case|what\s+if|(?<!regardless\sof\s)whether(?!\s+or\s+not)"
    r"|imagine"
    r"|hypothetically|would\s+it(?!\s+be\s+possible\s+to)|in\s+(?:that|which)\s+case|if\s+so)\b"
)
_INTERROGATIVE = re.compile(
    r"^(?:can|could|will|would|shall|should|is|are|was|were|do|does|did|has|have|had|what|when"
    r"|where|why|how|which|who|whose)\b(?!')"  # "can't paint till ..." states; "?" asks
    r"(?!(?<=^do)\s+(?:the|a|an|all|both|this|that|not)\b)"  # "Do the framing first" orders
)
_CALLED_OFF = re.compile(
    r"\b(?:(?:is|are|was|were)(?:\s+not|n't)\s+(?:happening|going\s+ahead|coming)"
    r"|won't\s+(?:happen|be\s+happening)|(?:is|are|was|were|been)\s+(?:called\s+off|cancell?ed)"
    r"|fell\s+through|(?:is|are)\s+off\s+the\s+table)\b"
    r"(?!\s+(?:together|at\s+the\s+same\s+time|simultaneously|in\s+parallel|alongside|while|during))"
)
"""A plan said to be dropped: "the extra sprayer we talked about is not happening"."""
_BARE_SET = re.compile(
    r"\b(?:the\s+)?(?:first|second|third|last|other|1st|2nd|3rd)\s+(?:sets?|series|lot|batch)\b"
    r"|\bset\s+(?:no\.?\s*|#)?(?:[1-9]|one|two|three)\b"
)
_NOT_THAT = re.compile(r",?\s+not\s+(?:the\s+)?(?=\w)")
"""Between the thing meant and the one said wrongly: "it's the windows not the frames"."""
_SENTENCE_END = re.compile(r"[.!?\n]")
_VAGUE_ANSWERS = {
    Kind.DURATION_VAGUE: frozenset({Kind.DURATION, Kind.DURATION_DELTA, Kind.DURATION_FACTOR}),
    Kind.SHIFT_VAGUE: frozenset({Kind.SHIFT}),
}
_PUSH = re.compile(r"\b(?:push|pushed|delay|delayed|move\s+back|shift|later|late|slip)\b")
_SPEAKER = re.compile(r"(?m)^[A-Za-z][\w .&-]{0,24}(?:\([\w .&-]{1,20}\))?:\s")
"""A chat line's speaker ("Mike (PM): ", "Kev (Sparks): ")."""
_AGREED = re.compile(
    r"\s*(?:[a-z][\w .&-]{0,24}(?:\([\w .&-]{1,20}\))?:\s*)?"
    r"(?:(?:ok(?:ay)?|yes|yeah|yep|fine|right|agreed|so|sure|go\s+with)[\s,!.]+)*"
    r"(?P<n>\d+(?:\.\d+)?)\s*(?P<u>h\b|hrs?\b|hours?\b|mins?\b|minutes?\b)?"
    r"(?:[\s,!.]*(?:then|it\s+is|you're\s+right|youre\s+right|max|tops|agreed|ok|fine|it\s+is"
    r"|go|do\s+it))+[\s,!.]*"
)
"""An amount agreed on in a chat: "1.5 you're right", "ok 1hr then" (an agreeing word
needed: a bare "1 hr" may be anything)."""
_OR_ELSE = re.compile(r"\b(?:or|otherwise|else)\s+(?:[\w']+\s+){0,4}$")
"""What follows if a demand is not met ("by hour 6 or painting won't happen"): no plan
called off."""
_REJECTED = re.compile(
    r"\b(?:not\s+(?:agreed|approved|accepted|adopted)|rejected|declined|turned\s+down|vetoed"
    r"|(?:agreed|decided)\s+(?:that\s+)?(?:it\s+is|it's|this\s+is)\s+(?:not\s+needed|unnecessary)"
    r"|(?:i|we)\s+(?:said|told\s+(?:him|her|them))\s+no)\b"  # "he asked ... and i said no"
)
"""A proposal the meeting turned down ("Proposal to add a clash ... - NOT agreed"): what its
sentence says before this is not a change."""
_POLITE_IF = re.compile(
    r"\beven\s+if\b|\bif\s+(?:it's\s+no\s+trouble|it's\s+not\s+too\s+much\s+trouble"
    r"|you\s+don't\s+mind|that's\s+alright|i'm\s+honest|i\s+am\s+honest|you\s+ask\s+me|poss(?:ible)?|you\s+can|you\s+could|that's\s+ok(?:ay)?|ok(?:ay)?|that\s+works"
    r"|convenient|at\s+all\s+possible)\b"
)
"""A polite "if" that supposes nothing: "move the inspection earlier if poss"."""
_POLITE = re.compile(
    r"\b(?:(?:can|could|would|will)\s+(?:you|someone|somebody|anyone|anybody)|please|pls|plz"
    r"|(?:would|will|is)\s+it\s+be\s+possible\s+to|is\s+it\s+possible\s+to)\b"
)
_REQUEST_IF = re.compile(
    r"\b(?:appreciate(?:d)?(?:\s+it)?|grateful|thankful|obliged|pleased|glad|happy|helpful)"
    r"\s+(?:\w+\s+)?if\b"
)
"""A formal request, not a supposition: "we would be grateful if X were done by hour 4"."""
_DIRECTIVE = re.compile(
    r"\b(?:must|should|has\s+to|have\s+to|had\s+to|needs?\s+to|need|needs|required|requires?"
    r"|request(?:ed|s)?|appreciated?|grateful|kindly|wants?|wanted|insists?|insisted|ensure|make\s+sure|only|first|please|pls|plz"
    r"|let's|let\s+us|schedule|prefer(?:s|red)?|asked|asks|asking|would\s+like|is\s+to|are\s+to|ought\s+to|shall"
    r"|demands?|demanded|mandatory|necessary|can't|cannot|can\s+not|mustn't|shouldn't|keep)\b"
)
_IMPERATIVE = re.compile(
    r"^(?:do|complete|finish|schedule|put|make|start|begin|run|perform|get|plan|have|keep|let"
    r"|hold|wait|pause)\b"
)
_NOTATION = re.compile(r"→|->|=>|\bfs\b")
"""A planner's notation for a link: an arrow or "FS" between two task names."""
_PAST = re.compile(
    r"\b(?:yesterday|last\s+(?:week|time|month|year|night|job|project|shift)|previously"
    r"|in\s+the\s+past|on\s+the\s+(?:last|previous)\s+(?:job|project|site)|usually|normally"
    r"|typically|ago)\b"
)
_PAST_VERB = re.compile(
    r"\b(?:took|lasted|was|were|needed|required|had|ran|used\s+to|takes|needs|lasts)\b"
)
"""A past or habitual report ("last week the wiring took 3 hours") changes nothing now."""
_COORDINATION = re.compile(
    r"^(?:\s*(?:,|and|or|as\s+well\s+as|&|plus|together\s+with|along\s+with)\s*)+"
    r"(?:the\s+|both\s+)?$"
)

_SUBJECT_KINDS = frozenset(
    {
        Kind.DURATION,
        Kind.DURATION_DELTA,
        Kind.DURATION_FACTOR,
        Kind.DURATION_VAGUE,
        Kind.SHIFT,
        Kind.SHIFT_VAGUE,
        Kind.EARLIEST,
        Kind.DEADLINE,
        Kind.DEADLINE_LIFT,
        Kind.CLOCK,
    }
)
_CORRECTION = re.compile(
    r"\b(?:sorry|i\s+meant|correction|scratch\s+that|make\s+that|my\s+mistake|my\s+bad"
    r"|scrap\s+that|to\s+correct|i\s+(?:said|wrote|told\s+you|mentioned)|ignore\s+(?:what|that|my)"
    r"|(?:says|said|reckons|confirms)(?=[^.;\n]*\bnow\b)|now\s+(?:\w+\s+){0,2}says"
    r"|actually\s+no|no\s+wait)\b|\bactually[\s,]+(?=\d|an?\s+hour|half\s+an)"
)
"""Taken back, or said anew ("the driver says 2h now"): replaces what was said before."""
_RESTATED = (
    rf"\b(?:it's|it\s+is|its|actually|make\s+(?:it|that)|should\s+be|really|but|says|sorry"
    rf"|no|i\s+mean|rather)[\s,.:;-]+(?:(?:actually|only|really|just|now|no|by)[\s,.:;-]+)*"
    rf"[+-]?\s*(?P<v>{TIME_OR_DURATION})"
)
_REPORTED = re.compile(r"\bi\s+(?:wrote|said|mentioned|told\s+you|reported)\s+(?:that\s+)?")
"""The amount meant, after one said wrongly: "I said hour 8 - it's hour 9"."""
_RECAP = re.compile(
    r"\b(?:remind(?:er)?|repeat(?:ed|ing|s)?|reiterat\w*|recap|as\s+(?:i\s+|we\s+)?"
    r"(?:mentioned|noted|said|stated|reported)|to\s+confirm"
    r"|confirm(?:ed|s|ing)|final|locking\s+in|lock\s+in|to\s+sum\s+up|summary|once\s+more)\b"
)
"""A sentence that says again what the message said: its changes are not new ones."""
_TOGETHER_WORDS = re.compile(rf"{TOGETHER}|\b(?:overlap|clash|conflict)")
"""A conflict said in so many words, which an order's reason never is."""
_OBJECT_PRONOUN = re.compile(r"\s+(?:it|them|these|those|this|that)\b")
_NO_CONSTRAINT = re.compile(
    r"\W*no\s+(?:new\s+)?(?:constraints?|logic|clash\s+constraints?)\s+(?:is\s+|are\s+)?"
    r"(?:needed|required|necessary|added)\W*$"
)
"""A sentence that says the clash or issue before it needs no constraint: a report."""
_CLASH_REPORT = re.compile(
    r"\b(?:soft|hard|clearance)\s+clash\b|\bclash\s+(?:between|report|run)\b"
)
"""A BIM clash report ("soft clash between A and B"): its resolution says the conflict again."""
_SO = re.compile(
    r"^\W*(?:so|which\s+means|that\s+means|meaning|i\.e\.|thus|hence|therefore"
    r"|as\s+a\s+result|accordingly|consequently)\b"
)
_ELLIPSIS = re.compile(
    r"^(?:so\s+(?:is|are|does|do|has|have|will)\s|same\s+(?:for|with|goes\s+for)\b)"
    r"|\b(?:too|as\s+well|also|likewise|similarly|the\s+same)$"
)


_PART_OF = re.compile(rf"\b(?P<n>{NUMBER})\s+of\s+(?:the|our|these|those|its|their)\s+$")
_Item = TypeVar("_Item", TaskMention, Cue)
_PIECE = re.compile(r",\s*|\s+-+\s+|[()]|:\s")


def _pieces(text: str, start: int, end: int) -> list[tuple[int, int]]:
    """The comma-, dash- and bracket-separated pieces of a clause."""
    out: list[tuple[int, int]] = []
    s = start
    for m in _PIECE.finditer(text, start, end):
        out.append((s, m.start()))
        s = m.end()
    out.append((s, end))
    return [(a, b) for a, b in out if b > a]


def _subject_of(change: Change) -> tuple[str, ...]:
    """What a change is about: its kind and its task, robot type or robot."""
    fields = change.model_dump(exclude={"hours", "delta"})
    return tuple(str(v) for v in fields.values())


_WORK = frozenset(
    canon(w)
    for w in re.findall(
        r"\w+",
        "task job work activity step phase operation crew team guys people worker workers "
        "installer installers fitter fitters staff men sub subs subcontractor subcontractors",
    )
)
"""Words that make a mention name work, not material ("the window *task* is late")."""
_WORK_KINDS = _SUBJECT_KINDS - {Kind.SHIFT, Kind.SHIFT_VAGUE, Kind.CLOCK} | {
    Kind.DEP_ADD,
    Kind.DEP_REMOVE,
    Kind.DEP_REMOVE_PAIR,
    Kind.CONFLICT_ADD,
    Kind.CONFLICT_REMOVE,
}
"""What is said of work, not of a robot's coming (a robot "here in 2 hours" is not late)."""
_VAGUE_THING = re.compile(r"\b(?:stuff|things|bits|gear|kit)\b")
_LATE_KINDS = frozenset({Kind.SHIFT, Kind.SHIFT_VAGUE, Kind.EARLIEST})
_ROBOT_KINDS = frozenset({Kind.ROBOT_DOWN, Kind.ROBOT_ADDED, Kind.ROBOT_BACK, Kind.ROBOT_TOTAL})
_FAMILY = {
    Kind.DURATION: "duration",
    Kind.DURATION_DELTA: "duration",
    Kind.DURATION_FACTOR: "duration",
    Kind.DURATION_VAGUE: "duration",
    Kind.SHIFT: "shift",
    Kind.SHIFT_VAGUE: "shift",
    Kind.EARLIEST: "shift",
    Kind.DEADLINE: "deadline",
    Kind.DEADLINE_LIFT: "deadline",
    Kind.CLOCK: "deadline",
}


def _same(change: Change) -> object:
    """What makes two changes the same (a conflict is an unordered pair)."""
    if isinstance(change, AddConflict | RemoveConflict):
        return (change.kind, frozenset(change.tasks))
    return change


_EITHER = re.compile(
    r"\b(?:can't|cannot|can\s+not|mustn't|must\s+not|shouldn't|won't|may\s+not)\s+either\b"
    r"|\bneither\s+(?:can|may|should|must)\b|\bnor\s+(?:can|may|should|must)\b"
)
_STATE = re.compile(r"online|operational|working|running|in\s+service|available")
_TRANSITION = re.compile(r"\b(?:back|again|returned|repaired|fixed|restored|re\w+ed)\b")
_AT_TIME = re.compile(r"\s*(?:(?:hour|hr)\s*\d|\d{1,2}(?::\d\d|\s*(?:am|pm)\b))")
_BROUGHT = re.compile(
    r"\s+(?:(?:will|is|are|was|were|be|being|been|has|have|get|gets|got|now|still|only)\s+)*"
    r"(?:delivered|shipped|brought|dispatched|trucked|hauled|lifted\s+up|craned)\b"
)
_ELIDED = (
    r"[\w\s'-]{1,40}?\b(?:is|are|was|were|will\s+be|has\s+been)\s*,\s*by\s+"
    rf"(?P<v>{DURATION})\s*$"
)
_DELAY_WORD = re.compile(r"\b(?:delayed|late|behind|pushed\s+back|held\s+up|slipping|slipped)\b")
_ACTIVE = re.compile(r"(?:has|have|had)\s+delivered\b")
_PART_OF_THEM = re.compile(r"\b(?P<n>one|two|three|both|all|\d)\s+of\s+them\b")
_FUTURE = re.compile(
    r"\b(?:will|should|shall|might|expected|tomorrow|later|next|soon|tonight|going\s+to|hopefully)\b"
)
"""A robot "back tomorrow" is down until then: it takes back no fault said today."""
_OBJECT = re.compile(r"\s+(?:it|them)\b")
_ONE = re.compile(r"\bone\b(?=\s*(?:$|[.,;!)]|too\b|as\s+well\b|more\b))")
_PRONOUN = re.compile(r"\b(?:it|it's|they|they're|theyre)\b(?!\s+(?:apart|together))")
_ON_TIME = re.compile(
    r"\b(?:on\s+(?:time|schedule|track)|as\s+(?:planned|scheduled)|no\s+(?:delay|longer\s+late)"
    r"|(?:is|are|was|were)(?:\s+not|n't)\s+(?:late|delayed)(?!\s+by))\b"
)
"""Said of a task after a delay of it was: the delay is over ("... but it's on schedule")."""

Named = TaskMention | RobotMention


def _named(view: _ClauseView) -> list[Named]:
    return sorted([*view.tasks, *view.robots], key=lambda m: m.start)


def _antecedent(named: list[Named], verbs: frozenset[str], text: str) -> Named | None:
    """The task or robot named last, if it was settled: what "it" stands for next. A bare
    task verb ("... were *delivered* to the wrong gate") names no thing; work named by its
    verb ("the drilling") does."""

    def verb(m: Named) -> bool:
        if not (isinstance(m, TaskMention) and m.words and m.words <= verbs):
            return False
        return m.ambiguous or text[m.start : m.end].endswith(("ed", "ght"))

    things = [m for m in named if not verb(m)]
    if not things:
        return None
    last = things[-1]
    if isinstance(last, TaskMention):
        return last if last.targets else None
    return last if last.robot or last.robot_type else None


_ZERO_SUBJECT = re.compile(
    r"(?=(?:out|down|dead|offline|broken|back|fixed|repaired|gone|unusable)\s+(?!to\b|by\b)\w)"
)
"""A note's clause that starts with the robot's state, its subject left out ("Out for the
day"; a bare "Out." signs off a radio call)."""


def _pronoun(text: str, clause: Clause, antecedent: Named, zero: bool = False) -> list[Named]:
    """The clause's first pronoun as a mention of ``antecedent`` (or none); ``zero``: a clause
    that starts with a robot's state may leave the robot out, if nothing was said of it yet."""
    part = _PART_OF_THEM.search(text, clause.start, clause.end)
    if part is not None and isinstance(antecedent, RobotMention):  # "just one of them is down"
        conf = round(antecedent.confidence * CARRIED, 3)
        count = parse_count(part.group("n"))
        one = count is not None and count.n == 1
        return [
            replace(
                antecedent,
                start=part.start(),
                end=part.end(),
                confidence=conf,
                count=count,
                plural=not one,
            )
        ]
    m = _PRONOUN.search(text, clause.start, clause.end)
    if m is None and isinstance(antecedent, RobotMention):  # "add a sprayer? yes, adding one"
        m = _ONE.search(text, clause.start, clause.end)
    if m is None and zero and isinstance(antecedent, RobotMention):  # "Cracked. Out for the day."
        m = _ZERO_SUBJECT.match(text, clause.start, clause.end)
    if m is None:
        return []
    conf = round(antecedent.confidence * CARRIED, 3)
    if isinstance(antecedent, RobotMention):
        return [replace(antecedent, start=m.start(), end=m.end(), confidence=conf)]
    return [replace(antecedent, start=m.start(), end=m.end(), confidence=conf, modifier=False)]


def _undecided(m: TaskMention) -> TaskMention:
    """A mention taken as the work, put back as the question it was."""
    return TaskMention(m.start, m.end, m.candidates, (), 0.0, m.modifier, m.words)


def _start(cue: Cue) -> int:
    return cue.start


_SELF_FIX = re.compile(
    r"[\s,.:;-]*(?:(?:no|oh|uh|um|er|wait)[\s,.-]+)*(?:sorry|i\s+mean|i\s+meant|or\s+rather"
    r"|rather|correction|scratch\s+that)\b[\s,.:-]*(?:(?:for|to|the|it's|its|it\s+is|make\s+that"
    r"|is)\s+)*"
)
"""Between a thing said and the one meant instead: "the painting, no sorry, the inspection"."""


_NO_IMPACT = re.compile(
    r"\bno\s+(?:impact|change|changes|effect|downtime)\b|\bnothing\s+changes\b"
    r"|\b(?:doesn't|does\s+not|won't|will\s+not)\s+(?:affect|change)\s+(?:the\s+)?(?:plan|schedule)"
)


_STILL_UP = re.compile(
    r"\bstill\s+(?:working|running|going|usable|operational)\b|\b(?:running|working)\s+slow(?:er)?\b"
    r"|\bno\s+downtime\b"
)
"""A robot said to work on, only worse ("a seal is gone, so it's still working but slower"):
not down, and not back either."""
_ITEMS = re.compile(r"(?m)^[ \t]*(?:[-•*]|\d+[.)])[ \t]+\S.*\n[ \t]*(?:[-•*]|\d+[.)])[ \t]+\S")
"""Two list items in a row: a log whose lines each say their own thing."""
_RESOLVED = re.compile(
    r"\b(?:reset|rebooted|restarted|recovered|power[\s-]cycled)\b[^.;]{0,40}?"
    r"\b(?:resumed|running|back)\b"
)
"""A fault cleared on the spot ("rebooted, back 10:09", "reset 08:13, resumed route"): the
robot never left the plan."""
_ALL_QUIET = re.compile(
    r"\W*no\s+(?:impact|change|changes|effect|downtime)(?:\s+(?:expected|to\s+(?:the\s+)?"
    r"(?:plan|schedule)))?\W*$"
)
"""A sentence that only says "No impact.": of the whole message."""
_SENT = re.compile(
    r"\b(?:send|sends|sent|sending|give|gives|gave|giving|hand|hands|handed|handing|ship|shipped"
    r"|return|returned|returning)\b(?![^;.]*\b(?:from|fixed|repaired)\b)[^;.]*$"
)
"""A robot sent or given back: "send one of the R2s back", "give the extra cart back"."""
_RELATIVE = re.compile(r"\s+(?:that\s+|which\s+)?(?:we|they|you|i)\s+(?:just\s+|only\s+)?")
"""Between a robot and a verb that only says which one it is ("the cart *we* got")."""
_OWN_VERB = re.compile(
    r"\b(?:is|are|was|were|has|have|had|will|would|can|could|must|should|got|gets|went|fine|ok"
    r"|okay|working|running|stays|remains)\b|'s\b|'re\b"
)
_SENTENCE_MARK = re.compile(r"[.!?\n]")
_ANYMORE = re.compile(r"\b(?:any\s*more|no\s+longer|any\s+longer)\b")
_NEED_NOT = re.compile(
    r"\b(?:don't|do\s+not|doesn't|does\s+not|won't|no\s+need|needn't)\s+(?:need|have|want|require)?"
)
_LIFTED = re.compile(
    r"\b(?:scrap|drop|remove|cancel|lift|delete|get\s+rid\s+of|forget\s+about)\s+(?:the\s+)?"
    r"(?:requirement|rule|constraint|dependency|dependence|link|condition)\b"
)
"""An order named to be lifted: "scrap the requirement that the wiring waits for ..."."""
_CALL_BACK = re.compile(r"\b(?:call|ring|phone|text|get)\s+(?:you|me|him|her|them|us)\s+back\b")
_AMOUNT = re.compile(
    r"\d(?!\w*\s*(?:as\s+(?:originally\s+)?planned|as\s+scheduled|as\s+before))"
    r"|\b(?:an?\s+hour|half\s+an?\s+hour|(?:one|two|three|four|five|six)\s+(?:hours?|min))"
)
"""An amount said anew, not the plan's own ("it's 2h as planned" restores, "2 hours" sets)."""
_DROPPED = re.compile(r"\b(?:never\s+mind|nevermind|forget\s+it|disregard\s+(?:that|this))\b")
"""A speaker giving up on what they were saying: "the heavy one that does the - never mind"."""


def _robot_said(item: Draft | Clarification) -> bool:
    return isinstance(item, Draft) and isinstance(item.change, RobotDown | RobotUp | RobotCount)


def _back(item: Draft | Clarification) -> bool:
    """A robot said to be back (up again, or one more of its type)."""
    if not isinstance(item, Draft):
        return False
    c = item.change
    return isinstance(c, RobotUp) or (isinstance(c, RobotCount) and c.delta > 0)


_TOOL = re.compile(r"\b(?:with|using|via|by|thanks\s+to)\s+(?:the|a|an|our|its|their)?\s*$")
_GAPPED = (
    rf"\band\s+(?:the\s+)?(?:[a-z][a-z'-]*\s+){{1,5}}?(?:by|for)\s+(?P<v>{DURATION})"
    r"(?!\s+(?:late|early|later|earlier|longer|shorter|more|less))"
)


def _gapped(text: str, clause: Clause, cues: list[Cue]) -> list[Cue]:
    """ "X is delayed by 90 min and Y by an hour": the verb said once, for both."""
    out: list[Cue] = []
    for cue in cues:
        if cue.kind not in (Kind.SHIFT, Kind.DURATION_DELTA) or cue.value is None:
            continue
        for m in compiled(_GAPPED).finditer(text, cue.end, clause.end):
            d = parse_duration(m.group("v"))
            taken = any(c.start < m.end() and m.start("v") < c.end for c in [*cues, *out])
            if d is None or taken:
                continue
            value = d.hours if cue.value >= 0 else -d.hours
            out.append(replace(cue, start=m.start("v"), end=m.end(), value=value))
    return out


_TAKEN_BACK = re.compile(r"\bno\W+(?:sorry|wait|i\s+mean)\b")


def _unsaid(text: str, items: list[_Item]) -> list[_Item]:
    """Without what a speaker took back at once ("four hours late no sorry forty minutes")."""
    out: list[_Item] = []
    for i, a in enumerate(items):
        b = items[i + 1] if i + 1 < len(items) else None
        if b is not None and a.end <= b.start and _SELF_FIX.fullmatch(text, a.end, b.start):
            continue
        out.append(a)
    return out


_RESTART = re.compile(r"[\s,.-]*(?:the\s+|uh\s+|um\s+)*")


def _restarted(text: str, tasks: list[TaskMention]) -> list[TaskMention]:
    """Without a name a speaker starts again and completes: "the conduit, the conduit
    install", "the duct, the HVAC duct install"."""
    out: list[TaskMention] = []
    for i, m in enumerate(tasks):
        nxt = tasks[i + 1] if i + 1 < len(tasks) else None
        if (
            nxt is not None
            and m.words
            and m.words < nxt.words
            and m.end <= nxt.start
            and "," in text[m.end : nxt.start]
            and _RESTART.fullmatch(text, m.end, nxt.start)
        ):
            continue
        out.append(m)
    return out


@dataclass
class _ClauseView:
    clause: Clause
    tasks: list[TaskMention]
    robots: list[RobotMention]
    cues: list[Cue]
    skipped: bool


@dataclass
class _Reader:
    """One pass over one text."""

    original: str
    project: Project
    text: str = ""
    linker: Linker = field(init=False)
    _verb_canons: frozenset[str] = field(init=False, default=frozenset())
    _repaired: Repaired = field(init=False)
    out: list[Draft | Clarification] = field(default_factory=list)
    _emitted: list[tuple[int, int]] = field(default_factory=list)
    """The span (of the repaired text) of every draft emitted, in order."""
    _clauses: list[Clause] = field(default_factory=list)
    """The text's clauses, split once (``run``)."""
    _undone: set[str] = field(default_factory=set)
    """Robot types said to be down and then back in this message."""
    _last: tuple[Cue, float] | None = None
    _robot_cue: tuple[Cue, float] | None = None
    """The last robot cue read, for a robot listed after it ("..., and one R4")."""
    _vague: tuple[Kind, str, Clarification] | None = None
    """The last "how long / how late now?" asked of a task ("the painting will take longer"),
    for the amount the next sentence gives without naming it ("Let's allow an extra half
    hour")."""
    _asked: _ClauseView | None = None
    """The last question a chat put with an amount ("can we push wiring 2 hrs?"), for the
    amount a later line settles on ("ok 1hr then")."""
    """The last subject cue the clause just read had, for an ellipsis after it."""

    def __post_init__(self) -> None:
        self.linker = linker_for(self.project)
        self._repaired = oldest_first(repair(normalise(self.original), self.linker.known_words))
        self.text = self._repaired.text
        self._verb_canons = self.linker.verb_canons

    # ------------------------------------------------------------------------ outputs

    def _span(self, *spans: tuple[int, int] | None) -> tuple[int, int]:
        real = [s for s in spans if s is not None]
        return min(s for s, _ in real), max(e for _, e in real)

    def ask(
        self,
        question: str,
        span: tuple[int, int],
        candidates: Sequence[str] = (),
        about: About = "task",
    ) -> None:
        self.out.append(
            Clarification(
                question=question,
                span=self._repaired.span(*span),
                text=self.quote(span),
                candidates=list(candidates),
                about=about,
            )
        )

    def emit(self, change: Change, span: tuple[int, int], confidence: float) -> None:
        conf = round(max(0.0, min(1.0, confidence)), 3)
        change = on_site_down(self.project, change, self.text[span[0] : span[1]])
        self.out.append(Draft(change, self._repaired.span(*span), conf))
        self._emitted.append(span)

    def quote(self, span: tuple[int, int]) -> str:
        """The original words of a span of the (repaired) text."""
        s, e = self._repaired.span(*span)
        return self.original[s:e]

    def ask_task(self, mention: TaskMention) -> None:
        options = ", ".join(self.linker.label(c) for c in mention.candidates)
        span = (mention.start, mention.end)
        self.ask(
            f"Which task do you mean by {self.quote(span)!r}: {options}?", span, mention.candidates
        )

    # ---------------------------------------------------------------------------- pass

    def run(self) -> None:
        clauses = self._clauses = split_clauses(self.text)
        asking = {c.sentence for c in clauses if _REQUEST_IF.search(c.text)}
        quiet = {c.sentence for c in clauses if _NO_IMPACT.search(c.text)}
        if any(_ALL_QUIET.match(c.text) for c in clauses):  # "... back within 10 min. No impact."
            quiet = {c.sentence for c in clauses}
        still = {c.sentence for c in clauses if _STILL_UP.search(c.text)}
        unhurt = bool(_STILL_UP.search(self.text) and _NO_IMPACT.search(self.text))
        unhurt = unhurt or bool(_RESOLVED.search(self.text))  # "e-stop 08:12 ... reset 08:13"
        unhurt = unhurt and not _ITEMS.search(self.text)  # a log's "no downtime" is its line's
        views = [self._view(c, c.sentence in asking) for c in clauses]
        views = self._unrejected(views)
        views = [self._thing_before(views, i) for i in range(len(views))]
        open_ = {c.sentence for c in clauses if undecided(c.text)}
        naming = {v.clause.sentence for v in views if v.tasks or v.robots or v.cues}
        open_ |= {n - 1 for n in open_ - naming}  # "... another hour. Not sure he's right."
        unneeded = {c.sentence for c in clauses if _NO_CONSTRAINT.match(c.text)}
        open_ |= unneeded | {n - 1 for n in unneeded}  # "... clears it. No constraint needed."
        open_ |= {  # "..., 20 minutes instead of 30, no changes needed": a report
            c.sentence
            for c in clauses
            if any(
                says_no_change(self.text[a:b]) for a, b in _pieces(self.text, c.start, c.end)[1:]
            )
        }
        if (asked_at := unanswered_which_set(self.text)) is not None:  # "PM: which set?"
            open_ |= {v.clause.sentence for v in views if self._set_unsaid(v, asked_at)}
        views = [replace(v, skipped=True) if v.clause.sentence in open_ else v for v in views]
        history: list[TaskMention] = []
        last: tuple[Cue, float] | None = None
        said: set[tuple[str, ...]] = set()
        named: list[TaskMention | RobotMention] = []
        robot_news = False  # a robot change read since a robot was last named
        for i, view in enumerate(views):
            if view.skipped:
                self._retract(view)  # asks or supposes; still names what "it" may refer to next
                if view.clause.question and view.tasks and view.cues:
                    self._asked = view
                history.extend(view.tasks)
                named.extend(_named(view))
                continue
            if view.cues and any(m.ambiguous for m in view.tasks) and self._thread():
                tasks = named_before(view.tasks, history, self._verb_canons, self.linker.members)
                view = views[i] = replace(view, tasks=tasks)  # "Owen: frames is 1.25h"
            if any(self._bare_move(m) for m in view.tasks):
                view = views[i] = self._delivery_of(view, history)
            if self._vague is not None and not (view.tasks or view.robots):
                view = views[i] = self._amount_for_vague(view)
            if not (view.tasks or view.robots or view.cues) and self._settled_point(view.clause):
                continue  # "PM: make it hour 2": its "it" is the hour, not a task
            ante = _antecedent(named, self._verb_canons, self.text)
            carried = False
            if ante and (not (view.tasks or view.robots) or self._verb_of_pronoun(view)):
                asks = view.clause.sentence in asking
                carried = isinstance(ante, RobotMention) and not (view.tasks or view.robots)
                view = views[i] = self._view(view.clause, asks, ante, not robot_news)
            before = len(self.out)
            if not view.cues and self._task_fixed(view):
                history.extend(view.tasks)
                named.extend(_named(view))
                continue
            self._read(views, i, history, last)
            if carried:  # "both cargo robots died ... They're both down": said again of them
                self.out[before:] = self._not_again(self.out[:before], self.out[before:])
            news = any(_robot_said(d) for d in self.out[before:])
            robot_news = news if view.robots else robot_news or news
            self._on_time(view, before)
            if i and self._consequence(views, i):  # "..., so we have one more cargo robot"
                self.out[before:] = [
                    d
                    for d in self.out[before:]
                    if not (isinstance(d, Draft) and self._about(d.change) in said)
                ]
            if view.clause.sentence in quiet:  # "R2-1 update at 10:00, back at 10:20, no impact"
                self.out[before:] = [d for d in self.out[before:] if not _back(d)]
            if view.clause.sentence in still or unhurt:  # "still working but slower"
                self.out[before:] = [d for d in self.out[before:] if not _robot_said(d)]
            self._retract(view)  # after its own changes: "wiring +2h - wrong site, disregard"
            said = {self._about(d.change) for d in self.out[before:] if isinstance(d, Draft)}
            last = self._last or last
            history.extend(view.tasks)
            named.extend(_named(view))
        self.out = fine_after_all(self.text, self.out, self._repaired.span)

    def _set_unsaid(self, view: _ClauseView, before: int) -> bool:
        """The clause, before ``before``, names work done once per set and no set."""
        c = view.clause
        if c.end > before or SET_SAID.search(c.text):
            return False
        return any(len(self.linker.members(t)) > 1 for m in view.tasks for t in m.targets)

    def _retract(self, view: _ClauseView) -> None:
        """ "never mind", "ignore what I said about the drilling", "wrong site, disregard":
        changes said before go. "That"/"never mind" takes back the sentence before and this
        one; "the last bit" the last change; "everything"/"my last message" all of them;
        "about X" only those about X. Changes said after the words stand; a bare new amount
        ("scrap that, 2 hours") corrects instead (``_CORRECTION``)."""
        c = view.clause
        scope = retracts(c.text)
        if scope is None or (_AMOUNT.search(c.text, scope.at) and not view.tasks):
            return
        until = self._repaired.span(c.start + scope.at, c.end)[0]
        drafts = [d for d in self.out if isinstance(d, Draft) and d.span[0] < until]
        if scope.about is not None:
            named = {
                t for m in view.tasks if m.start >= c.start + scope.about for t in m.candidates
            }
            gone = [d for d in drafts if named & set(_subject_of(d.change))]
        elif scope.reach == "all":
            gone = drafts
        else:  # the clause before ("that last bit"), or the sentence before and this one
            earlier = [x for x in self._clauses if x.start < c.start] or [c]
            near = [x for x in earlier if x.sentence >= c.sentence - 1]
            first = earlier[-1] if scope.reach == "last" else (near or earlier)[0]
            since = self._repaired.span(first.start, first.end)[0]
            gone = [d for d in drafts if d.span[0] >= since]
        self.out = [d for d in self.out if not any(d is g for g in gone)]

    def _unrejected(self, views: list[_ClauseView]) -> list[_ClauseView]:
        """Clauses of a sentence before the word that turns its proposal down are skipped."""
        ends: dict[int, int] = {}
        for v in views:
            if m := _REJECTED.search(self.text, v.clause.start, v.clause.end):
                ends.setdefault(v.clause.sentence, m.end())
        return [
            replace(v, skipped=True) if v.clause.start < ends.get(v.clause.sentence, -1) else v
            for v in views
        ]

    def _set_again(
        self,
        views: list[_ClauseView],
        i: int,
        history: list[TaskMention],
        last: tuple[Cue, float],
    ) -> bool:
        """ "The first set of windows must be in by hour 3, and the second set by hour 6": a
        set said alone with a new amount is the change before, for that copy of its task."""
        view, cue = views[i], last[0]
        c = view.clause
        if view.tasks or view.robots or not history or not i:
            return False
        if views[i - 1].clause.sentence != c.sentence or len(history[-1].targets) != 1:
            return False
        m = _BARE_SET.search(self.text, c.start, c.end)
        if m is None:
            return False
        copy = self.linker.set_copy(self.text, c.start, history[-1].targets[0], m.start())
        if copy is None or copy == history[-1].targets[0]:
            return False
        value: float | None = None
        if cue.kind in (Kind.DEADLINE, Kind.EARLIEST):
            if t := compiled(TIMEPOINT).search(self.text, m.end(), c.end):
                value = parse_timepoint(t.group())
        elif cue.kind in (Kind.DURATION, Kind.SHIFT) and (
            d := compiled(DURATION).search(self.text, m.end(), c.end)
        ):
            parsed = parse_duration(d.group())
            value = None if parsed is None else parsed.hours
        if value is None:
            return False
        said = replace(cue, start=m.start(), end=c.end, value=value)
        self._subject_change(said, copy, (c.start, c.end), last[1] * CARRIED)
        return True

    def _verb_of_pronoun(self, view: _ClauseView) -> bool:
        """The clause has a task verb with "it" / "them" for its object ("moving them")."""
        return any(
            m.ambiguous
            and m.words <= self._verb_canons
            and m.words
            and _OBJECT.match(self.text, m.end)
            for m in view.tasks
        )

    def _of_pronoun(self, m: TaskMention, antecedent: TaskMention) -> TaskMention:
        """ "The duct materials went to the wrong gate, and moving *them* ...": a bare task
        verb whose object is a pronoun is the verb done to the thing named last."""
        if not (m.ambiguous and m.words and m.words <= self._verb_canons):
            return m
        if not _OBJECT.match(self.text, m.end):
            return m
        decision = self.linker._decide(set(m.words | antecedent.words), set(), "primary")
        if decision is None or len(decision[0]) != 1:
            return m
        members = self.linker.members(decision[0][0])
        copies = self.linker.members(antecedent.targets[0])
        k = copies.index(antecedent.targets[0]) if antecedent.targets[0] in copies else 0
        target = members[k] if k < len(members) else members[0]
        conf = round(antecedent.confidence * CARRIED, 3)
        return TaskMention(m.start, m.end, (members[0],), (target,), conf, m.modifier, m.words)

    def _on_time(self, view: _ClauseView, before: int) -> None:
        """ "The duct would be 1 hour late, but ... it's on schedule": a task said to be on
        time after its delay was read has no delay."""
        if not _ON_TIME.search(view.clause.text):
            return
        said = [*view.tasks, *(self._material(m, view.clause.start) for m in view.tasks)]
        tasks = {t for m in said for t in m.targets}
        spans = [self._repaired.span(m.start, m.end) for m in view.tasks]
        self.out[:before] = [
            d
            for d in self.out[:before]
            if not (
                isinstance(d, Draft)
                and isinstance(d.change, ShiftStart)
                and (
                    d.change.task in tasks or any(s < d.span[1] and d.span[0] < e for s, e in spans)
                )
            )
        ]

    def _not_again(
        self, earlier: list[Draft | Clarification], new: list[Draft | Clarification]
    ) -> list[Draft | Clarification]:
        """Robot changes a pronoun carries that repeat one already read of the same robots
        ("received one more robot of transport. Please add it.")."""

        def sign(d: Draft) -> int:
            c = d.change
            if isinstance(c, RobotCount):
                return 1 if c.delta > 0 else -1
            return -1 if isinstance(c, RobotDown) else 1

        said = {
            (self._about(d.change), sign(d))
            for d in earlier
            if isinstance(d, Draft) and _robot_said(d)
        }
        return [
            d
            for d in new
            if not (
                isinstance(d, Draft) and _robot_said(d) and (self._about(d.change), sign(d)) in said
            )
        ]

    def _consequence(self, views: list[_ClauseView], i: int) -> bool:
        """The clause follows from the one before ("so", "which means"), in one sentence or
        as the next ("... got delivered. So we've got one more cargo robot")."""
        prev, c = views[i - 1].clause, views[i].clause
        lead = self.text[prev.end : c.start] + " " + c.text[:20]
        return c.sentence - prev.sentence in (0, 1) and bool(_SO.search(lead))

    def _about(self, change: Change) -> tuple[str, ...]:
        """What a change is about, a robot as its type (a robot down is one fewer of them)."""
        if isinstance(change, RobotDown | RobotUp):
            return ("robot", self.project.robot_by_id[change.robot].type)
        if isinstance(change, RobotCount):
            return ("robot", change.robot_type)
        return _subject_of(change)

    def _read(
        self,
        views: list[_ClauseView],
        i: int,
        history: list[TaskMention],
        last: tuple[Cue, float] | None,
    ) -> None:
        """One clause: its cues, an ellipsis, the fallback reading, corrections."""
        if not views[i].cues and i and (said := self._elided(views, i)):
            views[i] = replace(views[i], cues=[said])
        view = views[i]
        c = view.clause
        before = len(self.out)
        own = _ON_TIME.search(c.text)  # "duct mats on time too" says its own state
        if not view.cues and last is not None and not own and self._ellipsis(views, i):
            self._again(last[0], view, last[1] * CARRIED)
        elif not view.cues and last is not None and self._set_again(views, i, history, last):
            pass  # "the first set by hour 3, and the second set by hour 6"
        elif not view.cues and i and (pair := self._pair_again(views, i)):
            self._pairs(pair, view, None, c.start, c.end, BASE_CONFIDENCE * CARRIED)
        elif not view.cues and view.robots and not view.tasks and self._listed(views, i):
            cue, conf = self._robot_cue or (None, 0.0)
            if cue is not None:  # "getting two R5s, and one heavy manipulator": same verb
                strong = replace(cue, strong=True)  # the list's verb was said of a robot
                self._robot(strong, view, c.start, c.end, conf * CARRIED, set())
        self._robot_cue = None if view.cues or not view.robots else self._robot_cue
        self._last = self._clause(views, i, history)
        self._fallback(views, i, history, before)
        if _CORRECTION.search(c.text):
            if len(self.out) == before:
                self._correct_amount(c)
            elif not self._restate(c, before):
                self._unreport(c, before)
            self._correct(before)
        elif self._restated_after(views, i, before):  # "I wrote glass +2h. ...: it's +30 min"
            self._correct_amount(c)
            self._correct(before)
        elif len(self.out) == before and not (view.cues or view.tasks or view.robots):
            self._settled(c)  # "Sarah: 1hr or 1.5?" ... "Mike (PM): 1.5 you're right"

    def _restated_after(self, views: list[_ClauseView], i: int, before: int) -> bool:
        """A bare amount ("it's +30 min") right after a clause that corrects or reports."""
        c = views[i].clause
        return (
            i > 0
            and len(self.out) == before
            and bool(_CORRECTION.search(views[i - 1].clause.text))
            and (
                compiled(_RESTATED).search(self.text, c.start, c.end) is not None
                or compiled(DURATION).fullmatch(self.text, c.start, c.end) is not None
            )  # "..., actually no, thirty. Thirty minutes."
        )

    def _unreport(self, clause: Clause, before: int) -> None:
        """ "I wrote that the frames would be late - it's the windows": what was reported
        as said before is not said now."""
        m = _REPORTED.search(self.text, clause.start, clause.end)
        if m is None:
            return
        end = next((a for a, _ in _pieces(self.text, m.end(), clause.end)[1:]), clause.end)
        n = sum(isinstance(d, Draft) for d in self.out[before:])
        spans = iter(self._emitted[len(self._emitted) - n :])
        kept: list[Draft | Clarification] = []
        for d in self.out[before:]:
            if isinstance(d, Draft):
                s, e = next(spans)
                if m.start() <= s and e <= end:
                    continue
            kept.append(d)
        self.out[before:] = kept

    def _fallback(
        self, views: list[_ClauseView], i: int, history: list[TaskMention], before: int
    ) -> None:
        """The clause (or a comma-separated piece of it) that said nothing the cues know,
        read from its contents instead (``fallback``)."""
        view = views[i]
        c = view.clause
        if not (view.tasks or view.robots):  # "Correction: 2 hours" is for the corrections
            return
        drafts = [d for d in self.out[before:] if isinstance(d, Draft)]
        if not drafts:
            self._guess(views, i, view, history, before)
            return
        said = self._emitted[-len(drafts) :]
        for s, e in _pieces(self.text, c.start, c.end):
            if any(a < e and s < b for a, b in said):
                continue
            tasks = [m for m in view.tasks if s <= m.start and m.end <= e]
            robots = [r for r in view.robots if s <= r.start and r.end <= e]
            if not (tasks or robots):
                continue
            piece = Clause(s, e, self.text[s:e], c.sentence, c.question)
            piece_view = _ClauseView(piece, tasks, robots, [], False)
            bare = not re.search(r"\d", piece.text)  # "..., duct mats too", not "... 2.5h too"
            if self._last and tasks and bare and _ELLIPSIS.search(piece.text):
                self._again(self._last[0], piece_view, self._last[1] * CARRIED)
                continue
            self._guess(views, i, piece_view, history, None, since=before)
        self._robot_tail(views, i, history, before)

    def _robot_tail(
        self, views: list[_ClauseView], i: int, history: list[TaskMention], before: int
    ) -> None:
        """A robot no change was read for, in a run-on clause that read others ("... and
        one of the cargo bots is out"): read from it to the next thing named."""
        view = views[i]
        c = view.clause
        names = sorted([m.start for m in view.tasks] + [r.start for r in view.robots])
        for r in view.robots:
            n = sum(isinstance(d, Draft) for d in self.out[before:])
            said = self._emitted[len(self._emitted) - n :]
            if any(a < r.end and r.start < b for a, b in said):
                continue
            end = min((s for s in names if s >= r.end), default=c.end)
            if _TOOL.search(self.text, c.start, r.start) or not fallback_cues(
                self.text, r.end, end, [], [r]
            ):
                continue  # "with the new lifter": a means; or nothing said of it after it
            piece = Clause(r.start, end, self.text[r.start : end], c.sentence, c.question)
            self._guess(views, i, _ClauseView(piece, [], [r], [], False), history, None, before)

    def _guess(
        self,
        views: list[_ClauseView],
        i: int,
        view: _ClauseView,
        history: list[TaskMention],
        before: int | None,
        since: int | None = None,
    ) -> None:
        """Read ``view`` with fallback cues; keep what they say only if it is a change.

        ``before``: replace what the clause said from there (questions only) if they do;
        ``since``: the clause's own drafts from there, which a piece must not repeat.
        """
        c = view.clause
        cues = fallback_cues(self.text, c.start, c.end, view.tasks, view.robots)
        if not cues and view.robots:  # "the inspection robot can't go b4 the windows are in"
            robots, tasks = self._robots_as_tasks(view.robots, list(view.tasks))
            cues = fallback_cues(self.text, c.start, c.end, tasks, robots)
            if any(cue.kind not in _WORK_KINDS - _FAMILY.keys() for cue in cues):
                return  # an order, not an amount ("the printer will be here in 2 hours")
            view = _ClauseView(c, tasks, robots, [], False)
        if not cues:
            return
        mark = len(self.out)
        saved = self.out[before:] if before is not None else []
        if before is not None:
            del self.out[before:]
            mark = before
        guessed = [replace(cue, guessed=True) for cue in cues]
        trial = [
            *views[:i],
            _ClauseView(c, view.tasks, view.robots, guessed, False),
            *views[i + 1 :],
        ]
        self._clause(trial, i, history)
        own = self.out[since:mark] if since is not None else []
        said = {_same(d.change) for d in own if isinstance(d, Draft)}
        self.out[mark:] = [
            d for d in self.out[mark:] if not (isinstance(d, Draft) and _same(d.change) in said)
        ]
        if not any(isinstance(d, Draft) for d in self.out[mark:]):
            del self.out[mark:]
            self.out.extend(saved)

    def _elided(self, views: list[_ClauseView], i: int) -> Cue | None:
        """ "Painting is NOT delayed; wiring is, by 1.5h": the verb of the clause before,
        left out, with the amount this one gives."""
        c = views[i].clause
        m = compiled(_ELIDED).match(self.text, c.start, c.end)
        prev = views[i - 1].clause
        if m is None or prev.sentence != c.sentence or not _DELAY_WORD.search(prev.text):
            return None
        d = parse_duration(m.group("v"))
        if d is None:
            return None
        return Cue(Kind.SHIFT, m.start("v"), m.end(), d.hours)

    def _pair_again(self, views: list[_ClauseView], i: int) -> Cue | None:
        """ "X and Y can't run together, and X and Z can't either": the conflict before,
        for the pair this clause names."""
        c = views[i].clause
        m = _EITHER.search(c.text)
        prev = [q for q in views[i - 1].cues if q.kind is Kind.CONFLICT_ADD]
        if m is None or not prev:
            return None
        return replace(prev[-1], start=c.start + m.start(), end=c.start + m.end())

    def _listed(self, views: list[_ClauseView], i: int) -> bool:
        """The clause goes on the list of the one before in its sentence (", and ...")."""
        if not i or views[i - 1].clause.sentence != views[i].clause.sentence:
            return False
        gap = self.text[views[i - 1].clause.end : views[i].clause.start]
        verb = _OWN_VERB.search(views[i].clause.text)  # "..., and the cargo robot is fine"
        return verb is None and re.fullmatch(r"\s*,?\s*(?:and|plus|&)\s*", gap) is not None

    def _ellipsis(self, views: list[_ClauseView], i: int) -> bool:
        """ "..., and so is the wiring", "same for the painting", "the wiring too"."""
        c = views[i].clause
        gap = self.text[views[i - 1].clause.end : c.start] if i else ""
        return bool(_ELLIPSIS.search(c.text) or re.search(r"\bso\s*$", gap))

    def _again(self, cue: Cue, view: _ClauseView, conf: float) -> None:
        """The previous clause's change, for the tasks this one names ("..., tiles too": a
        late thing is its delivery, as when said in full)."""
        for m in view.tasks:
            if cue.kind in _LATE_KINDS:
                m = self._material(m, view.clause.start)
            if m.ambiguous:
                self.ask_task(m)
                continue
            for tid in m.targets:
                self._subject_change(cue, tid, (view.clause.start, view.clause.end), conf)

    def _correct(self, before: int) -> None:
        """ "Sorry, I meant 2 hours": a change replaces what was said of the same thing."""
        new = [d for d in self.out[before:] if isinstance(d, Draft)]
        subjects = {_subject_of(d.change) for d in new}
        self.out[:before] = [
            d
            for d in self.out[:before]
            if not isinstance(d, Draft) or _subject_of(d.change) not in subjects
        ]

    def _restate(self, clause: Clause, before: int) -> bool:
        """ "I said the deadline is hour 8 - it's hour 9": the clause's changes, with the
        amount it ends on."""
        drafts = [d for d in self.out[before:] if isinstance(d, Draft)]
        said = self._emitted[len(self._emitted) - len(drafts) :]
        m = compiled(_RESTATED).search(self.text, clause.start, clause.end)
        if m is None or not drafts or any(a <= m.start("v") < b for a, b in said):
            return False
        hours = parse_timepoint(m.group("v"))
        if hours is None:
            return False
        for k, d in enumerate(self.out[before:], start=before):
            if not isinstance(d, Draft):
                continue
            c = d.change
            if isinstance(c, SetDuration | SetEarliestStart | SetDeadline):
                new: Change = c.model_copy(update={"hours": hours})
            elif isinstance(c, ShiftStart):
                new = c.model_copy(update={"hours": hours if c.hours >= 0 else -hours})
            else:
                continue
            self.out[k] = Draft(new, d.span, d.confidence)
        return True

    def _task_fixed(self, view: _ClauseView) -> bool:
        """ "Frames for set 2 are 1hr late" ... "it's the windows not the frames": the change
        said of the second thing is of the first, the same copy and the same kind of work."""
        c = view.clause
        fix = _NOT_THAT.search(self.text, c.start, c.end)
        if fix is None:
            return False
        right = [m for m in view.tasks if m.end <= fix.start()]
        wrong = [m for m in view.tasks if m.start >= fix.end()]
        if not (right and wrong):
            return False
        drafts = [d for d in self.out if isinstance(d, Draft)]
        old = getattr(drafts[-1].change, "task", None) if drafts else None
        if not isinstance(old, str) or not any(
            old in self.linker.members(w) for w in wrong[0].candidates
        ):
            return False
        moving = old in self.linker.transport
        said = right[-1]
        loose = said.ambiguous or said.default  # "the windows": which work on them is open
        kinds = [
            t
            for t in (said.candidates if loose else said.targets[:1])
            if (t in self.linker.transport) == moving
            and (not loose or t not in wrong[0].candidates)
        ]
        if len(kinds) != 1:
            return False
        copies, k = self.linker.members(kinds[0]), self.linker.members(old).index(old)
        if k >= len(copies):
            return False
        d = drafts[-1]
        self.out[self.out.index(d)] = replace(
            d, change=d.change.model_copy(update={"task": copies[k]})
        )
        return True

    def _bare_move(self, m: TaskMention) -> bool:
        """ "Their delivery": a move that names no thing (any of the moves)."""
        return m.ambiguous and all(c in self.linker.transport for c in m.candidates)

    def _delivery_of(self, view: _ClauseView, history: list[TaskMention]) -> _ClauseView:
        """ "The supplier of the duct framing steel ... their delivery will be delayed": a
        delivery that names no thing, in the sentence that named one, brings that thing
        for the work named (the one move its task waits on)."""
        move = next(m for m in view.tasks if self._bare_move(m))
        named = [m for m in [*history, *view.tasks] if m.end <= move.start and not m.ambiguous]
        if not named or _SENTENCE_END.search(self.text, named[-1].end, move.start):
            return view
        prev = named[-1]
        if len(prev.targets) != 1:
            return view
        tid = prev.targets[0]
        feeds = [c for c in self.linker.transport if tid in self.project.successors.get(c, ())]
        if tid in self.linker.transport:
            feeds = [tid]
        if len(feeds) != 1:
            return view
        tasks = [
            TaskMention(m.start, m.end, m.candidates, (feeds[0],), 0.75, m.modifier, m.words)
            if self._bare_move(m) and feeds[0] in m.candidates
            else m
            for m in view.tasks
        ]
        return replace(view, tasks=tasks)

    def _amount_for_vague(self, view: _ClauseView) -> _ClauseView:
        """ "The painting will take longer ... Let's allow an extra half hour": the amount a
        clause naming no task gives answers the question asked of the task before."""
        assert self._vague is not None
        kind, tid, question = self._vague
        fits = _VAGUE_ANSWERS[kind]
        cues = [q for q in view.cues if q.kind in fits and q.value is not None]
        if not cues:
            return view
        self._vague = None
        self.out = [d for d in self.out if d is not question]
        span = (view.clause.start, view.clause.end)
        self._subject_change(cues[0], tid, span, BASE_CONFIDENCE * CARRIED)
        return replace(view, cues=[q for q in view.cues if q not in cues])

    def _settled(self, clause: Clause) -> None:
        """A chat line that only gives an amount and agrees ("1.5 you're right", "ok 1hr
        then"): the amount the thread settles on for the last length or delay said, or
        for the one last asked about ("can we push wiring 2 hrs?")."""
        if len(_SPEAKER.findall(self.text)) < 2:
            return
        if self._settled_point(clause):
            return
        m = _AGREED.fullmatch(self.text, clause.start, clause.end)
        m = m or AGREED_FIRST.fullmatch(self.text, clause.start, clause.end)  # "right, 2.5"
        if m is None:
            return
        n = parse_number(m.group("n"))
        if n is None or n <= 0:
            return
        hours = n / 60 if (m.group("u") or "").startswith("m") else n
        drafts = [d for d in self.out if isinstance(d, Draft)]
        asked = self._asked
        amounts = drafts and isinstance(drafts[-1].change, SetDuration | ShiftStart)
        if asked is not None and not amounts:  # "... 2.5h now, right?" / "right, 2.5"
            self._asked = None
            kinds = [q for q in asked.cues if q.kind in (Kind.SHIFT, Kind.DURATION)]
            cue = min(kinds, key=lambda q: q.kind is not Kind.SHIFT, default=None)
            tids = [t for mm in asked.tasks if not mm.ambiguous for t in mm.targets]
            if cue is not None and _PUSH.search(asked.clause.text):  # "push wiring 2 hrs?"
                cue = replace(cue, kind=Kind.SHIFT)
            if cue is not None and len(tids) == 1:
                span = (clause.start, clause.end)
                value = -hours if (cue.value or 0) < 0 else hours
                self._subject_change(replace(cue, value=value), tids[0], span, BASE_CONFIDENCE)
            return
        change = drafts[-1].change if drafts else None
        if isinstance(change, SetDuration | ShiftStart):
            new = change.model_copy(update={"hours": -hours if change.hours < 0 else hours})
            if new == change:
                return
            self.emit(new, (clause.start, clause.end), drafts[-1].confidence * CARRIED)

    def _settled_point(self, clause: Clause) -> bool:
        """ "ok go with hour 6 then": the hour the thread settles on for the last deadline
        or earliest start said, or asked about (``settle``)."""
        if len(SPEAKERS.findall(self.text)) < 2:
            return False
        drafts = [d for d in self.out if isinstance(d, Draft)]
        last = drafts[-1].change if drafts else None
        asked = self._asked
        hours = agreed_point(self.text, clause.start, clause.end)
        if hours is None:
            return False
        span = (clause.start, clause.end)
        if isinstance(last, SetDeadline | SetEarliestStart):
            if last.hours != hours:
                self.emit(last.model_copy(update={"hours": hours}), span, drafts[-1].confidence)
            return True
        asked = asked or self._point_asked(clause)  # "can the inspection be done by hour 8?"
        if asked is None:
            return False
        cue = next(
            (
                q
                for q in find_cues(self.text, asked.clause.start, asked.clause.end)
                if q.kind in (Kind.DEADLINE, Kind.EARLIEST)
            ),
            None,
        )
        tids = [t for mm in asked.tasks if not mm.ambiguous for t in mm.targets]
        if cue is None or len(tids) != 1:
            return False
        self._asked = None
        self._subject_change(replace(cue, value=hours), tids[0], span, BASE_CONFIDENCE)
        return True

    def _thread(self) -> bool:
        """The text is a chat or mail thread: two or more posts with their speakers."""
        return len(SPEAKERS.findall(self.text)) >= 2

    def _point_asked(self, clause: Clause) -> _ClauseView | None:
        """The question just before ``clause`` if it asks for a task's hour ("can the
        inspection be done by hour 8?": its "by hour 8" is weak, so no cue was kept)."""
        before = [c for c in self._clauses if c.end <= clause.start and c.question]
        if not before or any(isinstance(d, Draft) for d in self.out):
            return None
        view = self._view(before[-1])
        return view if view.tasks else None

    def _correct_amount(self, clause: Clause) -> None:
        """ "Correction: 2 hours": the last change said, with the amount now given ("no -
        by hour eight": an hour of the plan for a deadline or an earliest start)."""
        m = compiled(DURATION).search(self.text, clause.start, clause.end)
        drafts = [d for d in self.out if isinstance(d, Draft)]
        d = parse_duration(m.group()) if m else None
        change = drafts[-1].change if drafts else None
        if isinstance(change, SetEarliestStart | SetDeadline):
            point = compiled(TIME_OR_DURATION).search(self.text, clause.start, clause.end)
            hours = parse_timepoint(point.group()) if point else None
            if hours is not None:
                new_point = change.model_copy(update={"hours": hours})
                self.emit(new_point, (clause.start, clause.end), drafts[-1].confidence * CARRIED)
            return
        if d is None or change is None:
            return
        if isinstance(change, SetDuration):
            new: Change = change.model_copy(update={"hours": d.hours})
        elif isinstance(change, ShiftStart):
            new = change.model_copy(update={"hours": d.hours if change.hours >= 0 else -d.hours})
        else:
            return
        self.emit(new, (clause.start, clause.end), drafts[-1].confidence * CARRIED)

    def _clause(
        self, views: list[_ClauseView], i: int, history: list[TaskMention]
    ) -> tuple[Cue, float] | None:
        """Read one clause's cues; the last subject cue read, for an ellipsis after it."""
        view = views[i]
        c = view.clause
        last: tuple[Cue, float] | None = None
        seen: set[tuple[str, ...]] = set()
        for j, cue in enumerate(view.cues):
            lo = view.cues[j - 1].end if j else c.start
            hi = view.cues[j + 1].start if j + 1 < len(view.cues) else c.end
            if not cue.guessed and self._negated(cue, lo):
                continue
            if cue.weak and not self._directive(c):
                continue
            conf = BASE_CONFIDENCE * (WEAK_CUE if cue.weak else 1.0)
            conf *= TERSE if cue.terse else 1.0
            conf *= GUESSED if cue.guessed else 1.0
            if self._hedged(c, cue):
                conf *= HEDGED
            if cue.kind in _SUBJECT_KINDS:
                if self._vague_settled(cue, views, i):
                    continue
                self._subject_cue(cue, view, history, lo, hi, conf, seen)
                last = (cue, conf)
            elif cue.kind in (Kind.DEP_ADD, Kind.DEP_REMOVE):
                again = self._repeated(cue, view.cues[j - 1] if j else None, view)
                self._dependency(cue, view, history, lo, hi, conf, again)
            elif cue.kind in (Kind.DEP_REMOVE_PAIR, Kind.CONFLICT_ADD, Kind.CONFLICT_REMOVE):
                prev = views[i - 1] if i and views[i - 1].clause.sentence == c.sentence else None
                self._pairs(cue, view, prev, lo, hi, conf, history)
            else:
                self._robot(cue, view, lo, hi, conf, seen)
                self._robot_cue = (cue, conf)
        return last

    def _view(
        self,
        clause: Clause,
        request: bool = False,
        antecedent: Named | None = None,
        zero: bool = False,
    ) -> _ClauseView:
        """``request``: the sentence asks politely ("grateful if ..., and if ..."): its "if"
        supposes nothing. ``antecedent``: the task a pronoun of a clause naming nothing
        stands for ("the conduit was late yesterday, and today *it's* late again")."""
        t = self.text
        robots = self.linker.robots(t, clause.start, clause.end)
        masked = [(r.start, r.end) for r in robots]
        tasks = [
            self.linker.work(t, clause.start, m)
            for m in self.linker.tasks(t, clause.start, clause.end, masked)
        ]
        if antecedent is not None and not (tasks or robots):
            carried = _pronoun(t, clause, antecedent, zero)
            tasks = [m for m in carried if isinstance(m, TaskMention)]
            robots = [m for m in carried if isinstance(m, RobotMention)]
        elif isinstance(antecedent, TaskMention):
            tasks = [self._of_pronoun(m, antecedent) for m in tasks]
        if any(not self._bare_verb(m) for m in tasks):  # "the start of X has *moved* 3 h later"
            tasks = [m for m in tasks if not self._bare_verb(m)]
        found = find_cues(t, clause.start, clause.end)
        if any(c.kind in (Kind.EARLIEST, Kind.DEADLINE) and not c.weak for c in found):
            found = [  # "paint not b4 h5, done by h7": a "done by" listed with another bound
                replace(c, weak=False) if c.kind is Kind.DEADLINE else c for c in found
            ]
        cues = [
            c
            for c in found
            if (robots or c.kind not in _ROBOT_KINDS) and (not c.weak or self._directive(clause))
        ]
        cues = sorted([*cues, *terse_cues(t, clause.start, clause.end, tasks, cues)], key=_start)
        cues = [c for c in cues if not self._per_item(c)]
        cues = [c for c in cues if not self._why_of_order(c, cues)]
        cues = [  # "I'll call you back" is no robot back
            c
            for c in cues
            if not (c.kind is Kind.ROBOT_BACK and _CALL_BACK.search(t, max(0, c.start - 20), c.end))
        ]
        cues = [  # "the extra cargo robot we got this morning, ...": says which, adds none
            c
            for c in cues
            if not (
                c.kind is Kind.ROBOT_ADDED
                and any(_RELATIVE.fullmatch(t, r.end, c.start) for r in robots if r.end <= c.start)
            )
        ]
        cues = [  # "we don't need X waiting on Y anymore": an order lifted
            replace(c, kind=Kind.DEP_REMOVE)
            if c.kind is Kind.DEP_ADD
            and (
                (
                    _ANYMORE.search(t, c.end, clause.end)
                    and _NEED_NOT.search(t, clause.start, c.start)
                )
                or _LIFTED.search(t, clause.start, c.start)  # "scrap the rule that X waits for Y"
            )
            else c
            for c in cues
        ]
        cues = [  # "we had to send one of the two R2s back": it goes, it does not come
            replace(c, kind=Kind.ROBOT_DOWN)
            if c.kind is Kind.ROBOT_BACK
            and _SENT.search(t, max(clause.start, c.start - 50), c.start)
            else c
            for c in cues
        ]
        tasks, cues = _restarted(t, _unsaid(t, tasks)), _unsaid(t, cues)
        if (old := superseded(t, clause.start, clause.end)) and any(c.end > old[1] for c in cues):
            # "planned for 1 h, now 2 h": the old plan's cue goes, the new one stays
            cues = [c for c in cues if not (old[0] <= c.start and c.end <= old[1])]
        cues = sorted([*cues, *_gapped(t, clause, cues)], key=_start)
        robots = [r for r in robots if not self._heading(r, robots, cues)]
        if any(c.kind in _WORK_KINDS for c in cues) and not any(
            c.kind in _ROBOT_KINDS for c in cues
        ):
            robots, tasks = self._robots_as_tasks(robots, tasks)
        body = clause.text
        opens = re.search(r"(?:^|[.!?\n])[\s\"'>*-]*$", t[max(0, clause.start - 40) : clause.start])
        asked = clause.question or bool(opens and _INTERROGATIVE.match(body))  # not "..., will be"
        supposed = not request and bool(_HYPOTHETICAL.search(_POLITE_IF.sub(" ", body)))
        skipped = (asked and not _POLITE.search(body)) or supposed or bool(_DROPPED.search(body))
        past = _PAST.search(body) and _PAST_VERB.search(body)
        if past and cues:  # "Remove logic A → B: frames were pre-staged yesterday": the why
            colon = body.find(":", max(c.end for c in cues) - clause.start)
            if colon >= 0:
                past = _PAST.search(body, 0, colon) and _PAST_VERB.search(body, 0, colon)
        skipped = skipped or bool(past)
        if unreal(body) and not (request or _POLITE.search(body) or _CORRECTION.search(body)):
            real = [c for c in cues if not self._unreal_at(clause, c, tasks)]
            skipped = skipped or not real  # "might take 3 h"; not "appreciated if ... could"
            cues = real  # "painting might slip, the wiring definitely takes 3 hours"
        off = _CALLED_OFF.search(body)
        skipped = skipped or bool(off and not _OR_ELSE.search(body, 0, off.start()))
        if cues and len(tasks) >= 2:  # "the frames for set 1 the installation is 0,75 h"
            tasks = verb_of_thing(
                tasks,
                self._verb_canons,
                lambda tid, e: self.linker.set_copy(t, clause.start, tid, e),
            )
        if any(c.kind in (Kind.DEP_ADD, Kind.DEP_REMOVE) for c in cues):  # "needs the move"
            tasks = step_of_named(self.project, tasks, self._verb_canons, self.linker.members)
        return _ClauseView(clause, tasks, robots, cues, skipped)

    def _unreal_at(self, clause: Clause, cue: Cue, tasks: list[TaskMention]) -> bool:
        """The cue is only possible, proposed or denied (``modality``): a marker in its own
        piece of the clause, or in an earlier piece that names no task of its own ("worst
        case, ...", "Proposal: ..."); "painting might slip, the wiring takes 3 h" states one."""
        pieces = _pieces(self.text, clause.start, clause.end)
        before = [p for p in pieces if p[1] <= cue.start]
        own = next((p for p in pieces if p[1] > cue.start), (cue.start, cue.end))
        if unreal(self.text[own[0] : max(own[1], cue.end)]):  # "... at lunch as usual"
            return True
        return any(
            unreal(self.text[a:b]) and not any(a <= m.start < b for m in tasks) for a, b in before
        )

    def _per_item(self, cue: Cue) -> bool:
        """ "20 holes, each takes 2 minutes", "3 min per window": not the task's length."""
        return _FAMILY.get(cue.kind) == "duration" and per_item(self.text, cue.start, cue.end)

    def _heading(self, r: RobotMention, robots: list[RobotMention], cues: list[Cue]) -> bool:
        """A robot before a colon heads what follows ("Cargo: we got two ..."): it is not the
        robot changed, unless the line only says its state ("Inspection bot: sensor faulty")."""
        if not self.text.startswith(":", r.end):
            return False
        state = {Kind.ROBOT_DOWN, Kind.ROBOT_BACK}
        if any(o.start > r.end for o in robots) or any(c.kind in _WORK_KINDS for c in cues):
            return True
        near = [c for c in cues if c.kind in state and r.end < c.start < r.end + 40]
        return not any("(" not in self.text[r.end : c.start] for c in near)

    def _robots_as_tasks(
        self, robots: list[RobotMention], tasks: list[TaskMention]
    ) -> tuple[list[RobotMention], list[TaskMention]]:
        """ "The inspection robot can't start before hour 3", "don't run the sprayer while
        ...": a robot type that only one task needs, said of as work, is that task."""
        kept: list[RobotMention] = []
        for r in robots:
            tid = self._only_task(r.robot_type) if r.robot is None and r.robot_type else None
            if tid is None:
                kept.append(r)
                continue
            conf = round(0.8 * (r.confidence or 1.0), 3)
            tasks.append(TaskMention(r.start, r.end, (tid,), (tid,), conf))
        return kept, sorted(tasks, key=lambda m: m.start)

    def _only_task(self, rt: str) -> str | None:
        """The one task robots of type ``rt`` can do on their own, if there is one."""
        caps = self.project.robot_types[rt].capabilities
        fits = [
            tid
            for tid, task in self.project.tasks.items()
            if task.requires and all(caps.get(c, 0) >= n for c, n in task.requires.items())
        ]
        return fits[0] if len(fits) == 1 else None

    def _negated(self, cue: Cue, lo: int) -> bool:
        before = _TAKEN_BACK.sub(" ", self.text[lo : cue.start])  # "no sorry, 40 min late"
        before = before.rsplit(",", 1)[-1]  # "if it's no trouble, please push ...": not negated
        words = before.split()[-3:]
        return bool(_NEGATION.search(" ".join(words)))

    def _directive(self, clause: Clause) -> bool:
        """Says what should happen, not what happened: "must", "requested", "Lay bricks ..."."""
        if _DIRECTIVE.search(clause.text) or _IMPERATIVE.match(clause.text):
            return True
        first = clause.text.split(maxsplit=1)[0] if clause.text.split() else ""
        return canon(first) in self._verb_canons

    def _hedged(self, clause: Clause, cue: Cue) -> bool:
        outside = self.text[clause.start : cue.start] + " " + self.text[cue.end : clause.end]
        return bool(_HEDGE.search(_POLITE.sub(" ", outside)))  # "could you / someone" asks

    def _vague_settled(self, cue: Cue, views: list[_ClauseView], i: int) -> bool:
        """A vague "is delayed" next to a precise "an hour late" says nothing more."""
        if cue.kind not in (Kind.DURATION_VAGUE, Kind.SHIFT_VAGUE):
            return False
        family = _FAMILY[cue.kind]
        near = [*views[i].cues, *(views[i + 1].cues if i + 1 < len(views) else [])]
        return any(
            _FAMILY.get(c.kind) == family and c.kind not in (Kind.DURATION_VAGUE, Kind.SHIFT_VAGUE)
            for c in near
        )

    # ------------------------------------------------------------------ subject cues

    def _subject(
        self,
        cue: Cue,
        view: _ClauseView,
        history: list[TaskMention],
        lo: int,
        hi: int,
    ) -> tuple[TaskMention, bool] | None:
        """The task a cue is about: inside it, else just before it, else after, else earlier."""
        tasks = view.tasks
        inside = [m for m in tasks if m.start < cue.end and cue.start < m.end]
        settled = [m for m in inside if not m.ambiguous]
        if settled:
            return settled[0], False
        before = [m for m in tasks if m.start >= lo and m.end <= cue.start]
        if before:
            heads = [m for m in before if not m.modifier]
            return (heads or before)[-1], False
        it = _PRONOUN.search(self.text, lo, cue.start)
        named_before = it is not None and any(m.end <= it.start() for m in tasks)
        if it and not named_before and (said := self._subject_before(history, view.clause.start)):
            # "conduit install 1hr 15. also it has to finish by hr five or ... wiring": it
            return replace(said, start=it.start(), end=it.end()), True
        after = [m for m in tasks if m.start >= cue.end and m.end <= hi]
        if after:
            return after[0], False
        if inside:  # a cue word that is also a task word ("moved up by") is the last resort
            return inside[0], False
        if view.robots or cue.kind is Kind.CLOCK:
            return None
        earlier = [m for m in tasks if m.end <= cue.start] or history
        if earlier:
            return earlier[-1], True
        return None

    def _subject_before(self, history: list[TaskMention], start: int) -> TaskMention | None:
        """The subject of the last sentence before ``start`` that named a task: its first
        settled task ("The inspection must wait for the duct. And *it* ..." is the
        inspection)."""
        said = [m for m in history if m.end <= start]
        if not said:
            return None
        cut = max(
            (k.end() for k in _SENTENCE_MARK.finditer(self.text, 0, said[-1].start)), default=0
        )
        first = [m for m in said if m.start >= cut and m.targets and not m.modifier]
        return first[0] if first else None

    def _subject_cue(
        self,
        cue: Cue,
        view: _ClauseView,
        history: list[TaskMention],
        lo: int,
        hi: int,
        conf: float,
        seen: set[tuple[str, ...]],
    ) -> None:
        found = self._subject(cue, view, history, lo, hi)
        cue_span = (cue.start, cue.end)
        if found is None:
            if view.robots or cue.kind is Kind.CLOCK:
                return
            self.ask(
                f"Which task does {self.quote(cue_span)!r} refer to?",
                cue_span,
                self.linker.originals(),
            )
            return
        mention, carried = found
        # "Painting and wiring are both delayed": the subject and what is coordinated with it.
        group = [mention] if carried else self._group(view.tasks, mention, leftwards=True)
        span = cue_span if carried else self._span(cue_span, *[(m.start, m.end) for m in group])
        if cue.kind in _LATE_KINDS:
            group = [self._material(m, view.clause.start) for m in group]
        elif _FAMILY[cue.kind] == "duration":  # "the conduit will take 2 h": move or install?
            group = [_undecided(m) if m.default and not self._names_work(m) else m for m in group]
        for m in group:
            if m.ambiguous:
                self.ask_task(m)
                return
        targets = tuple(dict.fromkeys(t for m in group for t in m.targets))
        key = (_FAMILY[cue.kind], *targets)
        if key in seen:
            return
        seen.add(key)
        conf *= min(m.confidence for m in group) * (CARRIED if carried else 1.0)
        for tid in targets:
            self._subject_change(cue, tid, span, conf)

    def _bare_verb(self, m: TaskMention) -> bool:
        """An ambiguous mention that is one past-tense task verb ("moved", "delivered")."""
        said = self.text[m.start : m.end]
        return (
            m.ambiguous
            and bool(m.words)
            and m.words <= self._verb_canons
            and (" " not in said and said.endswith(("ed", "ght")))
        )

    def _names_work(self, m: TaskMention) -> bool:
        """ "The ductwork", "the paint job", "the conduit crew": the work, not the thing."""
        near = tokenize(self.text, m.start, min(len(self.text), m.end + 30))
        toks = [t for t in near if t.start < m.end + 8]  # whole words: "running" is not "run"
        if any(canon(t.text) in _WORK or t.text.endswith("work") or t.text == "run" for t in toks):
            return True
        return any(  # "the glazing", "the cabling": a trade's word for its work
            t.text.endswith("ing") and canon(t.text) != stem(t.text)
            for t in tokenize(self.text, m.start, m.end)
        )

    def _material(self, m: TaskMention, clause_start: int) -> TaskMention:
        """ "The window frames are late": a thing, not work, is late, so its delivery is.

        Only for a mention that names no work (no task verb) and whose candidates hold
        exactly one transport task for exactly those words.
        """
        said = {
            canon(t.text) for t in tokenize(self.text, m.start, min(len(self.text), m.end + 12))
        }
        if not (m.ambiguous or m.default):
            return self._delivered(m, clause_start)
        if m.words & self._verb_canons or said & _WORK:  # "the conduit *guys* are late"
            return _undecided(m) if m.default else m
        if m.default and self._names_work(m):
            return m  # "the glazing", "the ductwork": a word for the work itself
        if _VAGUE_THING.search(self.text, m.start, min(len(self.text), m.end + 7)):
            return _undecided(m) if m.default else m  # "the duct stuff": which of them?
        moves = [c for c in m.candidates if c in self.linker.transport]
        if len(moves) > 1:
            moves = [c for c in moves if self.linker.nouns(c) == set(m.words) - GENERIC]
        if len(moves) != 1:
            return m
        copies = self.linker.members(moves[0])
        work = self.linker.members(m.targets[0]) if m.targets else []
        k = work.index(m.targets[0]) if m.targets and m.targets[0] in work else 0
        target = copies[k] if k < len(copies) else moves[0]
        targets: tuple[str, ...] = (target,)
        if not m.targets:  # "2nd set frames late", "both sets of frames": the set says which
            targets = self.linker.set_copies(self.text, clause_start, moves[0], m.end) or targets
        if len(m.targets) > 1 and all(t in work for t in m.targets):  # "both sets of frames"
            at = [work.index(t) for t in m.targets]
            targets = tuple(copies[i] for i in at if i < len(copies)) or targets
        return TaskMention(m.start, m.end, m.candidates, targets, 0.75, m.modifier, m.words)

    def _delivered(self, m: TaskMention, clause_start: int) -> TaskMention:
        """ "The HVAC duct will be *delivered* 45 minutes late": a name of work followed by
        a verb of bringing is the thing, and its delivery is what is late (the one transport
        task whose nouns the name holds)."""
        if not _BROUGHT.match(self.text, m.end) or m.words & self._verb_canons:
            return m
        nouns = set(m.words) - GENERIC
        moves = [
            c
            for c in self.linker.originals()
            if c in self.linker.transport and self.linker.nouns(c) and self.linker.nouns(c) <= nouns
        ]
        if len(moves) != 1:
            return m
        target = self.linker.set_copy(self.text, clause_start, moves[0], m.end) or moves[0]
        return TaskMention(m.start, m.end, (moves[0],), (target,), 0.75, m.modifier, m.words)

    def _subject_change(self, cue: Cue, tid: str, span: tuple[int, int], conf: float) -> None:
        task = self.project.tasks[tid]
        label = self.linker.label(tid)
        v = cue.value
        match cue.kind:
            case Kind.DURATION if v is not None:
                self._duration(tid, v, span, conf)
            case Kind.DURATION_DELTA if v is not None:
                self._duration(tid, task.duration_hours + v, span, conf)
            case Kind.DURATION_FACTOR if v is not None:
                self._duration(tid, task.duration_hours * v, span, conf)
            case Kind.SHIFT if v is not None:
                self.emit(ShiftStart(task=tid, hours=v), span, conf)
            case Kind.EARLIEST if v is not None:
                self.emit(SetEarliestStart(task=tid, hours=v), span, conf)
            case Kind.DEADLINE if v is not None and v > 0:
                self.emit(SetDeadline(task=tid, hours=v), span, conf)
            case Kind.DEADLINE_LIFT:
                self.emit(SetDeadline(task=tid, hours=None), span, conf)
            case Kind.DURATION_VAGUE:
                self.ask(f"How long will {label} take now?", span, [tid], "amount")
                self._vague = (cue.kind, tid, cast(Clarification, self.out[-1]))
            case Kind.SHIFT_VAGUE:
                self.ask(f"By how many hours is {label} delayed?", span, [tid], "amount")
                self._vague = (cue.kind, tid, cast(Clarification, self.out[-1]))
            case Kind.CLOCK:
                self.ask(
                    f"{self.quote((cue.start, cue.end))!r} is a clock time, but the plan counts "
                    f"hours from its start: which hour from the start is meant for {label}?",
                    span,
                    [tid],
                    "time",
                )

    def _duration(self, tid: str, hours: float, span: tuple[int, int], conf: float) -> None:
        hours = round(hours, 6)
        if hours <= 0:
            self.ask(
                f"That leaves {self.linker.label(tid)} no time: how long will it take?",
                span,
                [tid],
                "amount",
            )
            return
        self.emit(SetDuration(task=tid, hours=hours), span, conf)

    # ------------------------------------------------------------------ dependencies

    def _group(
        self, tasks: list[TaskMention], anchor: TaskMention, leftwards: bool
    ) -> list[TaskMention]:
        """The anchor and the mentions coordinated with it ("drilling and wiring")."""
        ordered = sorted(tasks, key=lambda m: m.start)
        i = ordered.index(anchor)
        group = [anchor]
        step = -1 if leftwards else 1
        j = i
        while 0 <= j + step < len(ordered):
            a, b = (ordered[j + step], ordered[j]) if leftwards else (ordered[j], ordered[j + step])
            if not _COORDINATION.match(self.text[a.end : b.start]):
                break
            if ordered[j + step].modifier and not anchor.modifier:
                break  # "for the second set of windows, the frame install": a setting, not a task
            group.append(ordered[j + step])
            j += step
        return sorted(group, key=lambda m: m.start)

    def _repeated(self, cue: Cue, prev: Cue | None, view: _ClauseView) -> list[TaskMention]:
        """ "X has to happen after A and after B": the second "after" is said of X too; the
        mentions before the first one (else nothing)."""
        if prev is None or prev.kind is not cue.kind or prev.pred_first != cue.pred_first:
            return []
        word = self.text[cue.start : cue.end].split()[-1:]
        if self.text[prev.start : prev.end].split()[-1:] != word:
            return []
        said = [m for m in view.tasks if prev.end <= m.start and m.end <= cue.start]
        if not said or not re.fullmatch(r"\s*,?\s*and\s+", self.text[said[-1].end : cue.start]):
            return []
        return [m for m in view.tasks if m.end <= prev.start][-1:]

    def _dependency(
        self,
        cue: Cue,
        view: _ClauseView,
        history: list[TaskMention],
        lo: int,
        hi: int,
        conf: float,
        again: Sequence[TaskMention] = (),
    ) -> None:
        tasks = view.tasks
        before = list(again) or [m for m in tasks if m.start >= lo and m.end <= cue.start]
        after = [m for m in tasks if m.start >= cue.end and m.end <= hi]
        if not before:  # "can't *paint* till the inspection is done": the verb is the task
            before = [m for m in tasks if cue.start <= m.start and m.end <= cue.end]
        if _AT_TIME.match(self.text, cue.end):  # "can't be moved before 08:00": a time, no task
            return
        if cue.weak:
            before = [m for m in before if cue.start - m.end <= 40]
            after = [m for m in after if m.start - cue.end <= 30]
        carried = False
        if not before and not cue.weak and after:
            earlier = [m for m in history if m.targets and m.end <= cue.start]
            if earlier:
                before, carried = [earlier[-1]], True
        if not before or not after:
            return
        left = self._group(tasks, before[-1], leftwards=True) if not carried else before
        right = self._group(tasks, after[0], leftwards=False)
        notation = bool(_NOTATION.search(self.text, cue.start, cue.end))
        if notation:  # "Painting FS wiring, inspection last": one name each side
            left, right = left[-1:], right[:1]
        for m in (*left, *right):
            if m.ambiguous:
                self.ask_task(m)
                return
        preds, succs = (left, right) if cue.pred_first else (right, left)
        span = self._span(
            (cue.start, cue.end),
            *[(m.start, m.end) for m in (*left, *right) if not carried or m in right],
        )
        conf *= min(m.confidence for m in (*left, *right)) * (CARRIED if carried else 1.0)
        for p in (t for m in preds for t in m.targets):
            for s in (t for m in succs for t in m.targets):
                if p == s or (notation and self._noted(cue, p, s)):
                    continue
                if cue.kind is Kind.DEP_ADD:
                    self.emit(AddDependency(task=p, successor=s), span, conf)
                else:
                    self.emit(RemoveDependency(task=p, successor=s), span, conf)

    def _thing_before(self, views: list[_ClauseView], i: int) -> _ClauseView:
        """ "The glazing units for set 2 are heavier; installation will take an hour": a
        clause naming only a verb of work does it to the thing the clause before, in its
        sentence, named without one (the first task that has both, in that thing's set)."""
        view = views[i]
        verbs = self._verb_canons
        if (
            not i
            or not view.tasks
            or any(not m.ambiguous or not m.words <= verbs for m in view.tasks)
        ):
            return view
        prev = views[i - 1]
        if prev.clause.sentence != view.clause.sentence:
            return view
        things = [m for m in prev.tasks if m.words and not m.words & verbs]
        if not things:
            return view
        thing = things[-1]
        tasks = []
        for m in view.tasks:
            fits = [t for t in thing.candidates if t in m.candidates]
            if not fits or _OBJECT_PRONOUN.match(self.text, m.end):  # "moving *them*": a pronoun
                return view
            copy = self.linker.set_copy(self.text, prev.clause.start, fits[0], thing.end)
            conf = thing.confidence or BASE_CONFIDENCE
            tasks.append(replace(m, targets=(copy or fits[0],), confidence=conf))
        return replace(view, tasks=tasks)

    def _conflict_said(self, a: str, b: str) -> bool:
        return any(
            isinstance(d, Draft)
            and isinstance(d.change, AddConflict)
            and {a, b} == set(d.change.tasks)
            for d in self.out
        )

    def _unsay(self, kind: type[Change], clause: Clause) -> None:
        """The words' reading of a link goes where the clause's notation states it exactly
        ("they needn't wait for the conduit (own tray): drop T7 → T12")."""
        s, e = self._repaired.span(clause.start, clause.end)
        self.out = [
            d
            for d in self.out
            if not (isinstance(d, Draft) and isinstance(d.change, kind) and s <= d.span[0] < e)
        ]

    def _noted(self, cue: Cue, pred: str, succ: str) -> bool:
        """A link in a planner's notation ("Adding FS: T14 → T12") that the message already
        said in words, or a bare "A FS B" whose reverse is the plan's link ("Painting FS
        wiring"): the notation restates it."""
        said = [d.change for d in self.out if isinstance(d, Draft)]
        if cue.kind is Kind.DEP_ADD:
            if self.text[cue.start : cue.end] == "fs" and succ in self.project.tasks[pred].after:
                return True
            return AddDependency(task=pred, successor=succ) in said
        return RemoveDependency(task=pred, successor=succ) in said

    # -------------------------------------------------------------- pairs of tasks

    def _pairs(
        self,
        cue: Cue,
        view: _ClauseView,
        prev: _ClauseView | None,
        lo: int,
        hi: int,
        conf: float,
        history: Sequence[TaskMention] = (),
    ) -> None:
        mentions = [
            m
            for m in view.tasks
            if m.start >= lo
            and m.end <= hi
            # "*Drop* T6 → T7": an unclear name inside the cue is the cue's own verb
            and not (m.ambiguous and cue.start <= m.start and m.end <= cue.end)
        ]
        colon = self.text.find(":", cue.end, hi)
        named = [m for m in mentions if colon < 0 or m.end <= colon]
        if colon >= 0 and sum(max(1, len(m.targets)) for m in named) >= 2:
            mentions = named  # "Remove logic A → B: <why>": the pair is the heading's
        it = _PRONOUN.search(self.text, view.clause.start, cue.start)
        if it and it.group().startswith("they") and prev is not None and len(prev.tasks) >= 2:
            # "one crew for A and B, so they can't run together": they are A and B
            mentions = [m for m in mentions if not (m.start < it.end() and it.start() < m.end)]
            it = None
        settled = [m for m in history if m.targets and m.end <= view.clause.start]
        if it and settled and sum(max(1, len(m.targets)) for m in mentions) == 1:
            # "drilling 45 min, plus it can't run during the inspection": it is the drilling
            mentions = [replace(settled[-1], start=it.start(), end=it.end()), *mentions]
        heads = [m for m in mentions if not m.modifier]  # "framing *for the ducts*" is one name
        if cue.guessed and sum(max(1, len(m.targets)) for m in heads) >= 2:
            mentions = heads
        if sum(max(1, len(m.targets)) for m in mentions) < 2 and prev is not None and not prev.cues:
            mentions = [*prev.tasks, *mentions]
        subject = [m for m in view.tasks if m.end <= lo and not m.modifier][:1]
        one = len({t for m in mentions for t in m.targets}) == 1 and all(
            m.targets for m in mentions
        )
        if cue.kind is Kind.CONFLICT_ADD and one and subject:
            mentions = [*subject, *mentions]  # "it takes 1h, ... and mustn't run while X"
        if not mentions or sum(max(1, len(m.targets)) for m in mentions) < 2:
            return
        for m in mentions:
            if m.ambiguous:
                self.ask_task(m)
                return
        ids = list(dict.fromkeys(t for m in mentions for t in m.targets))
        if len(ids) < 2:
            return
        span = self._span((cue.start, cue.end), *[(m.start, m.end) for m in mentions])
        conf *= min(m.confidence for m in mentions)
        for a, b in combinations(ids, 2):
            if cue.kind is Kind.CONFLICT_ADD:
                if _CLASH_REPORT.search(self.text) and self._conflict_said(a, b):
                    continue  # "soft clash between A and B ... Agreed: A and B not together"
                self.emit(AddConflict(tasks=(a, b)), span, conf)
            elif cue.kind is Kind.CONFLICT_REMOVE:
                self.emit(RemoveConflict(tasks=(a, b)), span, conf)
            else:
                tasks = self.project.tasks
                p, q = (a, b) if a in tasks[b].after else (b, a)
                if p not in tasks[q].after:
                    continue
                if _NOTATION.search(self.text, cue.start, cue.end):
                    if self._noted(cue, p, q):
                        continue  # "don't need to wait for the conduit: drop T7 → T12"
                    self._unsay(RemoveDependency, view.clause)
                self.emit(RemoveDependency(task=p, successor=q), span, conf)

    # ------------------------------------------------------------------------ robots

    def _robot(
        self,
        cue: Cue,
        view: _ClauseView,
        lo: int,
        hi: int,
        conf: float,
        seen: set[tuple[str, ...]],
    ) -> None:
        before = [r for r in view.robots if r.start >= lo and r.end <= cue.start]
        after = [r for r in view.robots if r.start >= cue.end and r.end <= hi]
        inside = [r for r in view.robots if r.start < cue.end and cue.start < r.end]
        if cue.kind is Kind.ROBOT_TOTAL and cue.value is None:  # "down to *one cargo robot*"
            before = []
        if after and _ACTIVE.match(self.text, cue.start, cue.end):
            before = []  # "the rental company has delivered *two robots*": the object
        if not (before or after or inside):
            return
        mention = before[-1] if before else (after[0] if after else inside[0])
        if cue.kind is Kind.ROBOT_ADDED and not (cue.strong or mention.addition):
            return
        # "R1-1 and R1-2 are down", "the sprayer and the cargo robot are down"
        group = [mention]
        for r in reversed(before[:-1]):
            if not _COORDINATION.match(self.text[r.end : group[0].start]):
                break
            group.insert(0, r)
        if not before:  # "we're down one sprayer and one cargo robot"
            for r in after[1:]:
                if not _COORDINATION.match(self.text[group[-1].end : r.start]):
                    break
                group.append(r)
        if cue.kind is Kind.ROBOT_ADDED:  # "got another sprayer from the yard + a 2nd rover"
            group += [r for r in after if r.addition and r.start > group[-1].end]
        span = self._span((cue.start, cue.end), *[(r.start, r.end) for r in group])
        for r in group:
            key = ("robot", str(r.start))
            if key not in seen:
                seen.add(key)
                self._one_robot(cue, r, span, conf * r.confidence)

    def _one_robot(
        self, cue: Cue, mention: RobotMention, span: tuple[int, int], conf: float
    ) -> None:
        if mention.robot is not None:
            change: Change = (
                RobotDown(robot=mention.robot)
                if cue.kind is Kind.ROBOT_DOWN
                else RobotUp(robot=mention.robot)
            )
            self.emit(change, span, conf)
            return
        rt = mention.robot_type
        if rt is None:
            cands = list(mention.candidates)
            if cue.kind is not Kind.ROBOT_ADDED and self.project.has_fleet:
                cands = [c for c in cands if self.project.count(c) > 0] or cands
            if len(cands) == 1 and len(mention.candidates) > 1:
                rt, conf = cands[0], conf * 0.8
            else:
                options = ", ".join(self.linker.type_label(c) for c in cands)
                what = self.quote((mention.start, mention.end))
                self.ask(f"Which robot type is {what!r}: {options}?", span, cands, "robot")
                return
        self._robot_change(cue, mention, rt, span, conf)

    def _robot_change(
        self, cue: Cue, mention: RobotMention, rt: str, span: tuple[int, int], conf: float
    ) -> None:
        label = self.linker.type_label(rt)
        count = mention.count
        n: int | None
        if count is None:
            n = None if mention.plural else 1
        elif count.every:
            n = None
        else:
            n = count.n
        if part := _PART_OF.search(self.text, 0, mention.start):  # "one of the two sprayers"
            n = int(parse_number(part.group("n")) or 1)
        if (cue.guessed or cue.kind is Kind.ROBOT_ADDED) and cue.value:  # "two fewer", "+2"
            n = int(cue.value)
        if n is None and (count is None or count.every) and cue.kind is not Kind.ROBOT_ADDED:
            n = self.project.count(rt) if cue.kind is Kind.ROBOT_DOWN else None
        near = self.text[max(0, cue.start - 30) : cue.end + 25]
        if cue.kind is Kind.ROBOT_BACK and _FUTURE.search(near) and self._down_here(rt):
            return  # "the sprayer is down. It should be back tomorrow": down until then
        if (
            cue.kind is Kind.ROBOT_BACK
            and self.text[cue.start : cue.end] == "again"
            and self._down_here(rt)
        ):
            return  # "Sprayer down. It's the nozzle again": the fault again, not the robot back
        if cue.kind is Kind.ROBOT_BACK and self._undown(rt):
            return  # "the sprayer was down for 20 minutes but it's back up": no change
        if cue.kind is Kind.ROBOT_BACK:
            down = [r for r in self.project.robots_down if self.project.robot_by_id[r].type == rt]
            if not down and self._state_only(cue):
                return  # "the two cargo robots ... are all online": as planned
            for rid in down[: n or len(down)]:
                self.emit(RobotUp(robot=rid), span, conf)
            if down or n is None:  # "all ... are back" and none is down: nothing changes
                return
        if cue.kind is Kind.ROBOT_TOTAL:
            if cue.value is not None:  # "sprayer x2"
                count = Count(int(cue.value))
            if count is None or count.n is None:
                self.ask(f"How many {label} robots are left?", span, [rt], "amount")
                return
            delta = count.n - self.project.count(rt) - self._said_of(rt)
            if delta or not self._said_of(rt):  # "#2 delivered ... we now have two": once
                self.emit(RobotCount(robot_type=rt, delta=delta), span, conf)
            return
        if not n:
            self.ask(f"How many {label} robots?", span, [rt], "amount")
            return
        delta = -n if cue.kind is Kind.ROBOT_DOWN else n
        # "the sprayer", "all three cargo robots" - but "one of the spray robots" says there
        # are more of them than the project has: that is asked, not changed.
        said = self.text[mention.start : mention.end]
        partitive = bool(re.search(r"\bof\s+(?:the|our|these|those|its|their)\b", said))
        if delta < 0 and not partitive and self._down_instead(rt, n, span, conf):
            return
        self.emit(RobotCount(robot_type=rt, delta=delta), span, conf)

    def _why_of_order(self, cue: Cue, cues: list[Cue]) -> bool:
        """ "T3 to follow T2: frames and glass share the one hoist": after an order and its
        colon, a shared resource is why the order is, not a conflict of its own."""
        if cue.kind is not Kind.CONFLICT_ADD:
            return False
        for c in cues:
            if c.kind is Kind.DEP_ADD and c.end <= cue.start:
                colon = self.text.find(":", c.end, cue.start)
                if colon >= 0 and not _TOGETHER_WORDS.search(self.text, colon, cue.end):
                    return True
        return False

    def _said_of(self, rt: str) -> int:
        """How many robots of type ``rt`` the message has added (or taken) so far: a total
        said after them is where the fleet ends, with them in it."""
        n = 0
        for d in self.out:
            if not isinstance(d, Draft):
                continue
            c = d.change
            if isinstance(c, RobotCount) and c.robot_type == rt:
                n += c.delta
            elif (
                isinstance(c, RobotDown | RobotUp) and self.project.robot_by_id[c.robot].type == rt
            ):
                n += -1 if isinstance(c, RobotDown) else 1
        return n

    def _state_only(self, cue: Cue) -> bool:
        """ "Online", "operational", "working" without "back" or "again": a state, which a
        robot that is not down is in already (one "back online" is one more, as the paper
        counts)."""
        said = self.text[cue.start : cue.end]
        near = self.text[max(0, cue.start - 25) : cue.end + 15]
        return bool(_STATE.fullmatch(said)) and not _TRANSITION.search(near)

    def _down_here(self, rt: str) -> bool:
        """A robot of type ``rt`` was said to be down earlier in this message."""
        return any(
            isinstance(d, Draft)
            and (
                (
                    isinstance(d.change, RobotCount)
                    and d.change.delta < 0
                    and d.change.robot_type == rt
                )
                or (
                    isinstance(d.change, RobotDown)
                    and self.project.robot_by_id[d.change.robot].type == rt
                )
            )
            for d in self.out
        )

    def _undown(self, rt: str) -> bool:
        """Take back the last robot of type ``rt`` said to be down in this message (once: a
        second reading of the same words finds it taken back)."""
        if rt in self._undone:
            return True
        for k in range(len(self.out) - 1, -1, -1):
            d = self.out[k]
            c = d.change if isinstance(d, Draft) else None
            if (isinstance(c, RobotCount) and c.delta < 0 and c.robot_type == rt) or (
                isinstance(c, RobotDown) and self.project.robot_by_id[c.robot].type == rt
            ):
                del self.out[k]
                self._undone.add(rt)
                return True
        return False

    def _about_type(self, item: Draft | Clarification, rt: str) -> bool:
        if not isinstance(item, Draft):
            return False
        c = item.change
        if isinstance(c, RobotCount):
            return c.robot_type == rt
        robot = self.project.robot_by_id.get(c.robot) if isinstance(c, RobotDown) else None
        return robot is not None and robot.type == rt

    def _down_instead(self, rt: str, n: int, span: tuple[int, int], conf: float) -> bool:
        """With one sprayer, "the sprayer is down" means that robot: the fleet stays as it is.

        A smaller fleet would leave a task nobody can do (the project refuses it); a robot
        out of service is a state the planner reports on instead.
        """
        up = [
            r.id
            for r in self.project.robots
            if r.type == rt and r.id not in self.project.robots_down
        ]
        if len(up) < n or problem(self.project, RobotCount(robot_type=rt, delta=-n)) is None:
            return False
        if any(self._about_type(item, rt) for item in self.out):
            return False  # counts said before this one: the total is asked about, not guessed
        for rid in up[:n]:
            self.emit(RobotDown(robot=rid), span, conf)
        return True

    def result(self, backend: str) -> Interpretation:
        items = _once(self.out, self._recaps(), quoted_spans(self.original))
        items = _named_once(items, self.text)
        if says_unsure(self.text):  # "... no idea which delivery they mean": asked back
            items = [self._unsure(d) for d in items]
        items = _unordered(items, [self._repaired.span(c.start, c.end) for c in self._clauses])
        return settle(self.original, self.project, backend, items)

    def _unsure(self, item: Draft | Clarification) -> Draft | Clarification:
        """A task change the writer said they are not sure of, as the question it is."""
        task = getattr(item.change, "task", None) if isinstance(item, Draft) else None
        if not isinstance(item, Draft) or not isinstance(task, str):
            return item
        cands = self.linker.members(task)
        s, e = item.span
        said = describe(item.change, self.project)
        return Clarification(
            question=f"The message is not sure which task is meant: is it {said}?",
            span=item.span,
            text=self.original[s:e],
            candidates=cands,
            about="task",
        )

    def _recaps(self) -> list[tuple[int, int]]:
        """Sentences that say again what was said ("as mentioned", "to confirm", "final:")."""
        sentences: dict[int, list[Clause]] = {}
        for c in self._clauses:
            sentences.setdefault(c.sentence, []).append(c)
        out: list[tuple[int, int]] = []
        for clauses in sentences.values():
            s, e = clauses[0].start, clauses[-1].end
            if _RECAP.search(self.text, s, e):
                out.append(self._repaired.span(s, e))
        return out


def _once(
    items: list[Draft | Clarification],
    recaps: Sequence[tuple[int, int]] = (),
    quoted: Sequence[tuple[int, int]] = (),
) -> list[Draft | Clarification]:
    """Each change once, as last said: a change read twice from one phrase, or said again
    where the text says it repeats itself (``recaps``: "as mentioned", "a reminder", "ok
    final: ..."), or said both in a quote and outside it (``quoted``: a forwarded mail and
    its summary), is one; a task's amount said again with another value ("frames 2h late ...
    only 1h late now") is the later one. A repeat not marked as one counts twice, as in the
    paper's narratives; robot counts add up."""
    out: list[Draft | Clarification] = []
    for item in items:
        if isinstance(item, Draft):
            key = _amount_of(item.change)
            adds = isinstance(item.change, RobotCount)

            def echoed(d: Draft, item: Draft = item) -> bool:
                return _overlap(d, item) or _inside(d, quoted) != _inside(item, quoted)

            out = [
                d
                for d in out
                if not (
                    isinstance(d, Draft)
                    and (
                        (
                            _same(d.change) == _same(item.change)
                            and not adds
                            and (echoed(d) or _inside(item, recaps))
                        )
                        or (
                            key is not None
                            and _amount_of(d.change) == key
                            and _same(d.change) != _same(item.change)
                        )
                        or (adds and d.change == item.change and echoed(d))
                    )
                )
            ]
        out.append(item)
    return out


def _named_once(items: list[Draft | Clarification], text: str) -> list[Draft | Clarification]:
    """A robot named by its id and said down twice ("08:10 R2-1 hydraulic leak ... R2-1 out
    for rest of day") is one robot down once: one machine cannot fail twice over."""
    seen: set[str] = set()
    out: list[Draft | Clarification] = []
    for item in items:
        if isinstance(item, Draft) and isinstance(item.change, RobotDown | RobotUp):
            rid = item.change.robot
            key = f"{type(item.change).__name__}:{rid}"
            if key in seen and re.search(rf"(?<![\w-]){re.escape(rid.lower())}(?![\w-])", text):
                continue
            seen.add(key)
        out.append(item)
    return out


def _unordered(
    items: list[Draft | Clarification], clauses: Sequence[tuple[int, int]]
) -> list[Draft | Clarification]:
    """Without a conflict read in the very clause that orders the same two tasks ("drilling
    must be done before the frames go in - the rig needs the same platform"): it gives the
    reason for the order. Said on its own elsewhere, a conflict stays (as in the paper)."""

    def clause_of(d: Draft) -> int:
        return next((k for k, (s, e) in enumerate(clauses) if s <= d.span[0] < e), -1)

    ordered = {
        (frozenset((d.change.task, d.change.successor)), clause_of(d))
        for d in items
        if isinstance(d, Draft) and isinstance(d.change, AddDependency)
    }
    return [
        d
        for d in items
        if not (
            isinstance(d, Draft)
            and isinstance(d.change, AddConflict)
            and (frozenset(d.change.tasks), clause_of(d)) in ordered
        )
    ]


def _inside(d: Draft, spans: Sequence[tuple[int, int]]) -> bool:
    return any(s <= d.span[0] and d.span[1] <= e for s, e in spans)


def _overlap(a: Draft, b: Draft) -> bool:
    return a.span[0] < b.span[1] and b.span[0] < a.span[1]


def _amount_of(change: Change) -> tuple[str, ...] | None:
    """What a change sets an amount of (a task's length, delay, earliest start, deadline)."""
    if isinstance(change, SetDuration | ShiftStart | SetEarliestStart | SetDeadline):
        return _subject_of(change)
    return None


def interpret_rules(text: str, project: Project) -> Interpretation:
    """Read ``text`` against ``project`` with the deterministic rules."""
    reader = _Reader(text, project)
    reader.run()
    return reader.result("rules")
