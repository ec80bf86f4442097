"""A JSON schema compiled into plain Python checks: the fast *yes* of message validation.

``jsonschema`` walks a schema keyword by keyword for every message (0.3-2 ms for an order or a
state, most of a burst's time). The VDA 5050 schemas use a small subset of draft 2020-12 —
``type``, ``properties``, ``required``, ``items``, ``enum`` (of strings), ``minimum``,
``maximum`` and local ``$ref`` — so ``compile_schema`` writes them out as Python functions
(one ``if`` per assertion, compiled once) that answer *is it valid?* with the same semantics
as ``Draft202012Validator`` (``format`` is an
annotation there, as here). A schema with any other assertion keyword raises ``Unsupported``
and the caller keeps ``jsonschema``. Only the yes is trusted: ``schema.message_errors`` asks
``jsonschema`` for the errors of whatever this refuses, so messages stay exactly as before.
The equivalence is tested on every vendored schema (``tests/vda5050/test_vda5050_fastschema``).
"""

from __future__ import annotations

import numbers
from collections.abc import Callable, Mapping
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


def _type_test(kind: str, v: str) -> str:
    """A Python expression: ``v`` is of the JSON type ``kind`` (as draft 2020-12 says)."""
    return {
        "string": f"isinstance({v}, str)",
        "object": f"isinstance({v}, dict)",
        "array": f"isinstance({v}, list)",
        "boolean": f"isinstance({v}, bool)",
        "null": f"{v} is None",
        "number": f"(isinstance({v}, _Number) and not isinstance({v}, bool))",
        "integer": (
            f"((isinstance({v}, int) and not isinstance({v}, bool))"
            f" or (isinstance({v}, float) and {v}.is_integer()))"
        ),
    }[kind]


class _Writer:
    """Writes one Python function per schema (and per ``$ref`` target), then compiles them."""

    def __init__(self, root: Mapping[str, Any]) -> None:
        self.root = root
        self.constants: dict[str, object] = {"_Number": numbers.Number, "_MISSING": _MISSING}
        self.refs: dict[str, str] = {}
        self.functions: list[list[str]] = []
        self.names = 0

    def name(self, prefix: str) -> str:
        self.names += 1
        return f"{prefix}{self.names}"

    def constant(self, value: object) -> str:
        name = self.name("_c")
        self.constants[name] = value
        return name

    def function(self, schema: object) -> str:
        name = self.name("_check")
        lines = [f"def {name}(v0):"]
        self.functions.append(lines)
        self.node(schema, "v0", lines, 1)
        lines.append("    return True")
        return name

    def ref(self, pointer: object) -> str:
        if not isinstance(pointer, str) or not pointer.startswith("#"):
            raise Unsupported(f"$ref {pointer!r} (only local references)")
        if pointer not in self.refs:
            target: Any = self.root
            for part in filter(None, pointer[1:].split("/")):
                part = part.replace("~1", "/").replace("~0", "~")
                if isinstance(target, list) and part.isdigit() and int(part) < len(target):
                    target = target[int(part)]
                elif isinstance(target, Mapping) and part in target:
                    target = target[part]
                else:
                    raise Unsupported(f"$ref {pointer!r} points nowhere")
            self.refs[pointer] = name = self.name("_check")
            lines = [f"def {name}(v0):"]
            self.functions.append(lines)  # written before its body: a reference may recurse
            self.node(target, "v0", lines, 1)
            lines.append("    return True")
        return self.refs[pointer]

    def node(self, schema: object, v: str, out: list[str], depth: int) -> None:
        """Lines that ``return False`` unless ``v`` is valid against ``schema``."""
        pad = "    " * depth
        if schema is True:
            return
        if schema is False or not isinstance(schema, Mapping):
            if schema is not False:
                raise Unsupported(f"schema {schema!r}")
            out.append(f"{pad}return False")
            return
        unknown = [k for k in schema if k not in ANNOTATIONS and k not in _ASSERTIONS]
        if unknown:
            raise Unsupported(f"keyword {unknown[0]!r}")
        kinds = schema.get("type")
        listed = [kinds] if isinstance(kinds, str) else kinds
        if kinds is not None:
            if not isinstance(listed, list) or not all(k in _TYPE_NAMES for k in listed):
                raise Unsupported(f"type {kinds!r}")
            out.append(f"{pad}if not ({' or '.join(_type_test(k, v) for k in listed)}):")
            out.append(f"{pad}    return False")
        only = listed[0] if isinstance(listed, list) and len(listed) == 1 else None
        if "enum" in schema:
            values = schema["enum"]
            if not isinstance(values, list) or not all(type(e) is str for e in values):
                raise Unsupported("enum of anything but strings")
            allowed = self.constant(frozenset(values))
            out.append(f"{pad}if not (isinstance({v}, str) and {v} in {allowed}):")
            out.append(f"{pad}    return False")
        for key, op in (("minimum", "<"), ("maximum", ">")):
            if key in schema:
                limit = schema[key]
                if isinstance(limit, bool) or not isinstance(limit, int | float):
                    raise Unsupported(f"{key} {limit!r}")
                guard = "" if only in ("number", "integer") else f"{_type_test('number', v)} and "
                out.append(f"{pad}if {guard}{v} {op} {limit!r}:")
                out.append(f"{pad}    return False")
        if "$ref" in schema:
            out.append(f"{pad}if not {self.ref(schema['$ref'])}({v}):")
            out.append(f"{pad}    return False")
        self.object(schema, v, out, depth, only == "object")
        self.array(schema, v, out, depth, only == "array")

    def object(
        self, schema: Mapping[str, Any], v: str, out: list[str], depth: int, known: bool
    ) -> None:
        required, properties = schema.get("required"), schema.get("properties")
        if required is None and properties is None:
            return
        pad = "    " * depth
        if not known:
            out.append(f"{pad}if isinstance({v}, dict):")
            pad, depth = pad + "    ", depth + 1
        if required is not None:
            if not isinstance(required, list) or not all(isinstance(k, str) for k in required):
                raise Unsupported("required")
            for key in required:
                out.append(f"{pad}if {key!r} not in {v}:")
                out.append(f"{pad}    return False")
        if properties is not None:
            if not isinstance(properties, Mapping):
                raise Unsupported("properties")
            for key, sub in properties.items():
                w = self.name("v")
                inner: list[str] = []
                self.node(sub, w, inner, depth + 1)
                if inner:
                    out.append(f"{pad}{w} = {v}.get({key!r}, _MISSING)")
                    out.append(f"{pad}if {w} is not _MISSING:")
                    out.extend(inner)

    def array(
        self, schema: Mapping[str, Any], v: str, out: list[str], depth: int, known: bool
    ) -> None:
        if "items" not in schema:
            return
        pad = "    " * depth
        if not known:
            out.append(f"{pad}if isinstance({v}, list):")
            pad, depth = pad + "    ", depth + 1
        w = self.name("v")
        inner: list[str] = []
        self.node(schema["items"], w, inner, depth + 1)
        if inner:
            out.append(f"{pad}for {w} in {v}:")
            out.extend(inner)

    def build(self, schema: Mapping[str, Any]) -> Check:
        entry = self.function(schema)
        source = "\n".join("\n".join(f) for f in self.functions) + "\n"
        scope: dict[str, Any] = dict(self.constants)
        exec(compile(source, "<vda5050 schema>", "exec"), scope)  # our own generated code
        check: Check = scope[entry]
        return check


_MISSING = object()
_TYPE_NAMES = frozenset({"string", "object", "array", "boolean", "null", "number", "integer"})
_ASSERTIONS = frozenset(
    {"type", "enum", "minimum", "maximum", "required", "properties", "items", "$ref"}
)


def compile_schema(schema: Mapping[str, Any]) -> Check:
    """``check(message)`` is True exactly when ``Draft202012Validator(schema)`` finds no
    error; ``Unsupported`` if the schema needs more than this compiler knows."""
    dialect = schema.get("$schema")
    if dialect is not None and "2020-12" not in str(dialect):
        raise Unsupported(f"dialect {dialect!r}")
    return _Writer(schema).build(schema)
