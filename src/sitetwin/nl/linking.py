"""Catalogue linking: which tasks, robot types and robots a stretch of text names.

The index is built from the project itself (task names, descriptions and aliases; robot type
names, aliases and capabilities; capability descriptions), so linking works for any trade,
not only the paper's. A mention that fits several entries equally well is reported with all
of them as candidates and no target: the caller asks instead of guessing.
"""

from __future__ import annotations

import re
from collections import defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from functools import partial

from rapidfuzz import fuzz, process

from sitetwin.domain.models import Project
from sitetwin.nl.lexicon import (
    CAPABILITY_GENERIC,
    CAPABILITY_SYNONYMS,
    DETERMINERS,
    GAP_WORDS,
    GENERIC,
    NOT_TYPOS,
    PHRASE_END,
    PREPOSITIONS,
    STOP,
)
from sitetwin.nl.numbers import COUNT, NUMBER, Count, parse_count, parse_ordinal
from sitetwin.nl.text import Token, canon, tokenize

__all__ = ["Linker", "RobotMention", "TaskMention"]

_AUXILIARIES = re.compile(
    r"\s+(?:(?:must|will|shall|should|can|could|would|has|have|had|is|are|was|were|be|been"
    r"|being|to|get|got|gets|need|needs|now|still|also|all|both)\s+)+"
)
_FUZZY_CUTOFF = 82.0

_ROBOT_WORDS = ("robot", "bot")
_COUNT_BEFORE = re.compile(
    r"(?:\b(?P<more>another|an?\s+(?:extra|additional|further)|a\s+further)\s+(?=\S+\s))?"
    rf"(?:(?P<count>{COUNT})\s+)?(?:of\s+)?(?:(?:the|our|my|these|those|its|their)\s+)?"
    r"(?:(?P<add>more|additional|extra|new|spare|further|replacement|second|third|fourth"
    r"|fifth)\s+)?$"
)
_COPY_BEFORE = re.compile(
    r"(?:\b(?P<q>both|all|each|every)\s+(?:of\s+)?(?:the\s+)?(?:" + NUMBER + r"\s+)?"
    r"|\bthe\s+(?P<o>first|second|third|fourth|fifth|sixth|\d+(?:st|nd|rd|th)|other|last)\s+"
    r"(?:one\s+of\s+the\s+)?)$"
)


def _words(text: str) -> list[str]:
    return [t.text for t in tokenize(text.lower())]


def _canons(text: str) -> tuple[str, ...]:
    """The catalogue words of a name, without the little words between them."""
    return tuple(canon(w) for w in _words(text) if w not in STOP)


@dataclass(frozen=True, slots=True)
class TaskMention:
    """A stretch of text naming a task: what it may mean and what it is taken to mean."""

    start: int
    end: int
    candidates: tuple[str, ...]
    """Task ids that fit, best first (copies are represented by their original)."""
    targets: tuple[str, ...]
    """The task ids meant; empty when the mention is ambiguous."""
    confidence: float
    modifier: bool = False
    """Follows a preposition ("materials *for the duct installation*"): rarely the subject."""
    words: frozenset[str] = frozenset()
    """The catalogue words it was linked from (empty for a literal id)."""

    @property
    def ambiguous(self) -> bool:
        return not self.targets


@dataclass(frozen=True, slots=True)
class RobotMention:
    """A stretch of text naming a robot, a robot type, or robots described by capability."""

    start: int
    end: int
    robot: str | None
    robot_type: str | None
    candidates: tuple[str, ...]
    """Robot type ids that fit when the type is not clear."""
    count: Count | None
    addition: bool
    """Said to come on top: "two *more*", "a *new*", "another"."""
    plural: bool
    confidence: float


@dataclass
class _Group:
    """A catalogue task and its copies (``T8``, ``T8.2``, ...)."""

    key: str
    members: list[str]
    primary: list[tuple[str, ...]] = field(default_factory=list)
    secondary: list[tuple[str, ...]] = field(default_factory=list)
    surfaces: set[str] = field(default_factory=set)


@dataclass(frozen=True, slots=True)
class _Word:
    """A text token with the catalogue words it stands for."""

    token: Token
    canons: tuple[str, ...]
    score: float


def _inflections(word: str) -> set[str]:
    """A word and the forms a typo of it is likely to be a typo of."""
    forms = {word}
    root = word[:-1] if word.endswith("e") else word
    double = root + root[-1] if root and root[-1] not in "aeiouwy" else root
    forms.update({root + "ing", root + "ed", word + "s", double + "ing", root + "ation"})
    return forms


def _member_order(key: str, tid: str) -> tuple[bool, int, str]:
    """The original first, then copies by number (``T8``, ``T8.2``, ``T8.10``)."""
    tail = tid[len(key) :].lstrip(".-_")
    return tid != key, int(tail) if tail.isdigit() else 10**6, tid


def _id_pattern(ident: str, plural: bool = False) -> re.Pattern[str]:
    tail = "s?" if plural else ""
    return re.compile(rf"(?<![\w.-]){re.escape(ident.lower())}{tail}(?![\w-]|\.\d)")


def _looks_like_id(ident: str) -> bool:
    return any(c.isdigit() or c == "_" for c in ident) or ident != ident.lower()


class Linker:
    """An index of one project's names, built once per interpretation."""

    def __init__(self, project: Project) -> None:
        self.project = project
        self._groups: dict[str, _Group] = {}
        self._group_of: dict[str, str] = {}
        self._build_tasks()
        self._build_robots()
        vocab_surfaces: dict[str, str] = {}
        for word in {w for g in self._groups.values() for w in g.surfaces} | self._robot_surfaces:
            for form in _inflections(word):
                if len(form) >= 4:
                    vocab_surfaces.setdefault(form, canon(word))
        self._surfaces = vocab_surfaces
        self._surface_list = sorted(vocab_surfaces)
        self._vocab = frozenset(vocab_surfaces.values()) | self._task_vocab | self._robot_vocab

    # ----------------------------------------------------------------------------- index

    def _build_tasks(self) -> None:
        for tid, task in self.project.tasks.items():
            key = task.template if task.template else tid
            group = self._groups.setdefault(key, _Group(key, []))
            group.members.append(tid)
            self._group_of[tid] = key
            names = [n for n in (task.name, *task.aliases) if n]
            if not task.name and task.description:
                names.append(task.description)
            elif task.description:
                group.secondary.append(_canons(task.description))
            for n in names:
                variant = _canons(n)
                if variant and variant not in group.primary:
                    group.primary.append(variant)
                group.surfaces.update(w for w in _words(n) if w not in STOP)
        for group in self._groups.values():
            group.members.sort(key=partial(_member_order, group.key))
        df: dict[str, int] = defaultdict(int)
        for group in self._groups.values():
            for c in {c for v in group.primary for c in v}:
                df[c] += 1
        self._weight = {c: 1.0 / n for c, n in df.items()}
        self._task_vocab = frozenset(
            c for g in self._groups.values() for v in (*g.primary, *g.secondary) for c in v
        )
        self.task_verbs = frozenset(
            _words(n)[0]
            for t in self.project.tasks.values()
            for n in (t.name, *t.aliases)
            if n and _words(n)
        )
        """First words of task names ("lay", "install"): a clause starting so is an order."""
        self._task_ids = [
            (tid, _id_pattern(tid)) for tid in self.project.tasks if _looks_like_id(tid)
        ]

    def _build_robots(self) -> None:
        p = self.project
        self._robot_ids = [(r.id, r.type, _id_pattern(r.id)) for r in p.robots]
        self._type_ids = [(rt, _id_pattern(rt, plural=True)) for rt in p.robot_types]
        self._type_names: list[tuple[tuple[str, ...], str]] = []
        self._heads: dict[str, set[str]] = defaultdict(set)
        robot_canons = {canon(w) for w in _ROBOT_WORDS}
        surfaces: set[str] = set(_ROBOT_WORDS)
        for rt, rtype in p.robot_types.items():
            for name in (rtype.name, *rtype.aliases):
                variant = _canons(name)
                if not variant:
                    continue
                surfaces.update(w for w in _words(name) if w not in GAP_WORDS)
                self._type_names.append((variant, rt))
                head = variant[-1]
                self._heads[head].add(rt)
                if head in robot_canons and len(variant) > 1:
                    self._type_names.append((variant[:-1], rt))
        for w in robot_canons:
            self._heads[w] = set(p.robot_types)
        # capability phrases
        cap_words: dict[str, set[str]] = {}
        for cap in self._all_capabilities():
            text = f"{cap.replace('_', ' ')} {p.capabilities.get(cap, '')}"
            cap_words[cap] = set(_canons(text))
        self._cap_phrases: list[tuple[tuple[str, ...], str]] = []
        count: dict[str, int] = defaultdict(int)
        for words in cap_words.values():
            for c in words:
                count[c] += 1
        for cap, words in cap_words.items():
            phrases = {_canons(cap.replace("_", " "))}
            if cap in p.capabilities:
                phrases.add(_canons(p.capabilities[cap]))
            phrases.update((c,) for c in words if count[c] == 1 and c not in CAPABILITY_GENERIC)
            for triggers, synonyms in CAPABILITY_SYNONYMS:
                if words & triggers:
                    phrases.update(_canons(s) for s in synonyms)
            for ph in phrases:
                if ph:
                    self._cap_phrases.append((ph, cap))
            surfaces.update(w for w in _words(cap.replace("_", " ")) if w not in GAP_WORDS)
        self._cap_phrases.sort(key=lambda pc: -len(pc[0]))
        self._robot_surfaces = surfaces
        self._robot_vocab = (
            frozenset(c for v, _ in self._type_names for c in v)
            | frozenset(self._heads)
            | frozenset(c for ph, _ in self._cap_phrases for c in ph)
        )

    def _all_capabilities(self) -> list[str]:
        caps = dict.fromkeys(self.project.capabilities)
        for rtype in self.project.robot_types.values():
            caps.update(dict.fromkeys(rtype.capabilities))
        return list(caps)

    # --------------------------------------------------------------------------- helpers

    def members(self, tid: str) -> list[str]:
        """The task and its copies, original first."""
        return list(self._groups[self._group_of.get(tid, tid)].members)

    def originals(self) -> list[str]:
        """One id per catalogue task: the original, or the first copy if it has none."""
        return [g.members[0] for g in self._groups.values()]

    def label(self, tid: str) -> str:
        task = self.project.tasks.get(tid)
        return f"{tid} ({task.label})" if task and task.label else tid

    def type_label(self, rt: str) -> str:
        rtype = self.project.robot_types.get(rt)
        return f"{rt} ({rtype.name})" if rtype and rtype.name else rt

    def _known(self, w: str) -> tuple[str, ...]:
        """Catalogue words ``w`` is, or is made of ("bricklaying" = "brick" + "laying")."""
        c = canon(w)
        known = (c,) if c in self._vocab else ()
        if c not in self._task_vocab:
            for i in range(3, len(w) - 2):
                a, b = canon(w[:i]), canon(w[i:])
                if a in self._vocab and b in self._vocab:
                    return (*known, a, b)
        return known

    def _word(self, token: Token) -> _Word | None:
        """What catalogue words a token stands for: exactly, as a compound, or as a typo."""
        w = token.text
        if w in GAP_WORDS or w.isdigit():
            return None
        if known := self._known(w):
            return _Word(token, known, 1.0)
        if len(w) < 4 or w in NOT_TYPOS:
            return None
        hit = process.extractOne(
            w, self._surface_list, scorer=fuzz.ratio, score_cutoff=_FUZZY_CUTOFF
        )
        if hit is None or hit[0][0] != w[0]:
            return None
        known = self._known(hit[0]) or (self._surfaces[hit[0]],)
        return _Word(token, known, round(hit[1] / 100, 3))

    def _words_in(
        self, text: str, start: int, end: int, masked: Sequence[tuple[int, int]]
    ) -> list[tuple[Token, _Word | None]]:
        out: list[tuple[Token, _Word | None]] = []
        for tok in tokenize(text, start, end):
            if any(s <= tok.start < e for s, e in masked):
                out.append((tok, None))
                continue
            out.append((tok, self._word(tok)))
        return out

    # ----------------------------------------------------------------------------- tasks

    def tasks(
        self, text: str, start: int, end: int, masked: Sequence[tuple[int, int]] = ()
    ) -> list[TaskMention]:
        """Task mentions in ``text[start:end]`` (normalised text), in order."""
        found: list[TaskMention] = []
        taken: list[tuple[int, int]] = list(masked)
        for tid, pattern in self._task_ids:
            for m in pattern.finditer(text, start, end):
                if any(s < m.end() and m.start() < e for s, e in taken):
                    continue
                taken.append((m.start(), m.end()))
                found.append(TaskMention(m.start(), m.end(), (tid,), (tid,), 1.0))
        for chunk in self._chunks(text, start, end, taken):
            mention = self._link_chunk(text, start, chunk)
            if mention is not None:
                found.append(mention)
        found.sort(key=lambda m: m.start)
        return self._settle(self._join(text, start, found))

    def _chunks(
        self, text: str, start: int, end: int, masked: Sequence[tuple[int, int]]
    ) -> list[list[_Word]]:
        chunks: list[list[_Word]] = []
        current: list[_Word] = []
        gap_ok = False
        last_end = start
        for tok, word in self._words_in(text, start, end, masked):
            between = text[last_end : tok.start]
            joined = current and gap_ok and re.fullmatch(r"[\s'-]*", between) is not None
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

    def _link_chunk(self, text: str, clause_start: int, chunk: list[_Word]) -> TaskMention | None:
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
        for key, g in self._groups.items():
            variants = g.primary if tier == "primary" else g.secondary
            best_missing: int | None = None
            cover = 0.0
            for v in variants:
                kv = set(v)
                if not (cs & kv) - GENERIC:
                    continue
                cover = max(cover, sum(self._weight.get(c, 1.0) for c in cs & kv))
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
        self, text: str, clause_start: int, s: int, e: int, g: _Group
    ) -> tuple[tuple[str, ...], int]:
        """Which copies a mention means, and where the mention starts ("*both* window ...").

        The original unless the text says "both", "all", "each", "the second", ...
        """
        m = _COPY_BEFORE.search(text[clause_start:s])
        q_start = clause_start + m.start() if m else s
        if m and m.group("q"):
            coordination = m.group("q") == "both" and re.match(r"\s*(?:,|and\b)", text[e:])
            if not coordination:
                return tuple(g.members), q_start
        if m and m.group("o"):
            word = m.group("o")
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

    @staticmethod
    def _is_modifier(text: str, clause_start: int, s: int) -> bool:
        words = _words(text[clause_start:s])
        while words and words[-1] in DETERMINERS:
            words.pop()
        return bool(words) and words[-1] in PREPOSITIONS

    def _join(self, text: str, clause_start: int, mentions: list[TaskMention]) -> list[TaskMention]:
        """Two open mentions split by a verb ("windows must be installed") may name one task."""
        out: list[TaskMention] = []
        for m in mentions:
            prev = out[-1] if out else None
            if (
                prev is not None
                and prev.ambiguous
                and m.ambiguous
                and prev.words
                and m.words
                and _AUXILIARIES.fullmatch(text[prev.end : m.start])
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
                    m = TaskMention(m.start, m.end, m.candidates, (fits[0],), 0.8, m.modifier)
            out.append(m)
        return out

    # ---------------------------------------------------------------------------- robots

    def robots(self, text: str, start: int, end: int) -> list[RobotMention]:
        """Robot, robot type and described-robot mentions in ``text[start:end]``, in order."""
        found: list[RobotMention] = []
        taken: list[tuple[int, int]] = []

        def free(s: int, e: int) -> bool:
            return not any(a < e and s < b for a, b in taken)

        for rid, rtype, pattern in self._robot_ids:
            for m in pattern.finditer(text, start, end):
                if free(m.start(), m.end()):
                    s = self._swallow_noun_before(text, start, m.start())
                    e = self._swallow_noun(text, m.end(), end)
                    taken.append((s, e))
                    found.append(RobotMention(s, e, rid, rtype, (rtype,), None, False, False, 1.0))
        for rt, pattern in self._type_ids:
            for m in pattern.finditer(text, start, end):
                if free(m.start(), m.end()) and not text.startswith("-", m.end()):
                    e = self._swallow_noun(text, m.end(), end)
                    taken.append((m.start(), e))
                    found.append(self._typed(text, start, m.start(), e, rt, 1.0, m.group()))
        # Full names first ("heavy manipulator"), then robot nouns with the capabilities said
        # around them ("a robot with a spray gun"), then names said without "robot" ("sprayer").
        found.extend(self._named(text, start, end, self._words_in(text, start, end, taken), taken))
        found.extend(self._described(text, start, self._words_in(text, start, end, taken), taken))
        words = self._words_in(text, start, end, taken)
        found.extend(self._named(text, start, end, words, taken, headless=True))
        found.sort(key=lambda m: m.start)
        return found

    def _swallow_noun(self, text: str, pos: int, end: int) -> int:
        """Extend an id mention over a following robot noun ("R2 robots")."""
        m = re.match(r"\s+([a-z]+)", text[pos:end])
        if m and canon(m.group(1)) in self._heads:
            return pos + m.end()
        return pos

    def _swallow_noun_before(self, text: str, start: int, pos: int) -> int:
        """Extend an id mention over a robot noun before it ("robot R3-1")."""
        m = re.search(r"([a-z]+)\s+$", text[start:pos])
        if m and canon(m.group(1)) in self._heads:
            return start + m.start(1)
        return pos

    def _count(self, text: str, clause_start: int, s: int) -> tuple[Count | None, bool, int]:
        """How many, whether on top, and where that is said: "*two more* cargo robots"."""
        m = _COUNT_BEFORE.search(text[clause_start:s])
        if not m:
            return None, False, s
        count = parse_count(m.group("count")) if m.group("count") else None
        addition = bool(m.group("add") or m.group("more")) or bool(count and count.another)
        if count is None and m.group("more"):
            count = Count(1, another=True)
        said = m.group("more") or m.group("count") or m.group("add")
        return count, addition, clause_start + m.start() if said else s

    def _typed(
        self, text: str, cs: int, s: int, e: int, rt: str, conf: float, last: str
    ) -> RobotMention:
        count, addition, s = self._count(text, cs, s)
        plural = last.endswith("s") and canon(last) != last
        return RobotMention(s, e, None, rt, (rt,), count, addition, plural, conf)

    def _named(
        self,
        text: str,
        start: int,
        end: int,
        words: list[tuple[Token, _Word | None]],
        taken: list[tuple[int, int]],
        headless: bool = False,
    ) -> list[RobotMention]:
        """Robot type names and aliases; the longest name wins, equal names stay open."""
        out: list[RobotMention] = []
        i = 0
        while i < len(words):
            hits: dict[str, float] = {}
            longest = 0
            for variant, rt in self._type_names:
                if (variant[-1] in self._heads) == headless:
                    continue
                n = len(variant)
                seq = [w for _, w in words[i : i + n]]
                if n < longest or len(seq) < n:
                    continue
                if not all(
                    w is not None and v in w.canons for v, w in zip(variant, seq, strict=True)
                ):
                    continue
                if variant[-1] not in self._heads and any(
                    c in self._task_vocab for w in seq if w is not None for c in w.canons
                ):
                    continue  # "plastering" is the task; "plastering robot" is the robot
                if n > longest:
                    hits, longest = {}, n
                hits[rt] = min(w.score for w in seq if w is not None)
            if not hits:
                i += 1
                continue
            s, e = words[i][0].start, words[i + longest - 1][0].end
            e = self._swallow_noun(text, e, end)
            last = text[s:e].split()[-1]
            if len(hits) == 1:
                ((rt, score),) = hits.items()
                mention = self._typed(text, start, s, e, rt, score, last)
            else:
                base = self._typed(text, start, s, e, next(iter(hits)), 0.0, last)
                mention = RobotMention(
                    s,
                    e,
                    None,
                    None,
                    tuple(sorted(hits)),
                    base.count,
                    base.addition,
                    base.plural,
                    0.0,
                )
            taken.append((s, e))
            out.append(mention)
            i += longest
            while i < len(words) and words[i][0].start < e:
                i += 1
        return out

    def _described(
        self,
        text: str,
        start: int,
        words: list[tuple[Token, _Word | None]],
        taken: list[tuple[int, int]],
    ) -> list[RobotMention]:
        """Bare robot nouns, narrowed by the capabilities said around them."""
        out: list[RobotMention] = []
        for i, (tok, w) in enumerate(words):
            if w is None or any(a <= tok.start < b for a, b in taken):
                continue
            head = next((c for c in w.canons if c in self._heads), None)
            if head is None or (head in self._task_vocab and head not in ("robot", "bot")):
                continue
            lo = i
            while lo > 0 and i - lo < 4:
                prev = words[lo - 1][0]
                if prev.text in DETERMINERS or prev.text in PREPOSITIONS:
                    break
                if parse_count(prev.text) is not None or prev.text in (
                    "more",
                    "additional",
                    "extra",
                    "new",
                    "spare",
                    "further",
                    "replacement",
                ):
                    break
                if any(a <= prev.start < b for a, b in taken):
                    break
                lo -= 1
            hi = i
            while hi + 1 < len(words) and hi - i < 12:
                nxt = words[hi + 1][0]
                if nxt.text in PHRASE_END or any(a <= nxt.start < b for a, b in taken):
                    break
                hi += 1
            region = words[lo : hi + 1]
            caps, cap_end = self._capabilities(region)
            types = sorted(self._heads[head])
            s = words[lo][0].start
            e = max(tok.end, cap_end)
            count, addition, s = self._count(text, start, s)
            plural = tok.text.endswith("s") and canon(tok.text) != tok.text
            rt, cands, conf = self._by_capability(caps, types)
            taken.append((s, e))
            out.append(RobotMention(s, e, None, rt, cands, count, addition, plural, conf))
        return out

    def _capabilities(self, region: list[tuple[Token, _Word | None]]) -> tuple[set[str], int]:
        caps: set[str] = set()
        last_end = 0
        used = [False] * len(region)
        for phrase, cap in self._cap_phrases:
            n = len(phrase)
            for j in range(len(region) - n + 1):
                seq = region[j : j + n]
                if any(used[j : j + n]):
                    continue
                if all(
                    w is not None and p in w.canons for p, (_, w) in zip(phrase, seq, strict=True)
                ):
                    caps.add(cap)
                    for k in range(j, j + n):
                        used[k] = True
                    last_end = max(last_end, seq[-1][0].end)
        return caps, last_end

    def _by_capability(
        self, caps: set[str], types: Iterable[str]
    ) -> tuple[str | None, tuple[str, ...], float]:
        """The type whose capabilities are exactly those said; ties and misses stay open."""
        types = list(types)
        if not caps:
            if len(types) == 1:
                return types[0], (types[0],), 0.85
            return None, tuple(types), 0.0
        scored = []
        for rt in types:
            have = set(self.project.robot_types[rt].capabilities)
            if have & caps:
                scored.append((len(caps - have), len(have - caps), rt))
        if not scored:
            return None, tuple(types), 0.0
        scored.sort()
        best = scored[0]
        unique = len(scored) == 1 or scored[1][:2] != best[:2]
        if best[0] == 0 and unique:
            return best[2], (best[2],), 0.9 if best[1] == 0 else 0.85
        return None, tuple(rt for _, _, rt in scored), 0.0
