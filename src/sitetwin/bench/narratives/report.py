"""The narrative benchmark's reports: ``report.json``, ``report.md`` and ``accuracy.svg``.

The Markdown puts our figures for both template sets beside the paper's six models
(its Table "Average performance across all difficulty levels").
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from sitetwin.bench.narratives.run import Result
from sitetwin.bench.narratives.score import Key, Metrics, Score, score
from sitetwin.changes import describe, to_paper
from sitetwin.domain import Project

__all__ = ["PAPER_LLM_RESULTS", "RunInfo", "write_reports"]

PAPER_LLM_RESULTS: dict[str, tuple[float, float, float]] = {
    "gpt-4.1": (99.8, 99.2, 97.6),
    "gpt-4o": (99.5, 98.2, 93.4),
    "gpt-4.1-mini": (98.9, 96.1, 88.8),
    "gpt-4o-mini": (96.2, 79.3, 53.8),
    "claude-sonnet": (96.5, 77.9, 51.4),
    "claude-haiku": (96.2, 74.9, 45.4),
}
"""Constraint Accuracy, Parameter Accuracy, Correct Rate (%), the paper's 500 narratives."""
SHOWN_MISSES = 12
SET_NOTES: dict[str, str] = {
    "tuned": "the rules were improved by reading their misses on these narratives from the "
    "start (it also holds the paper's own example phrasings).",
    "held-out": "written with the tuned set and not looked at in round 1; in round 2 its "
    "misses were read and the rules improved, so it is no longer held out.",
    "held-out-2": "written and committed before round 2 and never looked at while the rules "
    "were changed: its misses were never used to change the rules. The honest figure.",
}
TYPE_NAMES = {
    0: "other (not a paper type)",
    1: "1 dependency",
    2: "2 duration",
    3: "3 start time",
    4: "4 robot number",
    5: "5 conflict",
}


@dataclass(frozen=True)
class RunInfo:
    command: str
    backend: str
    model: str | None
    n: int
    seed: int
    machine: Mapping[str, Any]


def _pct(x: float) -> str:
    return f"{100 * x:.1f}%"


def _keys(keys: Sequence[Key]) -> str:
    return "; ".join("[" + ", ".join(str(v) for v in k) + "]" for k in keys) or "nothing"


def _record(r: Result, project: Project) -> dict[str, Any]:
    i = r.interpretation
    return {
        "id": r.narrative.id,
        "group": r.narrative.group,
        "text": r.narrative.text,
        "gold": to_paper(list(r.narrative.gold))["changes"],
        "predicted": [c.model_dump(mode="json") for c in i.change_list] if i else [],
        "described": [describe(c, project) for c in i.change_list] if i else [],
        "questions": [q.question for q in i.questions] if i else [],
        "correct": r.outcome.correct,
        "ms": round(r.outcome.seconds * 1000, 3),
        "error": r.outcome.error,
    }


def _score_json(s: Score) -> dict[str, Any]:
    return {
        "overall": asdict(s.overall),
        "groups": {str(g): asdict(m) for g, m in s.groups.items()},
        "types": [
            {**asdict(t), "precision": t.precision, "recall": t.recall, "f1": t.f1} for t in s.types
        ],
        "latency_ms": s.latency_ms,
    }


def _table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return lines + ["| " + " | ".join(row) + " |" for row in rows]


def _row(m: Metrics) -> list[str]:
    return [_pct(m.constraint_accuracy), _pct(m.parameter_accuracy), _pct(m.correct_rate)]


def markdown(
    info: RunInfo, scores: Mapping[str, Score], results: Mapping[str, list[Result]]
) -> str:
    reader = info.backend + (f" ({info.model})" if info.model else "")
    lines = [
        "# Narrative benchmark: site narratives to schedule changes",
        "",
        f"Command: `{info.command}`",
        "",
        f"Reader: **{reader}**; {info.n} narratives per template set (five groups of "
        f"{info.n // 5} with 1-5 changes each), seed {info.seed}; the paper's catalogue "
        "(T1-T14, R1-R7) with six robots of each type.",
        "",
        "## Template sets, and why",
        "",
        "The generator phrases every change with one of three disjoint template sets "
        "(`sitetwin.bench.narratives.templates`), each with its own sentence templates, "
        "fillers, connectors, distractor sentences, task references, robot descriptions and "
        "duration styles.",
        "",
        *(f"- **{name}**: {SET_NOTES[name]}" for name in scores if name in SET_NOTES),
        "",
        "The author of the rules wrote all three sets: held out means *not tuned on*, not "
        "*unknown*. Generated text is not hand-written text (tests/nl holds those).",
        "",
        "## Results (mean over the five groups)",
        "",
    ]
    rows = [[f"sitetwin {reader}", name, *_row(s.overall)] for name, s in scores.items()]
    rows += [
        [f"{model} (paper)", "paper's 500", *(f"{v:.1f}%" for v in figs)]
        for model, figs in PAPER_LLM_RESULTS.items()
    ]
    lines += _table(
        ["reader", "narratives", "Constraint Acc.", "Parameter Acc.", "Correct Rate"], rows
    )
    lines += ["", "![accuracy per group](accuracy.svg)", "", "## Per group", ""]
    for name, s in scores.items():
        lines += [f"**{name}**", ""]
        lines += _table(
            ["changes", "n", "Constraint Acc.", "Parameter Acc.", "Correct Rate"],
            [[str(g), str(m.n), *_row(m)] for g, m in s.groups.items()],
        )
        lines.append("")
    lines += ["## Per constraint type (exact matches)", ""]
    rows = []
    for name, s in scores.items():
        for t in s.types:
            rows.append(
                [name, TYPE_NAMES[t.type], str(t.gold), str(t.predicted),
                 _pct(t.precision), _pct(t.recall), _pct(t.f1)]
            )  # fmt: skip
    lines += _table(["set", "type", "gold", "predicted", "precision", "recall", "F1"], rows)
    lines += ["", "## Latency per narrative", ""]
    lines += _table(
        ["set", "p50 ms", "p95 ms", "max ms"],
        [
            [name, *(f"{s.latency_ms[q]:.2f}" for q in ("p50", "p95", "max"))]
            for name, s in scores.items()
        ],
    )
    lines += [
        "",
        "## How the metrics are computed",
        "",
        "Changes are compared in the paper's form (type and parameters; conflicts as "
        "unordered pairs; numbers at 1e-6) as multisets. Per narrative with gold G and "
        "prediction P: type hits = |types(G) ∩ types(P)|, exact hits = |G ∩ P|. Per group: "
        "Constraint Accuracy = Σ type hits / Σ max(|G|, |P|); Parameter Accuracy = Σ exact "
        "hits / Σ max(|G|, |P|); Correct Rate = share of narratives with P = G. Missed and "
        "extra changes both count against. Overall = mean of the five groups. A question "
        "instead of a change counts as a miss.",
        "",
        "## Misses",
        "",
    ]
    for name, rs in results.items():
        misses = [r for r in rs if not r.outcome.correct]
        lines += [f"**{name}**: {len(misses)} of {len(rs)} narratives not fully right"]
        lines.append("")
        for r in misses[:SHOWN_MISSES]:
            o = r.outcome
            lines.append(f"- `{r.narrative.id}` {r.narrative.text}")
            lines.append(f"  - gold: {_keys(o.gold)}")
            lines.append(
                f"  - read: {_keys(o.predicted)}" + (f" (error: {o.error})" if o.error else "")
            )
            if r.interpretation and r.interpretation.questions:
                asked = " / ".join(q.question for q in r.interpretation.questions)
                lines.append(f"  - asked: {asked}")
        lines.append("")
    return "\n".join(lines)


_METRIC_COLORS = ("#4c78a8", "#f58518", "#54a24b")
_METRIC_NAMES = ("Constraint Accuracy", "Parameter Accuracy", "Correct Rate")


def bars(scores: Mapping[str, Score]) -> str:
    """Grouped bars per number of changes, one panel per template set (like the paper's figure)."""
    panel_w, h, top, left, bottom = 360, 220, 40, 40, 40
    width = left + panel_w * len(scores) + 20
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{h + top + bottom + 30}" '
        'font-family="sans-serif" font-size="11">'
    ]
    for p, (name, s) in enumerate(scores.items()):
        x0 = left + p * panel_w
        out.append(f'<text x="{x0 + panel_w / 2 - 20}" y="20" font-size="13">{name}</text>')
        for tick in (0, 25, 50, 75, 100):
            y = top + h - h * tick / 100
            out.append(
                f'<line x1="{x0}" x2="{x0 + panel_w - 30}" y1="{y}" y2="{y}" stroke="#ddd"/>'
            )
            out.append(f'<text x="{x0 - 28}" y="{y + 4}">{tick}%</text>')
        slot = (panel_w - 40) / max(1, len(s.groups))
        for gi, (g, m) in enumerate(s.groups.items()):
            values = (m.constraint_accuracy, m.parameter_accuracy, m.correct_rate)
            for k, v in enumerate(values):
                bw = slot / 4
                x = x0 + gi * slot + k * bw + bw / 2
                bh = h * v
                out.append(
                    f'<rect x="{x:.1f}" y="{top + h - bh:.1f}" width="{bw:.1f}" height="{bh:.1f}" '
                    f'fill="{_METRIC_COLORS[k]}">'
                    f"<title>{_METRIC_NAMES[k]} {100 * v:.1f}%</title></rect>"
                )
            out.append(
                f'<text x="{x0 + gi * slot + slot / 2 - 4:.1f}" y="{top + h + 15}">{g}</text>'
            )
        out.append(
            f'<text x="{x0 + panel_w / 2 - 50}" y="{top + h + 30}">changes per narrative</text>'
        )
    for k, label in enumerate(_METRIC_NAMES):
        x = left + k * 150
        y = top + h + bottom + 15
        out.append(f'<rect x="{x}" y="{y - 9}" width="10" height="10" fill="{_METRIC_COLORS[k]}"/>')
        out.append(f'<text x="{x + 14}" y="{y}">{label}</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


def write_reports(
    out_dir: Path, info: RunInfo, results: Mapping[str, list[Result]], project: Project
) -> tuple[dict[str, Score], list[Path]]:
    """Score each template set and write the three files; returns the scores and the paths.

    ``report.json`` lists only the narratives not fully right (the rest are the generator's,
    reproducible from the seed), so it stays small.
    """
    out_dir.mkdir(parents=True, exist_ok=True)
    scores = {name: score([r.outcome for r in rs]) for name, rs in results.items()}
    data = {
        "command": info.command,
        "backend": info.backend,
        "model": info.model,
        "n": info.n,
        "seed": info.seed,
        "machine": dict(info.machine),
        "paper": {
            m: dict(
                zip(("constraint_accuracy", "parameter_accuracy", "correct_rate"), v, strict=True)
            )
            for m, v in PAPER_LLM_RESULTS.items()
        },
        "sets": {
            name: {
                **_score_json(scores[name]),
                "n": len(rs),
                "misses": [_record(r, project) for r in rs if not r.outcome.correct],
            }
            for name, rs in results.items()
        },
    }
    paths = [out_dir / "report.json", out_dir / "report.md", out_dir / "accuracy.svg"]
    paths[0].write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    paths[1].write_text(markdown(info, scores, results) + "\n", encoding="utf-8")
    paths[2].write_text(bars(scores), encoding="utf-8")
    return scores, paths
