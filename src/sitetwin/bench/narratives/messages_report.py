"""``report.json`` and ``report.md`` for a hand-written message corpus (misses listed)."""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

from sitetwin.bench.narratives.messages import MessageResult, MessageScore, miss_record
from sitetwin.bench.narratives.report import PAPER_LLM_RESULTS, TYPE_NAMES
from sitetwin.bench.narratives.score import Key

__all__ = ["write_message_reports"]


def _pct(x: float) -> str:
    return f"{100 * x:.1f}%"


def _keys(keys: Sequence[Key]) -> str:
    return "; ".join("[" + ", ".join(str(v) for v in k) + "]" for k in keys) or "nothing"


def _score_json(s: MessageScore) -> dict[str, Any]:
    return {
        "overall": asdict(s.overall),
        "types": [
            {**asdict(t), "precision": t.precision, "recall": t.recall, "f1": t.f1} for t in s.types
        ],
        "latency_ms": s.latency_ms,
        "ambiguous": s.ambiguous,
        "ambiguous_asked": s.ambiguous_asked,
    }


def _markdown(
    command: str, backend: str, corpus: str, s: MessageScore, results: Sequence[MessageResult]
) -> str:
    m = s.overall
    lines = [
        "# Hand-written site messages to schedule changes",
        "",
        f"Command: `{command}`",
        "",
        f"Reader: **{backend}**; corpus `{corpus}`, {m.n} messages. Changes compared in the "
        "paper's form (a robot down/up is its type's number change -1/+1, summed per type; "
        "hours at 1e-6) as multisets; a question instead of a change is a miss.",
        "",
        "| reader | Constraint Acc. | Parameter Acc. | Correct Rate | p50 ms | p95 ms |",
        "|---|---|---|---|---|---|",
        f"| {backend} | {_pct(m.constraint_accuracy)} | {_pct(m.parameter_accuracy)} | "
        f"{_pct(m.correct_rate)} | {s.latency_ms['p50']:.2f} | {s.latency_ms['p95']:.2f} |",
    ]
    lines += [
        f"| {name} (paper, its 500 narratives) | {a:.1f}% | {b:.1f}% | {c:.1f}% | | |"
        for name, (a, b, c) in PAPER_LLM_RESULTS.items()
    ]
    lines += [
        "",
        f"Ambiguous messages: {s.ambiguous}, of which {s.ambiguous_asked} got a question.",
        "",
        "## Per constraint type (exact matches)",
        "",
        "| type | gold | predicted | precision | recall | F1 |",
        "|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {TYPE_NAMES[t.type]} | {t.gold} | {t.predicted} | {_pct(t.precision)} | "
        f"{_pct(t.recall)} | {_pct(t.f1)} |"
        for t in s.types
    ]
    misses = [r for r in results if not r.outcome.correct]
    lines += ["", f"## Misses ({len(misses)} of {len(results)})", ""]
    for r in misses:
        lines.append(f"- `{r.message.id}` {r.message.text!r}")
        lines.append(f"  - gold: {_keys(r.outcome.gold)}")
        lines.append(f"  - read: {_keys(r.outcome.predicted)}")
        if r.questions:
            lines.append(f"  - asked: {' / '.join(r.questions)}")
    return "\n".join(lines) + "\n"


def write_message_reports(
    out_dir: Path,
    *,
    command: str,
    backend: str,
    corpus: str,
    score: MessageScore,
    results: Sequence[MessageResult],
    machine: Mapping[str, Any],
) -> list[Path]:
    """Write the two reports; only the misses are listed one by one."""
    out_dir.mkdir(parents=True, exist_ok=True)
    data = {
        "command": command,
        "backend": backend,
        "corpus": corpus,
        "machine": dict(machine),
        **_score_json(score),
        "misses": [miss_record(r) for r in results if not r.outcome.correct],
    }
    paths = [out_dir / "report.json", out_dir / "report.md"]
    paths[0].write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    paths[1].write_text(_markdown(command, backend, corpus, score, results), encoding="utf-8")
    return paths
