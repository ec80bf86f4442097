#!/usr/bin/env python3
"""Generate examples/demo-building.ifc: the paper case study's building, small and reproducible.

One storey with one wall (drilled for a conduit run, then painted), two windows set in
openings of that wall, one HVAC duct run and one electrical conduit run fixed to the wall
(an IfcRelConnectsElements, which the demo mapping uses for "install conduit after drilling
the wall" and "paint the wall after the wiring"). Every element is an extruded rectangle, so
ifcopenshell.geom gives it a footprint. GlobalIds and the header are fixed: running the script
twice writes the same bytes, and a test checks that the checked-in file is up to date.

    .venv/bin/python scripts/make_demo_building.py [-o examples/demo-building.ifc]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import uuid
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

with contextlib.redirect_stdout(io.StringIO()):  # ifcopenshell prints notes on import
    import ifcopenshell
    import ifcopenshell.api.aggregate
    import ifcopenshell.api.context
    import ifcopenshell.api.feature
    import ifcopenshell.api.geometry
    import ifcopenshell.api.project
    import ifcopenshell.api.root
    import ifcopenshell.api.spatial
    import ifcopenshell.api.unit
    import ifcopenshell.guid

Entity = Any  # ifcopenshell.entity_instance: attributes are dynamic
Vec = tuple[float, float, float]

DEFAULT_OUT = Path(__file__).resolve().parent.parent / "examples" / "demo-building.ifc"
_NAMESPACE = uuid.UUID("6f1e0c1e-8d0b-4b6e-9a59-5173e7e7a1d0")
_TIMESTAMP = "2025-01-06T08:00:00"

# Sizes in metres. The wall runs along x from (0, 0); windows sit in it; the duct hangs
# under the ceiling in front of the wall; the conduit runs along the wall face.
WALL_LENGTH, WALL_THICKNESS, WALL_HEIGHT = 6.0, 0.2, 3.0
WINDOW_WIDTH, WINDOW_HEIGHT, WINDOW_DEPTH, SILL = 1.2, 1.5, 0.1, 0.9
WINDOW_X = (1.0, 3.8)
DUCT_WIDTH, DUCT_HEIGHT, DUCT_LENGTH = 0.4, 0.3, 5.0
CONDUIT_SIZE, CONDUIT_LENGTH = 0.05, 5.5


def _guid(key: str) -> str:
    return str(ifcopenshell.guid.compress(uuid.uuid5(_NAMESPACE, key).hex))


def _placement(origin: Vec) -> Any:
    matrix = np.eye(4)
    matrix[:3, 3] = [round(v, 6) for v in origin]
    return matrix


def _box(
    f: Any,
    body: Entity,
    size: Vec,
    *,
    along: str = "z",
) -> Entity:
    """An extruded rectangle from the local origin: x/y/z extents ``size``, extruded along an axis.

    Extrusion along x or y puts the rectangle profile in the plane across that axis, which is how
    duct and conduit runs are modelled (profile = cross-section, depth = run length).
    """
    sx, sy, sz = (round(v, 6) for v in size)
    if along == "z":
        axes: tuple[Vec, Vec] = ((0.0, 0.0, 1.0), (1.0, 0.0, 0.0))
        profile_xy, depth, centre = (sx, sy), sz, (round(sx / 2, 6), round(sy / 2, 6), 0.0)
    elif along == "x":
        axes = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
        profile_xy, depth, centre = (sy, sz), sx, (0.0, round(sy / 2, 6), round(sz / 2, 6))
    else:
        raise ValueError(along)
    z_axis, x_axis = axes
    placement = f.createIfcAxis2Placement3D(
        f.createIfcCartesianPoint(centre),
        f.createIfcDirection(z_axis),
        f.createIfcDirection(x_axis),
    )
    profile = f.createIfcRectangleProfileDef(
        "AREA",
        None,
        f.createIfcAxis2Placement2D(f.createIfcCartesianPoint((0.0, 0.0))),
        *profile_xy,
    )
    solid = f.createIfcExtrudedAreaSolid(
        profile, placement, f.createIfcDirection((0.0, 0.0, 1.0)), depth
    )
    return f.createIfcShapeRepresentation(body, "Body", "SweptSolid", [solid])


def _element(
    f: Any,
    body: Entity,
    ifc_class: str,
    name: str,
    origin: Vec,
    size: Vec,
    *,
    predefined_type: str | None = None,
    along: str = "z",
) -> Entity:
    element = ifcopenshell.api.root.create_entity(
        f, ifc_class=ifc_class, name=name, predefined_type=predefined_type
    )
    element.GlobalId = _guid(name)
    ifcopenshell.api.geometry.edit_object_placement(f, product=element, matrix=_placement(origin))
    ifcopenshell.api.geometry.assign_representation(
        f, product=element, representation=_box(f, body, size, along=along)
    )
    return element


def build() -> Any:
    """The demo building as an in-memory IFC4 file."""
    f = ifcopenshell.api.project.create_file(version="IFC4")
    f.header.file_name.name = "demo-building.ifc"
    f.header.file_name.time_stamp = _TIMESTAMP
    f.header.file_name.authorization = "sitetwin"
    f.header.file_name.author = ("sitetwin",)
    f.header.file_name.organization = ("sitetwin",)

    project = ifcopenshell.api.root.create_entity(f, ifc_class="IfcProject", name="Demo building")
    units = [
        ifcopenshell.api.unit.add_si_unit(f, unit_type=unit_type)
        for unit_type in ("LENGTHUNIT", "AREAUNIT", "VOLUMEUNIT", "PLANEANGLEUNIT", "TIMEUNIT")
    ]
    ifcopenshell.api.unit.assign_unit(f, units=units)  # metres, radians, seconds
    model = ifcopenshell.api.context.add_context(f, context_type="Model")
    body = ifcopenshell.api.context.add_context(
        f, context_type="Model", context_identifier="Body", target_view="MODEL_VIEW", parent=model
    )

    site = ifcopenshell.api.root.create_entity(f, ifc_class="IfcSite", name="Site")
    building = ifcopenshell.api.root.create_entity(f, ifc_class="IfcBuilding", name="Building")
    storey = ifcopenshell.api.root.create_entity(f, ifc_class="IfcBuildingStorey", name="Level 0")
    for parent, child in ((project, site), (site, building), (building, storey)):
        ifcopenshell.api.aggregate.assign_object(f, products=[child], relating_object=parent)
    for spatial in (site, building, storey):
        ifcopenshell.api.geometry.edit_object_placement(
            f, product=spatial, matrix=_placement((0.0, 0.0, 0.0))
        )
    storey.Elevation = 0.0

    wall = _element(
        f,
        body,
        "IfcWall",
        "Wall A",
        (0.0, 0.0, 0.0),
        (WALL_LENGTH, WALL_THICKNESS, WALL_HEIGHT),
        predefined_type="SOLIDWALL",
    )
    elements: list[Entity] = [wall]
    for k, x in enumerate(WINDOW_X, start=1):
        opening = _element(
            f,
            body,
            "IfcOpeningElement",
            f"Opening {k}",
            (x, -0.05, SILL),
            (WINDOW_WIDTH, WALL_THICKNESS + 0.1, WINDOW_HEIGHT),
            predefined_type="OPENING",
        )
        ifcopenshell.api.feature.add_feature(f, feature=opening, element=wall)
        window = _element(
            f,
            body,
            "IfcWindow",
            f"Window {k}",
            (x, (WALL_THICKNESS - WINDOW_DEPTH) / 2, SILL),
            (WINDOW_WIDTH, WINDOW_DEPTH, WINDOW_HEIGHT),
            predefined_type="WINDOW",
        )
        window.OverallWidth, window.OverallHeight = WINDOW_WIDTH, WINDOW_HEIGHT
        ifcopenshell.api.feature.add_filling(f, opening=opening, element=window)
        elements.append(window)
    duct = _element(
        f,
        body,
        "IfcDuctSegment",
        "Supply duct D1",
        (0.5, 0.8, WALL_HEIGHT - 0.1 - DUCT_HEIGHT),
        (DUCT_LENGTH, DUCT_WIDTH, DUCT_HEIGHT),
        predefined_type="RIGIDSEGMENT",
        along="x",
    )
    conduit = _element(
        f,
        body,
        "IfcCableCarrierSegment",
        "Conduit run C1",
        (0.25, -CONDUIT_SIZE, 0.4),
        (CONDUIT_LENGTH, CONDUIT_SIZE, CONDUIT_SIZE),
        predefined_type="CONDUITSEGMENT",
        along="x",
    )
    elements += [duct, conduit]
    ifcopenshell.api.geometry.connect_element(
        f, relating_element=wall, related_element=conduit, description="conduit fixed to wall"
    )
    ifcopenshell.api.spatial.assign_container(f, products=elements, relating_structure=storey)

    _fix_guids(f, keep={e.GlobalId for e in elements})
    return f


def _fix_guids(f: Any, keep: set[str]) -> None:
    """Deterministic GlobalIds for everything the API made with random ones."""
    roots: Sequence[Entity] = sorted(f.by_type("IfcRoot"), key=lambda e: e.id())
    for k, entity in enumerate(roots):
        if entity.GlobalId not in keep:
            entity.GlobalId = _guid(f"{entity.is_a()}/{entity.Name or ''}/{k}")


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", type=Path, default=DEFAULT_OUT)
    args = parser.parse_args(argv)
    out: Path = args.output
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".tmp")
    build().write(str(tmp))
    tmp.replace(out)
    print(f"wrote {out} ({out.stat().st_size} bytes)")


if __name__ == "__main__":
    main()
