"""Footprints of the demo building for the site view, and the cache by file content."""

from __future__ import annotations

import shutil
import time
from pathlib import Path

import pytest
from bimtest import DEMO

from sitetwin.bim.geometry import clear_cache, convex_hull, element_geometry


@pytest.fixture(autouse=True)
def _fresh_cache() -> None:
    clear_cache()


def test_demo_footprints() -> None:
    shapes = {g.name: g for g in element_geometry(DEMO)}
    assert set(shapes) == {"Wall A", "Window 1", "Window 2", "Supply duct D1", "Conduit run C1"}
    wall = shapes["Wall A"]
    assert wall.ifc_class == "IfcWall"
    assert (wall.bbox.xmin, wall.bbox.xmax, wall.bbox.ymin, wall.bbox.ymax) == (0, 6, 0, 0.2)
    assert (wall.bbox.zmin, wall.bbox.zmax) == (0, 3)
    assert sorted(wall.footprint) == [(0, 0), (0, 0.2), (6, 0), (6, 0.2)]
    w1, w2 = shapes["Window 1"].bbox, shapes["Window 2"].bbox
    assert (w1.xmin, w1.xmax, w1.zmin, w1.zmax) == (1.0, 2.2, 0.9, 2.4)
    assert (w2.xmin, w2.xmax) == (3.8, 5.0)
    assert wall.bbox.ymin <= w1.ymin < w1.ymax <= wall.bbox.ymax  # set in the wall
    duct = shapes["Supply duct D1"].bbox
    assert (duct.xmax - duct.xmin, duct.ymax - duct.ymin, duct.zmax - duct.zmin) == pytest.approx(
        (5.0, 0.4, 0.3)
    )
    conduit = shapes["Conduit run C1"].bbox
    assert conduit.ymax == pytest.approx(wall.bbox.ymin)  # on the wall face
    for g in shapes.values():
        assert len(g.footprint) == 4 and len(g.global_id) == 22


def test_cached_by_content(tmp_path: Path) -> None:
    copy = tmp_path / "same.ifc"
    shutil.copy(DEMO, copy)
    t0 = time.perf_counter()
    first = element_geometry(DEMO)
    t1 = time.perf_counter()
    second = element_geometry(copy)  # other path, same bytes: a cache hit
    t2 = time.perf_counter()
    assert first == second
    assert t2 - t1 < max(0.01, (t1 - t0) / 5)
    copy.write_text(copy.read_text().replace("'Wall A'", "'Wall B'"))
    assert "Wall B" in {g.name for g in element_geometry(copy)}


def test_convex_hull() -> None:
    square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.5, 0.5), (0.5, 0.0)]
    assert convex_hull(square) == [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
    assert convex_hull([(1.0, 1.0)]) == [(1.0, 1.0)]
