"""``sitetwin bench replan``: one change on a large site, replanned at T_R with a time limit.

Per site kind (``twin``: ``sitetwin.bench.twin.bench_project``, what ``sitetwin bench twin``
serves; ``site``: ``sitetwin.bench.scale.site_project``, floors, zones and deliveries) the
site is first planned with ``--plan-time-limit`` (not timed; the plan must pass
``plan.check``). At T_R = ``--at`` hours the tasks started by then are frozen and one change
is applied, then the site is replanned with ``--time-limit``:

* ``duration``: a task planned to start after T_R + 30 min (an electrical T12 if there is
  one) takes 50 % longer;
* ``robot_down``: the robot with the most tasks planned to start after T_R (of a type with
  a second robot) is down;
* ``late_start``: a task planned to start after T_R + 30 min (a window frame T8 if there is
  one) may not start until an hour after its planned start.

The changes are picked from the plan, so they bind. Each replan's wall time (model building
included) to a checked plan, status, objective, bound and gap, and how much of the plan
moved are reported; every plan goes through ``plan.check`` as a replan, and the run fails
if one breaks a rule, changes frozen work or does not honour its change.
"""

from __future__ import annotations

import json
import shlex
import time
from functools import lru_cache, partial
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console

from sitetwin.bench.cases import Case, Problem
from sitetwin.bench.harness import RunConfig, Solver, check_problem, run_cases
from sitetwin.bench.machine import machine_info
from sitetwin.bench.records import Record
from sitetwin.bench.report import ReportInfo, write_reports
from sitetwin.bench.scale import MeasuredResult, site_project
from sitetwin.bench.svg import Target, target_plot
from sitetwin.bench.twin import bench_project
from sitetwin.changes import Change, RobotDown, SetDuration, SetEarliestStart, apply, describe
from sitetwin.domain.models import Assignment, Plan, Project
from sitetwin.plan.check import check
from sitetwin.plan.frozen import EPS, frozen_tasks
from sitetwin.solver import Result, SolveOptions, replan, solve

__all__ = [
    "CHANGES",
    "SITES",
    "TARGET_S",
    "change_failures",
    "moved",
    "pick_change",
    "replan_cases",
    "replan_cmd",
    "replan_plot",
    "short_change",
    "timed_replan",
]

SITES = ("twin", "site")
CHANGES = ("duration", "robot_down", "late_start")
TARGET_S = 2.0
"""Issue 3: at 300 tasks / 50 robots one change replans in <= 2 s."""
AHEAD_H = 0.5
"""A changed task is planned to start at least this long after T_R (it has not started)."""


def _project(kind: str, tasks: int, robots: int, seed: int) -> Project:
    if kind == "twin":
        return bench_project(tasks, robots)
    if kind == "site":
        return site_project(tasks, robots, seed)
    raise ValueError(f"unknown site kind {kind!r} (choose from {', '.join(SITES)})")


@lru_cache(maxsize=4)
def base_plan(
    kind: str, tasks: int, robots: int, seed: int, limit_s: float, workers: int
) -> tuple[Project, Result]:
    """The site and its plan before the change (one solve per site in a worker process)."""
    project = _project(kind, tasks, robots, seed)
    result = solve(project, SolveOptions(time_limit_s=limit_s, workers=workers, seed=seed))
    if result.plan is None:
        raise RuntimeError(f"no plan for the {kind} site in {limit_s:g} s: {result.message}")
    found = check(project, result.plan)
    if found:
        raise RuntimeError(f"the {kind} site's plan breaks {len(found)} rule(s): {found[0]}")
    return project, result


def _later(plan: Plan, at_hours: float) -> list[Assignment]:
    return sorted(
        (a for a in plan.tasks if a.start_hours > at_hours + AHEAD_H),
        key=lambda a: (a.start_hours, a.id),
    )


def _of_type(later: list[Assignment], task_type: str) -> Assignment:
    return next((a for a in later if a.id.split(".")[0] == task_type), later[0])


def pick_change(
    kind: str, project: Project, plan: Plan, at_hours: float, unit_hours: float
) -> Change:
    """The change ``kind`` (one of ``CHANGES``) to a task or robot that has work after T_R."""
    later = _later(plan, at_hours)
    if not later:
        raise ValueError(f"no task starts after {at_hours + AHEAD_H:g} h: choose an earlier --at")
    if kind == "duration":
        a = _of_type(later, "T12")
        longer = round(1.5 * (a.end_hours - a.start_hours) / unit_hours) * unit_hours
        return SetDuration(task=a.id, hours=max(longer, unit_hours))
    if kind == "late_start":
        a = _of_type(later, "T8")
        return SetEarliestStart(task=a.id, hours=a.start_hours + 1.0)
    if kind == "robot_down":
        types = [r.type for r in project.robots]
        work: dict[str, int] = {}
        for a in plan.tasks:
            if a.start_hours <= at_hours + EPS:
                continue
            for rid in a.robots:
                work[rid] = work.get(rid, 0) + 1
        spare = [
            rid
            for rid in work
            if types.count(project.robot_by_id[rid].type) > 1 and rid not in project.robots_down
        ]
        if not spare:
            raise ValueError("no robot with work after T_R has a second robot of its type")
        return RobotDown(robot=min(spare, key=lambda rid: (-work[rid], rid)))
    raise ValueError(f"unknown change {kind!r} (choose from {', '.join(CHANGES)})")


def build_replan(
    site: str,
    tasks: int,
    robots: int,
    seed: int,
    change: str,
    at_hours: float,
    plan_limit_s: float,
    options: SolveOptions,
) -> Problem:
    """The changed site, the plan being executed and T_R (the base solve is not timed)."""
    clock = time.monotonic()
    project, base = base_plan(site, tasks, robots, seed, plan_limit_s, options.workers)
    assert base.plan is not None
    picked = pick_change(change, project, base.plan, at_hours, options.time_unit_hours)
    changed = apply(project, [picked])
    return Problem(
        project=changed,
        previous=base.plan,
        at_hours=at_hours,
        meta={
            "site": site,
            "change_kind": change,
            "change": picked.model_dump(mode="json"),
            "change_text": describe(picked, project),
            "at_hours": at_hours,
            "frozen": len(frozen_tasks(changed, base.plan, at_hours)),
            "base_status": base.status.value,
            "base_objective": base.objective,
            "base_gap": base.gap,
            "base_makespan_h": base.makespan_hours,
            "base_solve_s": base.wall_s,
            "plan_time_limit_s": plan_limit_s,
            "prepare_s": time.monotonic() - clock,
        },
    )


def moved(previous: Plan, plan: Plan, frozen: set[str]) -> dict[str, int]:
    """How much of ``previous`` the replan changed: tasks retimed, re-teamed, robots touched.

    ``robots_changed``: robots whose work (task, start, end) differs between the two plans.
    """
    old = previous.by_id
    retimed = reassigned = changed = moved_frozen = 0
    for a in plan.tasks:
        b = old.get(a.id)
        if b is None:
            continue
        times = abs(a.start_hours - b.start_hours) > EPS or abs(a.end_hours - b.end_hours) > EPS
        team = set(a.robots) != set(b.robots)
        retimed += times
        reassigned += team
        changed += times or team
        moved_frozen += a.id in frozen and (times or team)

    def work(p: Plan) -> dict[str, set[tuple[str, float, float]]]:
        out: dict[str, set[tuple[str, float, float]]] = {}
        for a in p.tasks:
            key = (a.id, round(a.start_hours, 6), round(a.end_hours, 6))
            for rid in a.robots:
                out.setdefault(rid, set()).add(key)
        return out

    before, after = work(previous), work(plan)
    robots = sum(1 for rid in before.keys() | after.keys() if before.get(rid) != after.get(rid))
    return {
        "tasks_moved": changed,
        "tasks_retimed": retimed,
        "tasks_reassigned": reassigned,
        "robots_changed": robots,
        "frozen_moved": moved_frozen,
    }


def timed_replan(
    project: Project,
    options: SolveOptions | None = None,
    *,
    previous: Plan | None = None,
    at_hours: float | None = None,
) -> Result:
    """``solver.replan``, timed from the call to a checked plan; what moved in its meta."""
    if previous is None or at_hours is None:
        raise ValueError("the replan bench needs the previous plan and T_R")
    options = options or SolveOptions()
    clock = time.perf_counter()
    result = replan(project, previous, at_hours, options)
    replan_s = time.perf_counter() - clock
    meta: dict[str, Any] = {"replan_s": replan_s, "time_limit_s": options.time_limit_s}
    if result.plan is not None:
        found = check(project, result.plan, previous=previous, at_hours=at_hours)
        meta["to_checked_plan_s"] = time.perf_counter() - clock
        meta["check_s"] = meta["to_checked_plan_s"] - replan_s
        meta["checked"] = not found
        meta |= moved(previous, result.plan, frozen_tasks(project, previous, at_hours))
    return MeasuredResult(**dict(result), meta=meta)


def change_failures(problem: Problem, plan: Plan) -> list[str]:
    """Frozen work changed, or the change not honoured by ``plan`` (empty when fine)."""
    assert problem.previous is not None and problem.at_hours is not None
    out = []
    old, new = problem.previous.by_id, plan.by_id
    frozen = frozen_tasks(problem.project, problem.previous, problem.at_hours)
    for tid in sorted(frozen):
        if new.get(tid) != old[tid]:
            out.append(
                f"[frozen] {tid} was started by T_R and changed: {old[tid]} -> {new.get(tid)}"
            )
    change = problem.meta.get("change", {})
    kind = change.get("kind")
    if kind == "duration":
        a = new[change["task"]]
        took = a.end_hours - a.start_hours
        if abs(took - change["hours"]) > EPS:
            out.append(f"[change] {a.id} takes {took:g} h, not {change['hours']:g} h")
    elif kind == "earliest_start":
        a = new[change["task"]]
        if a.start_hours < change["hours"] - EPS:
            out.append(
                f"[change] {a.id} starts at {a.start_hours:g} h, before {change['hours']:g} h"
            )
    elif kind == "robot_down":
        rid = change["robot"]
        used = [a.id for a in plan.tasks if rid in a.robots and a.id not in frozen]
        if used:
            out.append(f"[change] robot {rid} is down but works on {', '.join(used[:3])}")
    return out


def check_replan(problem: Problem, plan: Plan) -> list[str]:
    """``plan.check`` as a replan, then frozen work and the change itself."""
    return check_problem(problem, plan) + change_failures(problem, plan)


def replan_cases(
    sites: list[str],
    tasks: int,
    robots: int,
    seed: int,
    changes: list[str],
    at_hours: float,
    plan_limit_s: float,
) -> list[Case]:
    """One case per site kind and change, named ``twin-t300-r50-duration``."""
    return [
        Case(
            f"{site}-t{tasks}-r{robots}-{change}",
            f"{site} {tasks}x{robots}",
            partial(build_replan, site, tasks, robots, seed, change, at_hours, plan_limit_s),
        )
        for site in sites
        for change in changes
    ]


def _f(x: Any, spec: str) -> str:
    return format(x, spec) if isinstance(x, int | float) else "-"


def replan_section(records: list[Record], limit_s: float) -> list[str]:
    """``report.md`` lines: per site and change, time to a checked plan and what moved."""
    header = [
        "site", "tasks", "robots", "change", "frozen", "status", "to checked plan (s)",
        "objective", "bound", "gap", "makespan before → after (h)", "tasks moved",
        "retimed", "re-teamed", "robots changed", "checked",
    ]  # fmt: skip
    lines = ["", "## Replans", "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    times = []
    for r in records:
        m, meta = r.main, r.meta
        took = meta.get("to_checked_plan_s")
        if isinstance(took, float):
            times.append(took)
        row = [
            r.family, str(r.tasks), str(r.robots), str(meta.get("change_text", r.name)),
            str(meta.get("frozen", "-")), m.status if m else "failed", _f(took, ".2f"),
            _f(m.objective if m else None, ".1f"), _f(m.bound if m else None, ".1f"),
            _f(m.gap if m else None, ".2%"),
            f"{_f(meta.get('base_makespan_h'), '.2f')} → {_f(m.makespan if m else None, '.2f')}",
            *(str(meta.get(k, "-")) for k in
              ("tasks_moved", "tasks_retimed", "tasks_reassigned", "robots_changed")),
            "ok" if meta.get("checked") and not r.failed else "FAILED",
        ]  # fmt: skip
        lines.append("| " + " | ".join(row) + " |")
    worst = max(times, default=None)
    verdict = (
        "met"
        if worst is not None and worst <= TARGET_S and len(times) == len(records)
        else "missed"
    )
    lines += [
        "",
        f"Target (issue 3): one change at 300 tasks / 50 robots replans in ≤ {TARGET_S:g} s. "
        f"Slowest replan here: {_f(worst, '.2f')} s with a {limit_s:g} s limit: **{verdict}**.",
        "",
        "To checked plan: from the call of `solver.replan` (instance and model building "
        "included) to its plan having passed `plan.check` as a replan. Frozen: tasks the plan "
        "had started by T_R, kept exactly. Tasks moved: tasks whose start, end or team differs "
        "from the plan before the change (retimed: start or end; re-teamed: team); robots "
        "changed: robots whose work (task, start, end) differs. Gap: (objective - bound) / "
        "objective of the paper's objective with the deviation penalty.",
    ]
    return lines


def append_replan(out: Path, records: list[Record], limit_s: float) -> Path:
    """The replan section in ``report.md``, rows in ``report.json``, ``replan.svg``."""
    md = out / "report.md"
    text = md.read_text(encoding="utf-8") + "\n".join(replan_section(records, limit_s)) + "\n"
    md.write_text(text, encoding="utf-8")
    js = out / "report.json"
    data: dict[str, Any] = json.loads(js.read_text(encoding="utf-8"))
    data["target_s"] = TARGET_S
    data["replan"] = [
        {
            "name": r.name,
            "tasks": r.tasks,
            "robots": r.robots,
            **r.meta,
            **(
                {
                    k: getattr(r.main, k)
                    for k in ("status", "objective", "bound", "gap", "makespan", "wall_s")
                }
                if r.main
                else {}
            ),
            "failures": r.failures,
        }
        for r in records
    ]
    js.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    svg = out / "replan.svg"
    svg.write_text(replan_plot(data["replan"]), encoding="utf-8")
    return svg


def short_change(change: dict[str, Any]) -> str:
    """A change in a few words, for a plot label: ``T12.8 3 h``, ``R6-1 down``."""
    match change.get("kind"):
        case "duration":
            return f"{change['task']} takes {change['hours']:g} h"
        case "earliest_start":
            return f"{change['task']} not before {change['hours']:g} h"
        case "robot_down":
            return f"{change['robot']} down"
    return str(change.get("kind", "?"))


def replan_plot(rows: list[dict[str, Any]]) -> str:
    """``replan.svg``: each replan's seconds to a checked plan against the 2 s target."""
    figures = []
    for row in rows:
        took = row.get("to_checked_plan_s")
        site = str(row.get("site", row["name"]))
        figures.append(
            Target(
                f"{site}: {short_change(row.get('change', {}))}",
                round(took, 2) if isinstance(took, float) else None,
                TARGET_S,
                "s",
            )
        )
    return target_plot("One change replanned: seconds to a checked plan", figures)


def _names(text: str, allowed: tuple[str, ...], option: str) -> list[str]:
    names = [x.strip() for x in text.split(",") if x.strip()]
    bad = [x for x in names if x not in allowed]
    if not names or bad:
        raise typer.BadParameter(f"{option}: choose from {', '.join(allowed)} (got {text!r})")
    return names


def replan_cmd(
    out_dir: Annotated[Path, typer.Option("--out", help="Folder for the reports.")],
    tasks: Annotated[int, typer.Option(min=14, help="Tasks per site (about).")] = 300,
    robots: Annotated[int, typer.Option(min=7, help="Robots per site.")] = 50,
    sites: Annotated[
        str, typer.Option(help="Site kinds: twin (bench twin's), site (bench scale's).")
    ] = "twin,site",
    changes: Annotated[
        str, typer.Option(help="Changes, one replan each: duration, robot_down, late_start.")
    ] = "duration,robot_down,late_start",
    time_limit: Annotated[float, typer.Option(min=0.01, help="Seconds per replan.")] = 2.0,
    plan_time_limit: Annotated[
        float, typer.Option(min=0.01, help="Seconds for the plan before the change.")
    ] = 30.0,
    at: Annotated[float, typer.Option(min=0, help="T_R: hours into the plan.")] = 2.0,
    seed: Annotated[int, typer.Option(min=0, help="Seed of the site generator and solver.")] = 0,
    workers: Annotated[int, typer.Option(min=1, help="CP-SAT workers per solve.")] = 2,
    as_json: Annotated[bool, typer.Option("--json", help="Print the rows as JSON.")] = False,
) -> None:
    """One change on a large site, replanned at T_R: time to a checked plan, gap, what moved."""
    site_list = _names(sites, SITES, "--sites")
    change_list = _names(changes, CHANGES, "--changes")
    argv = ["sitetwin", "bench", "replan", "--tasks", str(tasks), "--robots", str(robots)]
    argv += ["--sites", sites, "--changes", changes, "--time-limit", f"{time_limit:g}"]
    argv += ["--plan-time-limit", f"{plan_time_limit:g}", "--at", f"{at:g}"]
    argv += ["--seed", str(seed), "--workers", str(workers), "--out", str(out_dir)]
    err = Console(stderr=True, highlight=False)
    options = SolveOptions(time_limit_s=time_limit, workers=workers, seed=seed)
    config = RunConfig(
        options=options, main=Solver("pooled", timed_replan), check=check_replan, jobs=1
    )
    machine = machine_info()
    cases = replan_cases(site_list, tasks, robots, seed, change_list, at, plan_time_limit)
    outcome = run_cases(cases, config, console=err, description="replan")
    info = ReportInfo(
        title="Replanning at scale: one change at T_R",
        command=shlex.join(argv),
        machine=machine,
        settings={
            "sites": sites,
            "tasks": tasks,
            "robots": robots,
            "changes": changes,
            "T_R (h)": at,
            "plan time limit (s)": plan_time_limit,
            "replan time limit (s)": time_limit,
            "seed": seed,
            "objective": "the paper's (C_m 1000, C_s 1, C_r 1) + deviation (C_x 1, C_t 1)",
            "CP-SAT workers per solve": workers,
            "jobs": 1,
        },
        gaps="bound",
    )
    written = write_reports(out_dir, outcome, info)
    written.append(append_replan(out_dir, outcome.records, time_limit))
    console = Console(highlight=False, width=200)
    if as_json:
        data = json.loads((out_dir / "report.json").read_text(encoding="utf-8"))
        console.print_json(json.dumps({"ok": outcome.ok, "replan": data["replan"]}))
    else:
        for line in replan_section(outcome.records, time_limit)[2:]:
            console.print(line, markup=False, highlight=False, soft_wrap=True)
        console.print("wrote " + ", ".join(map(str, written)), markup=False, soft_wrap=True)
    for r in outcome.failures[:5]:
        err.print(f"failed: {r.name}: {'; '.join(r.failures)}", markup=False, soft_wrap=True)
    if not outcome.ok:
        raise typer.Exit(1)
