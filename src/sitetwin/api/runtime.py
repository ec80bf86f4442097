"""The running service: the event store, the tokens, and every open site with its fleet,
its loop and its event feed. The API routes reach the twin only through this.

``start`` opens the sites saved in the registry plus those given at boot (the ``serve``
command's project); each site runs ``Site.run`` as a task of the server's event loop until
its work is complete (then it stays open for reading). ``close`` stops them all.
"""

from __future__ import annotations

import asyncio
import contextlib
import importlib
import logging
from collections.abc import Sequence
from dataclasses import dataclass

import sqlalchemy as sa

from sitetwin.api import tables
from sitetwin.api.auth import TokenStore
from sitetwin.api.feed import Feed
from sitetwin.api.fleets import make_fleet, vda5050_identity
from sitetwin.api.registry import BimConfig, SiteConfig, SiteRegistry
from sitetwin.domain.models import Project
from sitetwin.errors import InputError, InvalidValueError, SiteTwinError
from sitetwin.fleet.scenario import check_scenario
from sitetwin.fleet.sim import SimFleet
from sitetwin.twin.errors import UnknownSiteError
from sitetwin.twin.events import ProjectLoaded
from sitetwin.twin.materials import materials_of
from sitetwin.twin.orchestrator import RunSummary, Site, TwinOptions, TwinService
from sitetwin.twin.run import schedule_operator
from sitetwin.twin.state import fold
from sitetwin.twin.store import EventStore

__all__ = ["Runtime", "SiteExistsError", "SiteHandle"]

log = logging.getLogger(__name__)

STOP_GRACE_S = 2.0


def _warm_up() -> None:
    """Import the natural-language reader now: compiling its patterns takes seconds, and the
    first text intervention would otherwise stall every site and request meanwhile."""
    with contextlib.suppress(ImportError):
        importlib.import_module("sitetwin.nl")


class SiteExistsError(InputError):
    """A new site's id is taken (by an open site or by a log in the database)."""


async def _write_back(bim: BimConfig, site: Site) -> None:
    """Keep the site's IFC model as-run (``bim.sync``): the log first, then each new event.

    ifcopenshell is blocking, so writes run in a thread; a model that cannot take an event
    (say, a task it has no IfcTask for) is logged and never stops the site.
    """
    from sitetwin.bim.links import load_links
    from sitetwin.bim.sync import AsRunModel

    link = await asyncio.to_thread(load_links, bim.links or "")
    model: AsRunModel | None = None
    async for event in site.follow():
        if model is None:
            project = site.state.initial_project
            if project is None:
                continue
            # The log starts with plan v1 of the project as loaded, not as it is now.
            model = await asyncio.to_thread(AsRunModel, bim.model, project, link)
        try:
            await asyncio.to_thread(model.write, event)
        except SiteTwinError as e:
            log.warning(
                "site %s: as-built write-back of revision %d: %s", site.id, event.revision, e
            )


@dataclass
class SiteHandle:
    """One open site and what runs it."""

    config: SiteConfig
    site: Site
    sim: SimFleet | None
    feed: Feed
    task: asyncio.Task[RunSummary] | None = None
    error: str | None = None

    @property
    def running(self) -> bool:
        return self.task is not None and not self.task.done()


class Runtime:
    """Owns the store (closed by ``close``); one per server process."""

    def __init__(
        self,
        db_url: str | None = None,
        *,
        options: TwinOptions | None = None,
        boot: Sequence[tuple[SiteConfig, Project | None]] = (),
    ) -> None:
        self.store = EventStore(db_url)
        self.options = options or TwinOptions()
        self.tokens = TokenStore(self.store.engine)
        self.registry = SiteRegistry(self.store.engine)
        self.service = TwinService(self.store, self.options)
        self.boot = list(boot)
        self.handles: dict[str, SiteHandle] = {}
        self._write_backs: dict[str, asyncio.Task[None]] = {}
        self.started = False
        self.failed: dict[str, str] = {}
        """Saved sites that could not be opened, with the reason."""
        self._open_lock = asyncio.Lock()

    # -- lifecycle --------------------------------------------------------------------------

    async def start(self) -> None:
        """Open every saved site and every boot site (a boot config replaces a saved one)."""
        await asyncio.to_thread(_warm_up)
        boot = {config.id: (config, project) for config, project in self.boot}
        for config in self.registry.all():
            if config.id not in boot:
                await self._open_logged(config, None)
        for config, project in boot.values():
            await self.open(config, project)
        self.started = True

    def preflight(self) -> None:
        """Refuse boot sites that cannot open (no project and no log, a scenario naming ids
        the project lacks) before a server starts, with the usual one-line typed error."""
        for config, project in self.boot:
            first = self.store.events(config.id, limit=1)
            loaded = first[0].data if first and isinstance(first[0].data, ProjectLoaded) else None
            if loaded is None and project is None:
                raise InvalidValueError(
                    f"site {config.id!r} has no log in {self.store.safe_url}: give a project",
                    field="project",
                )
            base = loaded.project if loaded is not None else project
            assert base is not None
            materials = (
                [m.id for m in loaded.materials]
                if loaded is not None
                else [m.id for m in materials_of(base, self.options.delivery_capabilities)]
            )
            check_scenario(config.fleet.scenario, base, materials)

    async def _open_logged(self, config: SiteConfig, project: Project | None) -> None:
        try:
            await self.open(config, project)
        except Exception as e:  # a broken saved site must not keep the others down
            log.exception("site %s could not be opened", config.id)
            self.failed[config.id] = str(e)

    async def open(self, config: SiteConfig, project: Project | None = None) -> SiteHandle:
        """Start (or resume) a site and its loop; saved so that a restart opens it again."""
        async with self._open_lock:
            if config.id in self.handles:
                raise SiteExistsError(f"site {config.id!r} is open already", field="id")
            events = self.store.events(config.id)
            state = fold(events)
            began = events[0].wall_time if events else None
            config = vda5050_identity(config, self.registry.get(config.id), began)
            if state.project is None and project is None:
                raise InvalidValueError(
                    f"site {config.id!r} has no log yet: give a project", field="project"
                )
            fleet, sim = make_fleet(config, state, project, self.options)
            site = await self.service.open_site(config.id, fleet, project)
            self.registry.save(config)
            schedule_operator(site, config.fleet.scenario.operator)
            handle = SiteHandle(config=config, site=site, sim=sim, feed=Feed(site))
            handle.task = asyncio.create_task(self._run(handle), name=f"site {config.id}")
            if config.bim is not None and config.bim.links is not None:
                self._write_backs[config.id] = asyncio.create_task(
                    _write_back(config.bim, site), name=f"as-built {config.id}"
                )
            self.handles[config.id] = handle
            self.failed.pop(config.id, None)
            return handle

    async def create(self, config: SiteConfig, project: Project) -> SiteHandle:
        """Open a brand-new site; ``SiteExistsError`` if the id has a log or is open."""
        if config.id in self.handles or self.store.last_revision(config.id) > 0:
            raise SiteExistsError(f"site {config.id!r} exists already", field="id")
        return await self.open(config, project)

    async def _run(self, handle: SiteHandle) -> RunSummary:
        try:
            summary = await handle.site.run(stop_when_stalled=False)
        except Exception as e:
            handle.error = str(e)
            log.exception("site %s stopped", handle.config.id)
            raise
        log.info(
            "site %s: %s at %.3f h",
            handle.config.id,
            "complete" if summary.complete else "stopped",
            summary.clock_hours,
        )
        return summary

    async def close(self) -> None:
        """Stop every site's loop, close the fleets, the feeds and the store."""
        for task in self._write_backs.values():
            task.cancel()
            with contextlib.suppress(BaseException):
                await task
        for handle in self.handles.values():
            handle.site.stop()
        for handle in self.handles.values():
            if handle.task is not None:
                done, _ = await asyncio.wait({handle.task}, timeout=STOP_GRACE_S)
                if not done:
                    handle.task.cancel()
                with contextlib.suppress(BaseException):
                    await handle.task
            await handle.feed.close()
        await self.service.close()
        self.handles.clear()
        self.store.close()

    # -- reading ----------------------------------------------------------------------------

    def handle(self, site_id: str) -> SiteHandle:
        try:
            return self.handles[site_id]
        except KeyError:
            raise UnknownSiteError(f"unknown site {site_id!r}", field="site") from None

    def readiness(self) -> str | None:
        """Why the service is not ready (None when it is): database down, sites not open."""
        try:
            with tables.read(self.store.engine) as conn:
                conn.execute(sa.text("SELECT 1"))
        except sa.exc.SQLAlchemyError as e:
            return f"database {self.store.safe_url} unreachable: {type(e).__name__}"
        if not self.started:
            return "sites are still being opened"
        broken = [f"{sid} ({why})" for sid, why in self.failed.items()]
        broken += [f"{h.config.id} ({h.error})" for h in self.handles.values() if h.error]
        if broken:
            return "sites not running: " + ", ".join(broken)
        return None
