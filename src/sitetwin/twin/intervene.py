"""Previews of interventions: what a text (or a list of typed changes) would change.

The natural-language reader is ``sitetwin.nl.interpret``; it is imported only when a text
arrives, and if it is not installed the preview says so and carries no changes (typed changes
still work). Nothing here applies anything: the preview is what a person confirms.
"""

from __future__ import annotations

import importlib
from collections.abc import Sequence
from typing import Any

from sitetwin.changes import Change, apply, describe
from sitetwin.domain.models import Project
from sitetwin.errors import InputError
from sitetwin.twin.events import Evidence, Preview

__all__ = ["NO_READER", "preview_changes", "preview_text"]

NO_READER = "natural-language interpretation is not available here; submit typed changes"


def _problem(project: Project, changes: Sequence[Change]) -> str | None:
    try:
        apply(project, changes)
    except InputError as e:
        return str(e)
    return None


def preview_changes(
    project: Project, changes: Sequence[Change], backend: str | None = None
) -> Preview:
    """A preview of typed changes: descriptions, and why they cannot apply (if so)."""
    return Preview(
        backend=backend,
        changes=tuple(changes),
        descriptions=tuple(describe(c, project) for c in changes),
        error=_problem(project, changes) if changes else None,
    )


def _interpreter() -> Any | None:
    try:
        return importlib.import_module("sitetwin.nl")
    except ImportError:
        return None


def preview_text(text: str, project: Project, backend: str = "rules") -> Preview:
    """Read ``text`` against ``project`` (changes with evidence, and questions)."""
    nl = _interpreter()
    if nl is None or not hasattr(nl, "interpret"):
        return Preview(questions=(NO_READER,))
    reading = nl.interpret(text, project, backend=backend)
    changes = [e.change for e in reading.changes]
    base = preview_changes(project, changes, backend=reading.backend)
    return base.model_copy(
        update={
            "evidence": tuple(
                Evidence(text=e.text, span=tuple(e.span), confidence=e.confidence)
                for e in reading.changes
            ),
            "questions": tuple(q.question for q in reading.questions),
        }
    )
