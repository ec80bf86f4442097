"""``sitetwin bench narratives`` without the command line: generate, read, score, report."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from sitetwin.bench.machine import machine_info
from sitetwin.bench.narratives.generate import generate, narrative_project
from sitetwin.bench.narratives.report import RunInfo, write_reports
from sitetwin.bench.narratives.run import Result, run
from sitetwin.bench.narratives.score import Score
from sitetwin.bench.narratives.templates import TEMPLATE_SETS
from sitetwin.nl import make_backend

__all__ = ["run_benchmark"]


def run_benchmark(
    out_dir: Path,
    *,
    n: int,
    seed: int,
    sets: Sequence[str],
    backend: str = "rules",
    command: str = "",
    options: dict[str, Any] | None = None,
    advance: Callable[[], None] = lambda: None,
) -> tuple[dict[str, Score], list[Path]]:
    """Read ``n`` narratives of each template set with ``backend``; write the reports."""
    options = options or {}
    reader = make_backend(backend, **options)
    project = narrative_project()
    results: dict[str, list[Result]] = {}
    for name in sets:
        narratives = generate(n, seed, TEMPLATE_SETS[name])
        results[name] = run(narratives, reader, project, advance)
    info = RunInfo(
        command=command,
        backend=backend,
        model=options.get("model"),
        n=n,
        seed=seed,
        machine=machine_info(),
    )
    return write_reports(out_dir, info, results, project)
