"""A JSON schema compiled into plain Python checks: the fast *yes* of message validation.

``jsonschema`` walks a schema keyword by keyword for every message (0.3-2 ms for an order or a
state, most of a burst's time). The VDA 5050 schemas use a small subset of draft 2020-12 —
``type``, ``properties``, ``required``, ``items``, ``enum`` (of strings), ``minimum``,
``maximum`` and local ``$ref`` — so ``compile_schema`` turns them into nested closures that
answer *is it valid?* with the same semantics as ``Draft202012Validator`` (``format`` is an
annotation there, as here). A schema with any other assertion keyword raises ``Unsupported``
and the caller keeps ``jsonschema``. Only the yes is trusted: ``schema.message_errors`` asks
``jsonschema`` for the errors of whatever this refuses, so messages stay exactly as before.
The equivalence is tested on every vendored schema (``tests/vda5050/test_vda5050_fastschema``).
"""

from __future__ import annotations

import numbers
from collections.abc import Callable, Mapping, Sequence
from typing import Any

__all__ = ["Check", "Unsupported", "compile_schema"]

Check = Callable[[object], bool]

ANNOTATIONS = frozenset(
    {
        "$schema",
        "$id",
        "$comment",
        "title",
        "description",
        "examples",
        "default",
        "deprecated",
        "readOnly",
        "writeOnly",
        "format",  # an annotation in 2020-12 unless a format checker is configured
        "definitions",
        "$defs",
        "unit",  # VDA 5050's own annotations
        "subtopic",
    }
)
"""Keywords that assert nothing: skipped (``definitions`` are reached through ``$ref``)."""


class Unsupported(ValueError):
    """The schema uses a keyword this compiler does not know: validate it with jsonschema."""


def _is_number(x: object) -> bool:
    return isinstance(x, numbers.Number) and not isinstance(x, bool)


def _is_integer(x: object) -> bool:
    if isinstance(x, bool):
        return False
    return isinstance(x, int) or (isinstance(x, float) and x.is_integer())


_TYPES: dict[str, Check] = {
    "string": lambda x: isinstance(x, str),
    "object": lambda x: isinstance(x, dict),
    "array": lambda x: isinstance(x, list),
    "boolean": lambda x: isinstance(x, bool),
    "null": lambda x: x is None,
    "number": _is_number,
    "integer": _is_integer,
}


def _type(names: object) -> Check:
    listed = [names] if isinstance(names, str) else names
    if not isinstance(listed, list) or not all(isinstance(n, str) for n in listed):
        raise Unsupported(f"type {names!r}")
    unknown = [n for n in listed if n not in _TYPES]
    if unknown:
        raise Unsupported(f"type {unknown[0]!r}")
    checks = [_TYPES[n] for n in listed]
    if len(checks) == 1:
        return checks[0]
    return lambda x: any(c(x) for c in checks)


def _enum(values: object) -> Check:
    if not isinstance(values, list) or not all(type(v) is str for v in values):
        raise Unsupported("enum of anything but strings")
    allowed = frozenset(values)
    return lambda x: isinstance(x, str) and x in allowed


def _bound(limit: object, *, lower: bool) -> Check:
    if not _is_number(limit):
        raise Unsupported(f"bound {limit!r}")
    m: Any = limit
    if lower:
        return lambda x: not _is_number(x) or not x < m
    return lambda x: not _is_number(x) or not x > m


def _required(names: object) -> Check:
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise Unsupported("required")
    keys = tuple(names)
    return lambda x: not isinstance(x, dict) or all(k in x for k in keys)


def _properties(checks: Sequence[tuple[str, Check]]) -> Check:
    pairs = tuple(checks)

    def check(x: object) -> bool:
        if not isinstance(x, dict):
            return True
        for key, sub in pairs:  # noqa: SIM110 (a loop is faster than all() of a generator)
            if key in x and not sub(x[key]):
                return False
        return True

    return check


def _items(sub: Check) -> Check:
    return lambda x: not isinstance(x, list) or all(sub(i) for i in x)


def _all(checks: Sequence[Check]) -> Check:
    if not checks:
        return lambda _x: True
    if len(checks) == 1:
        return checks[0]
    if len(checks) == 2:
        a, b = checks
        return lambda x: a(x) and b(x)
    listed = tuple(checks)

    def check(x: object) -> bool:
        for c in listed:  # noqa: SIM110 (as above)
            if not c(x):
                return False
        return True

    return check


class _Compiler:
    def __init__(self, root: Mapping[str, Any]) -> None:
        self.root = root
        self.refs: dict[str, Check] = {}

    def ref(self, pointer: object) -> Check:
        if not isinstance(pointer, str) or not pointer.startswith("#"):
            raise Unsupported(f"$ref {pointer!r} (only local references)")
        if pointer in self.refs:
            return self.refs[pointer]
        target: Any = self.root
        for part in filter(None, pointer[1:].split("/")):
            part = part.replace("~1", "/").replace("~0", "~")
            if isinstance(target, list) and part.isdigit() and int(part) < len(target):
                target = target[int(part)]
            elif isinstance(target, Mapping) and part in target:
                target = target[part]
            else:
                raise Unsupported(f"$ref {pointer!r} points nowhere")
        cell: list[Check] = []
        self.refs[pointer] = lambda x: cell[0](x)  # a recursive reference finds itself
        cell.append(self.schema(target))
        self.refs[pointer] = cell[0]
        return cell[0]

    def schema(self, schema: object) -> Check:
        if schema is True:
            return lambda _x: True
        if schema is False:
            return lambda _x: False
        if not isinstance(schema, Mapping):
            raise Unsupported(f"schema {schema!r}")
        checks: list[Check] = []
        if "type" in schema:
            checks.append(_type(schema["type"]))
        for key, value in schema.items():
            if key in ANNOTATIONS or key == "type":
                continue
            if key == "enum":
                checks.append(_enum(value))
            elif key in ("minimum", "maximum"):
                checks.append(_bound(value, lower=key == "minimum"))
            elif key == "required":
                checks.append(_required(value))
            elif key == "properties":
                if not isinstance(value, Mapping):
                    raise Unsupported("properties")
                checks.append(_properties([(k, self.schema(s)) for k, s in value.items()]))
            elif key == "items":
                checks.append(_items(self.schema(value)))
            elif key == "$ref":
                checks.append(self.ref(value))
            else:
                raise Unsupported(f"keyword {key!r}")
        return _all(checks)


def compile_schema(schema: Mapping[str, Any]) -> Check:
    """``check(message)`` is True exactly when ``Draft202012Validator(schema)`` finds no
    error; ``Unsupported`` if the schema needs more than this compiler knows."""
    dialect = schema.get("$schema")
    if dialect is not None and "2020-12" not in str(dialect):
        raise Unsupported(f"dialect {dialect!r}")
    return _Compiler(schema).schema(schema)
