"""Run one site end to end with the simulated fleet: ``run_site`` or ``python -m``.

``run_site(project, db_url, speed=None, scenario=…)`` opens the store, starts (or resumes)
the site, drives it until every task is completed and returns a ``RunSummary``. Run it again
on the same database after a crash and it carries on from the log: the simulation restarts
from the last reported state of robots, running work and materials.

    python -m sitetwin.twin.run --project paper --db sqlite:///run.db --speed max \\
        --scenario disruptions.yaml --json
"""

from __future__ import annotations

import argparse
import asyncio
import json
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from sitetwin.domain import load_project, paper_case_study
from sitetwin.domain.models import Project
from sitetwin.errors import SiteTwinError
from sitetwin.fleet.scenario import OperatorAction, Scenario, check_scenario, load_scenario
from sitetwin.fleet.sim import SimConfig, SimFleet
from sitetwin.twin.materials import materials_of
from sitetwin.twin.orchestrator import RunSummary, Site, TwinOptions, TwinService
from sitetwin.twin.resume import fleet_snapshot
from sitetwin.twin.state import fold
from sitetwin.twin.store import Appended, EventStore

__all__ = ["main", "run_site", "run_site_async", "schedule_operator"]


def schedule_operator(site: Site, actions: Sequence[OperatorAction]) -> None:
    """Have ``site`` carry out scripted operator actions at their times (once each, even
    across restarts: each has an idempotency key)."""
    for i, action in enumerate(actions):
        key = f"scenario:operator:{i}"

        async def act(action: OperatorAction = action, key: str = key) -> None:
            if action.text is not None:
                received = await site.receive_intervention(action.text, key=key)
                await site.confirm_intervention(received.id)
            else:
                await site.submit_changes(action.changes, source="typed", key=key)

        site.at(action.at, act, name=f"operator[{i}]")


async def run_site_async(
    project: Project,
    db_url: str | None = None,
    *,
    site: str = "default",
    speed: float | None = None,
    scenario: Scenario | None = None,
    sim: SimConfig | None = None,
    options: TwinOptions | None = None,
    on_ack: Callable[[str, Appended], None] | None = None,
) -> RunSummary:
    """``run_site`` inside a running event loop."""
    scenario = scenario or Scenario()
    options = options or TwinOptions()
    config = (sim or SimConfig()).model_copy(update={"speed": speed})
    if scenario.seed is not None and sim is None:
        config = config.model_copy(update={"seed": scenario.seed})
    with EventStore(db_url) as store:
        state = fold(store.events(site))
        resumed = state.project is not None
        base = state.initial_project if state.initial_project is not None else project
        materials = (
            list(state.materials)
            if resumed
            else [m.id for m in materials_of(base, options.delivery_capabilities)]
        )
        check_scenario(scenario, base, materials)
        fleet = SimFleet(
            state.project or project,
            materials=materials,
            config=config,
            disruptions=scenario.disruptions,
            snapshot=fleet_snapshot(state) if resumed else None,
        )
        service = TwinService(store, options)
        try:
            opened = await service.open_site(site, fleet, project, on_ack=on_ack)
            schedule_operator(opened, scenario.operator)
            return await opened.run()
        finally:
            await service.close()


def run_site(
    project: Project,
    db_url: str | None = None,
    *,
    site: str = "default",
    speed: float | None = None,
    scenario: Scenario | None = None,
    sim: SimConfig | None = None,
    options: TwinOptions | None = None,
    on_ack: Callable[[str, Appended], None] | None = None,
) -> RunSummary:
    """Run (or resume) a site to completion with the simulated fleet.

    ``speed`` is site hours per real hour (60 for the demo); None runs as fast as possible
    in virtual time. ``db_url`` defaults to ``$SITETWIN_DATABASE_URL`` or ``./sitetwin.db``.
    """
    return asyncio.run(
        run_site_async(
            project,
            db_url,
            site=site,
            speed=speed,
            scenario=scenario,
            sim=sim,
            options=options,
            on_ack=on_ack,
        )
    )


def _speed(text: str) -> float | None:
    if text in ("max", "inf", "0"):
        return None
    value = float(text)
    if value <= 0:
        raise argparse.ArgumentTypeError("speed must be positive, or 'max'")
    return value


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m sitetwin.twin.run", description="Run one site with the simulated fleet."
    )
    p.add_argument("--project", default="paper", help="'paper' (the case study) or a file")
    p.add_argument("--db", default=None, help="database URL (default $SITETWIN_DATABASE_URL)")
    p.add_argument("--site", default="default")
    p.add_argument("--speed", type=_speed, default=None, help="site h per real h, or 'max'")
    p.add_argument("--scenario", type=Path, default=None, help="YAML disruptions file")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--noise", type=float, default=0.1, help="duration noise (0-1)")
    p.add_argument("--duplicate-rate", type=float, default=0.0)
    p.add_argument("--late-rate", type=float, default=0.0)
    p.add_argument("--print-acks", action="store_true", help="print 'ack KEY REV' per report")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        project = paper_case_study() if args.project == "paper" else load_project(args.project)
        scenario = load_scenario(args.scenario) if args.scenario else None
        sim = SimConfig(
            seed=scenario.seed if scenario and scenario.seed is not None else args.seed,
            duration_noise=args.noise,
            duplicate_rate=args.duplicate_rate,
            late_rate=args.late_rate,
        )

        def ack(key: str, stored: Appended) -> None:
            print(f"ack {key} {stored.event.revision}", flush=True)

        summary = run_site(
            project,
            args.db,
            site=args.site,
            speed=args.speed,
            scenario=scenario,
            sim=sim,
            on_ack=ack if args.print_acks else None,
        )
    except SiteTwinError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(summary.model_dump(mode="json")), flush=True)
    else:
        print(
            f"site {summary.site}: {'complete' if summary.complete else 'NOT complete'}, "
            f"actual makespan {summary.actual_makespan_hours} h "
            f"(plan v1 {summary.planned_makespan_hours} h), {summary.plan_versions} plan "
            f"versions, {summary.events} events, {summary.wall_s} s"
        )
    return 0 if summary.complete else 1


if __name__ == "__main__":
    sys.exit(main())
