"""The site view's elements: BIM footprints joined with the tasks that build them."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from sitetwin.api.schemas.status import BoxPublic, ElementPublic
from sitetwin.twin.state import TaskStatus, TwinState

__all__ = ["element_state", "elements_view"]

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
