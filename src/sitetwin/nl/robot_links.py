"""Robot mentions: robot ids, type ids and names, and robots described by capability."""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import replace

from sitetwin.nl.lexicon import (
    DETERMINERS,
    PHRASE_END,
    PREPOSITIONS,
)
from sitetwin.nl.link_index import LinkIndex, Word
from sitetwin.nl.mentions import RobotMention
from sitetwin.nl.numbers import COUNT, Count, parse_count, parse_ordinal
from sitetwin.nl.robot_nouns import LIGHT, PAIR_OF_GRIPPERS, WEAK_HEADS, implied
from sitetwin.nl.robot_numbers import numbered_robot
from sitetwin.nl.text import Token, canon, tokenize

__all__ = ["RobotLinks"]

_COUNT_BEFORE = re.compile(
    r"(?:\b(?P<more>another|an?\s+(?:extra|additional|further)|a\s+further)\s+(?=\S+\s))?"
    r"(?<!\blevel\s)(?<!\bfloor\s)(?<!\bstorey\s)(?<!\bzone\s)(?<!\bbay\s)(?<!\broom\s)"
    r"(?<!\bgate\s)(?<!\barea\s)"  # "from level three the inspection robot": a place
    rf"(?:(?P<count>{COUNT})\s+(?:(?P<more2>more|extra|additional)\s+)?)?(?:of\s+)?"
    r"(?:(?:the|our|my|these|those|its|their)\s+)?"
    r"(?:(?P<add>more|additional|extra|new|spare|further|replacement|second|third|fourth"
    r"|fifth|\d+(?:nd|rd|th))\s+)?"
    r"(?:[a-z]+-)?$"  # "two *paint-*spraying robots": a modifier the name lacks
)


_RELATIVE = frozenset({"which", "that", "who"})
_HAVE = frozenset(
    {"has", "have", "had", "is", "are", "can", "carries", "carry", "uses", "use", "handles"}
    | {"combine", "combines", "feature", "features", "include", "includes", "offer", "offers"}
    | {"handle", "transport", "transports", "moves", "move", "sprays", "spray"}
)
"""After "which" / "that": the robot's description goes on ("that transport cargo")."""
_PUNCT = re.compile(r"[,;:]|\s-+\s")


_APPOSITION = re.compile(r"\s*[:(]\s*")
_BARE_NOUN = re.compile(r"\s+(?:of\s+(?:the\s+)?(?:type\s+)?)?")
"""Between "two robots" and the type they are: "two robots precise manipulator"."""


def _appositions(text: str, found: list[RobotMention]) -> list[RobotMention]:
    """ "New arm arrived: heavy one with the standard gripper", "Bertha (the suction
    lifter)": a robot of no clear type, described right after, is the one described; a type
    named right before its robots' ids ("both arms, R2-1 and R2-2") is those robots."""
    out: list[RobotMention] = []
    for k, m in enumerate(found):
        prior = out[-1] if out else None
        if (
            prior is not None
            and m.robot is None
            and prior.robot is None
            and m.robot_type is not None
            and m.robot_type == prior.robot_type
            and re.fullmatch(r"\s*[,(]\s*(?:(?:the|an?)\s+)?", text[prior.end : m.start])
            and re.fullmatch(r"(?:(?:the|an?)\s+)?\S+", text[m.start : m.end])
        ):
            continue  # "two more of the precise manipulators, the R5s": the type's id again
        nxt = found[k + 1] if k + 1 < len(found) else None
        if (
            m.robot is None
            and nxt is not None
            and nxt.robot is not None
            and nxt.robot_type == m.robot_type
            and re.fullmatch(r"\s*[,(:-]\s*", text[m.end : nxt.start])
        ):
            continue  # "both heavy arms, R2-1 and R2-2, are back": the ids say which
        prev = out[-1] if out else None
        if (
            prev is not None
            and prev.robot is None
            and prev.robot_type is None
            and m.robot_type is not None
            and m.count is None
            and (_APPOSITION.match(text, prev.end) or _BARE_NOUN.fullmatch(text, prev.end, m.start))
            and _gap_ok(text, prev.end, m.start)
        ):
            out[-1] = replace(m, start=prev.start, count=prev.count, addition=prev.addition)
            continue
        out.append(m)
    return out


def _gap_ok(text: str, end: int, start: int) -> bool:
    """Only a colon or bracket and a few words (a verb, an article) between two mentions."""
    return 0 <= start - end <= 12 and "." not in text[end:start]


class RobotLinks(LinkIndex):
    """Finds the robots and robot types a stretch of text names."""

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
        tokens = tokenize(text, start, end)
        found.extend(
            self._named(text, start, end, self._words_in(text, start, end, taken, tokens), taken)
        )
        found.extend(
            self._described(text, start, self._words_in(text, start, end, taken, tokens), taken)
        )
        words = self._words_in(text, start, end, taken, tokens)
        found.extend(self._named(text, start, end, words, taken, headless=True))
        found.sort(key=lambda m: m.start)
        return _appositions(text, [self._numbered(text, end, m) for m in found])

    def _numbered(self, text: str, end: int, m: RobotMention) -> RobotMention:
        """ "cargo one", "crgo 2 back": a type name with a fleet number after it is that
        robot (``numbered_robot``)."""
        if m.robot is not None or m.robot_type is None or m.count is not None:
            return m
        ids = {rid for rid, _, _ in self._robot_ids}
        said = numbered_robot(text, m.end, end, m.robot_type, ids)
        if said is None:
            return m
        rid, e = said
        return RobotMention(m.start, e, rid, m.robot_type, (m.robot_type,), None, False, False, 1.0)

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
        addition = bool(m.group("add") or m.group("more") or m.group("more2"))
        addition = addition or bool(count and count.another)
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
        words: list[tuple[Token, Word | None]],
        taken: list[tuple[int, int]],
        headless: bool = False,
    ) -> list[RobotMention]:
        """Robot type names and aliases; the longest name wins, equal names stay open."""
        out: list[RobotMention] = []
        by_first = self._names_by_first
        i = 0
        while i < len(words):
            hits: dict[str, float] = {}
            longest = 0
            first = words[i][1]
            starting = (
                [] if first is None else [v for c in first.canons for v in by_first.get(c, ())]
            )
            for variant, rt in starting:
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
        words: list[tuple[Token, Word | None]],
        taken: list[tuple[int, int]],
    ) -> list[RobotMention]:
        """Bare robot nouns, narrowed by the capabilities said around them."""
        out: list[RobotMention] = []
        for i, (tok, w) in enumerate(words):
            if any(a <= tok.start < b for a, b in taken):
                continue
            noun = implied(tok.text)
            if noun is None and (said := self._pronoun(words, i)) is not None:
                if any(a <= words[i - 1][0].start < b for a, b in taken):
                    continue  # "the glass lifter (suction one)": the robot said before
                noun = said
            head = "robot"
            weak = noun is None and tok.text in WEAK_HEADS
            if noun is None and not weak:
                found = next((c for c in w.canons if c in self._heads), None) if w else None
                if found is None or (found in self._task_vocab and found not in ("robot", "bot")):
                    continue
                head = found
            lo = i
            while lo > 0 and i - lo < 4:
                prev = words[lo - 1][0]
                if prev.text in DETERMINERS or prev.text in PREPOSITIONS:
                    break
                ordinal = parse_ordinal(prev.text) is not None or prev.text in ("nd", "rd", "th")
                hyphen = text[prev.end : words[lo][0].start] == "-"  # "the two-gripper arm"
                if (ordinal or parse_count(prev.text) is not None) and not hyphen:
                    break  # "a *third* cargo bot": how many, not what kind
                if prev.text in (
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
                after = words[hi + 2][0].text if hi + 2 < len(words) else ""
                if nxt.text in _RELATIVE and after in _HAVE:  # "the robot which have the camera"
                    hi += 2
                    continue
                if nxt.text in PHRASE_END or any(a <= nxt.start < b for a, b in taken):
                    break
                if _PUNCT.search(text, words[hi][0].end, nxt.start):
                    break  # "the painting robot works slow, the coating ...": another phrase
                hi += 1
            region = words[lo : hi + 1]
            caps, cap_end = self._capabilities(region)
            denied = self._denied(region)
            if not caps and i > 0 and words[i - 1][1] is None:  # "prayer bot": s-prayer
                caps = self._clipped(words[i - 1][0].text)
            caps = (caps | self._caps_of_word(noun)) - denied
            if weak and not caps:
                continue
            types = [t for t in sorted(self._heads[head]) if not denied & self._caps(t)]
            s = words[lo][0].start
            e = max(tok.end, cap_end)
            if PAIR_OF_GRIPPERS.search(text, max(start, s - 12), max(e, region[-1][0].end)):
                types = [t for t in types if len(self._grippers(t)) >= 2] or types
            count, addition, s = self._count(text, start, s)
            plural = tok.text.endswith("s") and canon(tok.text) != tok.text
            rt, cands, conf = self._by_capability(caps, types)
            taken.append((s, e))
            out.append(RobotMention(s, e, None, rt, cands, count, addition, plural, conf))
        return out

    def _pronoun(self, words: list[tuple[Token, Word | None]], i: int) -> str | None:
        """ "The heavy *one* with the standard gripper", "the spray *one*": a robot said as
        "one" after what it has, or before "with"; "" when it implies nothing more."""
        if words[i][0].text != "one" or i == 0:
            return None
        prev = words[i - 1]
        nxt = words[i + 1][0].text if i + 1 < len(words) else ""
        if prev[0].text in DETERMINERS and nxt == "with":
            return ""
        if nxt != "with" and (i < 2 or words[i - 2][0].text not in DETERMINERS):
            return None  # "Logistics One": a call sign, not "the heavy one"
        if prev[0].text in LIGHT:
            return ""
        caps, _ = self._capabilities([prev])
        return "" if caps else None

    def _clipped(self, word: str) -> set[str]:
        """Capabilities of a word that lost its first letter to autocorrect ("prayer bot" for
        the sprayer bot): only for capability words of five letters or more."""
        c = canon(word)
        return {
            cap
            for phrase, cap in self._cap_phrases
            if len(phrase) == 1 and len(phrase[0]) >= 5 and phrase[0][1:] == c
        }

    def _caps(self, rt: str) -> set[str]:
        return set(self.project.robot_types[rt].capabilities)

    def _grippers(self, rt: str) -> set[str]:
        """A type's gripper capabilities (by id or description)."""
        names = self.project.capabilities
        return {c for c in self._caps(rt) if "grip" in c or "grip" in names.get(c, "").lower()}

    def _caps_of_word(self, word: str | None) -> set[str]:
        """The capabilities one word stands for ("cargo", "heavy")."""
        if not word:
            return set()
        key = (canon(word),)
        return {cap for phrase, cap in self._cap_phrases if phrase == key}

    def _denied(self, region: list[tuple[Token, Word | None]]) -> set[str]:
        """Capabilities a phrase says the robot lacks: "no heavy lift", "the little arm"."""
        out: set[str] = set()
        for j, (tok, _) in enumerate(region):
            if tok.text in LIGHT:
                out |= self._caps_of_word("heavy")
            elif tok.text in ("no", "not", "without", "non"):
                caps, _ = self._capabilities(region[j + 1 : j + 4])
                out |= caps
        return out

    def _capabilities(self, region: list[tuple[Token, Word | None]]) -> tuple[set[str], int]:
        """Capabilities said in a robot phrase, and where the last of them ends.

        A verb that is itself a capability word ("carrying", "transporting") but takes another
        capability as its object ("carrying *a camera*") only links the robot to that object.
        """
        found: list[tuple[int, int, str]] = []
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
                    found.append((j, n, cap))
                    for k in range(j, j + n):
                        used[k] = True
        found.sort()
        kept = [
            (j, n, cap)
            for i, (j, n, cap) in enumerate(found)
            if not (
                n == 1
                and (  # "carrying a camera", "a robot that carries only a precise gripper"
                    region[j][0].text.endswith("ing")
                    or (j > 0 and region[j - 1][0].text in _RELATIVE)
                )
                and i + 1 < len(found)
                and found[i + 1][2] != cap
                and self._object_follows(region, j + 1, found[i + 1][0])
            )
        ]
        caps = {cap for _, _, cap in kept}
        last_end = max((region[j + n - 1][0].end for j, n, _ in kept), default=0)
        return caps, last_end

    @staticmethod
    def _object_follows(region: list[tuple[Token, Word | None]], start: int, nxt: int) -> bool:
        """Only an article or a count stands between a verb and the next capability."""
        between = [tok.text for tok, _ in region[start:nxt]]
        return len(between) <= 3 and all(
            t in DETERMINERS or t in ("only", "just") or parse_count(t) is not None for t in between
        )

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
