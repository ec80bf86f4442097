"""The cue prefilter: required literals must never rule out a pattern that would match."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from sitetwin.nl.cues import _SPECS
from sitetwin.nl.prefilter import required_literals
from sitetwin.nl.text import normalise

DATA = Path(__file__).parent / "data"


@pytest.mark.parametrize(
    ("source", "expected"),
    [
        (r"\btakes\s+\d+", frozenset({"takes"})),
        (r"(?:take|takes|taking)\s+\d+", frozenset({"tak"})),  # the parser shares prefixes
        (r"(?:late|behind)?\s*\d+", None),  # an optional group promises nothing
        (r"(?:late|a)\s+\d+", None),  # one branch too short to promise anything
        (r"(?:push(?:ed)?|moved)\s+(?:back|later)", frozenset({"push", "moved"})),
        (r"(?<=wait)\s+\d+", None),  # a look-behind is outside the match
    ],
)
def test_required_literals(source: str, expected: frozenset[str] | None) -> None:
    assert required_literals(source) == expected


def test_prefilter_never_rules_out_a_match() -> None:
    """Every cue pattern, on every tuned message: a match implies a literal is present."""
    texts = [
        normalise(json.loads(line)["text"])
        for path in sorted(DATA.glob("messages_*.jsonl"))
        for line in path.read_text(encoding="utf-8").splitlines()
        if line.strip()
    ]
    for spec in _SPECS:
        lits = required_literals(spec.pattern.pattern)
        if lits is None:
            continue
        compiled = re.compile(spec.pattern.pattern)
        for text in texts:
            for m in compiled.finditer(text):
                assert any(s in m.group() for s in lits), (spec.pattern.pattern[:60], m.group())
