"""``sitetwin bench messages FILE.jsonl``: a hand-written corpus, scored as the paper scores."""

from __future__ import annotations

import json
import shlex
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console

__all__ = ["messages_cmd"]

EXIT_BAD_INPUT = 2
out = Console(highlight=False, soft_wrap=True)
err = Console(stderr=True, highlight=False, soft_wrap=True)


def messages_cmd(
    corpus: Annotated[Path, typer.Argument(help="JSON lines {id, project, text, expected}.")],
    out_dir: Annotated[Path, typer.Option("--out", help="Folder for the reports.")],
    project: Annotated[
        str | None,
        typer.Option("--project", help="Project file (or case/paper) for every message."),
    ] = None,
    backend: Annotated[
        str, typer.Option(help="rules, openai, anthropic, openai-compatible or hybrid.")
    ] = "rules",
    model: Annotated[str | None, typer.Option(help="Model name (LLM backends).")] = None,
    base_url: Annotated[str | None, typer.Option(help="API base URL (LLM backends).")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the summary as JSON.")] = False,
) -> None:
    """Hand-written site messages: Constraint/Parameter Accuracy, Correct Rate, the misses."""
    from sitetwin.bench.machine import machine_info
    from sitetwin.bench.narratives.messages import load_messages, run_messages, score_messages
    from sitetwin.bench.narratives.messages_report import write_message_reports
    from sitetwin.errors import SiteTwinError
    from sitetwin.nl import make_backend

    argv = ["sitetwin", "bench", "messages", str(corpus), "--out", str(out_dir)]
    argv += ["--project", project] if project else []
    argv += ["--backend", backend] if backend != "rules" else []
    argv += ["--model", model] if model else []
    argv += ["--base-url", base_url] if base_url else []
    try:
        messages = load_messages(corpus)
        reader = make_backend(backend, model=model, base_url=base_url)
        results = run_messages(messages, reader, project)
    except (OSError, ValueError, SiteTwinError) as e:
        err.print(f"error: {e}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    s = score_messages(results)
    written = write_message_reports(
        out_dir,
        command=shlex.join(argv),
        backend=backend,
        corpus=str(corpus),
        score=s,
        results=results,
        machine=machine_info(),
    )
    m = s.overall
    if as_json:
        summary = {
            "n": m.n,
            "constraint_accuracy": m.constraint_accuracy,
            "parameter_accuracy": m.parameter_accuracy,
            "correct_rate": m.correct_rate,
            "latency_ms": s.latency_ms,
            "misses": [r.message.id for r in results if not r.outcome.correct],
        }
        out.print_json(json.dumps(summary))
        return
    out.print(
        f"{m.n} messages ({backend}): Constraint Acc. {100 * m.constraint_accuracy:.1f}%, "
        f"Parameter Acc. {100 * m.parameter_accuracy:.1f}%, Correct Rate "
        f"{100 * m.correct_rate:.1f}%, p95 {s.latency_ms['p95']:.2f} ms"
    )
    out.print("wrote " + ", ".join(str(p) for p in written), markup=False)
