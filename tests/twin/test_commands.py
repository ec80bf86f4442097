"""What people and the API do to a site: disruptions, replans, refused changes, live events."""

from __future__ import annotations

import asyncio
from collections.abc import AsyncGenerator

import pytest

from sitetwin.changes import SetDeadline
from sitetwin.domain import paper_case_study
from sitetwin.errors import InvalidValueError, UnknownIdError
from sitetwin.fleet.adapter import DisruptionKind
from sitetwin.fleet.scenario import parse_scenario
from sitetwin.fleet.sim import SimFleet
from sitetwin.twin.errors import ReplanError, SiteNotReadyError, UnknownSiteError
from sitetwin.twin.events import Event
from sitetwin.twin.materials import materials_of
from sitetwin.twin.orchestrator import Site, TwinService
from sitetwin.twin.run import run_site
from sitetwin.twin.state import fold
from sitetwin.twin.store import EventStore
from sitetwin.twin.triggers import Tolerance
from twin.twin_support import OPTIONS, audit_plans


class Open:
    """A started case-study site on a fresh fleet, closed on exit."""

    def __init__(self, db_url: str) -> None:
        self.db_url = db_url

    async def __aenter__(self) -> Site:
        self.store = EventStore(self.db_url)
        project = paper_case_study()
        self.service = TwinService(self.store, OPTIONS)
        fleet = SimFleet(project, materials=[m.id for m in materials_of(project)])
        return await self.service.open_site("s", fleet, project)

    async def __aexit__(self, *exc: object) -> None:
        await self.service.close()
        self.store.close()


def test_operator_disruptions_change_the_project_and_replan(db_url: str) -> None:
    async def go() -> None:
        async with Open(db_url) as site:
            v = site.state.version
            await site.report_disruption(DisruptionKind.ROBOT_BREAKDOWN, robot="R2-1")
            assert site.state.version == v + 1
            assert site.state.robots["R2-1"].down_source == "operator"
            assert all("R2-1" not in a.robots for a in site.plan.tasks if a.start_hours > 0)
            await site.report_disruption(
                DisruptionKind.MATERIAL_DELAYED, material="M-T5", until_hours=2.0
            )
            assert site.project.tasks["T5"].release_hours == 2.0
            assert site.plan.by_id["T5"].start_hours >= 2.0
            await site.report_disruption(DisruptionKind.ROBOT_REPAIRED, robot="R2-1")
            assert not site.state.robots["R2-1"].down
            adopted = await site.replan("the site manager asked")
            assert adopted.reason == "the site manager asked"
            assert site.state.version == v + 4
            assert [d.source for d in site.state.disruptions] == ["operator"] * 3
            assert all(not found for _, found in audit_plans(site.events()))

    asyncio.run(go())


def test_bad_operator_input_is_refused_and_nothing_is_stored(db_url: str) -> None:
    async def go() -> None:
        async with Open(db_url) as site:
            before = site.state
            with pytest.raises(UnknownIdError) as e:
                await site.report_disruption(DisruptionKind.ROBOT_BREAKDOWN, robot="R8-1")
            assert e.value.field == "robot"
            with pytest.raises(UnknownIdError) as e:
                await site.report_disruption(
                    DisruptionKind.MATERIAL_DELAYED, material="M-T99", until_hours=1
                )
            assert e.value.field == "material"
            with pytest.raises(InvalidValueError) as e2:
                await site.report_disruption(DisruptionKind.TASK_SLOW)
            assert e2.value.field == "disruption"
            with pytest.raises(InvalidValueError) as e2:
                await site.receive_intervention("   ")
            assert e2.value.field == "text"
            # Each deadline holds alone; together they need three heavy robots at once.
            impossible = [
                SetDeadline(task="T6", hours=0.5),
                SetDeadline(task="T8", hours=1.25),
                SetDeadline(task="T8.2", hours=1.25),
            ]
            with pytest.raises(ReplanError):
                await site.submit_changes(impossible)
            assert site.state == before
            assert fold(site.events()) == before

    asyncio.run(go())


def test_typed_changes_are_idempotent_by_key(db_url: str) -> None:
    async def go() -> None:
        async with Open(db_url) as site:
            change = [SetDeadline(task="T13", hours=6.0)]
            first = await site.submit_changes(change, key="ticket-17")
            assert first is not None and first.version == 2
            assert await site.submit_changes(change, key="ticket-17") is None
            assert site.state.version == 2

    asyncio.run(go())


def test_follow_streams_stored_then_new_events(db_url: str) -> None:
    async def go() -> None:
        async with Open(db_url) as site:
            stream: AsyncGenerator[Event, None] = site.follow(since=1)
            first = await anext(stream)
            assert first.revision == 2
            seen = [first]
            while seen[-1].revision < site.state.revision:
                seen.append(await anext(stream))
            waiting = asyncio.ensure_future(anext(stream))
            await asyncio.sleep(0)
            assert not waiting.done()
            await site.replan("stream test")
            new = await asyncio.wait_for(waiting, timeout=5)
            assert new.revision == seen[-1].revision + 1 and new.type == "plan_adopted"
            await stream.aclose()

    asyncio.run(go())


def test_the_service_knows_its_sites(db_url: str) -> None:
    async def go() -> None:
        async with Open(db_url) as site:
            service = TwinService(site.store)
            with pytest.raises(UnknownSiteError) as e:
                service.site("nowhere")
            assert e.value.field == "site"
            with pytest.raises(SiteNotReadyError):
                await service.open_site("empty", site.fleet)

    asyncio.run(go())


def test_a_paced_run_completes(db_url: str) -> None:
    summary = run_site(paper_case_study(), db_url, speed=10 * 3600, options=OPTIONS)
    assert summary.complete
    assert summary.wall_s > 0.4  # 5+ site hours at 10 h/s
    with EventStore(db_url) as store:
        assert all(not found for _, found in audit_plans(store.events("default")))


def test_a_paused_robot_holds_its_task(db_url: str) -> None:
    async def go() -> None:
        async with Open(db_url) as site:
            with pytest.raises(UnknownIdError) as e:
                await site.pause_robot("R0-0")
            assert e.value.field == "robot"
            order = site.state.tasks["T6"].order
            assert order is not None
            (worker,) = order.robots
            await site.pause_robot(worker)
            stalled = await site.run()  # virtual time: everything else, then nothing
            assert not stalled.complete
            assert site.state.robots[worker].paused
            assert site.state.tasks["T6"].progress == 0.0
            assert site.state.tasks["T7"].status.value == "uninitiated"
            await site.resume_robot(worker)
            summary = await site.run()
            assert summary.complete and not site.state.robots[worker].paused

    asyncio.run(go())


def test_the_overrun_tolerance_is_configurable(db_url: str) -> None:
    slow = parse_scenario("disruptions:\n  - {at: 0, kind: task_slow, task: T10, factor: 1.3}\n")
    strict = OPTIONS.model_copy(update={"tolerance": Tolerance(fraction=0.05, min_hours=0.05)})
    loose = OPTIONS.model_copy(update={"tolerance": Tolerance(fraction=0.5, min_hours=0.5)})
    tight = run_site(paper_case_study(), db_url, site="strict", scenario=slow, options=strict)
    relaxed = run_site(paper_case_study(), db_url, site="loose", scenario=slow, options=loose)
    assert any("T10 overran" in r for r in tight.replan_reasons)
    assert not any("overran" in r for r in relaxed.replan_reasons)
    assert tight.complete and relaxed.complete
