"""Score a reader on a hand-written corpus of site messages with the paper's metrics.

A corpus is JSON lines ``{"id", "project", "text", "expected": [typed changes],
"ambiguous"}``; ``project`` is ``"case"`` (the paper's case study), ``"paper"`` (the paper's
catalogue with six robots of each type) or a project file. Changes are compared in the
paper's form: a robot down (up) is its type's number change of -1 (+1), and the number
changes of one type are summed, so "R1-1 is down" and "one cargo robot fewer" are the same
answer. Everything else is as in ``score``: multisets, hours at 1e-6.
"""

from __future__ import annotations

import json
import time
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from sitetwin.bench.narratives.generate import narrative_project
from sitetwin.bench.narratives.score import Key, Metrics, Outcome, TypeScore, key, metrics
from sitetwin.bench.narratives.score import per_type as type_scores
from sitetwin.changes import Change, RobotCount, RobotDown, RobotUp
from sitetwin.changes.vocabulary import change_list_adapter
from sitetwin.domain import Project, load_project, paper_case_study
from sitetwin.errors import SiteTwinError
from sitetwin.nl import Backend

__all__ = [
    "Message",
    "MessageResult",
    "MessageScore",
    "load_messages",
    "paper_keys",
    "project_for",
    "run_messages",
    "score_messages",
]


@dataclass(frozen=True)
class Message:
    """One hand-written message and the changes it states."""

    id: str
    project: str
    text: str
    expected: tuple[Change, ...]
    ambiguous: bool = False
    note: str = ""


@dataclass(frozen=True)
class MessageResult:
    """One message read: its outcome, what was read and asked."""

    message: Message
    outcome: Outcome
    predicted: tuple[Change, ...]
    questions: tuple[str, ...]


@dataclass(frozen=True)
class MessageScore:
    """The corpus' figures: pooled metrics, per type, latency, the ambiguous ones asked."""

    overall: Metrics
    types: list[TypeScore]
    latency_ms: dict[str, float]
    ambiguous: int
    ambiguous_asked: int


def load_messages(path: Path) -> list[Message]:
    """The corpus' lines; a bad line is an ``InputError``-style ``ValueError`` naming it."""
    out: list[Message] = []
    for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        if not line.strip():
            continue
        try:
            item = json.loads(line)
            expected = tuple(change_list_adapter.validate_python(item["expected"]))
            out.append(
                Message(
                    id=str(item.get("id", n)),
                    project=str(item.get("project", "case")),
                    text=str(item["text"]),
                    expected=expected,
                    ambiguous=bool(item.get("ambiguous", False)),
                    note=str(item.get("note", "")),
                )
            )
        except (json.JSONDecodeError, KeyError, TypeError, ValidationError) as e:
            raise ValueError(f"{path}:{n}: not a message line ({type(e).__name__})") from None
    return out


@cache
def _named_project(name: str) -> Project:
    if name == "case":
        return paper_case_study()
    if name == "paper":
        return narrative_project()
    return load_project(Path(name))


def project_for(message: Message, override: str | None = None) -> Project:
    """The project a message is read against (``override`` for every message if given)."""
    return _named_project(override or message.project)


def paper_keys(changes: Iterable[Change], project: Project) -> tuple[Key, ...]:
    """Keys in the paper's form, robot downs/ups folded into their type's number change."""
    counts: Counter[str] = Counter()
    keys: list[Key] = []
    for c in changes:
        if isinstance(c, RobotDown | RobotUp):
            robot = project.robot_by_id.get(c.robot)
            rt = robot.type if robot is not None else c.robot
            counts[rt] += -1 if isinstance(c, RobotDown) else 1
        elif isinstance(c, RobotCount):
            counts[c.robot_type] += c.delta
        else:
            keys.append(key(c))
    keys += [key(RobotCount(robot_type=rt, delta=d)) for rt, d in sorted(counts.items()) if d]
    return tuple(keys)


def run_messages(
    messages: Sequence[Message],
    reader: Backend,
    override: str | None = None,
    advance: Callable[[], None] = lambda: None,
) -> list[MessageResult]:
    """Read every message; a failed read counts as reading nothing."""
    out: list[MessageResult] = []
    for m in messages:
        project = project_for(m, override)
        start = time.perf_counter()
        error: str | None = None
        predicted: tuple[Change, ...] = ()
        questions: tuple[str, ...] = ()
        try:
            result = reader(m.text, project)
            predicted = tuple(result.change_list)
            questions = tuple(q.question for q in result.questions)
        except SiteTwinError as e:
            error = str(e)
        seconds = time.perf_counter() - start
        gold = paper_keys(m.expected, project)
        outcome = Outcome(1, gold, paper_keys(predicted, project), seconds, error)
        out.append(MessageResult(m, outcome, predicted, questions))
        advance()
    return out


def _quantile(values: Sequence[float], q: float) -> float:
    ordered = sorted(values)
    if not ordered:
        return 0.0
    return ordered[min(len(ordered) - 1, max(0, round(q * (len(ordered) - 1))))]


def score_messages(results: Sequence[MessageResult]) -> MessageScore:
    outcomes = [r.outcome for r in results]
    ms = [o.seconds * 1000 for o in outcomes]
    latency = {
        "p50": _quantile(ms, 0.5),
        "p95": _quantile(ms, 0.95),
        "max": max(ms, default=0.0),
        "mean": sum(ms) / len(ms) if ms else 0.0,
    }
    ambiguous = [r for r in results if r.message.ambiguous]
    return MessageScore(
        overall=metrics(outcomes),
        types=type_scores(outcomes),
        latency_ms=latency,
        ambiguous=len(ambiguous),
        ambiguous_asked=sum(bool(r.questions) for r in ambiguous),
    )


def miss_record(r: MessageResult) -> dict[str, Any]:
    """What a report lists for a message not fully right."""
    return {
        "id": r.message.id,
        "text": r.message.text,
        "gold": [list(k) for k in r.outcome.gold],
        "read": [list(k) for k in r.outcome.predicted],
        "questions": list(r.questions),
        "error": r.outcome.error,
    }
