"""Validation of every VDA 5050 message, in and out, against the official JSON schemas.

The schemas of VDA 5050 2.0.0 and 2.1.0 are vendored in ``schemas/`` (MIT, see its
``PROVENANCE.md``). A message is checked against the schemas of its own ``version`` (any 2.0.x
against 2.0.0, 2.1.x against 2.1.0); timestamps are checked as ISO 8601 date-times here, since
``jsonschema`` skips ``format`` without optional packages.

Each schema is loaded once and also compiled by ``fastschema`` into plain checks: a message they
pass is valid (the same answer as ``jsonschema``, 10-30 times sooner); for one they refuse,
``jsonschema`` itself says what is wrong, so the errors read exactly as they always did.
"""

from __future__ import annotations

import json
from functools import cache
from importlib import resources
from typing import Any

from jsonschema import Draft202012Validator

from sitetwin.errors import SiteTwinError
from sitetwin.fleet.vda5050.clock import parse_stamp
from sitetwin.fleet.vda5050.fastschema import Check, Unsupported, compile_schema
from sitetwin.fleet.vda5050.topics import Topic

__all__ = [
    "SCHEMA_VERSIONS",
    "MessageError",
    "check_message",
    "message_errors",
    "prepare",
    "schema_version",
]

SCHEMA_VERSIONS: dict[str, str] = {"2.0": "v2_0_0", "2.1": "v2_1_0"}
"""Protocol major.minor → the folder of its vendored schemas."""


class MessageError(SiteTwinError):
    """A VDA 5050 message that does not match its schema (or is not JSON at all)."""


_FOLDERS: dict[str, str | None] = {}
"""``schema_version`` of the version strings seen (every message asks; bounded)."""


def schema_version(version: object) -> str | None:
    """The schema folder for a message's ``version`` (None if we have no schema for it)."""
    if not isinstance(version, str):
        return None
    try:
        return _FOLDERS[version]
    except KeyError:
        pass
    folder = _schema_folder(version)
    if len(_FOLDERS) < 256:
        _FOLDERS[version] = folder
    return folder


def _schema_folder(version: str) -> str | None:
    parts = version.split(".")
    if len(parts) < 2 or not all(p.isdigit() for p in parts[:3]):
        return None
    return SCHEMA_VERSIONS.get(f"{parts[0]}.{parts[1]}")


@cache
def _schema(folder: str, topic: Topic) -> dict[str, Any]:
    text = (
        resources.files("sitetwin.fleet.vda5050")
        .joinpath("schemas", folder, f"{topic}.schema")
        .read_text(encoding="utf-8")
    )
    schema: dict[str, Any] = json.loads(text)
    Draft202012Validator.check_schema(schema)
    return schema


@cache
def _validator(folder: str, topic: Topic) -> Draft202012Validator:
    return Draft202012Validator(_schema(folder, topic))


@cache
def _fast(folder: str, topic: Topic) -> Check | None:
    """The compiled check of a schema (None: it needs more than ``fastschema`` knows)."""
    try:
        return compile_schema(_schema(folder, topic))
    except Unsupported:
        return None


def prepare(version: str) -> None:
    """Load and compile the schemas of ``version`` now, not on the first message (which would
    wait some 50 ms for them)."""
    folder = schema_version(version)
    if folder is None:
        return
    for topic in Topic:
        _validator(folder, topic)
        _fast(folder, topic)


def _where(path: Any) -> str:
    return "/".join(str(p) for p in path) or "(message)"


def message_errors(topic: Topic, message: object, *, limit: int = 3) -> list[str]:
    """What is wrong with ``message`` as a ``topic`` message (empty if it is valid)."""
    if not isinstance(message, dict):
        return [f"a {topic} message must be a JSON object"]
    folder = schema_version(message.get("version"))
    if folder is None:
        return [f"version {message.get('version')!r} is not a supported VDA 5050 2.x version"]
    fast = _fast(folder, topic)
    if fast is not None and fast(message):
        errors: list[str] = []
    else:
        errors = [
            f"{_where(e.absolute_path)}: {e.message}"
            for e in sorted(_validator(folder, topic).iter_errors(message), key=lambda e: e.path)
        ][:limit]
    stamp = message.get("timestamp")
    if isinstance(stamp, str):
        try:
            parse_stamp(stamp)
        except ValueError:
            errors.append(f"timestamp: {stamp!r} is not an ISO 8601 date-time with a zone")
    return errors


def check_message(topic: Topic, message: object) -> None:
    """Raise ``MessageError`` naming the first problems if ``message`` is not valid."""
    errors = message_errors(topic, message)
    if errors:
        raise MessageError(f"invalid {topic} message: " + "; ".join(errors))
