"""``hybrid``: the rules read everything; a model re-reads only what the rules were unsure of.

Unsure means a question, a change below the confidence threshold, or a *silent* clause: one
that names a task or robot of the project but yielded neither a change nor a question (the
rules miss phrasings they do not know without a sound; the narrative benchmark shows it).
The model sees the whole text for context but is asked about those clauses only; its
answer replaces the rules' reading there, and the merged list is checked once more as a
whole. If the model cannot be reached, the rules' reading stands with a note saying so.
"""

from __future__ import annotations

from sitetwin.domain.models import Project
from sitetwin.nl.check import Draft, settle
from sitetwin.nl.clauses import split_clauses
from sitetwin.nl.linking import linker_for
from sitetwin.nl.llm.backend import LLMReader
from sitetwin.nl.llm.errors import LLMError
from sitetwin.nl.model import Clarification, Interpretation
from sitetwin.nl.rules import interpret_rules
from sitetwin.nl.text import normalise

__all__ = ["Hybrid", "silent_clauses", "unsure_regions"]

Span = tuple[int, int]


def _overlaps(a: Span, b: Span) -> bool:
    return a[0] < b[1] and b[0] < a[1]


def silent_clauses(text: str, project: Project, read: Interpretation) -> list[Span]:
    """Clauses that name a task or robot but gave no change and no question."""
    normal = normalise(text)
    linker = linker_for(project)
    said = [e.span for e in read.changes] + [q.span for q in read.questions]
    out: list[Span] = []
    for c in split_clauses(normal):
        if c.question or any(_overlaps((c.start, c.end), s) for s in said):
            continue
        if linker.robots(normal, c.start, c.end) or linker.tasks(normal, c.start, c.end):
            out.append((c.start, c.end))
    return out


def unsure_regions(text: str, spans: list[Span]) -> list[Span]:
    """The clauses holding the unsure spans, merged where they touch."""
    clauses = [(c.start, c.end) for c in split_clauses(normalise(text))]
    regions: list[Span] = []
    for span in spans:
        hit = [c for c in clauses if _overlaps(c, span)] or [span]
        regions.append((min(s for s, _ in hit), max(e for _, e in hit)))
    merged: list[Span] = []
    for s, e in sorted(regions):
        if merged and s <= merged[-1][1]:
            merged[-1] = (merged[-1][0], max(e, merged[-1][1]))
        else:
            merged.append((s, e))
    return merged


class Hybrid:
    """Rules first, the model for the rest."""

    name = "hybrid"

    def __init__(self, llm: LLMReader, threshold: float) -> None:
        self.llm = llm
        self.threshold = threshold

    def __call__(self, text: str, project: Project) -> Interpretation:
        first = interpret_rules(text, project)
        unsure = [q.span for q in first.questions]
        unsure += [e.span for e in first.changes if e.confidence < self.threshold]
        unsure += silent_clauses(text, project, first)
        if not unsure:
            return first.model_copy(update={"backend": self.name})
        regions = unsure_regions(text, unsure)
        try:
            second = self.llm.read(text, project, focus=regions)
        except LLMError as e:
            note = f"hybrid: the model was not asked ({e}); the rules' reading stands"
            return first.model_copy(update={"backend": self.name, "notes": [note]})

        def inside(span: Span) -> bool:
            return any(_overlaps(span, r) for r in regions)

        items: list[Draft | Clarification] = [
            Draft(e.change, e.span, e.confidence) for e in first.changes if not inside(e.span)
        ]
        items += [q for q in first.questions if not inside(q.span)]
        items += [Draft(e.change, e.span, e.confidence) for e in second.changes if inside(e.span)]
        items += [q for q in second.questions if inside(q.span)]
        items.sort(key=lambda i: i.span[0])
        return settle(text, project, self.name, items, second.notes)
