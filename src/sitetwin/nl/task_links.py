"""Task mentions: chunks of catalogue words, decided against task names, copies, joins."""

from __future__ import annotations

import re
from collections.abc import Sequence

from sitetwin.nl.lexicon import (
    DETERMINERS,
    GAP_WORDS,
    GENERIC,
    PREPOSITIONS,
)
from sitetwin.nl.link_index import Group, LinkIndex, Word, words_of
from sitetwin.nl.mentions import TaskMention
from sitetwin.nl.numbers import DURATION, NUMBER, parse_number, parse_ordinal
from sitetwin.nl.text import canon

__all__ = ["TaskLinks"]

_AUXILIARIES = re.compile(
    r"\s+(?:(?:must|will|shall|should|can|could|would|has|have|had|is|are|was|were|be|been"
    r"|being|to|get|got|gets|need|needs|now|still|also|all|both)\s+)+"
)
_TAKES_TO = re.compile(
    r"\s+(?:(?:will|would|should|could|may|might|now|still|also|is|are|going|gonna|to)\s+)*"
    r"(?:take|takes|took|need|needs|needed|require|requires)\s+"
    rf"(?:(?:only|about|around|roughly|approx)\s+)?{DURATION}\s+(?:each\s+)?to\s+"
)
"""Between a thing and its verb: "the second set of windows takes 45 min to *install*"."""
_OF = re.compile(r"\s*(?:of|for|from|in)?\s*(?:the\s+)?")
_COPY_BEFORE = re.compile(
    r"(?:\b(?P<q>both|all|each|every)\s+(?:of\s+)?(?:the\s+)?(?:" + NUMBER + r"\s+)?"
    r"|\bthe\s+(?P<o>first|second|third|fourth|fifth|sixth|\d+(?:st|nd|rd|th)|other|last)\s+"
    r"(?:one\s+of\s+the\s+)?"
    r"|(?<![\w'])(?P<b>second|third|fourth|fifth|sixth|2nd|3rd|[4-9]th)\s+)$"
)


_GOES_IN = re.compile(r"\s+(?:go|goes|went|going|gone|are|is|get|gets|got)\s+(?:put\s+)?in\b")
"""After a thing: it is installed ("before the first frames go in")."""
_THOSE = re.compile(r"\b(?:those|these)\s+$")
_THOSE_IN = re.compile(r"\b(?:those|these)\b")
"""Before a name that points back: "installing *those* windows" (the set just said)."""
_NAMED_AS_WORK = re.compile(r"\s+(?:task|job|work|activity|step|thing)s?\b")


_SETS = r"(?:sets?|series|lots?|batch(?:es)?)"
"""Words for a set of copies: "set", and "series", "lot", "batch" as others write it."""
_SET = re.compile(
    rf"\b(?:(?P<o>first|second|third|last|1st|2nd|3rd|\d+th)[\s-]+(?:(?P<w>\w+)[\s-]+)?{_SETS}\b"
    rf"|{_SETS}\s+(?:no\.?\s*|number\s+|#)?(?P<n>\d+|one|two|three)\b"
    rf"(?!\s+(?:and|&|\+)\s+(?:{_SETS}\s+)?(?:2|two)\b)"
    rf"|(?P<all>(?:both|all|each)\s+(?:of\s+the\s+)?(?:(?P<w2>\w+)\s+)?(?:sets|series|lots|batches)"
    rf"|{_SETS}\s+(?:1|one)\s+(?:and|&|\+)\s+(?:{_SETS}\s+)?(?:2|two))\b)"
)
"""A set of copies ("the second window set", "set 2", "both sets", "the second series"):
not a task word."""

_NEXT_WORD = re.compile(r"[\s:,-]+([a-z]+)")
_AUX = frozenset({"are", "is", "were", "was", "get", "got", "been", "being", "be"})

_SET_GAP = re.compile(
    rf"\s+{_SETS}(?:\s+(?:no\.?\s*|number\s+|#)?(?:\d+|one|two|three))?\s*[:,-]?\s+"
    rf"|\s+(?:on|of|for|in)\s+(?:the\s+)?(?:first|second|third|last|1st|2nd|3rd|other)\s+"
    rf"{_SETS}\s+of\s+(?:the\s+)?"
)
"""A set said between a thing and its verb ("2nd window set install", "Windows set 2:
install") or between the verb and the thing ("the installation on the second set of
windows"): the two are one task."""


_TIME_SLOT = re.compile(
    r"\b(?:noise|quiet|delivery|time|access|weather|booking|crane|hoist|lift|shutdown|outage"
    r"|energi[sz]ation|working|inspection|possession)\s+(?P<w>windows?)\b"
)
"""A slot of time ("the noise window", "delivery window moved"): its *window* is no window."""


def _predicate(chunk: list[Word]) -> bool:
    """A chunk ending in a past participle ("installation moved") may end in its verb."""
    last = chunk[-1].token.text
    return len(chunk) > 1 and last.endswith("ed") and len(last) > 4


class TaskLinks(LinkIndex):
    """Finds the tasks a stretch of text names."""

    def tasks(
        self, text: str, start: int, end: int, masked: Sequence[tuple[int, int]] = ()
    ) -> list[TaskMention]:
        """Task mentions in ``text[start:end]`` (normalised text), in order."""
        found: list[TaskMention] = []
        taken: list[tuple[int, int]] = [
            *masked,
            *self._set_spans(text, start, end),
            *(m.span("w") for m in _TIME_SLOT.finditer(text, start, end)),
        ]
        for tid, pattern in self._task_ids:
            for m in pattern.finditer(text, start, end):
                if any(s < m.end() and m.start() < e for s, e in taken):
                    continue
                taken.append((m.start(), m.end()))
                found.append(TaskMention(m.start(), m.end(), (tid,), (tid,), 1.0))
        sets = self._set_spans(text, start, end)
        for chunk in self._chunks(text, start, end, taken, sets):
            mention = self._link_chunk(text, start, chunk)
            if mention is not None and mention.ambiguous and _predicate(chunk):
                # "the window installation *moved* to hour 6": the verb is not in the name
                shorter = self._link_chunk(text, start, chunk[:-1])
                mention = shorter if shorter is not None and not shorter.ambiguous else mention
            if mention is not None:
                found.append(mention)
        found.sort(key=lambda m: m.start)
        return self._settle(self._join(text, start, found))

    def _set_spans(self, text: str, start: int, end: int) -> list[tuple[int, int]]:
        """Where sets are said; a thing inside one stays a word when a verb of work follows
        ("the 2nd *window* set install"), not when the set only says which copy ("the frame
        installation for the second window set")."""
        out: list[tuple[int, int]] = []
        for m in _SET.finditer(text, start, end):
            nxt = _NEXT_WORD.match(text, m.end(), end)
            if nxt is not None and nxt.group(1) in _AUX:  # "both window sets *are* installed"
                nxt = _NEXT_WORD.match(text, nxt.end(), end)
            w = "w" if m.group("w") is not None else "w2"
            if m.group(w) is None or nxt is None or canon(nxt.group(1)) not in self.verb_canons:
                out.append(m.span())
            else:
                out += [(m.start(), m.start(w)), (m.end(w), m.end())]
        return out

    def _chunks(
        self,
        text: str,
        start: int,
        end: int,
        masked: Sequence[tuple[int, int]],
        sets: Sequence[tuple[int, int]] = (),
    ) -> list[list[Word]]:
        """Runs of task words; a set said inside a name ("install of the 2nd set frames")
        does not break it."""
        chunks: list[list[Word]] = []
        current: list[Word] = []
        gap_ok = False
        last_end = start
        for tok, word in self._words_in(text, start, end, masked):
            if any(a <= tok.start < b for a, b in sets):
                continue
            between = "".join(
                ch
                for k, ch in enumerate(text[last_end : tok.start], start=last_end)
                if not any(a <= k < b for a, b in sets)
            )
            joined = (
                current
                and gap_ok
                and re.fullmatch(r"[\s'-]*", between) is not None
                and not re.search(r"\s-+\s", between)  # "the conduit delivery - material"
            )
            if word is not None and any(c in self._task_vocab for c in word.canons):
                if not joined and current:
                    chunks.append(current)
                    current = []
                current.append(word)
                gap_ok = True
            elif tok.text in GAP_WORDS and current and joined:
                gap_ok = True
            else:
                if current:
                    chunks.append(current)
                current = []
                gap_ok = False
            last_end = tok.end
        if current:
            chunks.append(current)
        return chunks

    def _link_chunk(self, text: str, clause_start: int, chunk: list[Word]) -> TaskMention | None:
        cs = {c for w in chunk for c in w.canons if c in self._task_vocab}
        if not cs - GENERIC:
            return None
        fuzzy = min(w.score for w in chunk)
        surfaces = {w.token.text for w in chunk}
        for tier in ("primary", "secondary"):
            decision = self._decide(cs, surfaces, tier)
            if decision is not None:
                keys, conf = decision
                break
        else:
            return None
        s, e = chunk[0].token.start, chunk[-1].token.end
        cands = tuple(self._groups[k].members[0] for k in keys)
        targets: tuple[str, ...] = ()
        if len(keys) == 1:
            targets, s = self._copies(text, clause_start, s, e, self._groups[keys[0]])
        modifier = self._is_modifier(text, clause_start, s)
        return TaskMention(s, e, cands, targets, round(conf * fuzzy, 3), modifier, frozenset(cs))

    def _decide(
        self, cs: set[str], surfaces: set[str], tier: str
    ) -> tuple[list[str], float] | None:
        """Groups a chunk's words fit: exact name > only name containing them > best cover."""
        full: list[tuple[int, str, bool]] = []
        exact: list[str] = []
        partial: list[tuple[float, str]] = []
        verbs = cs & self.verb_canons
        for key, g in self._groups.items():
            variants = g.primary if tier == "primary" else g.secondary
            best_missing: int | None = None
            cover = 0.0
            for v in variants:
                kv = set(v)
                if not (cs & kv) - GENERIC:
                    continue
                said = sum(self._weight.get(c, 1.0) for c in cs & kv)
                if verbs and kv & self.verb_canons and not verbs & kv:
                    said /= 2  # "the HVAC ducts' delivery" is a move, not the install
                cover = max(cover, said)
                if cs <= kv:
                    missing = len(kv - cs - GENERIC)
                    if (cs - GENERIC) == (kv - GENERIC):
                        exact.append(key)
                    if best_missing is None or missing < best_missing:
                        best_missing = missing
            if best_missing is not None:
                literal = surfaces <= g.surfaces
                full.append((best_missing, key, literal))
            elif cover:
                partial.append((cover, key))
        exact = list(dict.fromkeys(exact))
        if len(exact) == 1:
            return exact, 1.0
        if exact:
            return exact, 0.0
        if len(full) == 1:
            return [full[0][1]], 0.9
        if full:
            full.sort()
            as_written = [k for _, k, lit in full if lit]
            if len(as_written) == 1:
                return as_written, 0.85
            return [k for _, k, _ in full], 0.0
        if partial:
            partial.sort(key=lambda ck: -ck[0])
            if len(partial) == 1 or partial[0][0] > 1.5 * partial[1][0]:
                return [partial[0][1]], 0.7
            top = partial[0][0]
            return [k for c, k in partial if c >= top / 1.5], 0.0
        return None

    def _copies(
        self, text: str, clause_start: int, s: int, e: int, g: Group
    ) -> tuple[tuple[str, ...], int]:
        """Which copies a mention means, and where the mention starts ("*both* window ...").

        The original unless the text says "both", "all", "each", "the second", ...
        """
        m = _COPY_BEFORE.search(text[clause_start:s])
        q_start = clause_start + m.start() if m else s
        those = _THOSE.search(text, max(0, s - 8), s) or _THOSE_IN.search(text, s, e)
        said = self._set_said_before(text, s, g) if m is None and those else ()
        if len(g.members) > 1 and said:  # "installing *those* windows": the set just said
            return said, s
        if (
            m is None
            and len(g.members) > 1
            and (copy := self._set_copy(text, clause_start, e, g, s))
        ):
            return copy, s
        if m and m.group("q"):
            coordination = m.group("q") == "both" and re.match(r"\s*(?:,|and\b)", text[e:])
            if not coordination:
                return tuple(g.members), q_start
        if m and (m.group("o") or m.group("b")):  # "the 2nd frame install", "second delivery"
            word = m.group("o") or m.group("b")
            if word == "last":
                return (g.members[-1],), q_start
            if word == "other":
                return ((g.members[1],) if len(g.members) == 2 else ()), q_start
            k = parse_ordinal(word)
            if k is not None and k <= len(g.members):
                return (g.members[k - 1],), q_start
            return (), q_start
        if g.key in self.project.tasks:
            return (g.key,), s
        return ((g.members[0],) if len(g.members) == 1 else ()), s

    def _set_said_before(self, text: str, s: int, g: Group) -> tuple[str, ...]:
        """The copy of the last set named before ``s`` in the text ("the glass for the second
        window set ..., and installing those windows")."""
        sets = list(_SET.finditer(text, 0, s))
        if not sets:
            return ()
        last = sets[-1]
        if last.group("all"):
            return tuple(g.members)
        word = last.group("o") or last.group("n") or ""
        k = parse_ordinal(word) if last.group("o") else parse_number(word)
        if word == "last":
            return (g.members[-1],)
        if k is None or not 1 <= k <= len(g.members) or k != int(k):
            return ()
        return (g.members[int(k) - 1],)

    def _installs(self, tid: str) -> bool:
        """The task's name starts with the verb "install" (or a word for it)."""
        words = [canon(w) for w in re.findall(r"[a-z]+", self.project.tasks[tid].label.lower())]
        return bool(words) and words[0] == canon("install")

    def _names_next(self, text: str, pos: int) -> bool:
        """The next word after ``pos`` is a task word."""
        m = re.match(r"\s*([a-z]+)", text[pos:])
        return m is not None and canon(m.group(1)) in self._task_vocab

    def set_copy(self, text: str, clause_start: int, tid: str, e: int) -> str | None:
        """The copy of ``tid``'s group a set said near ``e`` means, if one is said."""
        copy = self.set_copies(text, clause_start, tid, e)
        return copy[0] if len(copy) == 1 else None

    def set_copies(self, text: str, clause_start: int, tid: str, e: int) -> tuple[str, ...]:
        """The copies of ``tid``'s group a set said near ``e`` means ("both sets": all)."""
        return self._set_copy(text, clause_start, e, self._groups[self._group_of.get(tid, tid)])

    def _set_copy(
        self, text: str, clause_start: int, e: int, g: Group, s: int | None = None
    ) -> tuple[str, ...]:
        """ "The 2nd set frames", "frames for set 2", "applies to both sets": which copies."""
        stop = re.search(r"[.;\n]", text[e:])
        hi = e + (stop.start() if stop else len(text) - e)
        sets = list(_SET.finditer(text, clause_start, hi))
        if not sets:
            return ()
        # the nearest after the mention, else the last before it; a set said before another
        # task's words is that task's ("window 45 mins longer, second set frame +1h")
        after = [m for m in sets if m.start() >= e and not self._names_next(text, m.end())]
        before = [m for m in sets if m.start() < e]
        if not (after or before):
            return ()
        m = after[0] if after else before[-1]
        own = [b for b in before if s is not None and _OF.fullmatch(text, b.end(), s)]
        if own:  # "the second set of windows ... than the first set": its own set
            m = own[-1]
        if m.group("all"):
            return tuple(g.members)
        word = m.group("o") or m.group("n") or ""
        k = parse_ordinal(word) if m.group("o") else parse_number(word)
        if word == "last":
            return (g.members[-1],)
        if k is None or not 1 <= k <= len(g.members) or k != int(k):
            return ()
        return (g.members[int(k) - 1],)

    @staticmethod
    def _is_modifier(text: str, clause_start: int, s: int) -> bool:
        words = words_of(text[clause_start:s])
        while words and words[-1] in DETERMINERS:
            words.pop()
        return bool(words) and words[-1] in PREPOSITIONS

    def _join(self, text: str, clause_start: int, mentions: list[TaskMention]) -> list[TaskMention]:
        """Two open mentions split by a verb ("windows must be installed") may name one task."""
        out: list[TaskMention] = []
        for m in mentions:
            prev = out[-1] if out else None
            verb = (  # "... takes 45 min to install": the verb names the work, however clear
                prev is not None
                and m.words <= self.verb_canons
                and _TAKES_TO.fullmatch(text, prev.end, m.start) is not None
            )
            if (
                prev is not None
                and prev.ambiguous
                and (m.ambiguous or verb)
                and prev.words
                and m.words
                and (
                    _AUXILIARIES.fullmatch(text[prev.end : m.start])
                    or verb
                    or _SET_GAP.fullmatch(text, prev.end, m.start)
                )
            ):
                decision = self._decide(set(prev.words | m.words), set(), "primary")
                if decision is not None and len(decision[0]) == 1:
                    g = self._groups[decision[0][0]]
                    targets, s = self._copies(text, clause_start, prev.start, m.end, g)
                    out[-1] = TaskMention(
                        s,
                        m.end,
                        (g.members[0],),
                        targets,
                        round(0.85 * decision[1], 3),
                        prev.modifier,
                        prev.words | m.words,
                    )
                    continue
            out.append(m)
        return out

    def _settle(self, mentions: list[TaskMention]) -> list[TaskMention]:
        """An ambiguous mention next to one that settles it ("the wall will be drilled")."""
        resolved = {t for m in mentions for t in m.targets}
        out: list[TaskMention] = []
        for m in mentions:
            if m.ambiguous:
                fits = [c for c in m.candidates if c in resolved]
                if len(fits) == 1:
                    named = bool(set(m.words) - self.verb_canons - GENERIC)  # a thing, not a verb
                    m = TaskMention(
                        m.start, m.end, m.candidates, (fits[0],), 0.8, m.modifier, m.words, named
                    )
            out.append(m)
        return out

    def work(self, text: str, clause_start: int, m: TaskMention) -> TaskMention:
        """An ambiguous thing ("the window frames") is the work done on it, if one task
        does exactly that: of the fitting tasks that move nothing, the one whose name adds
        the fewest other words. "The window *task*" names no thing and stays a question."""
        nouns = set(m.words) - self.verb_canons - GENERIC
        if not m.ambiguous or not nouns or _NAMED_AS_WORK.match(text, m.end):
            return m
        fits = [
            (len(self.nouns(c) - nouns), c)
            for c in m.candidates
            if c not in self.transport and nouns <= self.nouns(c)
        ]
        best = [c for extra, c in fits if extra == min(fits)[0]] if fits else []
        if len(best) > 1 and _GOES_IN.match(text, m.end):  # "before the frames go in"
            best = [c for c in best if self._installs(c)] or best
        if len(best) != 1:
            return m
        group = self._groups[self._group_of[best[0]]]
        targets, s = self._copies(text, clause_start, m.start, m.end, group)
        if not targets:
            return m
        conf = round(0.8 * m.confidence if m.confidence else 0.8, 3)
        return TaskMention(s, m.end, m.candidates, targets, conf, m.modifier, m.words, True)

    # ---------------------------------------------------------------------------- robots
