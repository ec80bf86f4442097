"""``sitetwin nl parse "TEXT"``: what a site message changes, shown for confirmation, applied.

Exit codes: 0 read (and applied with ``--apply``), 1 not applied because questions are open,
2 bad input (one line on stderr), 3 the model service failed (LLM backends).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated, Any, NoReturn

import typer
from rich.console import Console
from rich.markup import escape

from sitetwin.changes import apply, describe, paper_view
from sitetwin.domain import Project, load_project, paper_case_study, save_project
from sitetwin.errors import SiteTwinError
from sitetwin.nl import Backend, Interpretation, backend_names, make_backend
from sitetwin.nl.llm.errors import LLMError

__all__ = ["interpretation_json", "nl_app", "parse_command"]

EXIT_OK, EXIT_QUESTIONS, EXIT_BAD_INPUT, EXIT_SERVICE = 0, 1, 2, 3

out = Console(highlight=False, soft_wrap=True)
err = Console(stderr=True, highlight=False, soft_wrap=True)
nl_app = typer.Typer(
    help="Read site messages: the schedule changes they state.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _fail(message: str, code: int = EXIT_BAD_INPUT) -> NoReturn:
    err.print(f"error: {message}", markup=False, soft_wrap=True)
    raise typer.Exit(code)


def interpretation_json(result: Interpretation, project: Project) -> dict[str, Any]:
    """The machine-readable answer: the changes in the paper's form (ours where it has no
    type), our typed changes, the evidence for each, and the open questions."""
    changes = result.change_list
    return {
        "text": result.text,
        "backend": result.backend,
        "changes": paper_view(changes, lambda robot: project.robot_by_id[robot].type),
        "typed": [c.model_dump(mode="json") for c in changes],
        "interpretation": [
            {
                "change": e.change.model_dump(mode="json"),
                "described": describe(e.change, project),
                "span": list(e.span),
                "text": e.text,
                "confidence": e.confidence,
            }
            for e in result.changes
        ],
        "questions": [q.model_dump(mode="json") for q in result.questions],
        "notes": list(result.notes),
    }


def _show(result: Interpretation, project: Project) -> None:
    n = len(result.changes)
    if n:
        out.print(f"{n} change{'s' if n != 1 else ''} ({result.backend}):")
    elif not result.questions:
        out.print(f"nothing to change ({result.backend})")
    for i, e in enumerate(result.changes, start=1):
        out.print(
            f"  {i}. [bold]{escape(describe(e.change, project))}[/]  confidence {e.confidence:.2f}"
        )
        out.print(f'     from "{escape(e.text)}" (characters {e.span[0]}-{e.span[1]})', style="dim")
    if result.questions:
        out.print("questions:")
    for q in result.questions:
        out.print(f"  ? {escape(q.question)}")
        out.print(f'    about "{escape(q.text)}" ({q.about})', style="dim")
    for note in result.notes:
        out.print(f"note: {escape(note)}", style="yellow")


def _read(reader: Backend, text: str, project: Project) -> Interpretation:
    try:
        return reader(text, project)
    except LLMError as e:
        _fail(str(e), EXIT_SERVICE)


def _jsonl(reader: Backend, path: Path, project: Project) -> None:
    """One ``{"id", "text"}`` per line in, one answer with the same id per line out."""
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as e:
        _fail(f"{path}: {e}")
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        ident: Any = None
        try:
            item = json.loads(line)
            if not isinstance(item, dict) or not isinstance(item.get("text"), str):
                raise ValueError('expected {"id": ..., "text": "..."}')
            ident = item.get("id")
            answer = {"id": ident, **interpretation_json(reader(item["text"], project), project)}
        except (ValueError, SiteTwinError) as e:
            answer = {"id": ident, "error": f"{path}:{number}: {e}"}
        sys.stdout.write(json.dumps(answer) + "\n")


@nl_app.command("parse")
def parse_command(
    text: Annotated[str | None, typer.Argument(help="The site message to read.")] = None,
    project_file: Annotated[
        Path | None,
        typer.Option("--project", "-p", help="Project file (default: the paper's case study)."),
    ] = None,
    backend: Annotated[
        str, typer.Option(help=f"Who reads the text: {', '.join(backend_names())}.")
    ] = "rules",
    model: Annotated[str | None, typer.Option(help="Model name (LLM backends).")] = None,
    base_url: Annotated[str | None, typer.Option(help="API base URL (LLM backends).")] = None,
    prompt: Annotated[
        Path | None, typer.Option(help="Prompt template file (LLM backends).")
    ] = None,
    timeout: Annotated[
        float | None, typer.Option(help="Seconds per model request (LLM backends).")
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print machine-readable JSON.")] = False,
    jsonl: Annotated[
        Path | None, typer.Option(help='Read {"id", "text"} lines; write one answer per line.')
    ] = None,
    do_apply: Annotated[
        bool, typer.Option("--apply", help="Apply the changes and write -o (no open questions).")
    ] = False,
    output: Annotated[
        Path | None, typer.Option("--output", "-o", help="Where --apply writes the new project.")
    ] = None,
) -> None:
    """Read a site message: the changes it states (with evidence), or questions."""
    if (text is None) == (jsonl is None):
        _fail("give TEXT or --jsonl FILE (one of them)")
    if do_apply and (output is None or jsonl is not None):
        _fail("--apply needs -o NEW.yaml (and one TEXT)")
    try:
        project = load_project(project_file) if project_file else paper_case_study()
        options = {"model": model, "base_url": base_url, "prompt": prompt, "timeout_s": timeout}
        reader = make_backend(backend, **options)
    except SiteTwinError as e:
        _fail(str(e))
    if jsonl is not None:
        _jsonl(reader, jsonl, project)
        return
    assert text is not None
    if not text.strip():
        _fail("TEXT is empty: there is nothing to read")
    try:
        result = _read(reader, text, project)
    except SiteTwinError as e:
        _fail(str(e))
    if as_json:
        out.print_json(json.dumps(interpretation_json(result, project)))
    else:
        _show(result, project)
    if not do_apply:
        return
    if result.questions:
        n = len(result.questions)
        err.print(f"not applied: {n} open question{'s' if n != 1 else ''}; answer and rephrase")
        raise typer.Exit(EXIT_QUESTIONS)
    assert output is not None
    try:
        save_project(apply(project, result.change_list), output)
    except (SiteTwinError, OSError) as e:
        _fail(str(e))
    err.print(f"wrote {output} ({len(result.changes)} changes applied)", markup=False)
