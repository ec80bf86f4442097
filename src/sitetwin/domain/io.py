"""Reading and writing project and plan files (YAML or JSON); errors name file, line, field."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any, TypeVar

import yaml
from pydantic import BaseModel, Field, ValidationError

from sitetwin.domain.models import Plan, Project
from sitetwin.errors import FileFormatError, InputError

__all__ = [
    "dump_project",
    "load_fleet",
    "load_plan",
    "load_project",
    "parse_document",
    "parse_project",
    "read_document",
    "save_project",
]

M = TypeVar("M", bound=BaseModel)

MAX_FILE_BYTES = 20 * 1024 * 1024


def read_document(path: str | Path) -> tuple[str, Any]:
    """Read a YAML or JSON file; returns its text and parsed content."""
    p = Path(path)
    try:
        if p.stat().st_size > MAX_FILE_BYTES:
            raise FileFormatError(f"file larger than {MAX_FILE_BYTES} bytes", path=str(p))
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise FileFormatError("no such file", path=str(p)) from None
    except (OSError, UnicodeDecodeError) as e:
        raise FileFormatError(f"cannot read: {e}", path=str(p)) from None
    return text, parse_document(text, str(p))


def parse_document(text: str, source: str = "<input>") -> Any:
    """Parse YAML (a superset of the JSON we write); errors carry the line."""
    if source.endswith(".json"):
        try:
            return json.loads(text)
        except json.JSONDecodeError as e:
            raise FileFormatError(e.msg, path=source, line=e.lineno) from None
    try:
        return yaml.safe_load(text)
    except yaml.MarkedYAMLError as e:
        line = e.problem_mark.line + 1 if e.problem_mark else None
        raise FileFormatError(str(e.problem or e), path=source, line=line) from None
    except yaml.YAMLError as e:
        raise FileFormatError(str(e), path=source) from None


def _line_of(text: str, loc: tuple[int | str, ...]) -> int | None:
    """The 1-based line of the node at ``loc`` (a pydantic error path), as near as can be found."""
    try:
        node: yaml.Node | None = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError:
        return None
    line = node.start_mark.line + 1 if node else None
    for key in loc:
        if isinstance(node, yaml.MappingNode):
            match = [v for k, v in node.value if getattr(k, "value", None) == str(key)]
            if not match:
                break
            node = match[0]
        elif isinstance(node, yaml.SequenceNode) and isinstance(key, int) and key < len(node.value):
            node = node.value[key]
        else:
            break
        line = node.start_mark.line + 1
    return line


def _field_path(loc: tuple[int | str, ...]) -> str:
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def validate_document(model: type[M], data: Any, text: str, source: str) -> M:
    """Validate parsed data against a model, translating errors to ``FileFormatError``."""
    if not isinstance(data, dict):
        raise FileFormatError("expected a mapping at the top level", path=source, line=1)
    try:
        return model.model_validate(data)
    except ValidationError as e:
        err = e.errors()[0]
        loc = tuple(p for p in err["loc"] if not (isinstance(p, str) and "[" in p))
        msg = err["msg"]
        if err["type"] == "extra_forbidden":
            msg = "unknown field"
        raise FileFormatError(
            msg, path=source, line=_line_of(text, loc), field=_field_path(loc) or None
        ) from None
    except InputError as e:
        loc = tuple(int(p) if p.isdigit() else p for p in _split_field(e.field))
        raise FileFormatError(
            str(e.args[0]).removeprefix(f"{e.field}: "),
            path=source,
            line=_line_of(text, loc),
            field=e.field,
        ) from None


def _split_field(field: str | None) -> list[str]:
    if not field:
        return []
    return [p for p in field.replace("[", ".").replace("]", "").split(".") if p]


def parse_project(text: str, source: str = "<input>") -> Project:
    """A project from YAML/JSON text."""
    return validate_document(Project, parse_document(text, source), text, source)


def load_project(path: str | Path) -> Project:
    """A project from a YAML or JSON file."""
    text, data = read_document(path)
    return validate_document(Project, data, text, str(path))


def load_plan(path: str | Path) -> Plan:
    """A plan file: the ``--json`` output of ``sitetwin solve`` (extra keys ignored)."""
    text, data = read_document(path)
    return validate_document(Plan, data, text, str(path))


class _Fleet(BaseModel):
    fleet: dict[str, Annotated[int, Field(ge=0)]]


def load_fleet(path: str | Path) -> dict[str, int]:
    """A fleet file: ``{fleet: {R1: 2, R2: 1}}`` or just ``{R1: 2, R2: 1}``."""
    text, data = read_document(path)
    if isinstance(data, dict) and "fleet" not in data:
        data = {"fleet": data}
    return validate_document(_Fleet, data, text, str(path)).fleet


def dump_project(project: Project, fmt: str = "yaml") -> str:
    """Project as YAML or JSON text (defaults left out)."""
    data = project.model_dump(mode="json", exclude_defaults=True)
    if fmt == "json":
        return json.dumps(data, indent=1) + "\n"
    return yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=100)


def save_project(project: Project, path: str | Path) -> None:
    p = Path(path)
    p.write_text(dump_project(project, "json" if p.suffix == ".json" else "yaml"), encoding="utf-8")
