"""The site view's elements: BIM footprints joined with the tasks that build them; and the
same footprints as the simulated fleet's work spots, so robots stand where the plan draws
their work."""

from __future__ import annotations

import importlib.util
import logging
from collections.abc import Mapping, Sequence
from typing import Any

from sitetwin.api.registry import SiteConfig
from sitetwin.api.schemas.status import BoxPublic, ElementPublic
from sitetwin.fleet.sim import SitePlaces
from sitetwin.twin.state import TaskStatus, TwinState

__all__ = ["element_state", "elements_view", "sim_places", "work_places"]

log = logging.getLogger(__name__)
PARKING_GAP = 1.5
"""Metres between the building's plan and the row where idle robots park."""

_MODEL_STATES = {"as-built": "as_built", "in progress": "in_progress", "unbuilt": "unbuilt"}


def element_state(state: TwinState, tasks: Sequence[str]) -> str | None:
    """as_built once every task is completed, in_progress once one has started."""
    known = [state.tasks[t] for t in tasks if t in state.tasks]
    if not known:
        return None
    if all(t.status is TaskStatus.COMPLETED for t in known):
        return "as_built"
    if any(t.started_hours is not None or t.status is TaskStatus.COMPLETED for t in known):
        return "in_progress"
    return "unbuilt"


def elements_view(
    geometry: Sequence[Any],
    products: Mapping[str, Sequence[str]],
    state: TwinState,
    model_states: Mapping[str, str],
) -> list[ElementPublic]:
    """One entry per element with a body; ``products`` maps task id -> GlobalIds."""
    tasks_of: dict[str, list[str]] = {}
    for tid, gids in products.items():
        for gid in gids:
            tasks_of.setdefault(gid, []).append(tid)
    out = []
    for g in geometry:
        tasks = [t for t in tasks_of.get(g.global_id, []) if t in state.tasks]
        twin = element_state(state, tasks)
        model = _MODEL_STATES.get(model_states.get(g.global_id, ""), "unbuilt")
        out.append(
            ElementPublic(
                global_id=g.global_id,
                ifc_class=g.ifc_class,
                name=g.name,
                bbox=BoxPublic.model_validate(g.bbox.model_dump()),
                footprint=list(g.footprint),
                tasks=tuple(tasks),
                state=twin or model,
            )
        )
    return out


def _spots(g: Any, tasks: Sequence[str]) -> dict[str, tuple[float, float]]:
    """The element's tasks spread evenly along its long side (centre line of its box), so
    teams at one element do not stand on each other."""
    b = g.bbox
    along_x = b.xmax - b.xmin >= b.ymax - b.ymin
    cx, cy = (b.xmin + b.xmax) / 2, (b.ymin + b.ymax) / 2
    out = {}
    for k, tid in enumerate(tasks):
        f = (k + 0.5) / len(tasks)
        x = b.xmin + f * (b.xmax - b.xmin) if along_x else cx
        y = cy if along_x else b.ymin + f * (b.ymax - b.ymin)
        out[tid] = (x, y)
    return out


def work_places(
    geometry: Sequence[Any], products: Mapping[str, Sequence[str]], robots: int
) -> SitePlaces | None:
    """Each task on the element(s) it builds, tasks without one (a storey) in the middle of
    the plan, a parking row for ``robots`` just below it and storage at its left end; None
    when no element has a body."""
    if not geometry:
        return None
    tasks_of: dict[str, list[str]] = {}
    for tid, gids in products.items():
        for gid in gids:
            tasks_of.setdefault(gid, []).append(tid)
    found: dict[str, list[tuple[float, float]]] = {}
    for g in geometry:
        for tid, spot in _spots(g, tasks_of.get(g.global_id, [])).items():
            found.setdefault(tid, []).append(spot)
    tasks = {
        tid: (round(sum(x for x, _ in s) / len(s), 3), round(sum(y for _, y in s) / len(s), 3))
        for tid, s in found.items()
    }
    x0 = min(g.bbox.xmin for g in geometry)
    x1 = max(g.bbox.xmax for g in geometry)
    y0 = min(g.bbox.ymin for g in geometry)
    y1 = max(g.bbox.ymax for g in geometry)
    n = max(robots, 1)
    step = (x1 - x0) / n
    row = round(y0 - PARKING_GAP, 3)
    return SitePlaces(
        tasks=tasks,
        centre=(round((x0 + x1) / 2, 3), round((y0 + y1) / 2, 3)),
        parking=tuple((round(x0 + step * (i + 0.5), 3), row) for i in range(n)),
        storage=(round(x0 - PARKING_GAP, 3), row),
    )


def sim_places(config: SiteConfig, robots: int) -> SitePlaces | None:
    """The work spots of a site with a BIM model (None without one, without IFC support,
    or when the model cannot be read: the fleet then keeps its own frame)."""
    bim = config.bim
    if bim is None or importlib.util.find_spec("ifcopenshell") is None:
        return None
    try:
        from sitetwin import bim as ifc

        geometry = ifc.element_geometry(bim.model)
        products = ifc.load_links(bim.links).products if bim.links else {}
        return work_places(geometry, products, robots)
    except Exception as e:  # a broken model must not stop the site
        log.warning("work spots of %s from %s: %s", config.id, bim.model, e)
        return None
