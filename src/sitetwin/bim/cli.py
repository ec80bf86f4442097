"""``sitetwin ifc ...``: IFC import, 4D schedule export, as-built marks, footprints, validation.

ifcopenshell is imported inside the commands, not here: the main CLI imports this module, and
``sitetwin solve`` must neither wait for ifcopenshell nor need the ``bim`` extra. Typed errors
propagate to ``sitetwin.cli.main`` (one line on stderr, exit code 2); nothing is written
unless the whole command succeeded.
"""

from __future__ import annotations

import json
from datetime import datetime
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console

from sitetwin.errors import InvalidValueError, SiteTwinError

__all__ = ["ifc_app"]

EXIT_INVALID = 1

ifc_app = typer.Typer(
    help="BIM: import tasks from IFC, export plans as 4D schedules, write as-built state back.",
    no_args_is_help=True,
)
out = Console(highlight=False)
err = Console(stderr=True, highlight=False)

JsonOpt = Annotated[bool, typer.Option("--json", help="Print machine-readable JSON.")]


def _need_bim() -> None:
    """A clear error instead of an ImportError when the ``bim`` extra is missing."""
    try:
        import ifcopenshell  # noqa: F401
    except ImportError:
        raise SiteTwinError(
            "the ifc commands need ifcopenshell: pip install 'sitetwin[bim]'"
        ) from None


def _datetime(value: str | None, option: str) -> datetime:
    if value is None:
        return datetime.now().replace(second=0, microsecond=0)
    try:
        return datetime.fromisoformat(value)
    except ValueError:
        raise InvalidValueError(
            f"{value!r} is not an ISO 8601 date-time (2025-01-06T08:00)", field=option
        ) from None


def _print(as_json: bool, data: dict[str, Any], text: str) -> None:
    if as_json:
        out.print_json(json.dumps(data))
    else:
        out.print(text, markup=False, soft_wrap=True)


@ifc_app.command("import")
def import_cmd(
    model: Annotated[Path, typer.Argument(help="IFC model (IFC2X3, IFC4, IFC4X3).")],
    output: Annotated[Path, typer.Option("-o", "--output", help="Project file to write.")],
    mapping: Annotated[
        Path | None, typer.Option(help="Mapping file: IFC classes -> task templates.")
    ] = None,
    fleet: Annotated[Path | None, typer.Option(help="Fleet file (robot counts per type).")] = None,
    links: Annotated[
        Path | None,
        typer.Option(help="Where to write task -> product links [default: PROJECT.bim.json]."),
    ] = None,
    schedule: Annotated[
        str | None, typer.Option(help="Work schedule to read (name, id or GlobalId).")
    ] = None,
    from_elements: Annotated[
        bool, typer.Option("--from-elements", help="Ignore any schedule; generate from elements.")
    ] = False,
    as_json: JsonOpt = False,
) -> None:
    """Read a project from a model's work schedule, or generate it from its elements."""
    _need_bim()
    from sitetwin.bim._files import atomic_write
    from sitetwin.bim.importer import import_model
    from sitetwin.bim.links import dump_links, links_path
    from sitetwin.domain.io import dump_project, load_fleet

    counts = load_fleet(fleet) if fleet else None
    result = import_model(
        model,
        mapping,
        counts,
        source="elements" if from_elements else "auto",
        schedule=schedule,
    )
    links_file = links or links_path(output)
    fmt = "json" if output.suffix == ".json" else "yaml"
    project_bytes = dump_project(result.project, fmt).encode()
    link_bytes = dump_links(result.link)
    atomic_write(output, project_bytes)
    atomic_write(links_file, link_bytes)
    n_products = len(result.link.elements)
    origin = result.schedule if result.source == "schedule" else f"{n_products} elements"
    _print(
        as_json,
        {
            "project": str(output),
            "links": str(links_file),
            "source": result.source,
            "schedule": result.schedule,
            "tasks": len(result.project.tasks),
            "products": n_products,
        },
        f"{len(result.project.tasks)} tasks from {origin} -> {output} (links {links_file})",
    )


@ifc_app.command("export")
def export_cmd(
    project_file: Annotated[Path, typer.Argument(help="Project file (YAML or JSON).")],
    plan_file: Annotated[Path, typer.Argument(help="Plan (solve --json output).")],
    output: Annotated[Path, typer.Option("-o", "--output", help="IFC file to write.")],
    model: Annotated[
        Path | None, typer.Option(help="Add the schedule to a copy of this model (links products).")
    ] = None,
    links: Annotated[
        Path | None, typer.Option(help="Task -> product links [default: PROJECT.bim.json].")
    ] = None,
    start: Annotated[
        str | None, typer.Option(help="Date-time of plan hour 0 (ISO 8601) [default: now].")
    ] = None,
    name: Annotated[str | None, typer.Option(help="Name of the IfcWorkSchedule.")] = None,
    as_json: JsonOpt = False,
) -> None:
    """Write a plan as an IFC4 work schedule (tasks, times, sequences, products, robots)."""
    _need_bim()
    from sitetwin.bim.export import write_schedule
    from sitetwin.bim.links import links_path, load_links
    from sitetwin.domain.io import load_plan, load_project

    when = _datetime(start, "--start")
    project = load_project(project_file)
    plan = load_plan(plan_file)
    link_file = links or links_path(project_file)
    link = load_links(link_file) if model is not None and (links or link_file.exists()) else None
    summary = write_schedule(
        output,
        project,
        plan,
        start=when,
        model=model,
        link=link,
        name=name,
        plan_path=str(plan_file),
        project_path=str(project_file),
    )
    note = "" if model is None or link is not None else f" (no links file {link_file})"
    _print(
        as_json,
        summary.model_dump(mode="json"),
        f"{summary.tasks} tasks, {summary.sequences} sequences, {summary.products} products, "
        f"{summary.resources} robot types, {summary.schedule_start} to {summary.schedule_finish}"
        f" -> {output} ({summary.bytes} bytes){note}",
    )


@ifc_app.command("mark-built")
def mark_built_cmd(
    model: Annotated[Path, typer.Argument(help="IFC model with a sitetwin schedule.")],
    task: Annotated[str, typer.Argument(help="Task id (IfcTask.Identification).")],
    robot: Annotated[list[str], typer.Option(help="Robot that did it (repeatable).")],
    start: Annotated[str, typer.Option(help="Actual start (ISO 8601).")],
    finish: Annotated[str, typer.Option(help="Actual finish (ISO 8601).")],
    revision: Annotated[
        int | None, typer.Option(help="Only write if the model is at this revision.")
    ] = None,
    as_json: JsonOpt = False,
) -> None:
    """Record a finished task in the model: task status and times, element state as-built."""
    _need_bim()
    from sitetwin.bim.asbuilt import mark_as_built

    result = mark_as_built(
        model,
        task,
        robot,
        _datetime(start, "--start"),
        _datetime(finish, "--finish"),
        expected_revision=revision,
    )
    states = ", ".join(f"{gid} {state}" for gid, state in result.products.items()) or "none"
    _print(
        as_json,
        result.model_dump(mode="json"),
        f"{task}: revision {result.revision}{'' if result.changed else ' (unchanged)'}; "
        f"products {states}",
    )


@ifc_app.command("footprints")
def footprints_cmd(
    model: Annotated[Path, typer.Argument(help="IFC model.")],
    as_json: JsonOpt = False,
) -> None:
    """Plan footprints and bounding boxes of the elements (metres)."""
    _need_bim()
    from sitetwin.bim.geometry import element_geometry

    shapes = element_geometry(model)
    if as_json:
        out.print_json(json.dumps([g.model_dump(mode="json") for g in shapes]))
        return
    for g in shapes:
        b = g.bbox
        out.print(
            f"{g.global_id}  {g.ifc_class:<24} {g.name or '':<20} "
            f"x {b.xmin:g}..{b.xmax:g}  y {b.ymin:g}..{b.ymax:g}  z {b.zmin:g}..{b.zmax:g}",
            markup=False,
            soft_wrap=True,
        )


@ifc_app.command("validate")
def validate_cmd(
    model: Annotated[Path, typer.Argument(help="IFC model.")], as_json: JsonOpt = False
) -> None:
    """Check a model against its schema (ifcopenshell.validate); exit 1 if it is invalid."""
    _need_bim()
    from sitetwin.bim._ifc import open_model
    from sitetwin.bim.export import validation_errors

    errors = validation_errors(open_model(model))
    if as_json:
        out.print_json(json.dumps({"valid": not errors, "errors": errors}))
        if errors:
            raise typer.Exit(EXIT_INVALID)
        return
    for line in errors:
        out.print(line, markup=False, soft_wrap=True)
    if errors:
        out.print(f"{len(errors)} error(s)", markup=False)
        raise typer.Exit(EXIT_INVALID)
    out.print(f"ok: {model} is valid", markup=False)
