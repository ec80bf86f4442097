"""A second reading for a clause the cue patterns left empty: the kind from what it holds.

The cue patterns need a known phrase ("delayed by", "will take"). People write phrasings no
pattern has seen ("has been re-estimated: 90 min", "went back to the depot", "must be kept
apart in time"). Here the kind of change is decided from the combination of what the clause
names (tasks, robots), the quantity it gives (a duration, an hour of the plan, a factor)
and broad word classes (delay, early, duration, deadline, start, order, together, robot
down / added / back), matched by stem and with one typo allowed. The result is ordinary
cues, so the arguments are found and checked as for any other cue.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from functools import lru_cache

from rapidfuzz.distance import OSA

from sitetwin.nl.cue_base import AT_PLACE, Cue, Kind
from sitetwin.nl.keys import slip
from sitetwin.nl.mentions import RobotMention, TaskMention
from sitetwin.nl.numbers import (
    DURATION,
    FACTOR,
    NUMBER,
    TIMEPOINT,
    compiled,
    parse_duration,
    parse_factor,
    parse_number,
    parse_timepoint,
)
from sitetwin.nl.text import Token, stem, tokenize

__all__ = ["fallback_cues", "fallback_words", "per_item"]

_CLASSES: dict[str, str] = {
    "delay": "late later delay delayed behind postpone postponed push pushed slip slipped "
    "defer deferred hold held overdue lag lagging overran overrun eta wait waiting setback "
    "stuck pushback retard retarded",
    "early": "early earlier sooner ahead forward advance advanced anticipated anticipate",
    "more": "more longer extra additional slower overtime",
    "less": "less shorter quicker faster fewer saves saving",
    "duration": "take takes taking took last lasts need needs run runs estimate estimated "
    "re-estimated reestimated duration allow budget require requires long will now instead "
    "rather realistically",
    "deadline": "by finish finished done complete completed deadline latest ready wrapped end",
    "start": "start starts starting begin begins kick earliest from before b4 until till "
    "after commence",
    "order": "before b4 after until till once first then prior precede precedes "
    "wait waits waiting depend depends dependent prerequisite sequence",
    "together": "same parallel together overlap overlapping simultaneous simultaneously "
    "concurrent concurrently apart clash clashing alongside",
    "sharing": "share shares sharing shared",
    "down": "down broken broke dead offline fault faulty failed failure lost fewer removed "
    "withdrawn out depot workshop repair maintenance battery flat died crashed unavailable "
    "missing gone calibration charging service servicing tyre tire puncture "
    "decommissioned recalled leak leaking reduced decreased clogged jammed cracked "
    "tripped seized overheated",
    "added": "more extra additional another new arrived arriving arrive added joined rented "
    "hired loan borrowed delivered commissioned coming got gets received showed plus augmented "
    "reinforced expanded increased",
    "back": "back fixed repaired returned restored online operational again",
}
_NEGATION = re.compile(
    r"\b(?:not|never|no|nothing|isn't|aren't|wasn't|won't|doesn't|don't|can't|cannot|cant)\b"
)
_RELEASE = re.compile(r"\b(?:no\s+longer|anymore|any\s+more|not\s+any\s+longer)\b")
_TO_DEPOT = re.compile(
    r"\b(?:back|returned)\s+to\s+(?:the\s+)?(?:depot|yard|shop|workshop|store|base|vendor)"
)
_BACK_UP = re.compile(r"\bback\s+(?:up|online|in|on|from|to\s+work|again)\b|\bfixed|\brepaired")
_CALL_BACK = re.compile(r"\b(?:call|ring|phone|text|get)\s+(?:you|me|him|her|them|us)\s+back\b")
_INSTEAD = re.compile(r"\b(?:instead\s+of|rather\s+than|not|vs\.?|versus|from)\s*$")
_TOTAL = re.compile(r"\s+(?:total|in\s+total|overall|all\s+in|altogether)\b")
_PLUS = re.compile(r"(?:^|[\s(])(?:(\+)\s?|(-))$")
"""A sign on an amount ("+1h", "-30 min"); a spaced dash ("quick - 45 min") is not one."""


@lru_cache(maxsize=1)
def _stems() -> dict[str, frozenset[str]]:
    return {name: frozenset(stem(w) for w in words.split()) for name, words in _CLASSES.items()}


@lru_cache(maxsize=4096)
def _classes_of(word: str) -> frozenset[str]:
    """The word classes a word is in: by stem, or one edit from a long class word."""
    s = stem(word)
    found = {name for name, stems in _stems().items() if s in stems}
    if found or len(word) < 6:
        return frozenset(found)
    for name, words in _CLASSES.items():
        if any(
            w[0] == word[0]
            and len(w) >= 6
            and OSA.distance(word, w, score_cutoff=1) <= 1
            and slip(word, w)
            for w in words.split()
        ):
            found.add(name)
    return frozenset(found)


def fallback_words() -> frozenset[str]:
    """The class words (for the spelling repair's vocabulary)."""
    return frozenset(w for words in _CLASSES.values() for w in words.split() if w.isalpha())


_WISH = re.compile(
    r"\b(?:need|needs|want|wants|request|requested|order|ordered|tomorrow|next|will|going\s+to"
    r"|could|should|would|hope|hoping|maybe|might|asked)\b"
)
_HERE = re.compile(r"\b(?:here|arrived|on\s+site|today|delivered|this\s+morning|just)\b")
_BY_N = re.compile(rf"\bby\s+(?P<n>{NUMBER})(?:\s+(?:units?|robots?|bots?|machines?))?(?![\w-])")
_UNITS_MORE = re.compile(
    rf"\b(?:by\s+)?(?P<n>{NUMBER})\s+(?:additional|extra|more|new|further)\s+"
    r"(?:units?|robots?|bots?|machines?)\b"
)
_FEWER = re.compile(
    rf"\b(?P<n>{NUMBER})\s+(?:[a-z-]+\s+){{0,4}}?(?:fewer|less)\b(?!\s+than)"
    rf"|\bminus\s+(?P<m>{NUMBER})\b"
)
"""How many fewer: "two fewer sprayers", "one cargo robot less"."""
_LINKED = re.compile(
    r"\b(?:no\s+longer|not|aren't|isn't)\s+(?:\w+\s+)?(?:linked|tied|connected|coupled|dependent)"
    r"|\bindependent(?:ly)?\b"
)
_GO_AHEAD = re.compile(r"\b(?:may|can|could)\s+(?:now\s+)?(?:go\s+ahead|start|begin|proceed|run)\b")
_B4 = re.compile(r"\bb4\b")
_FINE = re.compile(
    r"\b(?:fine|ok|okay|good\s+to\s+go|nominal|no\s+(?:issues?|problems?|downtime)|on\s+(?:time|track"
    r"|schedule)|as\s+planned|at\s+100(?=\s*%)|still\s+(?:working|running|going)|running\s+slow(?:er)?|slower"
    r"|(?:swap|swapped|change|replacement|service|repairs?)\s+(?:is\s+|was\s+)?(?:done|complete|completed"
    r"|finished))\b"
)


def _found(text: str, start: int, end: int) -> dict[str, list[Token]]:
    out: dict[str, list[Token]] = {}
    for tok in tokenize(text, start, end):
        if tok.text == "hold" and re.match(r"\s+on\b", text[tok.end : tok.end + 4]):
            continue  # "hold on - okay -": a pause, not a hold-up
        for name in _classes_of(tok.text):
            out.setdefault(name, []).append(tok)
    for m in _B4.finditer(text, start, end):  # "b4" is two tokens to ``tokenize``
        for name in ("order", "start"):
            out.setdefault(name, []).append(Token("before", m.start(), m.end()))
            out[name].sort(key=lambda t: t.start)
    return out


def _negated_before(text: str, start: int, pos: int) -> bool:
    words = text[start:pos].split()[-3:]
    return bool(_NEGATION.search(" ".join(words)))


def fallback_cues(
    text: str,
    start: int,
    end: int,
    tasks: Sequence[TaskMention],
    robots: Sequence[RobotMention],
) -> list[Cue]:
    """Cues for ``text[start:end]`` decided from its contents; empty if nothing fits."""
    words = _found(text, start, end)
    if robots:
        cues = _robot_cues(text, start, end, _of_robots(text, words, robots))
        if cues or not tasks:
            return cues
    ids = {t for m in tasks for t in (m.targets or m.candidates[:1])}
    times = list(compiled(TIMEPOINT).finditer(text, start, end))
    factors = list(compiled(FACTOR).finditer(text, start, end))
    durations = [
        m
        for m in compiled(DURATION).finditer(text, start, end)
        if not any(t.start() <= m.start() < t.end() for t in times)
    ]
    if len(ids) >= 2 and not (times or factors or durations):
        return _pair_cues(text, start, end, tasks, words)
    if factors:
        f = factors[0]
        value = parse_factor(f.group())
        return [] if value is None else [Cue(Kind.DURATION_FACTOR, f.start(), f.end(), value)]
    if times:
        return _time_cues(text, start, times[0], words)
    if durations:
        return _duration_cues(text, start, end, durations, words)
    return []


_PARTICLE = re.compile(
    r"\b(?:carr(?:y|ied|ies|ying)|clean(?:ed|s|ing)?|sort(?:ed|s|ing)?|work(?:ed|s|ing)?"
    r"|figur(?:e|ed|es|ing)|check(?:ed|s|ing)?|help(?:ed|s|ing)?|find|found|point(?:ed)?"
    r"|roll(?:ed|s|ing)?|fill(?:ed|s|ing)?|ironed|lay|laid|set|try|tried|while|when|whenever"
    r"|once)\s+(?:\w+\s+){0,4}?$"
)
"""Before an "out" that is no fault: "carried out", "cleaned out", "while the bot is out"."""
_JOIN = re.compile(r"\b(?:so|because|as|since|and|but|while|which|meaning)\b|[,;]")
_THOSE = re.compile(r"\s+(?:\w+\s+)?(?:of\s+)?(?:those|these|them|ones?)\b")
_BESIDE = frozenset(
    {"get", "got", "gets", "getting", "new", "extra", "additional", "another", "more", "plus"}
)
"""Added words that say so only of a robot right after them ("got a second sprayer"), not
of a thing ("the sprayer is getting half the flow", "the new thicker paint")."""


def _of_robots(
    text: str, words: dict[str, list[Token]], robots: Sequence[RobotMention]
) -> dict[str, list[Token]]:
    """The class words that can be said of the robots named: an added word next to no robot,
    a particle "out", are dropped."""

    def beside(t: Token) -> bool:
        if _THOSE.match(text, t.end):  # "we got two more of those"
            return True
        return any(
            r.start <= t.start <= r.end + 1  # inside it, or right after ("a cart got ...")
            or (0 <= r.start - t.end <= 30 and "." not in text[t.end : r.start])
            for r in robots
        )

    def fault(t: Token) -> bool:
        if t.text != "out":
            return True
        return not _PARTICLE.search(text, max(0, t.start - 60), t.start)

    def own(t: Token) -> bool:  # "the goods lift is out *so* the cart has to ...": the lift's
        first = min((r.start for r in robots), default=t.start)
        return t.start >= first or not _JOIN.search(text, t.end, first)

    out = {k: [t for t in v if own(t)] for k, v in words.items()}
    out["added"] = [t for t in out.get("added", []) if t.text not in _BESIDE or beside(t)]
    out["down"] = [t for t in out.get("down", []) if fault(t)]
    downs = {t.end for t in out["down"]}
    out["back"] = [  # "the nozzle clogged again": down again, not back
        t
        for t in out.get("back", [])
        if not (t.text == "again" and any(0 <= t.start - e <= 2 for e in downs))
    ]
    return {k: v for k, v in out.items() if v}


_FROM_PLACE = re.compile(r"\b(?:from|off|out\s+of)\s+(?:the\s+|our\s+|a\s+)?$")
_AT_PLACE = re.compile(AT_PLACE)
_CHARGED = frozenset({"charged", "serviced", "repaired", "calibrated"})


def _down(text: str, start: int, tok: Token) -> bool:
    """A down word that says so: not "charged" (done), not "*from the* depot" (arriving)."""
    if tok.text in _CHARGED or (tok.text == "down" and _AT_PLACE.match(text, tok.end)):
        return False
    return not _FROM_PLACE.search(text, start, tok.start)


def _robot_cues(text: str, start: int, end: int, words: dict[str, list[Token]]) -> list[Cue]:
    body = text[start:end]
    if _FINE.search(body) or _CALL_BACK.search(body):
        return []
    if m := _TO_DEPOT.search(body):
        return [Cue(Kind.ROBOT_DOWN, start + m.start(), start + m.end())]
    if (m2 := _BACK_UP.search(body)) and "down" not in words:
        return [Cue(Kind.ROBOT_BACK, start + m2.start(), start + m2.end())]
    if (
        (by := _BY_N.search(body))
        and "down" in words
        and not _negated_before(text, start, by.start())
    ):
        n = parse_number(by.group("n"))  # "the number of sprayers has been reduced by one"
        if n is not None and n >= 1 and n == int(n):
            tok = words["down"][0]
            return [Cue(Kind.ROBOT_DOWN, tok.start, tok.end, float(n))]
    if m3 := _FEWER.search(body):  # "we have two fewer sprayers", "minus one cargo robot"
        n = parse_number(m3.group("n") or m3.group("m"))
        if n is not None and n >= 1 and n == int(n):
            return [Cue(Kind.ROBOT_DOWN, start + m3.start(), start + m3.end(), float(n))]
    words = {**words, "down": [t for t in words.get("down", []) if _down(text, start, t)]}
    for name, kind in (("down", Kind.ROBOT_DOWN), ("back", Kind.ROBOT_BACK)):
        if words.get(name) and not (name == "down" and "back" in words):
            tok = words[name][0]
            if not _negated_before(text, start, tok.start):
                return [Cue(kind, tok.start, tok.end)]
    if "added" in words and not (_WISH.search(body) and not _HERE.search(body)):
        tok = words["added"][0]
        if not _negated_before(text, start, tok.start):
            more = _UNITS_MORE.search(body) or _BY_N.search(body)  # "augmented by one unit"
            n = parse_number(more.group("n")) if more else None
            value = float(n) if n is not None and n >= 1 and n == int(n) else None
            return [Cue(Kind.ROBOT_ADDED, tok.start, tok.end, value, strong=True)]
    return []


_NOUN_AFTER = re.compile(r"\s+(?!then\b|and\b|before\b|so\b|of\b|please\b|thing\b)[a-z]")


def _ordinal(text: str, tok: Token) -> bool:
    """ "The *first* window set", "first floor": a count of things, not an order of work."""
    if tok.text != "first":
        return False
    before = text[max(0, tok.start - 5) : tok.start]
    return bool(re.search(r"\b(?:the|a|our|its|their)\s+$", before)) or bool(
        _NOUN_AFTER.match(text, tok.end)
    )


def _pair_cues(
    text: str,
    start: int,
    end: int,
    tasks: Sequence[TaskMention],
    words: dict[str, list[Token]],
) -> list[Cue]:
    body = text[start:end]
    if "together" in words:
        tok = words["together"][0]
        release = bool(re.search(r"\b(?:again|now\s+can|can\s+now|fine|ok|okay)\b", body))
        kind = Kind.CONFLICT_REMOVE if release and not _NEGATION.search(body) else Kind.CONFLICT_ADD
        return [Cue(kind, tok.start, tok.end)]
    if link := _LINKED.search(body):  # "X and Y are no longer linked"
        return [Cue(Kind.DEP_REMOVE_PAIR, start + link.start(), start + link.end())]
    words = {**words, "order": [t for t in words.get("order", []) if not _ordinal(text, t)]}
    if not words["order"]:
        del words["order"]
    if "order" not in words:
        if "sharing" in words:  # "share a crane": one at a time
            tok = words["sharing"][0]
            return [Cue(Kind.CONFLICT_ADD, tok.start, tok.end)]
        return []
    tok = words["order"][0]
    w = tok.text
    release = bool(_RELEASE.search(body)) or bool(
        re.search(r"\b(?:doesn't|don't|does\s+not|do\s+not|needn't)\s+(?:need|have)\b", body)
    )
    ahead = _GO_AHEAD.search(text, start, tok.start)  # "X may now go ahead before Y is done"
    if ahead and stem(w) in {"befor", "before"} and not _NEGATION.search(body):
        return [Cue(Kind.DEP_REMOVE, tok.start, tok.end)]
    kind = Kind.DEP_REMOVE if release else Kind.DEP_ADD
    left = [m for m in tasks if m.end <= tok.start]
    if not left:  # "once the wiring is done, paint": the first named is the predecessor
        first = min(tasks, key=lambda m: m.start)
        if first.start - tok.end > 6:  # "after a walk-round with the subs, we found ..."
            return []
        return [Cue(kind, first.end, first.end, pred_first=True)]
    negated = bool(_NEGATION.search(text[start : tok.start])) or bool(
        re.search(r"\b(?:can't|cannot|cant|mustn't|nobody|no\s+one)\b", text[start : tok.start])
    )
    if stem(w) in {stem(x) for x in ("before", "b4", "prior", "ahead", "first", "then", "precede")}:
        pred_first = not negated
    else:  # after, until, once, wait, depends: the one named after it comes first
        pred_first = False
    return [Cue(kind, tok.start, tok.end, pred_first=pred_first)]


_BY = re.compile(
    r"\b(?:by|deadline|latest|no\s+later\s+than|(?:finish|finished|done|complete|completed"
    r"|end|ends|wrap\s+up|wrapped\s+up)\s+at)\s+(?:the\s+)?$"
)
_UNTIL = re.compile(r"\b(?:until|till|before|b4|earlier\s+than|prior\s+to)\s+(?:the\s+)?$")
_FROM = re.compile(r"\b(?:after|from|at|earliest|start(?:s|ing)?|begin(?:s|ning)?)\s+(?:the\s+)?$")
_CANT = re.compile(r"\b(?:can't|cannot|cant|won't|not|no|nobody|never|mustn't|shouldn't)\b")
_ARRIVES = re.compile(r"\b(?:earliest|arriv\w*|available|not\s+before)\b")


def _time_cues(
    text: str, start: int, time: re.Match[str], words: dict[str, list[Token]]
) -> list[Cue]:
    """ "Done by hour 5" is a deadline; "can't start before hour 2", "from hour 3" a start."""
    value = parse_timepoint(time.group())
    if value is None:
        return []
    before = text[max(start, time.start() - 30) : time.start()]
    lead = text[start : time.start()]
    kind: Kind | None = None
    if _BY.search(before):
        kind = Kind.DEADLINE
    elif _UNTIL.search(before):  # "not until hour 3" / "must finish before hour 6"
        kind = Kind.EARLIEST if _CANT.search(lead) else Kind.DEADLINE
    elif _FROM.search(before) or _ARRIVES.search(text, start, time.end() + 12):
        kind = Kind.EARLIEST
    elif "deadline" in words:
        kind = Kind.DEADLINE
    return [] if kind is None else [Cue(kind, time.start(), time.end(), value)]


_BREAK = re.compile(r"[,:;]|\s-+\s")
_ELAPSED = re.compile(r"\s+(?:in|so\s+far|gone|done|down)\b(?=\s*(?:$|[,.;!]|and\b|halfway\b))")
"""After an amount of time already spent: "1hr in", "two hours so far"."""
_EACH_BEFORE = re.compile(r"\b\d+\s+[a-z]+,?\s+(?:each|every\s+one)\s+(?:\w+\s+)?$")
_EACH_AFTER = re.compile(
    r"\s*per\s+(?!hour|set\b|sets\b|task\b|job\b|the\b|our\b|their\b|his\b|her\b|my\b)[a-z]+\b"
)


def per_item(text: str, start: int, end: int) -> bool:
    """An amount said per piece ("20 holes, each takes 2 minutes", "5 min per pane"): not
    the length of the task (but "X and Y take 3 hours each" is each task's)."""
    return bool(
        _EACH_BEFORE.search(text, max(0, start - 30), start) or _EACH_AFTER.match(text, end)
    )


def _duration_cues(
    text: str,
    start: int,
    end: int,
    durations: Sequence[re.Match[str]],
    words: dict[str, list[Token]],
) -> list[Cue]:
    # "3 hrs not 2", "45 mins instead of 30": the amount not negated is the new one
    chosen = durations[0]
    for m in durations:
        if not _INSTEAD.search(text[start : m.start()]):
            chosen = m
            break
    d = parse_duration(chosen.group())
    if d is None or d.hours <= 0 or per_item(text, chosen.start(), chosen.end()):
        return []
    if _ELAPSED.match(text, chosen.end()):  # "wiring 1hr in, halfway there": time spent so far
        return []
    s, e = chosen.start(), chosen.end()
    sign = _PLUS.search(text[start:s])
    if sign:
        return [Cue(Kind.SHIFT, s, e, d.hours if sign.group(1) else -d.hours)]

    def said(name: str) -> bool:
        return any(not _negated_before(text, start, t.start) for t in words.get(name, []))

    if any(_negated_before(text, start, t.start) for t in words.get("duration", [])):
        return []  # "drilling won't take 2 hours"
    if said("early"):
        return [Cue(Kind.SHIFT, s, e, -d.hours)]
    if said("delay") and not any(_negated_before(text, start, t.start) for t in words["delay"]):
        return [Cue(Kind.SHIFT, s, e, d.hours)]

    def near(name: str) -> bool:  # "45 mins longer", "an extra 15 minutes", not "extra panels"
        return any(  # "will take longer, about 3 hours": the new length, said after a break
            (s - 14 <= t.start < s and not _BREAK.search(text, t.end, s))
            or (t.end <= e + 12 and text[e : t.start].isspace())
            for t in words.get(name, [])
        )

    if _TOTAL.match(text, e):  # "was quick - 45 min total": the new length
        return [Cue(Kind.DURATION, s, e, d.hours)]
    if near("more") or d.extra:
        return [Cue(Kind.DURATION_DELTA, s, e, d.hours)]
    if near("less"):
        return [Cue(Kind.DURATION_DELTA, s, e, -d.hours)]
    if "delay" in words or re.search(r"\bon\s+(?:time|schedule|track)\b", text[start:end]):
        return []
    return [Cue(Kind.DURATION, s, e, d.hours)]
