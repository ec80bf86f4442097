"""How a run compares with the published values: counts at / below / above the known makespan.

Added to the harness's reports (``report.md`` section, ``report.json`` key ``known``): the
harness's table measures time and proofs, this one measures the answer.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict

from sitetwin.bench.records import Record

__all__ = ["KnownSummary", "append_known", "known_summaries"]

SHOWN = 30


class KnownSummary(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    family: str
    n: int
    at_known: int
    """Makespan equal to the known value."""
    below_known: int
    """Better than the best known (impossible where the known value is a proven optimum)."""
    above_known: int
    no_plan: int
    proven_optimal: int
    known_proven: int
    """Instances whose known value is a proven optimum."""
    optima_matched: int
    """... of which we are at that optimum."""
    match_or_beat_open: int
    """Instances with only a best known value where we match or beat it."""
    mean_gap: float
    max_gap: float
    total_s: float

    @classmethod
    def of(cls, family: str, records: Sequence[Record]) -> KnownSummary:
        gaps = [r.gap_to_known for r in records if r.gap_to_known is not None]
        proven_known = [r for r in records if r.meta.get("known_proven")]
        open_known = [r for r in records if not r.meta.get("known_proven")]

        def count(rs: Sequence[Record], test: str) -> int:
            return sum(1 for r in rs if r.gap_to_known is not None and _test(r.gap_to_known, test))

        return cls(
            family=family,
            n=len(records),
            at_known=count(records, "eq"),
            below_known=count(records, "lt"),
            above_known=count(records, "gt"),
            no_plan=sum(1 for r in records if r.gap_to_known is None),
            proven_optimal=sum(1 for r in records if r.main is not None and r.main.optimal),
            known_proven=len(proven_known),
            optima_matched=count(proven_known, "eq"),
            match_or_beat_open=count(open_known, "le"),
            mean_gap=sum(gaps) / len(gaps) if gaps else 0.0,
            max_gap=max(gaps, default=0.0),
            total_s=sum(r.main.wall_s for r in records if r.main is not None),
        )


def _test(gap: float, test: str) -> bool:
    eps = 1e-9
    return {
        "eq": abs(gap) <= eps,
        "lt": gap < -eps,
        "gt": gap > eps,
        "le": gap <= eps,
    }[test]


def _as_other(r: Record) -> Record:
    """The record seen from its second solver (gap to known recomputed)."""
    o, known = r.other, r.known_objective
    gap = None
    if o is not None and o.objective is not None and known is not None:
        gap = (o.objective - known) / max(abs(known), 1e-9)
    return r.model_copy(update={"main": o, "other": None, "gap_to_known": gap})


def known_summaries(records: Sequence[Record]) -> list[KnownSummary]:
    """Per family; with a second solver, its rows too (family ``j30 (pyjobshop)``)."""
    families = list(dict.fromkeys(r.family for r in records))
    out = [KnownSummary.of(f, [r for r in records if r.family == f]) for f in families]
    for f in families:
        others = [_as_other(r) for r in records if r.family == f and r.other is not None]
        if others and (name := next(r.main.solver for r in others if r.main is not None)):
            out.append(KnownSummary.of(f"{f} ({name})", others))
    return out


def _markdown(records: Sequence[Record], summaries: Sequence[KnownSummary]) -> list[str]:
    header = [
        "Family", "n", "at known", "below known", "above known", "no plan", "proven optimal",
        "known optima matched", "open: match or beat", "mean gap", "max gap", "total time (s)",
    ]  # fmt: skip
    lines = ["", "## Against the known values", ""]
    lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for s in summaries:
        open_n = s.n - s.known_proven
        row = [
            s.family, str(s.n), str(s.at_known), str(s.below_known), str(s.above_known),
            str(s.no_plan), f"{s.proven_optimal}/{s.n}", f"{s.optima_matched}/{s.known_proven}",
            f"{s.match_or_beat_open}/{open_n}", f"{s.mean_gap:.2%}", f"{s.max_gap:.2%}",
            f"{s.total_s:.1f}",
        ]  # fmt: skip
        lines.append("| " + " | ".join(row) + " |")
    off = [r for r in records if r.gap_to_known is None or abs(r.gap_to_known) > 1e-9]
    if off:
        lines += ["", f"Not at the known value ({len(off)}):", ""]
        lines += ["| instance | ours | known | known is | status | bound | seconds |"]
        lines += ["|---|---|---|---|---|---|---|"]
        for r in off[:SHOWN]:
            m = r.main
            lines.append(
                f"| `{r.name}` | {_num(m.objective if m else None)} | {_num(r.known_objective)} "
                f"| {'optimum' if r.meta.get('known_proven') else 'best known'} "
                f"| {m.status if m else 'failed'} | {_num(m.bound if m else None)} "
                f"| {m.wall_s if m else 0:.2f} |"
            )
        if len(off) > SHOWN:
            lines.append(f"\n... and {len(off) - SHOWN} more (see report.json)")
    return lines


def _num(x: float | None) -> str:
    return "-" if x is None else f"{x:g}"


def append_known(out: Path, records: Sequence[Record], note: str = "") -> list[KnownSummary]:
    """Add the known-value section to ``out/report.md`` and ``out/report.json``."""
    summaries = known_summaries(records)
    md = out / "report.md"
    extra = _markdown(records, summaries) + ([f"\n{note}"] if note else [])
    md.write_text(md.read_text(encoding="utf-8") + "\n".join(extra) + "\n", encoding="utf-8")
    js = out / "report.json"
    data: dict[str, Any] = json.loads(js.read_text(encoding="utf-8"))
    data["known"] = [s.model_dump() for s in summaries]
    if note:
        data["note"] = note
    js.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    return summaries
