"""Per-family summaries of bench records: the rows of the paper's results table and more."""

from __future__ import annotations

import math
import statistics
from collections import Counter
from collections.abc import Iterable, Sequence

from pydantic import BaseModel, ConfigDict

from sitetwin.bench.records import Figures, Record

__all__ = ["FamilySummary", "SolverSummary", "TimeStats", "percentile", "summarize"]


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


def percentile(values: Sequence[float], q: float) -> float:
    """Nearest-rank percentile (``q`` in 0-100): a value that was actually measured."""
    ordered = sorted(values)
    rank = max(math.ceil(q / 100 * len(ordered)), 1)
    return ordered[rank - 1]


class TimeStats(_Frozen):
    """Seconds per instance."""

    mean: float
    median: float
    p95: float
    max: float
    total: float

    @classmethod
    def of(cls, seconds: Sequence[float]) -> TimeStats:
        if not seconds:
            return cls(mean=0.0, median=0.0, p95=0.0, max=0.0, total=0.0)
        return cls(
            mean=statistics.fmean(seconds),
            median=statistics.median(seconds),
            p95=percentile(seconds, 95),
            max=max(seconds),
            total=math.fsum(seconds),
        )


class SolverSummary(_Frozen):
    solver: str
    n: int
    optimal: int
    statuses: dict[str, int]
    max_variables: int
    max_constraints: int
    time: TimeStats

    @classmethod
    def of(cls, figures: Sequence[Figures]) -> SolverSummary:
        return cls(
            solver=figures[0].solver,
            n=len(figures),
            optimal=sum(f.optimal for f in figures),
            statuses=dict(Counter(f.status for f in figures)),
            max_variables=max(f.variables for f in figures),
            max_constraints=max(f.constraints for f in figures),
            time=TimeStats.of([f.wall_s for f in figures]),
        )


class FamilySummary(_Frozen):
    """One family: sizes, each solver's statuses and times, and the comparison."""

    family: str
    n: int
    failed: int
    tasks: tuple[int, int]
    robots: tuple[int, int]
    main: SolverSummary | None
    other: SolverSummary | None = None
    mean_time_ratio: float | None = None
    """Mean over instances of other/main time."""
    ratio_of_means: float | None = None
    """Mean other time / mean main time: the speed-up on the whole family."""
    both_optimal: int = 0
    agree: int = 0


def _summary(family: str, records: list[Record]) -> FamilySummary:
    built = [r for r in records if r.tasks]
    mains = [r.main for r in records if r.main is not None]
    others = [r.other for r in records if r.other is not None]
    ratios = [r.time_ratio for r in records if r.time_ratio is not None]
    main = SolverSummary.of(mains) if mains else None
    other = SolverSummary.of(others) if others else None
    ratio_of_means = None
    if main and other and main.time.mean > 0:
        ratio_of_means = other.time.mean / main.time.mean
    return FamilySummary(
        family=family,
        n=len(records),
        failed=sum(r.failed for r in records),
        tasks=(min((r.tasks for r in built), default=0), max((r.tasks for r in built), default=0)),
        robots=(
            min((r.robots for r in built), default=0),
            max((r.robots for r in built), default=0),
        ),
        main=main,
        other=other,
        mean_time_ratio=statistics.fmean(ratios) if ratios else None,
        ratio_of_means=ratio_of_means,
        both_optimal=sum(r.objectives_agree is not None for r in records),
        agree=sum(r.objectives_agree is True for r in records),
    )


def summarize(records: Iterable[Record]) -> list[FamilySummary]:
    """One summary per family, in the order the families first appear."""
    by_family: dict[str, list[Record]] = {}
    for r in records:
        by_family.setdefault(r.family, []).append(r)
    return [_summary(f, rs) for f, rs in by_family.items()]
