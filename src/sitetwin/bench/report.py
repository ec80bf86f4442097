"""A bench's reports in ``--out``: ``report.json``, ``report.md``, plots, plans.

Plots: ``times.svg`` always; ``gaps.svg`` where a gap means something (to the known value
of an external set, or to the solver's own bound at scale); ``compare.svg`` (time against
time per instance) when a second solver ran.

``report.json`` holds one flat record per instance plus the per-family summary, the
command line and the machine; ``report.md`` lays the summary out like the paper's results
table with reference figures beside ours; failed instances (and, on request, all) are
saved under ``plans/<name>/`` as files ``sitetwin check`` reads.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from sitetwin.bench.harness import Outcome
from sitetwin.bench.records import Artifacts, Record
from sitetwin.bench.stats import FamilySummary, SolverSummary, summarize
from sitetwin.bench.svg import COLORS, GapMark, Pair, Point, Series, gap_plot, ratio_plot, time_plot
from sitetwin.domain.io import dump_project

__all__ = [
    "Reference",
    "ReportInfo",
    "compare_plot",
    "gaps_plot",
    "markdown",
    "plot",
    "write_reports",
]

SHOWN_FAILURES = 20


@dataclass(frozen=True)
class Reference:
    """Published figures for one family (one row of a paper's table)."""

    label: str
    tasks: str
    robots: str
    max_variables: int
    max_constraints: int
    max_s: float
    mean_s: float


@dataclass(frozen=True)
class ReportInfo:
    """What the reports say about the run besides its records."""

    title: str
    command: str
    machine: Mapping[str, Any]
    settings: Mapping[str, Any]
    references: Mapping[str, Reference] = field(default_factory=dict)
    reference_name: str = "paper"
    gaps: Literal["known", "bound"] | None = None
    """Draw ``gaps.svg``: the gap to each instance's known value, or to its own bound."""


def _s(seconds: float) -> str:
    return f"{seconds:.3f}" if seconds < 100 else f"{seconds:.1f}"


def _range(lo_hi: tuple[int, int]) -> str:
    lo, hi = lo_hi
    return f"{lo}" if lo == hi else f"{lo}-{hi}"


def _ours(fam: FamilySummary, s: SolverSummary) -> list[str]:
    t = s.time
    return [
        _range(fam.tasks),
        _range(fam.robots),
        str(s.max_variables),
        str(s.max_constraints),
        _s(t.max),
        _s(t.mean),
        _s(t.median),
        _s(t.p95),
        f"{s.optimal}/{s.n}",
    ]


def _table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return lines + ["| " + " | ".join(row) + " |" for row in rows]


def _results_table(summaries: Sequence[FamilySummary], info: ReportInfo) -> list[str]:
    header = [
        "Family",
        "Source",
        "Tasks",
        "Robots",
        "Max # of Vars",
        "Max # of Cons.",
        "Max Time (s)",
        "Avg Time (s)",
        "Median (s)",
        "p95 (s)",
        "Proven optimal",
    ]
    rows: list[list[str]] = []
    for fam in summaries:
        ref = info.references.get(fam.family)
        label = ref.label if ref else fam.family
        for s in (fam.main, fam.other):
            if s is not None:
                rows.append([label, s.solver, *_ours(fam, s)])
                label = ""
        if ref is not None:
            rows.append(
                [
                    label,
                    info.reference_name,
                    ref.tasks,
                    ref.robots,
                    str(ref.max_variables),
                    str(ref.max_constraints),
                    f"{ref.max_s:.2f}",
                    f"{ref.mean_s:.2f}",
                    "",
                    "",
                    "",
                ]
            )
    return _table(header, rows)


def _compare_table(summaries: Sequence[FamilySummary]) -> list[str]:
    rows = []
    for fam in summaries:
        if fam.main is None or fam.other is None:
            continue
        a, b = fam.main, fam.other
        rows.append(
            [
                fam.family,
                str(fam.n),
                _s(a.time.mean),
                _s(b.time.mean),
                _s(a.time.total),
                _s(b.time.total),
                f"{fam.ratio_of_means or 0:.1f}x",
                f"{fam.mean_time_ratio or 0:.1f}x",
                f"{a.optimal}/{a.n}",
                f"{b.optimal}/{b.n}",
                f"{fam.agree}/{fam.both_optimal}",
            ]
        )
    if not rows:
        return []
    a_name = summaries[0].main.solver if summaries[0].main else "main"
    b_name = summaries[0].other.solver if summaries[0].other else "other"
    header = [
        "Family",
        "n",
        f"{a_name} mean (s)",
        f"{b_name} mean (s)",
        f"{a_name} total (s)",
        f"{b_name} total (s)",
        "ratio of means",
        "mean of ratios",
        f"{a_name} proven",
        f"{b_name} proven",
        "same optimum (both proven)",
    ]
    return ["", f"## {a_name} against {b_name}", "", *_table(header, rows)]


def _makespan_note(records: Sequence[Record]) -> list[str]:
    """Say so when the compared solvers minimise different things."""
    if not any(r.compared_on == "makespan" for r in records):
        return []
    return [
        "",
        "The two solvers minimise different objectives (the second one makespan alone), so "
        "they are compared on makespan: 'same optimum' counts instances where both proved "
        "their own optimum and the makespans are equal; a plan below the other's proven "
        "makespan bound would be a failure. Our solver's proof is for its own objective.",
    ]


def _failures(records: Sequence[Record]) -> list[str]:
    failed = [r for r in records if r.failed]
    if not failed:
        return ["", "No failures: every plan passed `plan.check`."]
    lines = ["", f"## Failures ({len(failed)})", ""]
    for r in failed[:SHOWN_FAILURES]:
        lines.append(f"- `{r.name}`: " + "; ".join(r.failures))
    if len(failed) > SHOWN_FAILURES:
        lines.append(f"- ... and {len(failed) - SHOWN_FAILURES} more (see report.json)")
    return lines


def _unproven(records: Sequence[Record]) -> list[str]:
    missed = [r for r in records if r.main is not None and not r.main.optimal]
    if not missed:
        return []
    names = ", ".join(
        f"`{r.name}` ({r.main.status}, gap {r.main.gap or 0:.2%})"
        for r in missed[:SHOWN_FAILURES]
        if r.main is not None
    )
    more = f" and {len(missed) - SHOWN_FAILURES} more" if len(missed) > SHOWN_FAILURES else ""
    return ["", f"Not proven optimal in the time limit ({len(missed)}): {names}{more}."]


def markdown(outcome: Outcome, info: ReportInfo) -> str:
    summaries = summarize(outcome.records)
    m = info.machine
    settings = ", ".join(f"{k} {v}" for k, v in info.settings.items())
    lines = [
        f"# {info.title}",
        "",
        f"Command: `{info.command}`",
        "",
        f"Machine: {m.get('cpu_count')} CPUs, {m.get('platform')}, Python {m.get('python')}, "
        f"OR-Tools {m.get('ortools')}, sitetwin {m.get('sitetwin')} ({m.get('git')}), "
        f"{m.get('date')}, load average at start {m.get('load_average')}.",
        "",
        f"Settings: {settings}. Wall time of the run: {_s(outcome.wall_s)} s.",
        "",
        "Times are each solve's wall time (model building included); p95 is nearest-rank.",
        "",
        *_results_table(summaries, info),
        *_compare_table(summaries),
        *_makespan_note(outcome.records),
        *_unproven(outcome.records),
        *_failures(outcome.records),
    ]
    return "\n".join(lines) + "\n"


def plot(outcome: Outcome, info: ReportInfo) -> str:
    """``times.svg``: every family, one box per solver, the references as dashed marks."""

    def label(family: str) -> str:
        ref = info.references.get(family)
        return ref.label if ref else family

    groups = [label(f.family) for f in summarize(outcome.records)]
    by_solver: dict[str, dict[str, list[Point]]] = {}
    for r in outcome.records:
        for fig in (r.main, r.other):
            if fig is not None:
                pts = by_solver.setdefault(fig.solver, {}).setdefault(label(r.family), [])
                pts.append(Point(fig.wall_s, fig.optimal))
    series = [
        Series(name, points, COLORS[i % len(COLORS)])
        for i, (name, points) in enumerate(by_solver.items())
    ]
    name = info.reference_name
    refs = {
        ref.label: [(f"{name} max", ref.max_s), (f"{name} mean", ref.mean_s)]
        for ref in info.references.values()
    }
    return time_plot(f"{info.title}: seconds per solve", groups, series, refs)


def gaps_plot(outcome: Outcome, info: ReportInfo) -> str:
    """``gaps.svg``: the main solver's gap per instance, sorted."""
    marks = []
    for r in outcome.records:
        m = r.main
        gap = r.gap_to_known if info.gaps == "known" else (m.gap if m else None)
        if m is None or m.objective is None:
            gap = None
        marks.append(GapMark(r.name, r.family, gap, m is not None and m.optimal))
    label = "gap to the known value" if info.gaps == "known" else "gap to the solver's bound"
    return gap_plot(f"{info.title}: {label}", label, marks)


def compare_plot(outcome: Outcome, info: ReportInfo) -> str | None:
    """``compare.svg``: the second solver's time against the main solver's (None if none)."""
    pairs = [
        Pair(r.name, r.main.wall_s, r.other.wall_s, r.objectives_agree)
        for r in outcome.records
        if r.main is not None and r.other is not None
    ]
    if not pairs:
        return None
    first = next(r for r in outcome.records if r.main is not None and r.other is not None)
    assert first.main is not None and first.other is not None
    a, b = first.main.solver, first.other.solver
    return ratio_plot(f"{info.title}: {b} against {a}, seconds per solve", a, b, pairs)


def _json(outcome: Outcome, info: ReportInfo) -> dict[str, Any]:
    return {
        "title": info.title,
        "command": info.command,
        "machine": dict(info.machine),
        "settings": dict(info.settings),
        "wall_s": outcome.wall_s,
        "ok": outcome.ok,
        "failed": [r.name for r in outcome.failures],
        "summary": [s.model_dump(mode="json") for s in summarize(outcome.records)],
        "records": [r.flat() for r in outcome.records],
    }


def write_reports(out: Path, outcome: Outcome, info: ReportInfo) -> list[Path]:
    """Write every report into ``out`` (created if needed); the paths written."""
    out.mkdir(parents=True, exist_ok=True)
    written = [out / "report.json", out / "report.md", out / "times.svg"]
    written[0].write_text(json.dumps(_json(outcome, info), indent=1) + "\n", encoding="utf-8")
    written[1].write_text(markdown(outcome, info), encoding="utf-8")
    written[2].write_text(plot(outcome, info), encoding="utf-8")
    if info.gaps is not None:
        written.append(out / "gaps.svg")
        written[-1].write_text(gaps_plot(outcome, info), encoding="utf-8")
    if (compared := compare_plot(outcome, info)) is not None:
        written.append(out / "compare.svg")
        written[-1].write_text(compared, encoding="utf-8")
    kept = [r for r in outcome.records if r.artifacts is not None]
    if kept:
        written.append(out / "plans")
        for r in kept:
            assert r.artifacts is not None
            _save_artifacts(out / "plans" / r.name, r.artifacts)
    return written


def _save_artifacts(folder: Path, a: Artifacts) -> None:
    """``project.json``, ``plan-<solver>.json`` [, ``previous.json``]: ready for ``check``."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "project.json").write_text(dump_project(a.project, "json"), encoding="utf-8")
    plans = {f"plan-{n}": p for n, p in a.plans.items()}
    if a.previous is not None:
        plans["previous"] = a.previous
    for stem, plan in plans.items():
        text = json.dumps(plan.model_dump(mode="json"), indent=1) + "\n"
        (folder / f"{stem}.json").write_text(text, encoding="utf-8")
    if a.at_hours is not None:
        (folder / "at_hours.txt").write_text(f"{a.at_hours:g}\n", encoding="utf-8")
