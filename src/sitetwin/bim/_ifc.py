"""The one door to ifcopenshell: quiet imports, opening files with typed errors, small helpers.

ifcopenshell prints notes to stdout on import (``sequence`` without networkx); that would
corrupt ``--json`` output, so every ifcopenshell import of sitetwin goes through here.
"""

from __future__ import annotations

import contextlib
import io
import re
from datetime import datetime
from pathlib import Path
from typing import Any
from zipfile import BadZipFile

with contextlib.redirect_stdout(io.StringIO()):
    import ifcopenshell
    import ifcopenshell.api.aggregate
    import ifcopenshell.api.control
    import ifcopenshell.api.project
    import ifcopenshell.api.pset
    import ifcopenshell.api.resource
    import ifcopenshell.api.root
    import ifcopenshell.api.sequence
    import ifcopenshell.api.unit
    import ifcopenshell.guid
    import ifcopenshell.util.element
    import ifcopenshell.util.sequence

from sitetwin.bim.errors import IfcFileError, UnsupportedSchemaError

__all__ = [
    "READ_SCHEMAS",
    "TASK_PSET",
    "Entity",
    "describe",
    "format_datetime",
    "format_duration",
    "ident",
    "ifcopenshell",
    "open_model",
    "parse_datetime",
    "parse_duration_hours",
    "pset",
    "set_pset",
]

Entity = Any
"""An ``ifcopenshell.entity_instance``: its IFC attributes are dynamic, so typed as Any."""

READ_SCHEMAS = ("IFC2X3", "IFC4", "IFC4X3")
"""Schema families sitetwin reads (``file.schema``; IFC4X3 covers IFC4X3_ADD2)."""

TASK_PSET = "Pset_SiteTwinTask"
"""sitetwin data on an IfcTask (requirements, nominal duration, template) for a lossless trip."""


def open_model(path: str | Path) -> Any:
    """Open an IFC file, or raise ``IfcFileError`` / ``UnsupportedSchemaError`` naming it."""
    p = Path(path)
    if not p.is_file():
        raise IfcFileError("no such file", path=str(p))
    zipped = p.suffix.lower() in (".ifczip", ".zip")
    try:
        model = ifcopenshell.open(str(p), format=".ifcZIP" if zipped else ".ifc")
    except ifcopenshell.SchemaError as e:
        schema = str(e).split(":", 1)[-1].strip() or "unknown"
        raise UnsupportedSchemaError(
            f"unsupported schema {schema} (sitetwin reads {', '.join(READ_SCHEMAS)})", path=str(p)
        ) from None
    except (ifcopenshell.Error, OSError, RuntimeError, ValueError, LookupError, BadZipFile) as e:
        raise IfcFileError(f"not an IFC file ({e})", path=str(p)) from None
    if model.schema not in READ_SCHEMAS:
        raise UnsupportedSchemaError(f"unsupported schema {model.schema_identifier}", path=str(p))
    return model


def ident(entity: Entity) -> str | None:
    """The user-facing id of a process or resource: Identification (IFC4) or its IFC2X3 name."""
    for attr in ("Identification", "TaskId", "ResourceIdentifier"):
        with contextlib.suppress(AttributeError):
            value = getattr(entity, attr)
            if value:
                return str(value)
    return None


def describe(entity: Entity) -> str:
    """``#42 IfcTask 'T8'``: how messages name an entity."""
    label = ident(entity) or getattr(entity, "Name", None)
    return f"#{entity.id()} {entity.is_a()}" + (f" {label!r}" if label else "")


def set_pset(model: Any, entity: Entity, name: str, props: dict[str, Any]) -> None:
    """Add or update properties of one property set of an entity."""
    existing = ifcopenshell.util.element.get_pset(entity, name)
    target = (
        model.by_id(existing["id"])
        if existing
        else ifcopenshell.api.pset.add_pset(model, product=entity, name=name)
    )
    ifcopenshell.api.pset.edit_pset(model, pset=target, properties=props)


def pset(entity: Entity, name: str) -> dict[str, Any]:
    """Properties of one property set of an entity (empty if it has none of that name)."""
    props = ifcopenshell.util.element.get_pset(entity, name)
    return {k: v for k, v in (props or {}).items() if k != "id"}


_DURATION = re.compile(
    r"^P(?:(?P<Y>\d+(?:[.,]\d+)?)Y)?(?:(?P<Mo>\d+(?:[.,]\d+)?)M)?(?:(?P<W>\d+(?:[.,]\d+)?)W)?"
    r"(?:(?P<D>\d+(?:[.,]\d+)?)D)?"
    r"(?:T(?:(?P<H>\d+(?:[.,]\d+)?)H)?(?:(?P<Mi>\d+(?:[.,]\d+)?)M)?(?:(?P<S>\d+(?:[.,]\d+)?)S)?)?$"
)


def parse_duration_hours(text: str, day_hours: float = 24.0) -> float:
    """Hours of an ISO 8601 duration (``PT1H30M``, ``P1DT2H``); a day is ``day_hours``.

    Years and months have no fixed length, so they are refused (``ValueError``).
    """
    m = _DURATION.match(text.strip())
    if not m or text.strip() in ("P", "PT") or text.strip().endswith("T"):
        raise ValueError(f"not an ISO 8601 duration: {text!r}")
    part = {k: float(v.replace(",", ".")) if v else 0.0 for k, v in m.groupdict().items()}
    if part["Y"] or part["Mo"]:
        raise ValueError(f"duration {text!r} in years or months has no fixed length")
    days = part["W"] * 7 + part["D"]
    return days * day_hours + part["H"] + part["Mi"] / 60 + part["S"] / 3600


def format_duration(hours: float) -> str:
    """ISO 8601 duration of some hours, to the second: ``PT1H30M``."""
    seconds = round(hours * 3600)
    h, rest = divmod(seconds, 3600)
    mi, s = divmod(rest, 60)
    out = "PT" + (f"{h}H" if h else "") + (f"{mi}M" if mi else "") + (f"{s}S" if s else "")
    return out if out != "PT" else "PT0S"


def format_datetime(dt: datetime) -> str:
    """IfcDateTime text, to the second."""
    return dt.replace(microsecond=0).isoformat(timespec="seconds")


def parse_datetime(text: str) -> datetime:
    """An IfcDateTime (ISO 8601); ``ValueError`` if it is not one."""
    return datetime.fromisoformat(text.strip())
