"""The closed loop with real parts: store, solver, checker and the simulated fleet."""

from __future__ import annotations

import asyncio
import time
from collections.abc import Awaitable, Callable

import pytest

from sitetwin.changes import AddDependency, SetDuration
from sitetwin.domain import Project, RobotType, Task, paper_case_study
from sitetwin.errors import ChangeError, UnknownIdError
from sitetwin.fleet.adapter import RobotStateReport, RobotStatus, TaskProgressReport
from sitetwin.fleet.sim import SimConfig, SimFleet
from sitetwin.twin.errors import InterventionError, ReportError
from sitetwin.twin.materials import materials_of
from sitetwin.twin.orchestrator import RunSummary, Site, TwinService, state_digest
from sitetwin.twin.run import run_site, run_site_async
from sitetwin.twin.state import InterventionStatus, TaskStatus, TwinState, fold
from sitetwin.twin.store import EventStore
from twin.twin_support import OPTIONS, audit_plans, disruption_scenario


def fleet_for(project: Project, **config: object) -> SimFleet:
    return SimFleet(
        project,
        materials=[m.id for m in materials_of(project)],
        config=SimConfig.model_validate(config),
    )


def test_the_case_study_runs_to_completion(db_url: str) -> None:
    began = time.monotonic()
    summary = run_site(paper_case_study(), db_url, site="case", options=OPTIONS)
    assert summary.complete
    assert summary.planned_makespan_hours == pytest.approx(5.25)
    assert summary.actual_makespan_hours is not None
    assert 4.5 < summary.actual_makespan_hours < 6.5  # +-10 % duration noise
    assert summary.plan_versions >= 1
    assert summary.event_counts["task_finished"] == 18
    with EventStore(db_url) as store:
        events = store.events("case")
    assert all(not found for _, found in audit_plans(events))
    state = fold(events)
    assert summary.state_digest == state_digest_of(state)
    assert all(t.status is TaskStatus.COMPLETED for t in state.tasks.values())
    assert all(e.status.value == "as_built" for e in state.elements.values())
    assert all(m.status.value == "installed" for m in state.materials.values())
    assert all(r.task is None for r in state.robots.values())
    print(
        f"\ncase study: actual makespan {summary.actual_makespan_hours:.3f} h, "
        f"{summary.plan_versions} plan version(s), {summary.events} events, "
        f"{time.monotonic() - began:.2f} s"
    )


def state_digest_of(state: TwinState) -> str:
    return state_digest(state)


def test_disruptions_trigger_replans_and_the_run_still_completes(db_url: str) -> None:
    summary = run_site(
        paper_case_study(), db_url, site="bad-day", scenario=disruption_scenario(), options=OPTIONS
    )
    assert summary.complete
    reasons = " | ".join(summary.replan_reasons)
    for expected in (
        "material M-T5 is late",
        "text change",
        "R2-1 is down (error)",
        "R2-1 is back",
    ):
        assert expected in reasons
    assert "overran" in reasons  # T10 runs 1.6x as long
    assert summary.plan_versions >= 6
    assert summary.replans_failed == 0
    with EventStore(db_url) as store:
        events = store.events("bad-day")
    audits = audit_plans(events)
    assert len(audits) == summary.plan_versions
    assert all(not found for _, found in audits)
    state = fold(events)
    assert state.tasks["T5"].started_hours is not None
    assert state.tasks["T5"].started_hours >= 1.5  # waited for its material
    assert state.project is not None and state.project.tasks["T8"].duration_hours == 2.0
    assert [i.status for i in state.interventions.values()] == [InterventionStatus.CONFIRMED]
    (overrun,) = [d for d in state.disruptions if d.disruption.value == "task_overrun"]
    t10 = state.tasks["T10"]
    assert overrun.task == "T10" and t10.started_hours is not None
    # Caught when it ran 10 % over its 2 h, not at some later report.
    assert overrun.at_hours - t10.started_hours == pytest.approx(2.2, abs=1e-6)
    kinds = {d.disruption.value for d in state.disruptions}
    assert {"robot_breakdown", "robot_repaired", "material_delayed", "task_overrun"} <= kinds
    for p in state.plans[1:]:
        assert p.diff.moved, f"v{p.version} moved nothing"
        assert p.at_hours is not None
    print(
        f"\ndisruptions: actual makespan {summary.actual_makespan_hours:.3f} h, "
        f"{summary.plan_versions} plan versions, {summary.events} events"
    )


def test_duplicate_reports_are_ignored(db_url: str) -> None:
    clean = run_site(paper_case_study(), db_url, site="clean", options=OPTIONS)
    noisy = run_site(
        paper_case_study(),
        db_url,
        site="dup",
        options=OPTIONS,
        sim=SimConfig(duplicate_rate=0.5),
    )
    assert noisy.duplicates_ignored > 20
    assert noisy.events == clean.events
    assert noisy.actual_makespan_hours == clean.actual_makespan_hours
    with EventStore(db_url) as store:
        a, b = fold(store.events("clean")), fold(store.events("dup"))
        keys = [e.key for e in store.events("dup") if e.key]
    assert len(keys) == len(set(keys))
    assert a.tasks == b.tasks
    assert [(r.status, r.battery, r.x, r.y) for r in a.robots.values()] == [
        (r.status, r.battery, r.x, r.y) for r in b.robots.values()
    ]


def test_late_reports_still_give_a_consistent_run(db_url: str) -> None:
    summary = run_site(
        paper_case_study(), db_url, options=OPTIONS, sim=SimConfig(late_rate=0.3, seed=4)
    )
    assert summary.complete
    with EventStore(db_url) as store:
        events = store.events("default")
    assert all(not found for _, found in audit_plans(events))
    state = fold(events)
    assert all(r.task is None for r in state.robots.values())


def test_a_team_starts_together(db_url: str) -> None:
    """A task needing two robot types waits until both are free, then both start it.

    The team task is the longest, so the unique optimum does the two short tasks first
    (a tie would let the solver put the team task first and test nothing)."""
    project = Project(
        name="team",
        robot_types={
            "A": RobotType(name="carrier", capabilities=["cargo"], count=1),
            "B": RobotType(name="camera", capabilities=["camera"], count=1),
        },
        tasks={
            "move": Task(name="Move beam", duration_hours=1.0, requires=["cargo"]),
            "look": Task(name="Scan wall", duration_hours=0.5, requires=["camera"]),
            "both": Task(name="Place beam", duration_hours=1.0, requires=["cargo", "camera"]),
        },
    )
    summary = run_site(project, db_url, options=OPTIONS, sim=SimConfig(duration_noise=0))
    assert summary.complete
    with EventStore(db_url) as store:
        state = fold(store.events("default"))
    both = state.tasks["both"]
    assert set(both.robots) == {"A-1", "B-1"}
    move, look = state.tasks["move"].finished_hours, state.tasks["look"].finished_hours
    assert move is not None and look is not None and look < move
    assert both.started_hours == pytest.approx(move)


async def _open(db_url: str, site_id: str = "s") -> tuple[EventStore, Site]:
    store = EventStore(db_url)
    project = paper_case_study()
    service = TwinService(store, OPTIONS)
    site = await service.open_site(site_id, fleet_for(project), project)
    return store, site


def test_bad_reports_and_changes_name_the_field_and_change_nothing(db_url: str) -> None:
    async def scenario() -> None:
        store, site = await _open(db_url)
        try:
            before = site.state
            with pytest.raises(ReportError) as e:
                await site.ingest(
                    RobotStateReport(key="x1", at_hours=0.1, robot="R9-1", status=RobotStatus.IDLE)
                )
            assert e.value.field == "report.robot"
            with pytest.raises(ReportError) as e2:
                await site.ingest(
                    TaskProgressReport(
                        key="x2", at_hours=0.1, order_id="T99#1", task="T99", fraction=0.5
                    )
                )
            assert e2.value.field == "report.task"
            with pytest.raises(ChangeError, match="cycle") as e3:
                await site.submit_changes([AddDependency(task="T13", successor="T1")])
            assert e3.value.field == "changes[0]"
            with pytest.raises(UnknownIdError) as e4:
                await site.submit_changes([SetDuration(task="T77", hours=1)])
            assert e4.value.field == "changes[0].task"
            assert site.state == before
            assert fold(store.events("s")) == before
        finally:
            await site.fleet.close()
            store.close()

    asyncio.run(scenario())


def test_interventions_preview_then_confirm_or_reject(db_url: str) -> None:
    async def scenario() -> None:
        store, site = await _open(db_url)
        try:
            v = site.state.version
            i = await site.receive_intervention("Installing the window frame will take 2 hours.")
            assert i.status is InterventionStatus.PENDING
            assert [c.model_dump() for c in i.preview.changes] == [
                {"kind": "duration", "task": "T8", "hours": 2.0}
            ]
            assert i.preview.backend == "rules" and i.preview.evidence
            assert site.state.version == v  # nothing applied yet
            adopted = await site.confirm_intervention(i.id)
            assert adopted is not None and adopted.version == v + 1
            assert site.project.tasks["T8"].duration_hours == 2.0
            assert await site.confirm_intervention(i.id) is None  # idempotent

            j = await site.receive_intervention("The drilling of the wall is delayed by one hour")
            rejected = await site.reject_intervention(j.id, "not true")
            assert rejected.status is InterventionStatus.REJECTED
            with pytest.raises(InterventionError):
                await site.confirm_intervention(j.id)
            with pytest.raises(InterventionError) as e:
                await site.confirm_intervention("nope")
            assert e.value.field == "intervention"
            assert fold(store.events("s")) == site.state
        finally:
            await site.fleet.close()
            store.close()

    asyncio.run(scenario())


def test_without_the_interpreter_text_previews_ask_for_typed_changes(
    db_url: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    import sitetwin.twin.intervene as intervene

    monkeypatch.setattr(intervene, "_interpreter", lambda: None)

    async def scenario() -> None:
        store, site = await _open(db_url)
        try:
            i = await site.receive_intervention("Installing the window frame will take 2 hours.")
            assert i.preview.changes == () and intervene.NO_READER in i.preview.questions
            with pytest.raises(InterventionError, match="no changes"):
                await site.confirm_intervention(i.id)
            typed = await site.receive_intervention(
                "window frame: 2 h", changes=[SetDuration(task="T8", hours=2)]
            )
            assert await site.confirm_intervention(typed.id) is not None
        finally:
            await site.fleet.close()
            store.close()

    asyncio.run(scenario())


def test_several_sites_run_in_one_process(db_url: str) -> None:
    async def both() -> list[RunSummary]:
        return list(
            await asyncio.gather(
                run_site_async(paper_case_study(), db_url, site="north", options=OPTIONS),
                run_site_async(
                    paper_case_study(),
                    db_url,
                    site="south",
                    options=OPTIONS,
                    scenario=disruption_scenario(),
                ),
            )
        )

    north, south = asyncio.run(both())
    with EventStore(db_url) as store:
        assert store.sites() == ["north", "south"]
        for summary in (north, south):
            assert summary.complete
            events = store.events(summary.site)
            assert [e.revision for e in events] == list(range(1, len(events) + 1))
            assert {e.site for e in events} == {summary.site}


def test_a_stopped_site_resumes_from_its_log(db_url: str) -> None:
    """Stop half-way, drop everything in memory, reopen: the fold equals the state held."""

    async def first_half() -> None:
        store, site = await _open(db_url)
        try:
            site.at(2.0, _stop(site))
            summary = await site.run()
            assert not summary.complete
            assert fold(store.events("s")) == site.state
        finally:
            await site.fleet.close()
            store.close()

    asyncio.run(first_half())
    summary = run_site(paper_case_study(), db_url, site="s", options=OPTIONS)
    assert summary.complete
    with EventStore(db_url) as store:
        events = store.events("s")
    assert summary.state_digest == state_digest_of(fold(events))
    assert all(not found for _, found in audit_plans(events))


def _stop(site: Site) -> Callable[[], Awaitable[None]]:
    async def stop() -> None:
        site.stop()

    return stop


def test_replans_use_their_own_time_limit(db_url: str, monkeypatch: pytest.MonkeyPatch) -> None:
    import sitetwin.twin.orchestrator as orchestrator
    from sitetwin.solver import Result, SolveOptions, solve

    limits: list[tuple[float, bool]] = []

    def spy(project: Project, options: SolveOptions, **kw: object) -> Result:
        limits.append((options.time_limit_s, kw.get("previous") is not None))
        return solve(project, options, **kw)  # type: ignore[arg-type]

    monkeypatch.setattr(orchestrator, "solve", spy)
    options = OPTIONS.model_copy(update={"replan_time_limit_s": 3.0})
    summary = run_site(
        paper_case_study(), db_url, site="limits", scenario=disruption_scenario(), options=options
    )
    assert summary.complete and summary.plan_versions >= 2
    first, *replans = limits
    assert first == (OPTIONS.solve.time_limit_s, False)
    assert replans and all(r == (3.0, True) for r in replans)


def test_a_replan_time_limit_must_be_positive() -> None:
    from pydantic import ValidationError

    from sitetwin.twin.orchestrator import TwinOptions

    with pytest.raises(ValidationError, match="replan_time_limit_s"):
        TwinOptions(replan_time_limit_s=0)
    assert TwinOptions().replan_options() == TwinOptions().solve
