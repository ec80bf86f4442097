"""The ``sitetwin`` command line: thin typer commands over domain, changes, solver and plan.

Exit codes: 0 ok, 1 infeasible (or a plan with violations), 2 bad input.
"""

from __future__ import annotations

import importlib
import json
import sys
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, NoReturn

import typer
from pydantic import ValidationError
from rich.console import Console
from rich.table import Table
from typer import _click as click  # typer 0.29 vendors click: its groups take these types
from typer.core import TyperGroup

from sitetwin import __version__
from sitetwin.changes import apply, load_changes
from sitetwin.domain import Plan, Project, load_plan, load_project
from sitetwin.domain.io import load_fleet
from sitetwin.errors import SiteTwinError

if TYPE_CHECKING:
    from sitetwin.solver import Result, SolveOptions

__all__ = ["app", "main"]

EXIT_OK, EXIT_INFEASIBLE, EXIT_BAD_INPUT = 0, 1, 2

LAZY_COMMANDS = {
    "bench": ("sitetwin.bench.cli", "bench_app"),
    "nl": ("sitetwin.nl.cli", "nl_app"),
    "ifc": ("sitetwin.bim.cli", "ifc_app"),
    "robot-emulator": ("sitetwin.fleet.vda5050.cli", "robot_emulator_cmd"),
}
"""Sub-commands imported only when they run: ``sitetwin nl parse`` need not load the
solver, the benches, IFC and the robot bus (it started in 2.2 s with them, 0.6 s without)."""


class _LazyGroup(TyperGroup):
    """The top-level group: its own commands plus ``LAZY_COMMANDS``, built on first use."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return [*super().list_commands(ctx), *LAZY_COMMANDS]

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        if cmd_name not in LAZY_COMMANDS:
            return super().get_command(ctx, cmd_name)
        module, attr = LAZY_COMMANDS[cmd_name]
        target = getattr(importlib.import_module(module), attr)
        if isinstance(target, typer.Typer):
            command: click.Command = typer.main.get_group(target)
        else:
            command = typer.main.get_command(_single(target))
        command.name = cmd_name
        return command


def _single(function: Any) -> typer.Typer:
    """A Typer app of one command: typer builds it as that command, not as a group."""
    one = typer.Typer(pretty_exceptions_enable=False)
    one.command()(function)
    return one


app = typer.Typer(
    name="sitetwin",
    help="Plan, replan and check robot-fleet schedules for construction sites.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    cls=_LazyGroup,
)
out = Console(highlight=False)
err = Console(stderr=True, highlight=False)

ProjectArg = Annotated[Path, typer.Argument(help="Project file (YAML or JSON).")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print machine-readable JSON.")]
TimeLimitOpt = Annotated[float, typer.Option(help="Solver time limit in seconds.")]
WorkersOpt = Annotated[int, typer.Option(help="CP-SAT worker threads.")]
SeedOpt = Annotated[int, typer.Option(help="Random seed of the solver.")]
LexOpt = Annotated[
    bool, typer.Option("--lexicographic", help="Makespan first, then the rest with it fixed.")
]
FleetOpt = Annotated[
    Path | None, typer.Option(help="Fleet file (robot counts per type) replacing the project's.")
]
GanttOpt = Annotated[Path | None, typer.Option(help="Write an SVG Gantt chart here.")]
UnitOpt = Annotated[float, typer.Option(help="Model time unit in minutes.")]


def _fail(message: str, code: int = EXIT_BAD_INPUT) -> NoReturn:
    err.print(f"error: {message}", markup=False, soft_wrap=True)
    raise typer.Exit(code)


def _project(path: Path, fleet: Path | None) -> Project:
    project = load_project(path)
    return project.with_fleet(load_fleet(fleet)) if fleet else project


def _options(
    time_limit: float, workers: int, seed: int, lexicographic: bool, unit: float
) -> SolveOptions:
    from sitetwin.solver import SolveOptions, Weights

    try:
        return SolveOptions(
            time_limit_s=time_limit,
            workers=workers,
            seed=seed,
            lexicographic=lexicographic,
            time_unit_hours=unit / 60,
            weights=Weights(),
        )
    except ValidationError as e:
        first = e.errors()[0]
        _fail(f"{'.'.join(map(str, first['loc'])) or 'options'}: {first['msg']}")


def _print_plan(project: Project, result: Result) -> None:
    if result.plan is None:
        return
    table = Table(title=f"{project.name}: plan", title_justify="left")
    for col in ("task", "name", "start h", "end h", "robots"):
        table.add_column(col, justify="right" if col.endswith(" h") else "left")
    for a in result.plan.tasks:
        task = project.tasks[a.id]
        table.add_row(
            a.id, task.label, f"{a.start_hours:g}", f"{a.end_hours:g}", ", ".join(a.robots)
        )
    out.print(table)
    from sitetwin.plan.gantt import text_gantt

    out.print(text_gantt(project, result.plan), markup=False, highlight=False)


def _summary(result: Result) -> str:
    parts = [f"status {result.status.value}"]
    if result.plan is not None:
        parts.append(f"makespan {result.makespan_hours:g} h")
        parts.append(f"objective {result.objective:g} (bound {result.bound:g})")
    parts.append(f"solved in {result.wall_s:.3f} s")
    parts.append(f"{result.size.variables} variables, {result.size.constraints} constraints")
    return ", ".join(parts)


def _report(
    project: Project, result: Result, as_json: bool, extra: dict[str, Any], gantt: Path | None
) -> None:
    from sitetwin.plan.gantt import svg_gantt
    from sitetwin.solver import Status

    if gantt and result.plan is not None:
        gantt.write_text(svg_gantt(project, result.plan), encoding="utf-8")
    if as_json:
        out.print_json(json.dumps({**result.to_json(), **extra}))
    else:
        _print_plan(project, result)
        out.print(_summary(result), markup=False)
        for key, value in extra.items():
            out.print(f"{key}: {', '.join(value) if value else 'none'}", markup=False)
    if result.message and result.status is Status.INFEASIBLE:
        err.print(f"infeasible: {result.message}", markup=False, soft_wrap=True)
    if result.status is Status.INFEASIBLE:
        raise typer.Exit(EXIT_INFEASIBLE)
    if result.plan is None:
        raise typer.Exit(EXIT_INFEASIBLE)


@app.command("solve")
def solve_cmd(
    project_file: ProjectArg,
    as_json: JsonOpt = False,
    time_limit: TimeLimitOpt = 60.0,
    lexicographic: LexOpt = False,
    gantt: GanttOpt = None,
    workers: WorkersOpt = 2,
    seed: SeedOpt = 0,
    fleet: FleetOpt = None,
    time_unit: UnitOpt = 1.0,
) -> None:
    """Find an optimal plan: makespan first, then total completion time and team size."""
    from sitetwin.solver import solve

    project = _project(project_file, fleet)
    result = solve(project, _options(time_limit, workers, seed, lexicographic, time_unit))
    _report(project, result, as_json, {}, gantt)


def changed_tasks(old: Plan, new: Plan) -> list[str]:
    """Tasks whose times or robots differ between two plans (new or dropped tasks included)."""
    before, after = old.by_id, new.by_id
    ids = [a.id for a in new.tasks] + [i for i in before if i not in after]
    return [
        i
        for i in ids
        if i not in before
        or i not in after
        or (before[i].start_hours, before[i].end_hours, sorted(before[i].robots))
        != (after[i].start_hours, after[i].end_hours, sorted(after[i].robots))
    ]


@app.command("replan")
def replan_cmd(
    project_file: ProjectArg,
    plan: Annotated[Path, typer.Option(help="The plan being executed (solve --json output).")],
    at: Annotated[float, typer.Option(help="Replanning time T_R in hours from the start.")],
    changes: Annotated[
        Path | None, typer.Option(help="Changes (the paper's JSON format or ours).")
    ] = None,
    as_json: JsonOpt = False,
    time_limit: TimeLimitOpt = 60.0,
    lexicographic: LexOpt = False,
    gantt: GanttOpt = None,
    workers: WorkersOpt = 2,
    seed: SeedOpt = 0,
    fleet: FleetOpt = None,
    time_unit: UnitOpt = 1.0,
) -> None:
    """Replan at time AT: started work is frozen, deviations from PLAN are penalised."""
    from sitetwin.solver import solve

    if at < 0:
        _fail("--at: must be >= 0")
    project = _project(project_file, fleet)
    previous = load_plan(plan)
    if changes is not None:
        project = apply(project, load_changes(changes))
    options = _options(time_limit, workers, seed, lexicographic, time_unit)
    result = solve(project, options, previous=previous, at_hours=at)
    extra = {"changed": changed_tasks(previous, result.plan)} if result.plan else {}
    _report(project, result, as_json, extra, gantt)


@app.command("check")
def check_cmd(
    project_file: ProjectArg,
    plan_file: Annotated[Path, typer.Argument(help="Plan to check (solve --json output).")],
    previous: Annotated[
        Path | None, typer.Option(help="The plan it replans (checks frozen work).")
    ] = None,
    at: Annotated[float | None, typer.Option(help="Replanning time in hours.")] = None,
    fleet: FleetOpt = None,
) -> None:
    """Check a plan against the project independently of the solver; non-zero on violations."""
    from sitetwin.plan.check import check as check_plan

    if (previous is None) != (at is None):
        _fail("--previous and --at go together")
    project = _project(project_file, fleet)
    plan = load_plan(plan_file)
    old = load_plan(previous) if previous else None
    violations = check_plan(project, plan, previous=old, at_hours=at)
    for v in violations:
        out.print(f"{v.kind.value}: {v.message}", markup=False, soft_wrap=True)
    if violations:
        out.print(f"{len(violations)} violation(s)", markup=False)
        raise typer.Exit(EXIT_INFEASIBLE)
    out.print(f"ok: {len(plan.tasks)} tasks, makespan {plan.makespan_hours:g} h", markup=False)


class FleetKind(StrEnum):
    sim = "sim"
    vda5050 = "vda5050"


def _speed(text: str) -> float | None:
    if text in ("max", "inf"):
        return None
    try:
        value = float(text)
    except ValueError:
        _fail(f"--speed: {text!r} is not a number or 'max'")
    if value <= 0:
        _fail("--speed: must be positive, or 'max'")
    return value


DbOpt = Annotated[
    str | None, typer.Option("--db", help="Database URL (default $SITETWIN_DATABASE_URL).")
]


@app.command("serve")
def serve_cmd(
    project: Annotated[
        str | None,
        typer.Option(help="Project file, or 'paper'; not needed to resume a site in --db."),
    ] = None,
    fleet: Annotated[FleetKind, typer.Option(help="Simulated robots or VDA 5050.")] = (
        FleetKind.sim
    ),
    speed: Annotated[
        str | None,
        typer.Option(help="Site hours per real hour, or 'max' (default: sim 60, vda5050 1)."),
    ] = None,
    db: DbOpt = None,
    port: Annotated[int, typer.Option(min=0, max=65535)] = 8000,
    host: Annotated[str, typer.Option()] = "127.0.0.1",
    scenario: Annotated[
        Path | None, typer.Option(help="Scripted disruptions (YAML) for the simulation.")
    ] = None,
    broker: Annotated[
        str | None, typer.Option(help="mqtt[s]://[USER:PASSWORD@]HOST:PORT (VDA 5050).")
    ] = None,
    fleet_file: Annotated[
        Path | None, typer.Option(help="VDA 5050 fleet file: which vehicle each robot is.")
    ] = None,
    ca_file: Annotated[
        Path | None, typer.Option(help="VDA 5050 broker over TLS: the CA to trust (PEM).")
    ] = None,
    cert_file: Annotated[
        Path | None, typer.Option(help="VDA 5050 broker: client certificate (PEM).")
    ] = None,
    key_file: Annotated[Path | None, typer.Option(help="Its private key (PEM).")] = None,
    tls_insecure: Annotated[
        bool, typer.Option(help="VDA 5050 broker: skip the TLS host name check.")
    ] = False,
    epoch: Annotated[
        float | None,
        typer.Option(help="VDA 5050, new site: Unix time of site hour 0 (default: now)."),
    ] = None,
    site: Annotated[str, typer.Option(help="Site id.")] = "default",
    seed: Annotated[int, typer.Option(help="Seed of the simulation.")] = 0,
    bim_model: Annotated[Path | None, typer.Option(help="The site's IFC model.")] = None,
    bim_links: Annotated[Path | None, typer.Option(help="Its task links (.bim.json).")] = None,
    time_limit: TimeLimitOpt = 10.0,
    replan_time_limit: Annotated[
        float | None,
        typer.Option(min=0.01, help="Time limit of replans (default: --time-limit)."),
    ] = None,
    workers: WorkersOpt = 2,
    duplicate_rate: Annotated[
        float, typer.Option(help="Simulation: share of reports delivered twice (testing).")
    ] = 0.0,
) -> None:
    """Serve the twin's API: REST, live event stream, bearer tokens (sitetwin token create)."""
    from sitetwin.api import Runtime
    from sitetwin.api.serve import load_site_project, run_server, site_config
    from sitetwin.fleet.vda5050.broker import tls_options
    from sitetwin.twin.orchestrator import TwinOptions

    pace = _speed(speed) if speed is not None else (60.0 if fleet is FleetKind.sim else 1.0)
    config = site_config(
        site,
        fleet=fleet.value,
        speed=pace,
        seed=seed,
        scenario=scenario,
        broker=broker,
        broker_tls=tls_options(ca_file, cert_file, key_file, tls_insecure),
        fleet_file=fleet_file,
        epoch=epoch,
        bim_model=bim_model,
        bim_links=bim_links,
        duplicate_rate=duplicate_rate,
    )
    options = TwinOptions(
        solve=_options(time_limit, workers, 0, False, 1.0),
        replan_time_limit_s=replan_time_limit,
    )
    runtime = Runtime(db, options=options, boot=[(config, load_site_project(project))])
    try:
        runtime.preflight()
    except SiteTwinError:
        runtime.store.close()
        raise
    run_server(runtime, host, port)


@app.command("demo")
def demo_cmd(
    port: Annotated[int, typer.Option(min=0, max=65535)] = 8000,
    host: Annotated[str, typer.Option()] = "127.0.0.1",
    db: Annotated[
        str | None, typer.Option("--db", help="Database URL (default: a fresh temporary one).")
    ] = None,
    speed: Annotated[str, typer.Option(help="Site hours per real hour, or 'max'.")] = "60",
) -> None:
    """The paper's case study served live: simulated fleet at 60x, scripted disruptions."""
    from sitetwin.api.demo import run_demo

    run_demo(
        host,
        port,
        db,
        _speed(speed),
        say=lambda line: out.print(line, markup=False, soft_wrap=True),
    )


class RoleChoice(StrEnum):
    viewer = "viewer"
    operator = "operator"
    admin = "admin"


token_app = typer.Typer(help="API tokens: create (printed once, stored as a hash), list, revoke.")
app.add_typer(token_app, name="token")


@token_app.command("create")
def token_create_cmd(
    role: Annotated[RoleChoice, typer.Option(help="viewer, operator or admin.")],
    db: DbOpt = None,
    name: Annotated[str, typer.Option(help="Who or what it is for.")] = "",
    site: Annotated[
        list[str] | None, typer.Option(help="Limit it to this site (repeatable).")
    ] = None,
) -> None:
    """Print a new token; only its hash is stored (in the event store's database)."""
    from sitetwin.api.auth import Role, TokenStore
    from sitetwin.twin.store import EventStore

    with EventStore(db) as store:
        issued = TokenStore(store.engine).create(Role(role.value), name, site or None)
    out.print(issued.token, markup=False)


@token_app.command("list")
def token_list_cmd(db: DbOpt = None, as_json: JsonOpt = False) -> None:
    """Every token: id, role, name, sites, created, revoked (never the secret)."""
    from sitetwin.api.auth import TokenStore
    from sitetwin.twin.store import EventStore

    with EventStore(db) as store:
        infos = TokenStore(store.engine).list()
    if as_json:
        out.print_json(json.dumps([i.model_dump(mode="json") for i in infos]))
        return
    for i in infos:
        sites = ",".join(i.sites) if i.sites is not None else "*"
        revoked = f" revoked {i.revoked_at:%Y-%m-%d %H:%M}" if i.revoked_at else ""
        out.print(f"{i.id} {i.role.value} {sites} {i.name!r}{revoked}", markup=False)


@token_app.command("revoke")
def token_revoke_cmd(
    token_id: Annotated[str, typer.Argument(help="The token's id (token list).")],
    db: DbOpt = None,
) -> None:
    """Revoke a token at once."""
    from sitetwin.api.auth import TokenStore
    from sitetwin.twin.store import EventStore

    with EventStore(db) as store:
        if not TokenStore(store.engine).revoke(token_id):
            _fail(f"unknown token {token_id!r}")
    out.print(f"revoked {token_id}", markup=False)


@app.command("version")
def version_cmd() -> None:
    """Print the version."""
    out.print(__version__)


def main() -> None:
    """Console entry point: typed errors become one line on stderr and exit code 2."""
    try:
        app()
    except SiteTwinError as e:
        err.print(f"error: {e}", markup=False, soft_wrap=True)
        sys.exit(EXIT_BAD_INPUT)
