"""Required literals of a regex: a cheap test that rules a pattern out before it runs.

Every cue pattern is a long regex (the number grammar is inlined), and a clause is tried
against all of them; most clauses match few. ``required_literals`` reads a pattern's parse
tree and returns strings of which *every* match must contain at least one ("take", "took",
"last", ... for "takes 2 hours"), so a clause containing none of them is skipped with a
substring test. The analysis is sound by construction: it only ever picks a sequence element
a match cannot skip (literal runs, mandatory groups and repeats, alternations whose every
branch has its own guarantee) and gives up (``None``) on anything else.
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = ["required_literals"]

_parser: Any = importlib.import_module("re._parser")
"""``sre_parse`` without its deprecation warning (the same module since Python 3.11)."""
_c: Any = importlib.import_module("re._constants")

MIN_LEN = 3
"""Shorter literals (" a ", "to") are in nearly every clause and filter nothing."""

_Lits = frozenset[str]


def _minimal(lits: set[str]) -> _Lits:
    """Drop any literal that contains another: the shorter one is found whenever it is."""
    ordered = sorted(lits, key=len)
    kept: list[str] = []
    for s in ordered:
        if not any(k in s for k in kept):
            kept.append(s)
    return frozenset(kept)


def _better(a: _Lits | None, b: _Lits | None) -> _Lits | None:
    """The more selective guarantee: longer shortest literal, then fewer literals."""
    if a is None:
        return b
    if b is None:
        return a
    ka = (min(map(len, a)), -len(a))
    kb = (min(map(len, b)), -len(b))
    return a if ka >= kb else b


def _seq(items: Any) -> _Lits | None:
    """A guarantee for a sequence: its best mandatory element (or literal run)."""
    best: _Lits | None = None
    run: list[str] = []

    def flush() -> None:
        nonlocal best
        if len(run) >= MIN_LEN:
            best = _better(best, frozenset({"".join(run)}))
        run.clear()

    for op, av in items:
        if op is _c.LITERAL:
            run.append(chr(av))
            continue
        flush()
        best = _better(best, _item(op, av))
    flush()
    return best


def _item(op: Any, av: Any) -> _Lits | None:
    if op is _c.SUBPATTERN:
        return _seq(av[-1])
    if op is _c.BRANCH:
        union: set[str] = set()
        for alt in av[1]:
            lits = _seq(alt)
            if lits is None:
                return None
            union |= lits
        return _minimal(union)
    if op in (_c.MAX_REPEAT, _c.MIN_REPEAT, getattr(_c, "POSSESSIVE_REPEAT", None)):
        low, _, body = av
        return _seq(body) if low >= 1 else None
    if op is getattr(_c, "ATOMIC_GROUP", None):
        return _seq(av)
    return None  # classes, assertions, anchors, backreferences: no literal promised


def required_literals(source: str) -> frozenset[str] | None:
    """Strings one of which every match of ``source`` contains, or ``None`` if unknown.

    Only for patterns compiled without flags (case matters: the texts are lower case)."""
    return _seq(_parser.parse(source))
