"""A model's answer -> drafts, questions, and the problems to send back to it.

Accepts our typed changes (``{"kind": ...}``) and the paper's (``{"constraint_type": ...}``)
in one list. Every problem is a line the model can act on: not JSON, a field missing, an id
the project lacks, a change that does not apply after the ones before it.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from typing import Any

from pydantic import TypeAdapter, ValidationError
from rapidfuzz import fuzz

from sitetwin.changes import Change, apply_one, describe, from_paper
from sitetwin.domain.models import Project
from sitetwin.errors import InputError
from sitetwin.nl.check import Draft, is_no_op, problem
from sitetwin.nl.model import About, Clarification

__all__ = ["LLM_CONFIDENCE", "Reading", "locate", "read_answer"]

LLM_CONFIDENCE = 0.9
"""A model's change whose evidence is found word for word in the text."""

_CHANGE: TypeAdapter[Change] = TypeAdapter(Change)


@dataclass
class Reading:
    """What one answer yields."""

    items: list[Draft | Clarification] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)
    """For the model: what to fix (empty if the answer can be used as it is)."""
    invalid: list[Clarification] = field(default_factory=list)
    """For the user, if retries run out: the changes that could not be used."""


def locate(text: str, quote: str) -> tuple[tuple[int, int], float]:
    """Where the model's evidence is in the text, and how well it matches (0..1)."""
    q = quote.strip().strip("\"'")
    if not q or not text:
        return (0, len(text)), 0.0
    i = text.lower().find(q.lower())
    if i >= 0:
        return (i, i + len(q)), 1.0
    words = re.findall(r"\w+", q)
    if words:
        m = re.search(r"\W+".join(map(re.escape, words)), text, re.IGNORECASE)
        if m:
            return (m.start(), m.end()), 0.95
    hit = fuzz.partial_ratio_alignment(q.lower(), text.lower())
    if hit is not None and hit.score >= 80 and hit.dest_end > hit.dest_start:
        return (hit.dest_start, hit.dest_end), round(hit.score / 100, 3)
    return (0, len(text)), 0.0


def _confidence(score: float) -> float:
    if score >= 0.95:
        return LLM_CONFIDENCE
    return round(LLM_CONFIDENCE * (0.85 if score >= 0.8 else 0.7), 3)


def _decode(answer: object) -> tuple[dict[str, Any] | None, str | None]:
    if isinstance(answer, str):
        try:
            answer = json.loads(answer)
        except ValueError as e:
            return None, f"the answer is not valid JSON ({e})"
    if not isinstance(answer, dict) or not isinstance(answer.get("changes"), list):
        return None, 'the answer must be a JSON object {"changes": [...], "questions": [...]}'
    return answer, None


def _change(entry: Any, i: int) -> tuple[Change | None, str, str | None]:
    """The change in one entry, its evidence, or what is wrong with it."""
    if not isinstance(entry, dict):
        return None, "", f"changes[{i}]: expected an object"
    body = dict(entry)
    evidence = body.pop("evidence", "")
    evidence = evidence if isinstance(evidence, str) else ""
    if "constraint_type" in body:
        try:
            return from_paper({"changes": [body]})[0], evidence, None
        except InputError as e:
            return None, evidence, f"changes[{i}]: {str(e).removeprefix('changes[0]')}"
    if "kind" not in body:
        return None, evidence, f'changes[{i}]: no "kind"'
    try:
        return _CHANGE.validate_python(body), evidence, None
    except ValidationError as e:
        err = e.errors()[0]
        where = ".".join(str(p) for p in err["loc"][1:]) or str(body.get("kind"))
        return None, evidence, f"changes[{i}].{where}: {err['msg']}"


def _about(candidates: list[str], question: str, project: Project) -> About:
    robots = set(project.robot_types) | {r.id for r in project.robots}
    if candidates:
        return "robot" if all(c in robots for c in candidates) else "task"
    q = question.lower()
    if re.search(r"\bhow\s+(?:long|many|much)\b|\bby\s+how\b", q):
        return "amount"
    if re.search(r"\bwhen\b|\bwhat\s+time\b|\bwhich\s+hour\b", q):
        return "time"
    return "confirm"


def _questions(answer: dict[str, Any], text: str, project: Project) -> list[Clarification]:
    known = {*project.tasks, *project.robot_types, *(r.id for r in project.robots)}
    out: list[Clarification] = []
    raw = answer.get("questions")
    for q in raw if isinstance(raw, list) else []:
        if not isinstance(q, dict) or not isinstance(q.get("question"), str):
            continue
        question = q["question"].strip()
        if not question:
            continue
        cands = q.get("candidates")
        candidates = [c for c in cands if c in known] if isinstance(cands, list) else []
        evidence = q.get("evidence")
        span, _ = locate(text, evidence if isinstance(evidence, str) else "")
        out.append(
            Clarification(
                question=question if question.endswith("?") else question + "?",
                span=span,
                text=text[span[0] : span[1]],
                candidates=list(dict.fromkeys(candidates)),
                about=_about(candidates, question, project),
            )
        )
    return out


def read_answer(answer: object, text: str, project: Project) -> Reading:
    """Check an answer against the project, change by change, in the model's order."""
    reading = Reading()
    decoded, wrong = _decode(answer)
    if decoded is None:
        reading.problems.append(wrong or "unusable answer")
        return reading
    running = project
    for i, entry in enumerate(decoded["changes"]):
        change, evidence, wrong = _change(entry, i)
        span, score = locate(text, evidence)
        if change is None:
            reading.problems.append(wrong or f"changes[{i}]: unusable")
            continue
        if is_no_op(project, change):
            continue
        why = problem(running, change)
        if why is not None:
            said = describe(change, running)
            reading.problems.append(f"changes[{i}] ({said}): {why}")
            reading.invalid.append(
                Clarification(
                    question=f"{said} cannot be applied ({why}); what is meant?",
                    span=span,
                    text=text[span[0] : span[1]],
                    about="invalid",
                )
            )
            continue
        running = apply_one(running, change)
        reading.items.append(Draft(change, span, _confidence(score)))
    reading.items.extend(_questions(decoded, text, project))
    return reading


def feedback(problems: list[str]) -> str:
    """The retry message: what was wrong, and to answer again in full."""
    lines = "\n".join(f"- {p}" for p in problems)
    return (
        "Your answer could not be used:\n"
        f"{lines}\n"
        "Answer again with the complete corrected JSON (every change, not only the corrected "
        "ones), using only ids from CONTEXT."
    )
