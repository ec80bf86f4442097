"""``sitetwin bench psplib|mspsp|fjsp``: the external sets through the harness, with gaps.

Exit codes as in the main CLI: 0 every plan passed ``plan.check``, 1 a failure, 2 bad input
(among them a missing benchmark folder).
"""

from __future__ import annotations

import json
import shlex
from enum import StrEnum
from pathlib import Path
from typing import Annotated, NoReturn

import typer
from rich.console import Console
from rich.table import Table

from sitetwin.bench.cases import Case
from sitetwin.bench.external.cases import (
    MSPSP_SETS,
    external_options,
    fjsp_cases,
    mspsp_cases,
    psplib_cases,
    select,
)
from sitetwin.bench.external.data import benchmarks_root
from sitetwin.bench.external.summary import KnownSummary, append_known
from sitetwin.bench.harness import RunConfig, Solver, run_cases
from sitetwin.bench.machine import machine_info
from sitetwin.bench.options import (
    Executor,
    ExecutorOpt,
    RayAddressOpt,
    check_address,
    executor_argv,
    executor_settings,
    require,
)
from sitetwin.bench.report import ReportInfo, write_reports
from sitetwin.bench.solvers import pooled, pyjobshop, pyjobshop_file
from sitetwin.errors import InputError

__all__ = ["fjsp_cmd", "mspsp_cmd", "psplib_cmd"]

EXIT_FAILED, EXIT_BAD_INPUT = 1, 2
out = Console(highlight=False)
err = Console(stderr=True, highlight=False)

OutOpt = Annotated[Path, typer.Option("--out", help="Folder for the reports.")]
DataOpt = Annotated[
    Path | None,
    typer.Option("--data", help="Benchmark folder (default $SITETWIN_BENCHMARKS or ../shared)."),
]
JobsOpt = Annotated[int, typer.Option(min=1, help="Worker processes.")]
WorkersOpt = Annotated[int, typer.Option(min=1, help="CP-SAT workers per solve.")]
FirstOpt = Annotated[int | None, typer.Option(min=1, help="Only the first N instances.")]
SampleOpt = Annotated[
    int | None, typer.Option(min=1, help="A seeded random subset of N instances.")
]
SeedOpt = Annotated[int, typer.Option(min=0, help="Seed of --sample.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print the summary as JSON.")]
MAIN = Solver("pooled", pooled, measures="makespan")
"""The external sets minimise makespan alone: our objective is the makespan."""


PYJOBSHOP_FILE = Solver("pyjobshop", pyjobshop, measures="makespan", from_source=pyjobshop_file)
"""PyJobShop reading each instance file with its own reader (an independent loader too)."""


class Compare(StrEnum):
    pyjobshop = "pyjobshop"


CompareOpt = Annotated[
    Compare | None,
    typer.Option(help="Also solve every instance with PyJobShop (its own reader and model)."),
]


def _fail(message: str, code: int = EXIT_BAD_INPUT) -> NoReturn:
    err.print(f"error: {message}", markup=False, soft_wrap=True)
    raise typer.Exit(code)


def _pick(cases: list[Case], first: int | None, sample: int | None, seed: int) -> list[Case]:
    if first is not None and sample is not None:
        _fail("--first and --sample: choose one")
    return cases[:first] if first is not None else select(cases, sample, seed)


InstancesOpt = Annotated[
    str | None,
    typer.Option(help="Comma-separated instance names (file names without extension)."),
]


def _named(cases: list[Case], instances: str | None) -> list[Case]:
    """The cases named in ``--instances`` (all without it), in the set's order."""
    if not instances:
        return cases
    wanted = {x.strip().removesuffix(".sm").removesuffix(".dzn") for x in instances.split(",")}
    wanted.discard("")
    if missing := sorted(wanted - {c.name for c in cases}):
        _fail(f"--instances: no instance {missing[0]!r} in the selected set(s)")
    return [c for c in cases if c.name in wanted]


def _print(summaries: list[KnownSummary]) -> None:
    table = Table(title="against the known values", title_justify="left")
    cols = ("family", "n", "at known", "below", "above", "proven", "mean gap", "max gap", "s")
    for col in cols:
        table.add_column(col)
    for s in summaries:
        table.add_row(
            s.family, str(s.n), str(s.at_known), str(s.below_known), str(s.above_known),
            f"{s.proven_optimal}/{s.n}", f"{s.mean_gap:.2%}", f"{s.max_gap:.2%}",
            f"{s.total_s:.1f}",
        )  # fmt: skip
    (out if out.is_terminal else Console(highlight=False, width=120, file=out.file)).print(table)


def _run(
    *,
    title: str,
    argv: list[str],
    cases: list[Case],
    out_dir: Path,
    jobs: int,
    workers: int,
    time_limit: float,
    settings: dict[str, object],
    as_json: bool,
    executor: Executor = Executor.process,
    ray_address: str | None = None,
    other: Solver | None = None,
) -> None:
    if not cases:
        _fail("no instances selected")
    check_address(executor, ray_address)
    try:
        options = external_options(time_limit, workers)
    except ValueError as e:
        _fail(f"--time-limit: {e}")
    config = RunConfig(
        options=options,
        main=MAIN,
        other=other,
        jobs=jobs,
        executor=executor.value,
        ray_address=ray_address,
    )
    argv = argv + executor_argv(executor, ray_address)
    info = ReportInfo(
        title=title,
        command=shlex.join(argv),
        machine=machine_info(),
        settings={
            **settings,
            "instances": len(cases),
            "CP-SAT workers per solve": workers,
            "time limit (s)": time_limit,
            "jobs": jobs,
            "objective": "makespan only, one time unit = 1 h",
            "compare": other.name if other else "none",
            **executor_settings(executor, ray_address),
        },
        reference_name="known",
        gaps="known",
    )
    try:
        outcome = run_cases(cases, config, console=err, description=title)
    except ConnectionError as e:
        _fail(str(e))
    written = write_reports(out_dir, outcome, info)
    summaries = append_known(out_dir, outcome.records)
    if as_json:
        data = {
            "ok": outcome.ok,
            "failed": [r.name for r in outcome.failures],
            "known": [s.model_dump() for s in summaries],
        }
        out.print_json(json.dumps(data))
    else:
        _print(summaries)
        out.print("wrote " + ", ".join(str(p) for p in written), markup=False, soft_wrap=True)
    for r in outcome.failures[:5]:
        err.print(f"failed: {r.name}: {'; '.join(r.failures)}", markup=False, soft_wrap=True)
    if not outcome.ok:
        raise typer.Exit(EXIT_FAILED)


def _argv(name: str, **opts: object) -> list[str]:
    argv = ["sitetwin", "bench", name]
    for key, value in opts.items():
        if value is not None and value is not False:
            argv += [
                f"--{key.replace('_', '-')}",
                f"{value:g}" if isinstance(value, float) else str(value),
            ]
    return argv


def _root(data: Path | None) -> Path:
    try:
        return benchmarks_root(data)
    except InputError as e:
        _fail(str(e))


def psplib_cmd(
    out_dir: OutOpt,
    data: DataOpt = None,
    jobs: JobsOpt = 1,
    workers: WorkersOpt = 2,
    time_limit: Annotated[float, typer.Option(help="Seconds per solve.")] = 10.0,
    instances: InstancesOpt = None,
    first: FirstOpt = None,
    sample: SampleOpt = None,
    seed: SeedOpt = 0,
    compare: CompareOpt = None,
    executor: ExecutorOpt = Executor.process,
    ray_address: RayAddressOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """PSPLIB J30 (480 RCPSP instances): gap to the proven optimum of each."""
    if compare is not None:
        require("pyjobshop", "pyjobshop", "--compare")
    root = _root(data)
    try:
        cases = _pick(_named(psplib_cases(root), instances), first, sample, seed)
    except InputError as e:
        _fail(str(e))
    _run(
        title="PSPLIB J30",
        argv=_argv(
            "psplib",
            instances=instances,
            jobs=jobs,
            workers=workers,
            time_limit=time_limit,
            first=first,
            sample=sample,
            seed=seed if sample else None,
            compare=compare.value if compare else None,
            out=out_dir,
        ),
        cases=cases,
        out_dir=out_dir,
        jobs=jobs,
        workers=workers,
        time_limit=time_limit,
        settings={"data": str(root / "psplib_j30"), "sample seed": seed if sample else "none"},
        as_json=as_json,
        executor=executor,
        ray_address=ray_address,
        other=PYJOBSHOP_FILE if compare else None,
    )


class MspspSet(StrEnum):
    s1a = "1a"
    s2a = "2a"
    s2b = "2b"
    s2c = "2c"
    all = "all"


def mspsp_cmd(
    out_dir: OutOpt,
    subset: Annotated[list[MspspSet], typer.Option("--set", help="Subset(s), or all.")] = [  # noqa: B006
        MspspSet.all
    ],
    data: DataOpt = None,
    jobs: JobsOpt = 1,
    workers: WorkersOpt = 2,
    time_limit: Annotated[float, typer.Option(help="Seconds per solve.")] = 10.0,
    instances: InstancesOpt = None,
    first: Annotated[int | None, typer.Option(min=1, help="Only the first N of each set.")] = None,
    sample: SampleOpt = None,
    seed: SeedOpt = 0,
    executor: ExecutorOpt = Executor.process,
    ray_address: RayAddressOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """MSPSP sets 1a, 2a, 2b, 2c: gap to the proven optimum or best known of each."""
    root = _root(data)
    sets = MSPSP_SETS if MspspSet.all in subset else tuple(dict.fromkeys(s.value for s in subset))
    try:
        named = _named([c for s in sets for c in mspsp_cases(root, (s,))], instances)
        cases: list[Case] = []
        for s in sets:
            cases += _pick([c for c in named if c.family == f"mspsp-{s}"], first, sample, seed)
    except InputError as e:
        _fail(str(e))
    argv = ["sitetwin", "bench", "mspsp"] + [x for s in subset for x in ("--set", s.value)]
    argv += _argv("", instances=instances, jobs=jobs, workers=workers, time_limit=time_limit,
                  first=first, sample=sample, seed=seed if sample else None,
                  out=out_dir)[3:]  # fmt: skip
    _run(
        title="MSPSP " + ", ".join(sets),
        argv=argv,
        cases=cases,
        out_dir=out_dir,
        jobs=jobs,
        workers=workers,
        time_limit=time_limit,
        settings={"data": str(root / "mspsp"), "sets": ", ".join(sets)},
        as_json=as_json,
        executor=executor,
        ray_address=ray_address,
    )


def fjsp_cmd(
    out_dir: OutOpt,
    data: DataOpt = None,
    instances: Annotated[
        str | None, typer.Option(help="Comma-separated, e.g. mk01,mk04 (default all ten).")
    ] = None,
    jobs: JobsOpt = 1,
    workers: WorkersOpt = 2,
    time_limit: Annotated[float, typer.Option(help="Seconds per solve.")] = 60.0,
    compare: CompareOpt = None,
    executor: ExecutorOpt = Executor.process,
    ray_address: RayAddressOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Brandimarte FJSP mk01-mk10: gap to the best known makespan of each."""
    if compare is not None:
        require("pyjobshop", "pyjobshop", "--compare")
    root = _root(data)
    names = None
    if instances:
        names = [f"Mk{x.strip().lower().removeprefix('mk')}" for x in instances.split(",")]
    try:
        cases = fjsp_cases(root, names)
    except InputError as e:
        _fail(str(e))
    _run(
        title="Brandimarte FJSP",
        argv=_argv(
            "fjsp",
            instances=instances,
            jobs=jobs,
            workers=workers,
            time_limit=time_limit,
            compare=compare.value if compare else None,
            out=out_dir,
        ),
        cases=cases,
        out_dir=out_dir,
        jobs=jobs,
        workers=workers,
        time_limit=time_limit,
        settings={"data": str(root / "fjsp_brandimarte")},
        as_json=as_json,
        executor=executor,
        ray_address=ray_address,
        other=PYJOBSHOP_FILE if compare else None,
    )
