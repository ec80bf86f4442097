"""``sitetwin bench ...``: run a bench, write its reports, exit non-zero if anything failed.

Exit codes as in the main CLI: 0 every instance passed, 1 a failure (a plan breaking a
rule, a solver error, solvers disagreeing), 2 bad input.
"""

from __future__ import annotations

import json
import shlex
from dataclasses import replace
from enum import StrEnum
from pathlib import Path
from typing import Annotated, NoReturn

import typer
from pydantic import ValidationError
from rich.console import Console
from rich.table import Table

from sitetwin.bench.external.commands import fjsp_cmd, mspsp_cmd, psplib_cmd
from sitetwin.bench.harness import Outcome, RunConfig, Solver, run_cases
from sitetwin.bench.machine import machine_info
from sitetwin.bench.mqtt import mqtt_cmd
from sitetwin.bench.narratives.messages_cli import messages_cmd
from sitetwin.bench.options import (
    Executor,
    ExecutorOpt,
    RayAddressOpt,
    check_address,
    executor_argv,
    executor_settings,
    require,
)
from sitetwin.bench.paper import FAMILIES, PAPER_RESULTS, paper_cases
from sitetwin.bench.replan import replan_cmd
from sitetwin.bench.report import ReportInfo, write_reports
from sitetwin.bench.scale import scale_cmd
from sitetwin.bench.solvers import MEASURES, SOLVERS
from sitetwin.bench.stats import summarize
from sitetwin.bench.twin import twin_cmd
from sitetwin.bench.ui import ui_cmd
from sitetwin.solver import SolveOptions, Weights

__all__ = ["bench_app"]

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2
SHOWN_FAILURES = 5

bench_app = typer.Typer(
    help="Benchmarks: run scenario families, check every plan, write JSON/Markdown/SVG reports.",
    no_args_is_help=True,
)
out = Console(highlight=False)
err = Console(stderr=True, highlight=False)


class Family(StrEnum):
    original = "original"
    window = "window"
    conflict = "conflict"
    replan = "replan"
    all = "all"


class Objective(StrEnum):
    paper = "paper"
    makespan = "makespan"


OBJECTIVES = {
    Objective.paper: Weights(),
    Objective.makespan: Weights(
        makespan=1, sum_end=0, team_size=0, assignment_change=0, time_change=0
    ),
}
"""``makespan``: makespan alone, as PyJobShop minimises it (a replan keeps started work)."""


def _fail(message: str, code: int = EXIT_BAD_INPUT) -> NoReturn:
    err.print(f"error: {message}", markup=False, soft_wrap=True)
    raise typer.Exit(code)


def _solver(name: str, option: str) -> Solver:
    if name not in SOLVERS:
        _fail(f"{option}: unknown solver {name!r} (choose from {', '.join(SOLVERS)})")
    return Solver(name, SOLVERS[name], measures=MEASURES.get(name, "objective"))


def _print_summary(outcome: Outcome) -> None:
    table = Table(title="seconds per solve", title_justify="left")
    for col in ("family", "solver", "tasks", "proven", "vars", "cons"):
        table.add_column(col)
    for col in ("mean", "median", "p95", "max"):
        table.add_column(col, justify="right")
    for fam in summarize(outcome.records):
        for s in (fam.main, fam.other):
            if s is None:
                continue
            t = s.time
            table.add_row(
                fam.family,
                s.solver,
                f"{fam.tasks[0]}-{fam.tasks[1]}",
                f"{s.optimal}/{s.n}",
                str(s.max_variables),
                str(s.max_constraints),
                *(f"{x:.3f}" for x in (t.mean, t.median, t.p95, t.max)),
            )
    # Logs and pipes get 80 columns by default, too narrow for the table.
    wide = out if out.is_terminal else Console(highlight=False, width=120, file=out.file)
    wide.print(table)


def _finish(outcome: Outcome, out_dir: Path, info: ReportInfo, as_json: bool) -> None:
    written = write_reports(out_dir, outcome, info)
    if as_json:
        summary = [s.model_dump(mode="json") for s in summarize(outcome.records)]
        failed = [r.name for r in outcome.failures]
        out.print_json(json.dumps({"ok": outcome.ok, "failed": failed, "summary": summary}))
    else:
        _print_summary(outcome)
        out.print("wrote " + ", ".join(str(p) for p in written), markup=False, soft_wrap=True)
    for r in outcome.failures[:SHOWN_FAILURES]:
        err.print(f"failed: {r.name}: {'; '.join(r.failures)}", markup=False, soft_wrap=True)
    if len(outcome.failures) > SHOWN_FAILURES:
        err.print(f"... {len(outcome.failures) - SHOWN_FAILURES} more failures in report.md")
    if not outcome.ok:
        raise typer.Exit(EXIT_FAILED)


@bench_app.command("paper")
def paper_cmd(
    out_dir: Annotated[Path, typer.Option("--out", help="Folder for the reports.")],
    family: Annotated[Family, typer.Option(help="Scenario family, or all four.")] = Family.all,
    n: Annotated[int, typer.Option("--n", min=1, help="Instances per family.")] = 1000,
    seed: Annotated[int, typer.Option(min=0, help="Seed of the scenario generator.")] = 0,
    jobs: Annotated[int, typer.Option(min=1, help="Worker processes.")] = 1,
    workers: Annotated[int, typer.Option(min=1, help="CP-SAT workers per solve.")] = 2,
    time_limit: Annotated[float, typer.Option(help="Seconds per solve.")] = 20.0,
    solver: Annotated[str, typer.Option(help="The solver measured.")] = "pooled",
    compare: Annotated[
        str | None,
        typer.Option(help="Also solve every instance with this solver (bigm, pyjobshop)."),
    ] = None,
    save_plans: Annotated[
        bool, typer.Option("--save-plans", help="Keep every plan under OUT/plans/.")
    ] = False,
    objective: Annotated[
        Objective, typer.Option(help="paper: C_m makespan + C_s sum(end) + C_r team size.")
    ] = Objective.paper,
    executor: ExecutorOpt = Executor.process,
    ray_address: RayAddressOpt = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the summary as JSON.")] = False,
) -> None:
    """The paper's scenario families (original, window, conflict, replan), seeded."""
    check_address(executor, ray_address)
    if "pyjobshop" in (solver, compare):
        require("pyjobshop", "pyjobshop", "--compare" if compare == "pyjobshop" else "--solver")
    main = _solver(solver, "--solver")
    if objective is Objective.makespan:
        main = replace(main, measures="makespan")
    other = _solver(compare, "--compare") if compare is not None else None
    if other is not None and other.name == main.name:
        _fail("--compare: choose a solver other than --solver")
    try:
        options = SolveOptions(
            time_limit_s=time_limit, workers=workers, weights=OBJECTIVES[objective]
        )
    except ValidationError as e:
        _fail(f"--time-limit: {e.errors()[0]['msg']}")
    families = FAMILIES if family is Family.all else (family.value,)
    cases = paper_cases(families, n, seed)
    config = RunConfig(
        options=options,
        main=main,
        other=other,
        jobs=jobs,
        keep_plans=save_plans,
        executor=executor.value,
        ray_address=ray_address,
    )
    argv = ["sitetwin", "bench", "paper", "--family", family.value, "--n", str(n)]
    argv += ["--seed", str(seed), "--jobs", str(jobs), "--workers", str(workers)]
    argv += ["--time-limit", f"{time_limit:g}", "--out", str(out_dir)]
    argv += ["--solver", solver] if solver != "pooled" else []
    argv += ["--compare", compare] if compare else []
    argv += ["--objective", objective.value] if objective is not Objective.paper else []
    argv += executor_argv(executor, ray_address)
    info = ReportInfo(
        title="The paper's scenario families",
        command=shlex.join(argv),
        machine=machine_info(),
        settings={
            "families": ", ".join(families),
            "n": n,
            "seed": seed,
            "solver": main.name,
            "objective": objective.value,
            "compare": other.name if other else "none",
            "CP-SAT workers per solve": workers,
            "time limit (s)": time_limit,
            "jobs": jobs,
            **executor_settings(executor, ray_address),
        },
        references=PAPER_RESULTS,
    )
    try:
        outcome = run_cases(cases, config, console=err, description=f"paper {family.value}")
    except ConnectionError as e:
        _fail(str(e))
    _finish(outcome, out_dir, info, as_json)


class TemplateChoice(StrEnum):
    all = "all"
    tuned = "tuned"
    held_out = "held-out"
    held_out_2 = "held-out-2"


@bench_app.command("narratives")
def narratives_cmd(
    out_dir: Annotated[Path, typer.Option("--out", help="Folder for the reports.")],
    n: Annotated[int, typer.Option("--n", min=5, help="Narratives per template set.")] = 500,
    seed: Annotated[int, typer.Option(min=0, help="Seed of the narrative generator.")] = 0,
    backend: Annotated[
        str, typer.Option(help="rules, openai, anthropic, openai-compatible or hybrid.")
    ] = "rules",
    model: Annotated[str | None, typer.Option(help="Model name (LLM backends).")] = None,
    base_url: Annotated[str | None, typer.Option(help="API base URL (LLM backends).")] = None,
    templates: Annotated[
        TemplateChoice, typer.Option(help="Template set: tuned, held-out, held-out-2 or all.")
    ] = TemplateChoice.all,
    as_json: Annotated[bool, typer.Option("--json", help="Print the summary as JSON.")] = False,
) -> None:
    """The paper's narrative benchmark: five groups of 1-5 changes, its three metrics."""
    from rich.progress import Progress

    from sitetwin.bench.narratives.bench import run_benchmark
    from sitetwin.bench.narratives.report import PAPER_LLM_RESULTS
    from sitetwin.errors import SiteTwinError

    sets = (
        ["tuned", "held-out", "held-out-2"]
        if templates is TemplateChoice.all
        else [templates.value]
    )
    argv = ["sitetwin", "bench", "narratives", "--n", str(n), "--seed", str(seed)]
    argv += ["--backend", backend, "--templates", templates.value, "--out", str(out_dir)]
    argv += ["--model", model] if model else []
    argv += ["--base-url", base_url] if base_url else []
    options = {"model": model, "base_url": base_url}
    try:
        with Progress(console=err, transient=True) as progress:
            task = progress.add_task(f"narratives ({backend})", total=n * len(sets))
            scores, written = run_benchmark(
                out_dir,
                n=n,
                seed=seed,
                sets=sets,
                backend=backend,
                command=shlex.join(argv),
                options=options,
                advance=lambda: progress.advance(task),
            )
    except SiteTwinError as e:
        _fail(str(e))
    if as_json:
        summary = {
            name: {
                "constraint_accuracy": s.overall.constraint_accuracy,
                "parameter_accuracy": s.overall.parameter_accuracy,
                "correct_rate": s.overall.correct_rate,
                "latency_ms": s.latency_ms,
            }
            for name, s in scores.items()
        }
        out.print_json(json.dumps({"backend": backend, "sets": summary}))
        return
    table = Table(title="narratives (mean over the five groups)", title_justify="left")
    for col in ("reader", "templates", "Constraint Acc.", "Parameter Acc.", "Correct Rate"):
        table.add_column(col)
    table.add_column("p95 ms", justify="right")
    for name, s in scores.items():
        m = s.overall
        table.add_row(
            backend,
            name,
            *(
                f"{100 * v:.1f}%"
                for v in (m.constraint_accuracy, m.parameter_accuracy, m.correct_rate)
            ),
            f"{s.latency_ms['p95']:.2f}",
        )
    for model_name, figures in PAPER_LLM_RESULTS.items():
        table.add_row(f"{model_name} (paper)", "paper's", *(f"{v:.1f}%" for v in figures), "")
    (out if out.is_terminal else Console(highlight=False, width=120, file=out.file)).print(table)
    out.print("wrote " + ", ".join(str(p) for p in written), markup=False, soft_wrap=True)


bench_app.command("psplib")(psplib_cmd)
bench_app.command("mspsp")(mspsp_cmd)
bench_app.command("fjsp")(fjsp_cmd)
bench_app.command("scale")(scale_cmd)
bench_app.command("replan")(replan_cmd)
bench_app.command("twin")(twin_cmd)
bench_app.command("ui")(ui_cmd)
bench_app.command("mqtt")(mqtt_cmd)
bench_app.command("messages")(messages_cmd)
bench_app.command("nl", help="Alias of `bench narratives` (issue 4 names it so).")(narratives_cmd)
