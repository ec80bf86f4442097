"""What the views are drawn from: the API's public models (``sitetwin.api.views``), read
from a site handle, so the pages show exactly what the REST routes return."""

from __future__ import annotations

import importlib.util
import logging
import os
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from sitetwin.api.runtime import SiteHandle
from sitetwin.api.schemas.plans import GanttPublic, PlanSummary
from sitetwin.api.schemas.sites import SitePublic
from sitetwin.api.schemas.status import DisruptionPublic, MaterialPublic, RobotPublic, TaskPublic
from sitetwin.api.site_view import elements_view
from sitetwin.api.views import (
    disruption_public,
    gantt_public,
    material_public,
    plan_summary,
    robot_public,
    site_public,
    task_public,
)
from sitetwin.domain.models import Project
from sitetwin.errors import UnknownIdError
from sitetwin.twin.diff import PlanDiff, diff_plans
from sitetwin.ui.site_plan import PlanElement, bim_elements, schematic_elements

__all__ = [
    "DisruptionPublic",
    "GanttData",
    "SiteElements",
    "disruptions",
    "gantt_data",
    "labels",
    "materials",
    "plan_summary",
    "robots",
    "site",
    "site_elements",
    "tasks",
    "templates",
    "type_names",
]

log = logging.getLogger(__name__)


def labels(project: Project) -> dict[str, str]:
    return {tid: t.label or tid for tid, t in project.tasks.items()}


def templates(project: Project) -> dict[str, str]:
    return {tid: t.template or tid for tid, t in project.tasks.items()}


def type_names(project: Project) -> dict[str, str]:
    return {rid: rt.name or rid for rid, rt in project.robot_types.items()}


def site(handle: SiteHandle) -> SitePublic:
    return site_public(handle)


def tasks(handle: SiteHandle) -> list[TaskPublic]:
    project = handle.site.project
    return [task_public(project, t) for t in handle.site.state.tasks.values()]


def robots(handle: SiteHandle) -> list[RobotPublic]:
    project = handle.site.project
    return [robot_public(project, r) for r in handle.site.state.robots.values()]


def materials(handle: SiteHandle) -> list[MaterialPublic]:
    return [material_public(m) for m in handle.site.state.materials.values()]


def disruptions(handle: SiteHandle) -> list[DisruptionPublic]:
    return [disruption_public(d) for d in handle.site.state.disruptions]


@dataclass(frozen=True)
class GanttData:
    gantt: GanttPublic
    versions: list[PlanSummary]
    diff: PlanDiff | None
    compare_version: int | None


def gantt_data(handle: SiteHandle, version: int | None, against: int | None) -> GanttData:
    """Plan ``version`` (None: the one in force) and its diff to ``against`` (None: the
    version before; 0: no comparison)."""
    s = handle.site.state
    plans = s.plans
    if not plans:
        raise UnknownIdError("the site has no plan yet", field="version")

    def pick(v: int, field: str) -> int:
        if not 1 <= v <= len(plans):
            raise UnknownIdError(f"no plan version {v} (the site has 1-{len(plans)})", field=field)
        return v - 1

    shown = plans[pick(version, "version")] if version is not None else plans[-1]
    diff: PlanDiff | None
    compare: int | None
    if against == 0:
        diff, compare = None, None
    elif against is None:
        if shown.version == 1:
            diff, compare = None, None
        else:
            diff, compare = shown.diff, shown.version - 1
    else:
        old = plans[pick(against, "against")]
        diff, compare = diff_plans(old.plan, shown.plan), old.version
    return GanttData(
        gantt=gantt_public(s, shown, handle.site.now()),
        versions=[plan_summary(p) for p in plans],
        diff=diff,
        compare_version=compare,
    )


@dataclass(frozen=True)
class SiteElements:
    elements: list[PlanElement]
    source: str
    """``bim`` or ``schematic``."""
    note: str = ""


@lru_cache(maxsize=8)
def _geometry(path: str, stamp: tuple[int, int]) -> tuple[list[Any], dict[str, str]]:
    """Footprints and model states of an IFC file, read once per version of the file."""
    del stamp  # part of the cache key only
    from sitetwin import bim

    geometry = list(bim.element_geometry(path))
    states = dict(bim.element_states(path))
    return geometry, states


@lru_cache(maxsize=8)
def _links(path: str, stamp: tuple[int, int]) -> dict[str, tuple[str, ...]]:
    del stamp
    from sitetwin import bim

    products = bim.load_links(path).products
    return {tid: tuple(gids) for tid, gids in products.items()}


def _stamp(path: str) -> tuple[int, int]:
    st = os.stat(path)
    return st.st_mtime_ns, st.st_size


def _bim_elements(handle: SiteHandle) -> list[PlanElement]:
    config = handle.config.bim
    assert config is not None
    geometry, states = _geometry(config.model, _stamp(config.model))
    products = _links(config.links, _stamp(config.links)) if config.links else {}
    return bim_elements(elements_view(geometry, products, handle.site.state, states))


def site_elements(handle: SiteHandle) -> SiteElements:
    """The BIM footprints when the site has a model (and IFC support is installed), else
    the schematic: boxes where the simulated fleet works, or a grid."""
    state = handle.site.state
    note = ""
    if handle.config.bim is not None:
        if importlib.util.find_spec("ifcopenshell") is None:
            note = "The site has a BIM model, but IFC support (the bim extra) is not installed."
        else:
            try:
                return SiteElements(_bim_elements(handle), "bim")
            except Exception as e:  # a broken model must not take the page down
                log.warning("site view of %s: %s", handle.config.id, e)
                note = f"The BIM model could not be read ({type(e).__name__}); schematic shown."
    locate = None
    if handle.sim is not None:
        from sitetwin.fleet.sim import task_location

        locate = task_location
    return SiteElements(
        schematic_elements(state.elements, labels(handle.site.project), locate),
        "schematic",
        note,
    )
