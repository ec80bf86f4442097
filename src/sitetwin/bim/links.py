"""Task-to-product links: the side table that keeps BIM identity next to a plain project.

A ``Project`` knows tasks, not walls. ``BimLink`` records, for a project imported from IFC,
which products (GlobalIds) each task works on, so that export can assign them to the IfcTasks
and the site view can colour footprints by task. It is saved beside the project file
(``project.yaml`` -> ``project.bim.json``).
"""

from __future__ import annotations

import json
from pathlib import Path

from pydantic import BaseModel, ConfigDict

from sitetwin.domain.io import read_document, validate_document

__all__ = ["BimLink", "ElementRef", "dump_links", "links_path", "load_links"]


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class ElementRef(_Frozen):
    """What a product is, for people and the site view."""

    ifc_class: str
    name: str | None = None


class BimLink(_Frozen):
    """The BIM side of an imported project: source model, products per task."""

    model: str
    """File name of the model the project was imported from."""
    model_sha256: str
    ifc_schema: str
    products: dict[str, list[str]] = {}
    """Task id -> GlobalIds of the products the task works on."""
    elements: dict[str, ElementRef] = {}
    """GlobalId -> class and name of every linked product."""
    ifc_tasks: dict[str, str] = {}
    """Task id -> GlobalId of the IfcTask it was read from (schedule imports only)."""

    def tasks_of(self, global_id: str) -> list[str]:
        """Tasks working on one product, in project order."""
        return [t for t, gids in self.products.items() if global_id in gids]


def links_path(project_path: str | Path) -> Path:
    """Where the links of a project file live: ``site.yaml`` -> ``site.bim.json``."""
    p = Path(project_path)
    return p.with_name(f"{p.stem}.bim.json")


def dump_links(link: BimLink) -> bytes:
    return (json.dumps(link.model_dump(mode="json"), indent=1) + "\n").encode()


def load_links(path: str | Path) -> BimLink:
    text, data = read_document(path)
    return validate_document(BimLink, data, text, str(path))
