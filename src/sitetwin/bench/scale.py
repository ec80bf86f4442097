"""Scale bench: generated construction sites of hundreds to a thousand tasks.

A site has floors of ``ZONES_PER_FLOOR`` zones. Every zone gets one copy of each of the
paper's three trade groups (electrical T1-T6-T7-T12-T13, windows T2-T3-T8-T9, HVAC
T4-T5-T10-T11, via ``copy_groups``); every floor gets one inspection (T14) after the
floor's last tasks. Per-floor precedences: a zone's window frame (T8) follows the window
(T9) of the zone below, its duct framing (T10) the duct (T11) below. Deliveries: the
material moves (T1-T5) of a zone cannot start before the zone's delivery, one hour per
floor plus a seeded 0, 15 or 30 min. The fleet spreads ``robots`` over R1-R7 in the
proportions of the paper's robot table (4:2:2:2:2:2:1).

Each solve runs in a fresh child process so that its peak memory (``ru_maxrss``) is its
own, and first measures the time to a first feasible plan (the makespan model stopped
at its first solution); the harness then checks the plan of the timed solve.
"""

from __future__ import annotations

import json
import math
import multiprocessing
import random
import resource
import shlex
import time
from concurrent.futures import ProcessPoolExecutor
from functools import partial
from pathlib import Path
from typing import Annotated, Any

import typer
from ortools.sat.python import cp_model
from pydantic import Field
from rich.console import Console

from sitetwin.bench.cases import Case, Problem
from sitetwin.bench.harness import Outcome, RunConfig, Solver, run_cases
from sitetwin.bench.machine import machine_info
from sitetwin.bench.options import (
    Executor,
    ExecutorOpt,
    RayAddressOpt,
    check_address,
    executor_argv,
    executor_settings,
)
from sitetwin.bench.records import Record
from sitetwin.bench.report import ReportInfo, write_reports
from sitetwin.domain.catalogue import PAPER_GROUPS, copy_groups, paper_catalogue
from sitetwin.domain.models import Plan, Project, Task
from sitetwin.solver import Result, SolveOptions, solve
from sitetwin.solver.instance import build_instance
from sitetwin.solver.objective import new_solver
from sitetwin.solver.pooled import PooledModel

__all__ = [
    "ZONES_PER_FLOOR",
    "MeasuredResult",
    "first_plan_s",
    "measured_pooled",
    "scale_cases",
    "scale_cmd",
    "site_fleet",
    "site_project",
]

ZONES_PER_FLOOR = 4
FLEET_WEIGHTS: dict[str, int] = {"R1": 4, "R2": 2, "R3": 2, "R4": 2, "R5": 2, "R6": 2, "R7": 1}
MOVES = ("T1", "T2", "T3", "T4", "T5")
FLOOR_LAST = ("T9", "T11", "T13")
"""The last task of each trade in a zone: the floor's inspection waits for them."""


def site_fleet(robots: int) -> dict[str, int]:
    """``robots`` split over R1-R7 by the paper's proportions (largest remainder, >= 1 each)."""
    if robots < len(FLEET_WEIGHTS):
        raise ValueError(f"a site needs at least {len(FLEET_WEIGHTS)} robots (one per type)")
    total = sum(FLEET_WEIGHTS.values())
    share = {t: robots * w / total for t, w in FLEET_WEIGHTS.items()}
    fleet = {t: max(1, math.floor(x)) for t, x in share.items()}
    by_remainder = sorted(FLEET_WEIGHTS, key=lambda t: (fleet[t] - share[t], t))
    k = 0
    while sum(fleet.values()) < robots:
        fleet[by_remainder[k % len(by_remainder)]] += 1
        k += 1
    return fleet


def _cid(tid: str, k: int) -> str:
    """``copy_groups``' id of copy ``k`` (from 1) of catalogue task ``tid``."""
    return tid if k == 1 else f"{tid}.{k}"


def site_project(tasks: int, robots: int, seed: int = 0) -> Project:
    """A site of about ``tasks`` tasks (13 per zone + 1 per floor) and ``robots`` robots."""
    zones = max(1, round(tasks / (13 + 1 / ZONES_PER_FLOOR)))
    floors = math.ceil(zones / ZONES_PER_FLOOR)
    base = copy_groups(
        paper_catalogue(),
        PAPER_GROUPS,
        (zones, zones, zones, floors),
        site_fleet(robots),
        name=f"site {tasks} tasks / {robots} robots (seed {seed})",
    )
    rng = random.Random(f"sitetwin-scale:{seed}:{tasks}:{robots}")
    out: dict[str, Task] = dict(base.tasks)

    def update(tid: str, **changes: Any) -> None:
        out[tid] = out[tid].model_copy(update=changes)

    for k in range(1, zones + 1):
        floor = (k - 1) // ZONES_PER_FLOOR
        delivery = floor * 1.0 + rng.choice((0.0, 0.25, 0.5))
        for tid in MOVES:
            update(_cid(tid, k), release_hours=delivery)
        if floor > 0:
            below = k - ZONES_PER_FLOOR
            update(_cid("T8", k), after=[*out[_cid("T8", k)].after, _cid("T9", below)])
            update(_cid("T10", k), after=[*out[_cid("T10", k)].after, _cid("T11", below)])
    for f in range(floors):
        members = range(f * ZONES_PER_FLOOR + 1, min((f + 1) * ZONES_PER_FLOOR, zones) + 1)
        update(_cid("T14", f + 1), after=[_cid(t, k) for k in members for t in FLOOR_LAST])
    return Project.model_validate({**base.model_dump(), "tasks": out})


def first_plan_s(project: Project, options: SolveOptions) -> tuple[float, float | None]:
    """Seconds to the first feasible schedule of the makespan model, and its makespan (h).

    The same model as the solver's first phase, stopped at its first solution; building
    the instance and the model is included.
    """
    clock = time.monotonic()
    inst = build_instance(project, options)
    pm = PooledModel(inst)
    pm.model.minimize(pm.makespan)
    s = new_solver(options, options.time_limit_s)
    s.parameters.stop_after_first_solution = True
    status = s.solve(pm.model)
    elapsed = time.monotonic() - clock
    if status not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        return elapsed, None
    return elapsed, inst.to_hours(int(s.value(pm.makespan)))


class MeasuredResult(Result):
    """A solver result with the scale bench's measurements (the harness adds them to meta)."""

    meta: dict[str, Any] = Field(default_factory=dict)


def _measure(project: Project, options: SolveOptions) -> MeasuredResult:
    """In the child: first plan, the timed solve, then the process's peak memory."""
    first_s, first_makespan = first_plan_s(project, options)
    result = solve(project, options)
    peak_kib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return MeasuredResult(
        **dict(result),
        meta={
            "first_plan_s": first_s,
            "first_plan_makespan_h": first_makespan,
            "peak_rss_mib": peak_kib / 1024,
            "time_limit_s": options.time_limit_s,
        },
    )


def measured_pooled(
    project: Project,
    options: SolveOptions | None = None,
    *,
    previous: Plan | None = None,
    at_hours: float | None = None,
) -> Result:
    """The pooled solver in a fresh process, with first-plan time and peak memory."""
    if previous is not None or at_hours is not None:
        raise ValueError("the scale bench does not replan")
    spawn = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=1, mp_context=spawn) as pool:
        return pool.submit(_measure, project, options or SolveOptions()).result()


def build_site(tasks: int, robots: int, seed: int, _options: SolveOptions) -> Problem:
    project = site_project(tasks, robots, seed)
    floors = sum(1 for t in project.tasks if t.split(".")[0] == "T14")
    return Problem(project=project, meta={"floors": floors, "seed": seed})


def scale_cases(sizes: list[tuple[int, int]], seed: int, limit_s: float) -> list[Case]:
    """One site per (tasks, robots) pair, named ``t1000-r100-10s``."""
    return [
        Case(f"t{n}-r{m}-{limit_s:g}s", f"{n}x{m}", partial(build_site, n, m, seed))
        for n, m in sizes
    ]


def scale_section(records: list[Record]) -> list[str]:
    """``report.md`` lines: per site and time limit, first plan, objective, gap, memory."""
    header = [
        "site", "tasks", "robots", "floors", "limit (s)", "status", "first plan (s)",
        "makespan (h)", "objective", "gap", "solve (s)", "peak RSS (MiB)",
    ]  # fmt: skip
    lines = ["", "## Scale", "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in records:
        m, meta = r.main, r.meta
        first = meta.get("first_plan_s")
        row = [
            r.family, str(r.tasks), str(r.robots), str(meta.get("floors", "")),
            f"{meta.get('time_limit_s', 0):g}", m.status if m else "failed",
            f"{first:.2f}" if isinstance(first, float) else "-",
            f"{m.makespan:g}" if m and m.makespan is not None else "-",
            f"{m.objective:.1f}" if m and m.objective is not None else "-",
            f"{m.gap:.2%}" if m and m.gap is not None else "-",
            f"{m.wall_s:.2f}" if m else "-",
            f"{meta.get('peak_rss_mib', 0):.0f}",
        ]  # fmt: skip
        lines.append("| " + " | ".join(row) + " |")
    lines += [
        "",
        "First plan: seconds to the first solution of the makespan model (instance and model "
        "building included), measured before the timed solve in the same child process. "
        "Gap: (objective - bound) / objective of the full paper objective; while the "
        "makespan phase is unproven its bound is C_m x the makespan bound. Peak RSS: "
        "`ru_maxrss` of the child process that ran both.",
    ]
    return lines


def append_scale(out: Path, records: list[Record]) -> None:
    """Add the scale section to ``out/report.md`` and the rows to ``out/report.json``."""
    md = out / "report.md"
    text = md.read_text(encoding="utf-8") + "\n".join(scale_section(records)) + "\n"
    md.write_text(text, encoding="utf-8")
    js = out / "report.json"
    data: dict[str, Any] = json.loads(js.read_text(encoding="utf-8"))
    data["scale"] = [
        {
            "name": r.name,
            "tasks": r.tasks,
            "robots": r.robots,
            **r.meta,
            **(
                {
                    k: getattr(r.main, k)
                    for k in ("status", "objective", "bound", "makespan", "wall_s")
                }
                if r.main
                else {}
            ),
            "gap": r.main.gap if r.main else None,
        }
        for r in records
    ]
    js.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")


def _pairs(tasks: list[int], robots: list[int]) -> list[tuple[int, int]]:
    """Pairs in order (100/20, 300/50, ...); a single value pairs with every other."""
    if len(tasks) == 1:
        tasks = tasks * len(robots)
    if len(robots) == 1:
        robots = robots * len(tasks)
    if len(tasks) != len(robots):
        raise ValueError("--tasks and --robots: give as many values (or one of either)")
    return list(zip(tasks, robots, strict=True))


def _int_list(text: str, option: str) -> list[int]:
    try:
        values = [int(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise typer.BadParameter(f"expected comma-separated integers, got {text!r}") from None
    if not values or min(values) < 1:
        raise typer.BadParameter(f"{option}: expected positive integers")
    return values


def scale_cmd(
    out_dir: Annotated[Path, typer.Option("--out", help="Folder for the reports.")],
    tasks: Annotated[str, typer.Option(help="Task counts, comma-separated.")] = "100,300,1000",
    robots: Annotated[str, typer.Option(help="Robot counts, paired with --tasks.")] = "20,50,100",
    limits: Annotated[str, typer.Option(help="Time limits (s), one solve each.")] = "10,60",
    seed: Annotated[int, typer.Option(min=0, help="Seed of the site generator.")] = 0,
    jobs: Annotated[int, typer.Option(min=1, help="Worker processes.")] = 1,
    workers: Annotated[int, typer.Option(min=1, help="CP-SAT workers per solve.")] = 2,
    executor: ExecutorOpt = Executor.process,
    ray_address: RayAddressOpt = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the rows as JSON.")] = False,
) -> None:
    """Generated construction sites: first plan, objective and gap per time limit, memory."""
    check_address(executor, ray_address)
    try:
        sizes = _pairs(_int_list(tasks, "--tasks"), _int_list(robots, "--robots"))
        site_fleet(min(m for _, m in sizes))
    except ValueError as e:
        raise typer.BadParameter(str(e)) from None
    limit_list = [float(x) for x in _int_list(limits, "--limits")]
    argv = ["sitetwin", "bench", "scale", "--tasks", tasks, "--robots", robots]
    argv += ["--limits", limits, "--seed", str(seed), "--jobs", str(jobs)]
    argv += ["--workers", str(workers), "--out", str(out_dir)]
    argv += executor_argv(executor, ray_address)
    err = Console(stderr=True, highlight=False)
    records: list[Record] = []
    wall = 0.0
    for limit in limit_list:
        options = SolveOptions(time_limit_s=limit, workers=workers)
        config = RunConfig(
            options=options,
            main=Solver("pooled", measured_pooled),
            jobs=jobs,
            executor=executor.value,
            ray_address=ray_address,
        )
        try:
            outcome = run_cases(
                scale_cases(sizes, seed, limit),
                config,
                console=err,
                description=f"scale {limit:g} s",
            )
        except ConnectionError as e:
            err.print(f"error: {e}", markup=False, soft_wrap=True)
            raise typer.Exit(2) from None
        records += outcome.records
        wall += outcome.wall_s
    merged = Outcome(records, wall)
    info = ReportInfo(
        title="Scale: generated construction sites",
        command=shlex.join(argv),
        machine=machine_info(),
        settings={
            "sizes": ", ".join(f"{n}x{m}" for n, m in sizes),
            "time limits (s)": limits,
            "seed": seed,
            "objective": "the paper's (C_m 1000, C_s 1, C_r 1), 1-minute time unit",
            "CP-SAT workers per solve": workers,
            "jobs": jobs,
            **executor_settings(executor, ray_address),
        },
        gaps="bound",
    )
    written = write_reports(out_dir, merged, info)
    append_scale(out_dir, records)
    console = Console(highlight=False, width=160)
    if as_json:
        data = json.loads((out_dir / "report.json").read_text(encoding="utf-8"))
        console.print_json(json.dumps({"ok": merged.ok, "scale": data["scale"]}))
    else:
        for line in scale_section(records)[2:-2]:
            console.print(line, markup=False, highlight=False, soft_wrap=True)
        console.print("wrote " + ", ".join(map(str, written)), markup=False, soft_wrap=True)
    for r in merged.failures[:5]:
        err.print(f"failed: {r.name}: {'; '.join(r.failures)}", markup=False, soft_wrap=True)
    if not merged.ok:
        raise typer.Exit(1)
