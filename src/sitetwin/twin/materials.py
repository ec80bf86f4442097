"""Which materials a project moves, derived from its tasks (no separate material list needed).

A *delivery task* requires one of the delivery capabilities (``cargo`` by default: the paper's
T1-T5 "Move …" tasks). It moves one material lot, ``M-<task id>``, and that lot is what its
successors install (T1 "Move Electrical Conduit" → T7 "Install Electrical Conduit"). The
lot's name is the task's label without a leading verb of motion.
"""

from __future__ import annotations

from collections.abc import Collection

from pydantic import BaseModel, ConfigDict

from sitetwin.domain.models import Project

__all__ = [
    "DELIVERY_CAPABILITIES",
    "Material",
    "delivery_tasks",
    "material_id",
    "materials_of",
]

DELIVERY_CAPABILITIES: tuple[str, ...] = ("cargo",)
_VERBS = ("move ", "deliver ", "carry ", "transport ", "bring ")


class Material(BaseModel):
    """A material lot: which task brings it to the work face and which tasks build it in."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    id: str
    name: str
    delivered_by: str
    installed_by: tuple[str, ...]


def material_id(task: str) -> str:
    """The lot a delivery task moves: ``M-T1`` for ``T1``."""
    return f"M-{task}"


def delivery_tasks(
    project: Project, capabilities: Collection[str] = DELIVERY_CAPABILITIES
) -> list[str]:
    """Tasks that move material: they require a delivery capability."""
    return [tid for tid, t in project.tasks.items() if any(c in t.requires for c in capabilities)]


def _name(label: str, fallback: str) -> str:
    low = label.lower()
    for verb in _VERBS:
        if low.startswith(verb):
            return label[len(verb) :].strip() or fallback
    return label or fallback


def materials_of(
    project: Project, capabilities: Collection[str] = DELIVERY_CAPABILITIES
) -> list[Material]:
    """One lot per delivery task, installed by its successors that are not deliveries."""
    deliveries = set(delivery_tasks(project, capabilities))
    out = []
    for tid in project.tasks:
        if tid not in deliveries:
            continue
        installers = tuple(s for s in project.successors[tid] if s not in deliveries)
        out.append(
            Material(
                id=material_id(tid),
                name=_name(project.tasks[tid].label, tid),
                delivered_by=tid,
                installed_by=installers,
            )
        )
    return out
