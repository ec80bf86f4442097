"""Run one reader over narratives: what it extracted, how long it took, what went wrong."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from sitetwin.bench.narratives.generate import Narrative
from sitetwin.bench.narratives.score import Outcome, key
from sitetwin.domain import Project
from sitetwin.errors import SiteTwinError
from sitetwin.nl import Backend, Interpretation

__all__ = ["Result", "run"]


@dataclass(frozen=True)
class Result:
    """One narrative read."""

    narrative: Narrative
    outcome: Outcome
    interpretation: Interpretation | None


def run(
    narratives: Sequence[Narrative],
    backend: Backend,
    project: Project,
    advance: Callable[[], None] = lambda: None,
) -> list[Result]:
    """Read every narrative; a failed read (a service error) counts as extracting nothing."""
    out: list[Result] = []
    for n in narratives:
        start = time.perf_counter()
        interpretation: Interpretation | None
        error: str | None = None
        try:
            interpretation = backend(n.text, project)
        except SiteTwinError as e:
            interpretation, error = None, str(e)
        seconds = time.perf_counter() - start
        predicted = tuple(key(c) for c in interpretation.change_list) if interpretation else ()
        gold = tuple(key(c) for c in n.gold)
        out.append(Result(n, Outcome(n.group, gold, predicted, seconds, error), interpretation))
        advance()
    return out
