"""The linking index of one project: its names as catalogue words, with typo tolerance.

Built from the project itself (task names, descriptions and aliases; robot type names,
aliases and capabilities; capability descriptions), so linking works for any trade.
"""

from __future__ import annotations

import re
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property, partial

from rapidfuzz import fuzz, process

from sitetwin.domain.models import Project
from sitetwin.nl.lexicon import (
    CAPABILITY_GENERIC,
    CAPABILITY_SYNONYMS,
    GAP_WORDS,
    GENERIC,
    NOT_TYPOS,
    STOP,
)
from sitetwin.nl.text import Token, canon, synonym_words, tokenize

__all__ = ["ROBOT_WORDS", "Group", "LinkIndex", "Word", "canons_of", "words_of"]

_CONJUNCTIONS = frozenset({"til", "till", "until", "unless", "whilst"})
"""Words that are never a name, whatever a name stems to ("til" is the stem of "tiles")."""
_FUZZY_CUTOFF = 82.0
_LOOKUPS = 50_000
ROBOT_WORDS = ("robot", "bot", "arm")
"""Nouns that name a robot of any type ("the suction arm"; "a heavy lifter", see ``text``)."""


def words_of(text: str) -> list[str]:
    return [t.text for t in tokenize(text.lower())]


def canons_of(text: str) -> tuple[str, ...]:
    """The catalogue words of a name, without the little words between them."""
    return tuple(canon(w) for w in words_of(text) if w not in STOP)


@dataclass
class Group:
    """A catalogue task and its copies (``T8``, ``T8.2``, ...)."""

    key: str
    members: list[str]
    primary: list[tuple[str, ...]] = field(default_factory=list)
    secondary: list[tuple[str, ...]] = field(default_factory=list)
    surfaces: set[str] = field(default_factory=set)


@dataclass(frozen=True, slots=True)
class Word:
    """A text token with the catalogue words it stands for."""

    token: Token
    canons: tuple[str, ...]
    score: float


def inflections(word: str) -> set[str]:
    """A word and the forms a typo of it is likely to be a typo of."""
    forms = {word}
    root = word[:-1] if word.endswith("e") else word
    double = root + root[-1] if root and root[-1] not in "aeiouwy" else root
    forms.update({root + "ing", root + "ed", word + "s", double + "ing", root + "ation"})
    return forms


def member_order(key: str, tid: str) -> tuple[bool, int, str]:
    """The original first, then copies by number (``T8``, ``T8.2``, ``T8.10``)."""
    tail = tid[len(key) :].lstrip(".-_")
    return tid != key, int(tail) if tail.isdigit() else 10**6, tid


def id_pattern(ident: str, plural: bool = False) -> re.Pattern[str]:
    tail = "s?" if plural else ""
    return re.compile(rf"(?<![\w.-]){re.escape(ident.lower())}{tail}(?![\w-]|\.\d)")


def looks_like_id(ident: str) -> bool:
    return any(c.isdigit() or c == "_" for c in ident) or ident != ident.lower()


class LinkIndex:
    """An index of one project's names, built once per interpretation."""

    def __init__(self, project: Project) -> None:
        self.project = project
        self._lookups: dict[str, tuple[tuple[str, ...], float] | None] = {}
        """Word -> its catalogue words and match score; words repeat, fuzzy search is slow."""
        self._groups: dict[str, Group] = {}
        self._group_of: dict[str, str] = {}
        self._build_tasks()
        self._build_robots()
        vocab_surfaces: dict[str, str] = {}
        for word in {w for g in self._groups.values() for w in g.surfaces} | self._robot_surfaces:
            for form in inflections(word):
                if len(form) >= 4:
                    vocab_surfaces.setdefault(form, canon(word))
        for word in synonym_words():  # "delivry" is a typo of "delivery", i.e. of "move"
            if len(word) >= 5 and canon(word) in self._task_vocab:
                vocab_surfaces.setdefault(word, canon(word))
        self._surfaces = vocab_surfaces
        self._surface_list = sorted(vocab_surfaces)
        self._task_names = sorted(
            (w, canon(w)) for g in self._groups.values() for w in g.surfaces if len(w) >= 6
        )
        """Task words as written, for abbreviations of them ("insp", "elec")."""
        self._vocab = frozenset(vocab_surfaces.values()) | self._task_vocab | self._robot_vocab

    # ----------------------------------------------------------------------------- index

    def _build_tasks(self) -> None:
        for tid, task in self.project.tasks.items():
            key = task.template if task.template else tid
            group = self._groups.setdefault(key, Group(key, []))
            group.members.append(tid)
            self._group_of[tid] = key
            names = [n for n in (task.name, *task.aliases) if n]
            if not task.name and task.description:
                names.append(task.description)
            elif task.description:
                group.secondary.append(canons_of(task.description))
            for n in names:
                variant = canons_of(n)
                if variant and variant not in group.primary:
                    group.primary.append(variant)
                group.surfaces.update(w for w in words_of(n) if w not in STOP)
        for group in self._groups.values():
            group.members.sort(key=partial(member_order, group.key))
        df: dict[str, int] = defaultdict(int)
        for group in self._groups.values():
            for c in {c for v in group.primary for c in v}:
                df[c] += 1
        self._weight = {c: 1.0 / n for c, n in df.items()}
        self._task_vocab = frozenset(
            c for g in self._groups.values() for v in (*g.primary, *g.secondary) for c in v
        )
        self.task_verbs = frozenset(
            words_of(n)[0]
            for t in self.project.tasks.values()
            for n in (t.name, *t.aliases)
            if n and words_of(n)
        )
        """First words of task names ("lay", "install"): a clause starting so is an order."""
        move = canon("move")
        self.transport = frozenset(
            tid
            for tid, t in self.project.tasks.items()
            if t.label and words_of(t.label) and canon(words_of(t.label)[0]) == move
        )
        """Tasks that bring material ("Move Window", "Deliver Bricks"): what is late when
        the material is."""
        self._task_ids = [
            (tid, id_pattern(tid)) for tid in self.project.tasks if looks_like_id(tid)
        ]

    def _build_robots(self) -> None:
        p = self.project
        self._robot_ids = [(r.id, r.type, id_pattern(r.id)) for r in p.robots]
        self._type_ids = [(rt, id_pattern(rt, plural=True)) for rt in p.robot_types]
        self._type_names: list[tuple[tuple[str, ...], str]] = []
        self._heads: dict[str, set[str]] = defaultdict(set)
        robot_canons = {canon(w) for w in ROBOT_WORDS}
        surfaces: set[str] = set(ROBOT_WORDS)
        for rt, rtype in p.robot_types.items():
            for name in (rtype.name, *rtype.aliases):
                variant = canons_of(name)
                if not variant:
                    continue
                surfaces.update(w for w in words_of(name) if w not in GAP_WORDS)
                self._type_names.append((variant, rt))
                head = variant[-1]
                self._heads[head].add(rt)
                if head in robot_canons and len(variant) > 1:
                    self._type_names.append((variant[:-1], rt))
        for w in robot_canons:
            self._heads[w] = set(p.robot_types)
        self._names_by_first: dict[str, list[tuple[tuple[str, ...], str]]] = {}
        """The type names by their first word, for a scan that tries only those a word starts."""
        for variant, rt in self._type_names:
            self._names_by_first.setdefault(variant[0], []).append((variant, rt))
        # capability phrases
        cap_words: dict[str, set[str]] = {}
        for cap in self._all_capabilities():
            text = f"{cap.replace('_', ' ')} {p.capabilities.get(cap, '')}"
            cap_words[cap] = set(canons_of(text))
        self._cap_phrases: list[tuple[tuple[str, ...], str]] = []
        count: dict[str, int] = defaultdict(int)
        for words in cap_words.values():
            for c in words:
                count[c] += 1
        for cap, words in cap_words.items():
            phrases = {canons_of(cap.replace("_", " "))}
            if cap in p.capabilities:
                phrases.add(canons_of(p.capabilities[cap]))
            phrases.update((c,) for c in words if count[c] == 1 and c not in CAPABILITY_GENERIC)
            for triggers, synonyms in CAPABILITY_SYNONYMS:
                if words & triggers:
                    phrases.update(canons_of(s) for s in synonyms)
            for ph in phrases:
                if ph:
                    self._cap_phrases.append((ph, cap))
            surfaces.update(w for w in words_of(cap.replace("_", " ")) if w not in GAP_WORDS)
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

    @cached_property
    def verb_canons(self) -> frozenset[str]:
        """First words of task names that are verbs: "install", not the "duct" of "Duct
        Structural Framing" (a word that also ends a name elsewhere is a noun)."""
        names = [canons_of(t.label) for t in self.project.tasks.values() if t.label]
        later = {c for n in names for c in n[1:]}
        return frozenset(n[0] for n in names if n and len(n) > 1 and n[0] not in later)

    @property
    def known_words(self) -> frozenset[str]:
        """Every word of the project's names: never a typo of something else."""
        return frozenset(self._surfaces) | self._robot_surfaces

    def nouns(self, tid: str) -> set[str]:
        """The catalogue words of a task's name without its verb ("Move Window" -> window)."""
        words = canons_of(self.project.tasks[tid].label)
        return set(words[1:]) - GENERIC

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

    def _word(self, token: Token) -> Word | None:
        """What catalogue words a token stands for: exactly, as a compound, or as a typo."""
        w = token.text
        if w not in self._lookups:
            if len(self._lookups) > _LOOKUPS:
                self._lookups.clear()
            self._lookups[w] = self._lookup(w)
        found = self._lookups[w]
        return None if found is None else Word(token, found[0], found[1])

    def _lookup(self, w: str) -> tuple[tuple[str, ...], float] | None:
        if w in GAP_WORDS or w in _CONJUNCTIONS or w.isdigit():
            return None
        if known := self._known(w):
            return known, 1.0
        if len(w) < 4 or w in NOT_TYPOS:
            return None
        if short := self._abbreviation(w):
            return short, 0.9
        hit = process.extractOne(
            w, self._surface_list, scorer=fuzz.ratio, score_cutoff=_FUZZY_CUTOFF
        )
        if hit is None or hit[0][0] != w[0]:
            return None
        return self._known(hit[0]) or (self._surfaces[hit[0]],), round(hit[1] / 100, 3)

    def _abbreviation(self, w: str) -> tuple[str, ...]:
        """ "insp", "elec", "struct": the start of one task word (two or more letters
        short of it), and of no other."""
        found = {
            c for name, c in self._task_names if name.startswith(w) and len(name) >= len(w) + 2
        }
        return (found.pop(),) if len(found) == 1 else ()

    def _words_in(
        self,
        text: str,
        start: int,
        end: int,
        masked: Sequence[tuple[int, int]],
        tokens: Sequence[Token] | None = None,
    ) -> list[tuple[Token, Word | None]]:
        """``tokens``: the stretch's tokens if already split (one split per clause)."""
        out: list[tuple[Token, Word | None]] = []
        for tok in tokenize(text, start, end) if tokens is None else tokens:
            if any(s <= tok.start < e for s, e in masked):
                out.append((tok, None))
                continue
            out.append((tok, self._word(tok)))
        return out

    # ----------------------------------------------------------------------------- tasks
