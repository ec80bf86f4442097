"""The closed loop of one site, and a service holding many sites.

A ``Site`` owns one event log (in the shared ``EventStore``) and one fleet (any
``RobotAdapter``). Everything it decides is written to the log before it acts, and its state
is only ever ``apply(state, stored_event)``:

1. ``start`` loads the project (``project_loaded``) and adopts plan v1 from ``solve``, or,
   after a restart, replays the log and re-sends the orders that were out.
2. Each robot report is stored (idempotently, by key), acknowledged to the fleet, and then
   the site *reacts*: replan if a trigger fired (``sitetwin.twin.triggers``), then dispatch
   every task that is ready (``sitetwin.twin.dispatch``).
3. A replan happens at T_R = the site clock rounded up to the solver's unit: the as-run plan
   (``sitetwin.twin.asrun``) freezes started work, ``solve(project, previous=…, at_hours=T_R)``
   plans the rest, ``plan.check.assert_valid`` must pass, and the result is a new
   ``plan_adopted`` version with its reason and diff. Orders the new plan no longer wants are
   cancelled.
4. People change the site through ``submit_changes`` (typed), ``receive_intervention`` →
   ``confirm_intervention`` (text, previewed first), ``report_disruption`` and ``replan``. A
   change that does not apply or cannot be planned raises a typed error and stores nothing.

Commands and reports are serialised by one lock per site; readers use ``state`` (an immutable
snapshot) and never wait.
"""

from __future__ import annotations

import asyncio
import contextlib
import hashlib
import logging
import time
import uuid
from collections.abc import AsyncGenerator, Awaitable, Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

from sitetwin.changes import Change, RobotDown, RobotUp, SetEarliestStart, apply, describe
from sitetwin.domain.models import Plan, Project
from sitetwin.errors import InputError, InvalidValueError, SiteTwinError, UnknownIdError
from sitetwin.fleet.adapter import DisruptionKind, RobotAdapter, RobotReport, TaskOrder
from sitetwin.plan.check import PlanViolationError, assert_valid
from sitetwin.plan.frozen import EPS
from sitetwin.solver import SolveOptions, Status, solve
from sitetwin.twin.asrun import as_run_plan, grid_round, grid_up
from sitetwin.twin.diff import diff_plans
from sitetwin.twin.dispatch import PlanOrder, ready_to_dispatch, waits_for
from sitetwin.twin.errors import (
    InterventionError,
    ReplanError,
    ReportError,
    SiteNotReadyError,
    UnknownSiteError,
)
from sitetwin.twin.events import (
    ChangeApplied,
    ChangeSource,
    DisruptionReported,
    Event,
    EventData,
    InterventionConfirmed,
    InterventionReceived,
    InterventionRejected,
    PlanAdopted,
    ProjectLoaded,
    ReplanFailed,
    TaskCancelled,
    TaskDispatched,
    TaskProgress,
)
from sitetwin.twin.ingest import report_event, report_key
from sitetwin.twin.intervene import preview_changes, preview_text
from sitetwin.twin.materials import DELIVERY_CAPABILITIES, materials_of
from sitetwin.twin.repair import greedy_replan
from sitetwin.twin.state import (
    InterventionState,
    InterventionStatus,
    PlanVersion,
    TaskStatus,
    TwinState,
    fold,
)
from sitetwin.twin.store import Appended, EventStore, check_site_id
from sitetwin.twin.triggers import Tolerance, next_overrun, replan_triggers

__all__ = ["RunSummary", "Site", "TwinOptions", "TwinService", "state_digest"]

log = logging.getLogger(__name__)


class TwinOptions(BaseModel):
    """How a site plans and when it replans."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    solve: SolveOptions = SolveOptions(time_limit_s=10.0)
    replan_time_limit_s: Annotated[float, Field(gt=0)] | None = None
    """Time limit of replans, when it should differ from the first plan's: robots wait while
    a replan runs, but nothing waits for the first plan."""
    tolerance: Tolerance = Tolerance()
    """How far a running task may overrun its planned duration before the site replans."""
    delivery_capabilities: tuple[str, ...] = DELIVERY_CAPABILITIES
    nl_backend: str = "rules"
    batch_max: int = 500
    """At most this many waiting reports are stored in one transaction."""
    idle_poll_s: float = 0.5
    """In ``run(stop_when_stalled=False)``, how often to look again when nothing happens."""

    def replan_options(self) -> SolveOptions:
        """The solver options of a replan: the first plan's, with the replan time limit."""
        if self.replan_time_limit_s is None:
            return self.solve
        return self.solve.model_copy(update={"time_limit_s": self.replan_time_limit_s})


class RunSummary(BaseModel):
    """How a run went: completion, makespans, plan versions, event counts, time taken."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    site: str
    complete: bool
    planned_makespan_hours: float | None
    """Of plan v1."""
    final_plan_makespan_hours: float | None
    actual_makespan_hours: float | None
    plan_versions: int
    replan_reasons: list[str]
    replans_failed: int
    events: int
    event_counts: dict[str, int]
    duplicates_ignored: int
    reports_rejected: int
    clock_hours: float
    wall_s: float
    state_digest: str


def state_digest(state: TwinState) -> str:
    """A fingerprint of a whole state (equal states, equal digests)."""
    return hashlib.sha256(state.model_dump_json().encode()).hexdigest()


@dataclass
class _Timer:
    at: float
    name: str
    action: Callable[[], Awaitable[object]]


class Site:
    """One site's closed loop: its log, its fleet, its plan. See the module docstring."""

    def __init__(
        self,
        site_id: str,
        store: EventStore,
        fleet: RobotAdapter,
        options: TwinOptions | None = None,
        *,
        on_ack: Callable[[str, Appended], None] | None = None,
    ) -> None:
        check_site_id(site_id)
        self.id = site_id
        self.store = store
        self.fleet = fleet
        self.options = options or TwinOptions()
        self.on_ack = on_ack
        """Called after a report is stored and before the fleet is told (tests, metrics)."""
        self._state = fold(store.events(site_id))
        self._lock = asyncio.Lock()
        self._changed = asyncio.Event()
        self._poke = asyncio.Event()
        self._timers: list[_Timer] = []
        self._order: PlanOrder | None = None
        self._release_cache: tuple[int, list[tuple[float, str]]] | None = None
        self._stopped = False
        self.duplicates_ignored = 0
        self.reports_rejected = 0
        self.invalid_plans = 0

    # -- reading ----------------------------------------------------------------------------

    @property
    def state(self) -> TwinState:
        """The state now (immutable: keep it as long as you like)."""
        return self._state

    @property
    def project(self) -> Project:
        if self._state.project is None:
            raise SiteNotReadyError(f"site {self.id!r} has no project yet")
        return self._state.project

    @property
    def plan(self) -> Plan:
        if self._state.plan is None:
            raise SiteNotReadyError(f"site {self.id!r} has no plan yet")
        return self._state.plan

    def now(self) -> float:
        """The site clock, in hours."""
        return max(self.fleet.now_hours(), 0.0)

    def events(self, since: int = 0, limit: int | None = None) -> list[Event]:
        """Stored events after revision ``since``."""
        return self.store.events(self.id, since=since, limit=limit)

    async def follow(self, since: int = 0) -> AsyncGenerator[Event, None]:
        """Every event after ``since``, then each new one as it is stored (for SSE)."""
        rev = since
        while True:
            changed = self._changed
            batch = self.store.events(self.id, since=rev)
            for e in batch:
                rev = e.revision
                yield e
            if not batch:
                await changed.wait()

    # -- the log ----------------------------------------------------------------------------

    def _append(
        self, data: EventData, *, at: float | None = None, key: str | None = None
    ) -> Appended:
        """Store an event and fold it in; returns the stored one (existing for a known key)."""
        return self._append_many([(data, self.now() if at is None else at, key)])[0]

    def _append_many(self, items: Sequence[tuple[EventData, float, str | None]]) -> list[Appended]:
        """Store several events in one transaction and fold them in."""
        if not items:
            return []
        stored = self.store.append_many(self.id, items)
        fresh = [a.event for a in stored if not a.duplicate]
        if fresh:
            if fresh[0].revision != self._state.revision + 1:
                # Someone else wrote to this site: catch up from the log.
                self._state = fold(
                    self.store.events(self.id, since=self._state.revision), self._state
                )
            else:
                self._state = fold(fresh, self._state)
            self._wake_readers()
        return stored

    def _wake_readers(self) -> None:
        """Tell ``follow`` readers (and an idle ``run``) that the log grew."""
        self._changed.set()
        self._changed = asyncio.Event()
        self._poke.set()

    def _key_seen(self, key: str | None) -> Event | None:
        return self.store.by_key(self.id, key) if key is not None else None

    # -- lifecycle --------------------------------------------------------------------------

    async def start(self, project: Project | None = None) -> None:
        """Load the project and adopt plan v1, or resume a site that has a log.

        On resume the log wins: ``project`` is only used for a site without one.
        """
        async with self._lock:
            if self._state.project is None:
                if project is None:
                    raise SiteNotReadyError(f"site {self.id!r} has no project: give one")
                materials = tuple(materials_of(project, self.options.delivery_capabilities))
                self._append(
                    ProjectLoaded(project=project, materials=materials), at=0.0, key="project"
                )
            for i in self._state.interventions.values():
                if i.status is InterventionStatus.CONFIRMED and not i.applied and i.preview.changes:
                    # Confirmed just before a crash: finish what was decided.
                    try:
                        self._apply_changes(list(i.preview.changes), "text", intervention=i.id)
                    except InputError as e:
                        log.warning(
                            "site %s: intervention %s no longer applies: %s", self.id, i.id, e
                        )
            if self._state.plan is None:
                await self._first_plan()
            elif self._state.needs_replan:
                await self._replan_or_record("resume: changes not yet planned")
            await self._reconcile()
            for t in self._state.tasks.values():
                if t.dispatched and t.order is not None:
                    await self.fleet.dispatch(t.order)  # the same order id: idempotent
            await self._react()

    async def run(self, *, stop_when_stalled: bool = True) -> RunSummary:
        """Drive the loop until every task is completed (or ``stop``, or a stall)."""
        began = time.monotonic()
        while not self._stopped and not self._state.complete:
            await self._fire_timers()
            until = self._next_wakeup()
            report = await self.fleet.next_report(until_hours=until)
            if report is not None:
                batch = await self._gather(report)
                async with self._lock:
                    await self._ingest(batch, strict=False)
                continue
            if until is None:
                if stop_when_stalled:
                    log.warning("site %s: nothing more will happen; stopping", self.id)
                    break
                self._poke.clear()
                with contextlib.suppress(TimeoutError):
                    await asyncio.wait_for(self._poke.wait(), timeout=self.options.idle_poll_s)
            async with self._lock:
                await self._react()
        await self._drain()
        return self.summary(wall_s=time.monotonic() - began)

    def stop(self) -> None:
        """Make ``run`` return after the report it is waiting for."""
        self._stopped = True
        self._poke.set()

    def at(self, hours: float, action: Callable[[], Awaitable[object]], name: str = "") -> None:
        """Run ``action`` (a command of this site) once the site clock reaches ``hours``."""
        self._timers.append(_Timer(at=hours, name=name, action=action))
        self._timers.sort(key=lambda t: t.at)
        self._poke.set()

    def summary(self, wall_s: float = 0.0) -> RunSummary:
        s = self._state
        return RunSummary(
            site=self.id,
            complete=s.complete,
            planned_makespan_hours=s.plans[0].plan.makespan_hours if s.plans else None,
            final_plan_makespan_hours=s.plan.makespan_hours if s.plan else None,
            actual_makespan_hours=s.actual_makespan_hours,
            plan_versions=len(s.plans),
            replan_reasons=[p.reason for p in s.plans[1:]],
            replans_failed=s.replans_failed,
            events=s.revision,
            event_counts=dict(s.event_counts),
            duplicates_ignored=self.duplicates_ignored,
            reports_rejected=self.reports_rejected,
            clock_hours=s.clock_hours,
            wall_s=round(wall_s, 3),
            state_digest=state_digest(s),
        )

    async def _fire_timers(self) -> None:
        now = self.now()
        while self._timers and self._timers[0].at <= now + EPS:
            timer = self._timers.pop(0)
            try:
                await timer.action()
            except SiteTwinError as e:
                log.warning("site %s: scheduled %s failed: %s", self.id, timer.name, e)

    def _next_wakeup(self) -> float | None:
        """The next site time the loop must look again even if no report comes."""
        now = self.now()
        s = self._state
        times: list[float] = [t.at for t in self._timers]
        overrun = next_overrun(s, self.options.tolerance)
        if overrun is not None:
            # Due already (a report came in at that very time): look again right now.
            times.append(max(overrun, now))
        for release, tid in self._releases():
            if release > now + EPS:
                t = s.tasks[tid]
                if t.status is not TaskStatus.COMPLETED and not t.dispatched:
                    times.append(release)
                    break
        future = [t for t in times if t > now + EPS]
        if len(future) < len(times):
            return now  # a timer is due already
        return min(future, default=None)

    async def _drain(self) -> None:
        """Store the reports already waiting (a finished run's last robot states)."""
        while (report := await self.fleet.next_report(until_hours=self.now())) is not None:
            batch = await self._gather(report)
            async with self._lock:
                await self._ingest(batch, strict=False)

    # -- reports ----------------------------------------------------------------------------

    async def ingest(self, report: RobotReport) -> Appended:
        """Store a robot report (once per key), acknowledge it, react to it.

        ``ReportError`` (an unknown robot, task or material) stores nothing.
        """
        return (await self.ingest_many([report]))[0]

    async def ingest_many(self, reports: Sequence[RobotReport]) -> list[Appended]:
        """Store reports in one transaction, acknowledge them, then react once.

        All or nothing: a ``ReportError`` in any of them stores none.
        """
        async with self._lock:
            return await self._ingest(reports, strict=True)

    async def _ingest(self, reports: Sequence[RobotReport], *, strict: bool) -> list[Appended]:
        items: list[tuple[EventData, float, str | None]] = []
        kept: list[RobotReport] = []
        for report in reports:
            try:
                data = report_event(self._state, report)
            except ReportError as e:
                if strict:
                    raise
                self.reports_rejected += 1
                log.warning("site %s: report %s refused: %s", self.id, report.key, e)
                await self.fleet.ack(report.key)
                continue
            items.append((data, report.at_hours, report_key(report.key)))
            kept.append(report)
        stored = self._append_many(items)
        react = False
        for report, (data, _, _), app in zip(kept, items, stored, strict=True):
            if app.duplicate:
                self.duplicates_ignored += 1
            elif not isinstance(data, TaskProgress):
                # Progress alone never frees a robot or changes the site; overruns are
                # caught by the clock (``_next_wakeup``).
                react = True
            if self.on_ack is not None:
                self.on_ack(report.key, app)
            await self.fleet.ack(report.key)
        if react:
            await self._react()
        return stored

    async def _gather(self, first: RobotReport) -> list[RobotReport]:
        """``first`` and the reports already waiting behind it (the clock does not move)."""
        batch = [first]
        while len(batch) < self.options.batch_max:
            more = await self.fleet.next_report(until_hours=self.now())
            if more is None:
                break
            batch.append(more)
        return batch

    # -- commands ---------------------------------------------------------------------------

    async def submit_changes(
        self,
        changes: Sequence[Change],
        *,
        source: ChangeSource = "typed",
        key: str | None = None,
    ) -> PlanVersion | None:
        """Apply confirmed changes and replan; the new plan version (None for a known key).

        A change that does not apply raises its typed error (``UnknownIdError``,
        ``ChangeError`` for a cycle…); one that leaves no plan raises ``ReplanError``. Either
        way nothing is stored.
        """
        async with self._lock:
            if self._key_seen(key) is not None:
                return None
            return await self._change_and_replan(list(changes), source, key=key)

    async def receive_intervention(
        self, text: str, *, changes: Sequence[Change] | None = None, key: str | None = None
    ) -> InterventionState:
        """Store an intervention with its preview (text read by ``nl.interpret``, or the
        given typed ``changes``); nothing is applied until it is confirmed."""
        if not text.strip() and not changes:
            raise InvalidValueError("an intervention needs text or changes", field="text")
        async with self._lock:
            if (seen := self._key_seen(key)) is not None and isinstance(
                seen.data, InterventionReceived
            ):
                return self._state.interventions[seen.data.intervention]
            project = self.project
            if changes:
                preview = preview_changes(project, list(changes))
            else:
                # In a thread: reading text (and importing the reader) must not stall the loop.
                preview = await asyncio.to_thread(
                    preview_text, text, project, backend=self.options.nl_backend
                )
            iid = uuid.uuid4().hex[:12]
            self._append(
                InterventionReceived(intervention=iid, text=text, preview=preview), key=key
            )
            return self._state.interventions[iid]

    async def confirm_intervention(self, intervention: str) -> PlanVersion | None:
        """Apply a pending intervention's changes and replan (None if it was confirmed
        already). Raises ``InterventionError`` if it is unknown, was rejected or has no
        changes, the change's own typed error if it no longer applies, and ``ReplanError``
        if it leaves no plan; in each case nothing is stored."""
        async with self._lock:
            i = self._intervention(intervention)
            if i.status is InterventionStatus.CONFIRMED:
                return None
            if i.status is InterventionStatus.REJECTED:
                raise InterventionError(
                    f"intervention {intervention} was rejected", field="intervention"
                )
            if not i.preview.changes:
                raise InterventionError(
                    f"intervention {intervention} has no changes to apply"
                    + (f" ({'; '.join(i.preview.questions)})" if i.preview.questions else ""),
                    field="intervention",
                )
            return await self._change_and_replan(
                list(i.preview.changes), "text", intervention=intervention
            )

    async def reject_intervention(self, intervention: str, reason: str = "") -> InterventionState:
        """Mark a pending intervention rejected (nothing changes on site)."""
        async with self._lock:
            i = self._intervention(intervention)
            if i.status is InterventionStatus.CONFIRMED:
                raise InterventionError(
                    f"intervention {intervention} was confirmed already", field="intervention"
                )
            if i.status is InterventionStatus.PENDING:
                self._append(InterventionRejected(intervention=intervention, reason=reason))
            return self._state.interventions[intervention]

    async def report_disruption(
        self,
        disruption: DisruptionKind,
        *,
        robot: str | None = None,
        material: str | None = None,
        until_hours: float | None = None,
        detail: str = "",
    ) -> PlanVersion | None:
        """An operator says something happened on site: record it, change the project to
        match and replan. Robot breakdown/repair need ``robot``; a delayed material needs
        ``material`` and ``until_hours``. (With a simulated fleet, inject the disruption into
        the simulation instead, so the world changes and the twin sees it.)"""
        async with self._lock:
            project = self.project
            changes: list[Change]
            if disruption in (DisruptionKind.ROBOT_BREAKDOWN, DisruptionKind.ROBOT_REPAIRED):
                if robot is None:
                    raise InvalidValueError("name the robot", field="robot")
                if robot not in project.robot_by_id:
                    raise UnknownIdError(f"unknown robot {robot!r}", field="robot")
                down = disruption is DisruptionKind.ROBOT_BREAKDOWN
                changes = [RobotDown(robot=robot) if down else RobotUp(robot=robot)]
            elif disruption is DisruptionKind.MATERIAL_DELAYED:
                m = self._state.materials.get(material or "")
                if m is None:
                    raise UnknownIdError(f"unknown material {material!r}", field="material")
                if until_hours is None:
                    raise InvalidValueError("say when it arrives", field="until_hours")
                changes = [SetEarliestStart(task=m.delivered_by, hours=until_hours)]
            else:
                raise InvalidValueError(
                    f"cannot report {disruption.value!r} here: use a change or an intervention",
                    field="disruption",
                )
            apply(project, changes)  # refuse before anything is stored
            self._append(
                DisruptionReported(
                    disruption=disruption,
                    source="operator",
                    robot=robot,
                    material=material,
                    detail=detail or "; ".join(describe(c, project) for c in changes),
                )
            )
            self._apply_changes(changes, "operator")
            return await self._replan_or_record(f"operator: {disruption.value}")

    async def replan(self, reason: str = "operator request") -> PlanVersion:
        """Replan now; ``ReplanError`` if no plan is found (the current one stays)."""
        async with self._lock:
            adopted = await self._replan_or_record(reason)
            if adopted is None:
                raise ReplanError(self._state.last_replan_failure or "no plan found")
            return adopted

    async def pause_robot(self, robot: str) -> None:
        """Hold a robot where it is (its team's task keeps its progress); the robot reports
        ``paused`` and takes no new orders until ``resume_robot``."""
        self._robot(robot)
        await self.fleet.pause(robot)

    async def resume_robot(self, robot: str) -> None:
        """Let a paused robot carry on."""
        self._robot(robot)
        await self.fleet.resume(robot)

    def _robot(self, rid: str) -> None:
        if rid not in self._state.robots:
            raise UnknownIdError(f"unknown robot {rid!r}", field="robot")

    def _intervention(self, iid: str) -> InterventionState:
        i = self._state.interventions.get(iid)
        if i is None:
            raise InterventionError(f"unknown intervention {iid!r}", field="intervention")
        return i

    # -- planning (the lock is held) --------------------------------------------------------

    async def _first_plan(self) -> None:
        project = self.project
        result = await asyncio.to_thread(solve, project, self.options.solve)
        if result.plan is None:
            raise ReplanError(f"no initial plan: {result.message or result.status.value}")
        assert_valid(project, result.plan)
        self._append(
            PlanAdopted(
                version=1,
                reason="initial plan",
                plan=result.plan,
                diff=diff_plans(None, result.plan),
                status=result.status.value,
                objective=result.objective,
                solve_s=round(result.wall_s, 4),
            ),
            key="plan:1",
        )

    async def _plan(self, project: Project, reason: str) -> PlanAdopted:
        """A checked replan of ``project`` at T_R from what has happened; not yet stored."""
        unit = self.options.solve.time_unit_hours
        at = grid_up(self.now(), unit)
        baseline = as_run_plan(self._state, at, unit, project)
        result = await asyncio.to_thread(
            solve, project, self.options.replan_options(), previous=baseline, at_hours=at
        )
        plan, status, note = result.plan, result.status.value, ""
        if plan is None and result.status is Status.UNKNOWN:
            # No first solution in the time limit (large sites): a greedy plan beats none.
            plan = greedy_replan(project, self.options.solve, baseline, at)
            status, note = "greedy", " (greedy: the solver found no plan in time)"
        if plan is None:
            raise ReplanError(f"{reason}: {result.message or result.status.value}")
        try:
            assert_valid(project, plan, previous=baseline, at_hours=at)
        except PlanViolationError as e:
            self.invalid_plans += 1
            raise ReplanError(f"{reason}: the {status} plan was refused: {e}") from e
        return PlanAdopted(
            version=self._state.version + 1,
            reason=reason + note,
            plan=plan,
            diff=diff_plans(self._state.plan, plan),
            at_hours=at,
            baseline=baseline,
            status=status,
            objective=result.objective if plan is result.plan else None,
            solve_s=round(result.wall_s, 4),
        )

    def _apply_changes(
        self, changes: list[Change], source: ChangeSource, *, intervention: str | None = None
    ) -> None:
        project = self.project
        self._append(
            ChangeApplied(
                changes=tuple(changes),
                source=source,
                descriptions=tuple(describe(c, project) for c in changes),
                intervention=intervention,
            )
        )

    async def _change_and_replan(
        self,
        changes: list[Change],
        source: ChangeSource,
        *,
        intervention: str | None = None,
        key: str | None = None,
    ) -> PlanVersion:
        """Validate, plan, then store: confirmation, change and plan, or nothing."""
        if not changes:
            raise InvalidValueError("no changes given", field="changes")
        project = self.project
        candidate = apply(project, changes)
        what = "; ".join(describe(c, project) for c in changes)
        adopted = await self._plan(candidate, f"{source} change: {what}")
        if intervention is not None:
            self._append(InterventionConfirmed(intervention=intervention))
        self._append(
            ChangeApplied(
                changes=tuple(changes),
                source=source,
                descriptions=tuple(describe(c, project) for c in changes),
                intervention=intervention,
            ),
            key=key,
        )
        self._append(adopted, key=f"plan:{adopted.version}")
        await self._reconcile()
        await self._dispatch_ready()
        current = self._state.current
        assert current is not None
        return current

    async def _replan_or_record(self, reason: str) -> PlanVersion | None:
        """Replan the project as it is; on failure store ``replan_failed`` and keep the plan."""
        try:
            adopted = await self._plan(self.project, reason)
        except ReplanError as e:
            log.warning("site %s: %s", self.id, e)
            self._append(ReplanFailed(reason=reason, message=str(e), at_hours=self.now()))
            return None
        self._append(adopted, key=f"plan:{adopted.version}")
        await self._reconcile()
        return self._state.current

    async def _react(self) -> None:
        """Replan if something drifted, then send out whatever is ready."""
        if self._state.plan is None:
            return
        now = self.now()
        triggers = replan_triggers(self._state, now, self.options.tolerance)
        if triggers:
            for t in triggers:
                if t.overrun is not None:
                    self._append(
                        DisruptionReported(
                            disruption=DisruptionKind.TASK_OVERRUN,
                            source="twin",
                            task=t.overrun,
                            detail=t.reason,
                        )
                    )
            changes = [c for t in triggers for c in t.changes]
            if changes:
                self._apply_changes(changes, "fleet")
            await self._replan_or_record("; ".join(t.reason for t in triggers))
        await self._dispatch_ready()

    def _releases(self) -> list[tuple[float, str]]:
        """Tasks with a release time, earliest first (kept until the project changes)."""
        project = self._state.project
        key = self._state.last_change_revision
        if self._release_cache is None or self._release_cache[0] != key:
            rows = (
                sorted(
                    (t.release_hours, tid) for tid, t in project.tasks.items() if t.release_hours
                )
                if project is not None
                else []
            )
            self._release_cache = (key, rows)
        return self._release_cache[1]

    def _plan_order(self) -> PlanOrder:
        """The plan in force, indexed (kept until the next version)."""
        if self._order is None or self._order.version != self._state.version:
            self._order = PlanOrder(self._state)
        return self._order

    async def _dispatch_ready(self) -> None:
        s = self._state
        for ready in ready_to_dispatch(s, self.now(), self._plan_order()):
            t = self._state.tasks[ready.task]
            m = self._state.materials.get(t.material) if t.material else None
            order = TaskOrder(
                order_id=f"{ready.task}#{t.attempts + 1}",
                task=ready.task,
                robots=ready.robots,
                description=t.description,
                duration_hours=ready.duration_hours,
                material=t.material,
                destination=f"work area of {', '.join(m.installed_by)}"
                if m is not None and m.installed_by
                else None,
            )
            self._append(
                TaskDispatched(order=order, plan_version=self._state.version),
                key=f"dispatch:{order.order_id}",
            )
            await self.fleet.dispatch(order)

    async def _reconcile(self) -> None:
        """Withdraw orders the plan in force no longer wants (other team, or not yet)."""
        s = self._state
        current = s.current
        if current is None:
            return
        now = self.now()
        by_id = current.plan.by_id
        order = self._plan_order()
        for tid, t in s.tasks.items():
            if t.order is None or not (t.status is TaskStatus.ONGOING or t.dispatched):
                continue
            a = by_id.get(tid)
            keep = a is not None and set(a.robots) == set(t.order.robots)
            if keep and a is not None and t.status is TaskStatus.ONGOING:
                # Started before this plan was made: the plan froze it, or restarts it.
                planned_before = (t.started_revision or 0) < current.revision
                frozen_at = grid_round(t.started_hours or 0.0, self.options.solve.time_unit_hours)
                restarted = current.at_hours is not None and abs(a.start_hours - frozen_at) > EPS
                keep = not (planned_before and restarted)
            elif keep and a is not None:
                keep = not waits_for(s, a, now, order)
            if not keep:
                self._append(
                    TaskCancelled(
                        task=tid,
                        order_id=t.order.order_id,
                        reason=f"plan v{current.version} changed it",
                    )
                )
                await self.fleet.cancel(t.order.order_id)


class TwinService:
    """Several sites in one process, sharing one event store; each has its own fleet."""

    def __init__(self, store: EventStore, options: TwinOptions | None = None) -> None:
        self.store = store
        self.options = options or TwinOptions()
        self._sites: dict[str, Site] = {}

    @property
    def sites(self) -> Mapping[str, Site]:
        return dict(self._sites)

    def site(self, site_id: str) -> Site:
        try:
            return self._sites[site_id]
        except KeyError:
            raise UnknownSiteError(f"unknown site {site_id!r}", field="site") from None

    async def open_site(
        self,
        site_id: str,
        fleet: RobotAdapter,
        project: Project | None = None,
        *,
        options: TwinOptions | None = None,
        on_ack: Callable[[str, Appended], None] | None = None,
    ) -> Site:
        """Start (or resume) a site with its fleet; ``project`` is needed for a new site."""
        if site_id in self._sites:
            raise InvalidValueError(f"site {site_id!r} is open already", field="site")
        site = Site(site_id, self.store, fleet, options or self.options, on_ack=on_ack)
        await site.start(project)
        self._sites[site_id] = site
        return site

    async def close(self) -> None:
        """Stop every site and close their fleets (the store is the caller's)."""
        for site in self._sites.values():
            site.stop()
            await site.fleet.close()
        self._sites.clear()
