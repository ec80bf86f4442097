"""Footprints for the site view: each element's plan outline and bounding box, in metres.

ifcopenshell.geom triangulates every product with a body (world coordinates, openings cut);
the footprint is the convex hull of its vertices seen from above, the box their x/y/z
extent. Geometry is slow next to everything else the twin does, so results are cached by the
SHA-256 of the file's bytes: a second call on an unchanged model costs one hash, and an
as-built write-back (a new file) is computed afresh.
"""

from __future__ import annotations

import os
import threading
from collections import OrderedDict
from pathlib import Path
from typing import Any

import ifcopenshell.geom  # prints nothing on import (unlike ifcopenshell.api.sequence)
from pydantic import BaseModel, ConfigDict

from sitetwin.bim._files import sha256_file
from sitetwin.bim._ifc import ifcopenshell, open_model

__all__ = ["BBox", "ElementGeometry", "clear_cache", "convex_hull", "element_geometry"]

_SKIP = ("IfcOpeningElement", "IfcSpace", "IfcVirtualElement", "IfcAnnotation", "IfcGrid")
_CACHE_SIZE = 16


class BBox(BaseModel):
    """Axis-aligned bounds in world coordinates (metres)."""

    model_config = ConfigDict(frozen=True)

    xmin: float
    ymin: float
    zmin: float
    xmax: float
    ymax: float
    zmax: float


class ElementGeometry(BaseModel):
    """One element as the site view draws it."""

    model_config = ConfigDict(frozen=True)

    global_id: str
    ifc_class: str
    name: str | None
    bbox: BBox
    footprint: list[tuple[float, float]]
    """Convex outline in plan, counter-clockwise, first point not repeated."""


_cache: OrderedDict[str, tuple[ElementGeometry, ...]] = OrderedDict()
_lock = threading.Lock()


def clear_cache() -> None:
    with _lock:
        _cache.clear()


def _cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def convex_hull(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """Andrew's monotone chain; collinear points dropped, counter-clockwise."""
    pts = sorted(set(points))
    if len(pts) <= 2:
        return pts
    lower: list[tuple[float, float]] = []
    for p in pts:
        while len(lower) >= 2 and _cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[tuple[float, float]] = []
    for p in reversed(pts):
        while len(upper) >= 2 and _cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def _compute(path: str) -> tuple[ElementGeometry, ...]:
    model = open_model(path)
    make_settings: Any = ifcopenshell.geom.settings  # untyped in ifcopenshell
    settings = make_settings()
    settings.set("use-world-coords", True)
    products = [
        p
        for p in model.by_type("IfcProduct")
        if getattr(p, "Representation", None) is not None and not any(p.is_a(c) for c in _SKIP)
    ]
    if not products:
        return ()
    threads = max(1, min(4, os.cpu_count() or 1))
    iterator: Any = ifcopenshell.geom.iterator(settings, model, threads, include=products)
    out: list[tuple[int, ElementGeometry]] = []
    if iterator.initialize():
        while True:
            shape = iterator.get()
            verts = shape.geometry.verts
            xs, ys, zs = verts[0::3], verts[1::3], verts[2::3]
            if xs:
                element = model.by_id(shape.id)
                out.append(
                    (
                        shape.id,
                        ElementGeometry(
                            global_id=element.GlobalId,
                            ifc_class=element.is_a(),
                            name=element.Name,
                            bbox=BBox(
                                xmin=round(min(xs), 6),
                                ymin=round(min(ys), 6),
                                zmin=round(min(zs), 6),
                                xmax=round(max(xs), 6),
                                ymax=round(max(ys), 6),
                                zmax=round(max(zs), 6),
                            ),
                            footprint=convex_hull(
                                [(round(x, 6), round(y, 6)) for x, y in zip(xs, ys, strict=True)]
                            ),
                        ),
                    )
                )
            if not iterator.next():
                break
    return tuple(g for _, g in sorted(out, key=lambda pair: pair[0]))


def element_geometry(path: str | Path) -> list[ElementGeometry]:
    """Footprints and boxes of every element with a body, in file order (cached by content)."""
    key = sha256_file(path) if Path(path).is_file() else ""
    with _lock:
        hit = _cache.get(key) if key else None
        if hit is not None:
            _cache.move_to_end(key)
            return list(hit)
    result = _compute(str(path))
    with _lock:
        _cache[key] = result
        while len(_cache) > _CACHE_SIZE:
            _cache.popitem(last=False)
    return list(result)
