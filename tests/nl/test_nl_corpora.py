"""Three hand-written corpora by authors who never saw the rules (emails and minutes in
``messages_a``; terse texts, typos and voice notes in ``messages_b``; voice dictation,
non-native English, formal client letters, robot technicians' logs and end-of-shift
summaries in ``messages_c``; supplier notices, Slack threads, radio logs, quoted mails,
paper-style narratives with capability descriptions and hard distractors in
``messages_de``, the former ``bench/corpora/fresh.jsonl`` of authors d and e;
superintendent emails, forwards and a technician naming robots by what they are in
``messages_f``; foreman texts, radio transcripts and a second-language engineer in
``messages_g``, the former ``fresh2_f`` / ``fresh2_g``; a PM's multi-speaker group chat,
vague client emails and meeting minutes in ``messages_h``, the former ``fresh2_h``), read as the
paper scores: robot down/up count as their type's number change of -1/+1. These are the
authors' tune parts; their held-out parts are not in the repository.

The messages the rules still get wrong are listed in ``MISSES`` and marked as strict
expected failures, so a fix shows up as an unexpected pass and the list must shrink.
"""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import pytest

from sitetwin.bench.narratives.messages import (
    Message,
    load_messages,
    paper_keys,
    project_for,
)
from sitetwin.nl import interpret

DATA = Path(__file__).parent / "data"
CORPORA = (
    "messages_a.jsonl",
    "messages_b.jsonl",
    "messages_c.jsonl",
    "messages_de.jsonl",
    "messages_f.jsonl",
    "messages_g.jsonl",
    "messages_h.jsonl",
    "messages_j.jsonl",
    "messages_k.jsonl",
)
MESSAGES = [m for f in CORPORA for m in load_messages(DATA / f)]
THRESHOLDS = {
    "a": 0.93,
    "b": 0.99,
    "c": 0.97,
    "d": 0.98,
    "e": 0.94,
    "f": 0.9,
    "g": 0.97,
    "h": 0.91,
    "j": 0.9,
    "k": 0.89,
}
"""Fully right per author, just under what the rules reach: a regression fails here too."""
MISSES = frozenset(
    [
        "a-0017",
        "a-0019",
        "a-0023",
        "a-0044",
        "a-0065",
        "a-0097",
        "a-0110",
        "b-0042",
        "c-0066",
        "c-0085",
        # messages_de: tuned on in round 5
        "d-0032",
        "d-0137",
        "e-0023",
        "e-0026",
        "e-0040",
        "e-0084",
        "e-0100",
        "e-0127",
        "e-0137",
        "e-0139",
        # messages_f, messages_g (the former bench/corpora/fresh2_f, _g): tuned on in round 5
        "f-0005",
        "f-0013",
        "f-0027",
        "f-0035",
        "f-0038",
        "f-0041",
        "f-0069",
        "f-0075",
        "f-0087",
        "f-0088",
        "f-0094",
        "f-0129",
        "f-0137",
        "f-0142",
        "g-0074",
        "g-0081",
        "g-0085",
        # messages_h (the former bench/corpora/fresh2_h): tuned on in round 6
        "h-0006",
        "h-0030",
        "h-0054",
        "h-0056",
        "h-0059",
        "h-0066",
        "h-0068",
        "h-0076",
        "h-0080",
        "h-0090",
        "h-0093",
        "h-0105",
        "h-0149",
        # messages_j (the former bench/corpora/fresh2_j): tuned on in round 7
        "j-0014",
        "j-0017",
        "j-0019",
        "j-0028",
        "j-0045",
        "j-0066",
        "j-0072",
        "j-0073",
        "j-0076",
        "j-0077",
        "j-0098",
        "j-0103",
        "j-0124",
        "j-0147",
        # messages_k (the former bench/corpora/fresh2_k): tuned on in round 7
        "k-0004",
        "k-0008",
        "k-0010",
        "k-0037",
        "k-0041",
        "k-0053",
        "k-0062",
        "k-0072",
        "k-0076",
        "k-0102",
        "k-0103",
        "k-0127",
        "k-0134",
        "k-0136",
        "k-0140",
    ]
)


def _case(m: Message) -> object:
    marks = [pytest.mark.xfail(strict=True, reason="not read right yet")] if m.id in MISSES else []
    return pytest.param(m, id=m.id, marks=marks)


def _right(message: Message) -> bool:
    project = project_for(message)
    result = interpret(message.text, project)
    return Counter(paper_keys(result.change_list, project)) == Counter(
        paper_keys(message.expected, project)
    )


@pytest.mark.parametrize("message", [_case(m) for m in MESSAGES])
def test_corpus_message(message: Message) -> None:
    project = project_for(message)
    result = interpret(message.text, project)
    got = Counter(paper_keys(result.change_list, project))
    assert got == Counter(paper_keys(message.expected, project)), result.questions


@pytest.mark.parametrize("author", sorted(THRESHOLDS))
def test_corpus_rate(author: str) -> None:
    mine = [m for m in MESSAGES if m.id.startswith(f"{author}-")]
    rate = sum(_right(m) for m in mine) / len(mine)
    assert rate >= THRESHOLDS[author], f"{author}: {rate:.1%}"


def test_corpora_are_whole() -> None:
    assert len(MESSAGES) == 1390
    assert len({m.id for m in MESSAGES}) == len(MESSAGES)
    assert {m.id for m in MESSAGES} >= MISSES
